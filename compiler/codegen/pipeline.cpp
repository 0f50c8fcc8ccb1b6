// Parallel module compilation: every module owns its LLVMContext and TargetMachine, so workers
// share nothing but the (read-only) plan; objects come back as memory buffers.
#include "compiler/codegen/pipeline.h"

#include "compiler/codegen/cpu_kernel.h"
#include "compiler/codegen/descriptor.h"
#include "compiler/codegen/kernel_body.h"

#include <llvm/Config/llvm-config.h>
#include <llvm/IR/LegacyPassManager.h>
#include <llvm/IR/Verifier.h>
#include <llvm/MC/MCSubtargetInfo.h>
#include <llvm/MC/TargetRegistry.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/Host.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/Target/TargetMachine.h>
#include <llvm/Target/TargetOptions.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace polyc::codegen {

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}
double seconds_since(std::uint64_t start_ns) { return (now_ns() - start_ns) * 1e-9; }

std::uint64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u + static_cast<std::uint64_t>(ts.tv_nsec);
}
double cpu_seconds_since(std::uint64_t start_ns) { return (thread_cpu_ns() - start_ns) * 1e-9; }

namespace {

void initialize_llvm() {
  static std::once_flag once;
  std::call_once(once, [] {
    llvm::InitializeNativeTarget();
    llvm::InitializeNativeTargetAsmPrinter();
  });
}

bool has_feature(const std::string& features, const std::string& name) {
  // Last mention wins, as in LLVM's feature strings.
  bool on = false;
  std::size_t pos = 0;
  while (pos <= features.size()) {
    std::size_t end = features.find(',', pos);
    if (end == std::string::npos) end = features.size();
    std::string f = features.substr(pos, end - pos);
    if (f.size() > 1 && f.substr(1) == name) on = f[0] == '+';
    pos = end + 1;
  }
  return on;
}

llvm::CodeGenOpt::Level codegen_level(int level) {
  switch (std::clamp(level, 0, 3)) {
  case 0: return llvm::CodeGenOpt::None;
  case 1: return llvm::CodeGenOpt::Less;
  case 2: return llvm::CodeGenOpt::Default;
  default: return llvm::CodeGenOpt::Aggressive;
  }
}

// LLVM takes an unknown CPU as a generic one without even 64-bit mode and aborts later ("64-bit
// code requested on a subtarget that doesn't support it"): refuse it here, with what to run instead.
void require_known_cpu(const std::string& triple, const std::string& cpu) {
  std::string error;
  const llvm::Target* target = llvm::TargetRegistry::lookupTarget(triple, error);
  if (!target) throw CodegenError("no LLVM target for " + triple + ": " + error);
  std::unique_ptr<llvm::MCSubtargetInfo> info(target->createMCSubtargetInfo(triple, "", ""));
  if (info && !info->isCPUStringValid(cpu))
    throw CodegenError("unknown cpu '" + cpu + "' for " + triple +
                       " (LLVM " LLVM_VERSION_STRING "): use 'native' or a name that `llc-" +
                       std::to_string(LLVM_VERSION_MAJOR) +
                       " -mcpu=help` lists, e.g. x86-64-v3, znver3, skylake-avx512");
}

} // namespace

ResolvedTarget resolve_target(const Options& options) {
  initialize_llvm();
  ResolvedTarget t;
  t.triple = llvm::sys::getProcessTriple();
  if (options.cpu.empty() || options.cpu == "native") {
    t.cpu = llvm::sys::getHostCPUName().str();
    llvm::StringMap<bool> host;
    if (llvm::sys::getHostCPUFeatures(host)) {
      std::vector<std::string> list;
      for (const auto& kv : host) list.push_back((kv.second ? "+" : "-") + kv.first().str());
      std::sort(list.begin(), list.end());
      for (const std::string& f : list) t.features += (t.features.empty() ? "" : ",") + f;
    }
  } else {
    t.cpu = options.cpu;
    require_known_cpu(t.triple, t.cpu);
  }
  if (!options.features.empty()) t.features += (t.features.empty() ? "" : ",") + options.features;

  unsigned bits = 128;
  if (has_feature(t.features, "avx512f")) bits = 512;
  else if (has_feature(t.features, "avx") || has_feature(t.features, "avx2")) bits = 256;
  const unsigned elem = options.precision == Precision::f64 ? 64 : 32;
  t.vector_width = options.vector_width ? options.vector_width : bits / elem;
  if (t.vector_width & (t.vector_width - 1) || t.vector_width > 64)
    throw CodegenError("vector width " + std::to_string(t.vector_width) + " is not a power of two up to 64");
  t.description.precision = options.precision;
  t.description.vector_width = t.vector_width;
  // Embedded broadcast and ymm16-31 need AVX-512 (VL below 512 bits); AVX2 and SSE have 16.
  const bool avx512 = has_feature(t.features, "avx512f") &&
                      (t.vector_width * elem >= 512 || has_feature(t.features, "avx512vl"));
  t.description.broadcast_operands = avx512 || t.vector_width <= 1;
  t.description.vector_registers = avx512 ? 32 : 16;
  return t;
}

std::unique_ptr<llvm::TargetMachine> make_target_machine(const ResolvedTarget& t, const Options& options) {
  initialize_llvm();
  std::string error;
  const llvm::Target* target = llvm::TargetRegistry::lookupTarget(t.triple, error);
  if (!target) throw CodegenError("no LLVM target for " + t.triple + ": " + error);
  llvm::TargetOptions to;
  to.EnableFastISel = options.fast_isel;
  std::unique_ptr<llvm::TargetMachine> tm(target->createTargetMachine(
      t.triple, t.cpu, t.features, to, llvm::Reloc::PIC_, llvm::None, codegen_level(options.opt_level)));
  if (!tm) throw CodegenError("LLVM cannot generate code for cpu '" + t.cpu + "'");
  // FastISel is otherwise on at -O0 and off above: make the option mean what it says.
  tm->setFastISel(options.fast_isel);
  tm->setO0WantsFastISel(options.fast_isel);
  return tm;
}

// One function (or the descriptor) to be emitted into some module.
struct Pipeline::Item {
  std::size_t cost;
  std::function<void(llvm::Module&)> emit;
};

void choose_walk(const TargetDescription& t, const Options& options, KernelSpec& k) {
  if (options.walk == WalkChoice::monomials) return;
  const unsigned max_ops = function_ops(t, options.max_function_ops);
  // Subtrees above a quarter of a chunk (a node costs about 2 operations) are split into their
  // children's, so that chunks can be cut near their size.
  const int unit_nodes = static_cast<int>(std::max(16u, max_ops / 4));
  if (options.walk == WalkChoice::automatic) {
    // Where the kernel is tiled, the nested walk is no more operations and still tiled, and the
    // kernel has no many-paths entry to keep (it walks the monomials and must give the same bits;
    // for a kernel of one path it is the path's own entry, so it is dropped).
    if ((k.multi_path && k.paths.size() > 1) ||
        !tiles_chunks(t, k, KernelBody(t, k, k.accumulators).chunks(max_ops).size()))
      return;
    KernelSpec nested = k;
    nested.walk = Walk::horner;
    nested.horner = HornerForest(k.pattern, unit_nodes);
    nested.accumulators = 1;
    nested.multi_path = false;
    if (nested.horner.operations() > k.tree.multiplies() + k.pattern.num_terms() ||
        !tiles_chunks(t, nested, KernelBody(t, nested, 1).chunks(max_ops).size()))
      return;
    k = std::move(nested);
    return;
  }
  k.walk = Walk::horner;
  k.horner = HornerForest(k.pattern, unit_nodes);
  k.accumulators = 1;   // the subtrees are the independent chains
  k.multi_path = false; // its entry walks the monomials
}

Pipeline::Pipeline(std::span<const poly::PolySystem> systems, const Options& options, CompileReport* report)
    : systems_(systems), options_(options), report_(report ? report : &own_report_) {
  *report_ = CompileReport{};
  std::uint64_t t0 = thread_cpu_ns();
  target_ = resolve_target(options_);
  plan_ = plan_module(systems, options_.shape == CodeShape::folded_constants, options_.union_slack);
  for (KernelSpec& k : plan_.kernels) {
    k.accumulators = options_.accumulators ? options_.accumulators
                                           : auto_accumulators(static_cast<int>(k.pattern.outputs.size()));
    // The many-paths entry where it pays: shared tables, and a kernel small enough to be one
    // function (the entry is about as large as the kernel itself).
    KernelBody body(target_.description, k, k.accumulators);
    k.multi_path = options_.multi_path && !k.folded && body.chunks(options_.max_function_ops).size() == 1;
    choose_walk(target_.description, options_, k);
  }
  report_->times.plan = cpu_seconds_since(t0);
  report_->paths = systems.size();
  report_->kernels = plan_.kernels.size();
  report_->vector_width = target_.vector_width;
  report_->cpu = target_.cpu;
  report_->features = target_.features;
  for (const KernelSpec& k : plan_.kernels) report_->pattern_terms += k.pattern.num_terms();
  for (const PathPlan& p : plan_.paths) report_->path_terms += p.nonzero_terms;
}

Pipeline::~Pipeline() = default;

std::string Pipeline::describe_plan() const {
  std::string text = "; target " + target_.cpu + ", " + std::to_string(target_.vector_width) + " lanes of " +
                     (options_.precision == Precision::f64 ? "double" : "float") + ", " +
                     std::to_string(target_.description.vector_registers) + " vector registers\n" + to_text(plan_);
  for (const KernelSpec& k : plan_.kernels) {
    const KernelBody body(target_.description, k, k.accumulators);
    const std::size_t functions = body.chunks(function_ops(target_.description, options_.max_function_ops)).size();
    text += "; " + k.name + ": " + std::to_string(functions) + (functions == 1 ? " function" : " functions") +
            (k.multi_path ? " and a many-paths entry" : "") +
            (expands_table(target_.description, k, functions) ? ", table broadcast into vectors per call" : "") +
            (tiles_chunks(target_.description, k, functions)
                 ? ", tiled: each function over " + std::to_string(kTileVectors) +
                       " ray vectors, its coefficients broadcast per tile"
                 : "") +
            (has_direct_form(target_.description, k, functions, options_.small_calls)
                 ? ", calls of fewer than " + std::to_string(kDirectVectors) +
                       " ray vectors direct (each coefficient broadcast at its multiply-add)"
                 : "") +
            "\n";
  }
  return text;
}

std::vector<Pipeline::Item> Pipeline::items(bool typed_tables) const {
  std::vector<Item> items;
  const TargetDescription t = target_.description;
  DescriptorInfo info;
  info.module_name = options_.module_name;
  info.producer = "polyc 0.1.0";
  info.target = target_.cpu + " " + target_.features;
  info.precision = options_.precision;
  info.vector_width = target_.vector_width;
  info.folded = options_.shape == CodeShape::folded_constants;
  info.typed_tables = typed_tables;
  items.push_back(
      {systems_.size() * 4 + 16, [this, info](llvm::Module& m) { emit_descriptor(m, systems_, plan_, info); }});
  for (const KernelSpec& k : plan_.kernels) {
    KernelBody body(t, k, k.accumulators);
    std::vector<NodeRange> chunks = body.chunks(function_ops(t, options_.max_function_ops));
    const bool tiled = tiles_chunks(t, k, chunks.size());
    std::span<const double> folded;
    if (k.folded) folded = plan_.paths[k.paths.front()].table;
    std::size_t body_cost = k.tree.multiplies() + 2 * k.pattern.num_terms();
    std::size_t wrapper_cost = 40 + 4 * (k.pattern.num_inputs + k.pattern.outputs.size());
    if (chunks.size() == 1) wrapper_cost += body_cost;
    const bool direct = has_direct_form(t, k, chunks.size(), options_.small_calls);
    items.push_back({wrapper_cost, [&k, t, chunks, folded, direct](llvm::Module& m) {
                       KernelBody b(t, k, k.accumulators);
                       emit_cpu_kernel(m, t, k, b, chunks, folded, direct);
                     }});
    if (direct)
      items.push_back({wrapper_cost, [&k, t, chunks](llvm::Module& m) {
                         KernelBody b(t, k, k.accumulators);
                         emit_cpu_direct_kernel(m, t, k, b, chunks);
                       }});
    if (k.multi_path)
      items.push_back({wrapper_cost, [&k, t, this](llvm::Module& m) {
                         KernelBody b(t, k, k.accumulators);
                         emit_cpu_paths_kernel(m, t, k, b, options_.block_monomials);
                       }});
    if (chunks.size() > 1)
      for (std::size_t c = 0; c < chunks.size(); ++c)
        items.push_back({(direct ? 2 : 1) * body_cost / chunks.size() + 8,
                         [&k, t, c, chunks, folded, tiled, direct](llvm::Module& m) {
          KernelBody b(t, k, k.accumulators);
          if (tiled) b.emit_tiled_chunk_function(m, chunk_symbol(k, c), chunks[c], c == 0, c + 1 == chunks.size());
          else b.emit_chunk_function(m, chunk_symbol(k, c), chunks[c], folded);
          if (direct) b.emit_chunk_function(m, chunk_symbol(k, c) + kDirectSuffix, chunks[c], {});
                         }});
  }
  return items;
}

namespace {

struct Timers {
  std::mutex mutex;
  StageTimes times;
  std::size_t instructions = 0, functions = 0, bytes = 0;
};

// Function attributes that make the code generator use exactly the chosen vectors.
void set_function_attributes(llvm::Module& m, const ResolvedTarget& t, const Options& options) {
  const unsigned bits = t.vector_width * (options.precision == Precision::f64 ? 64 : 32);
  for (llvm::Function& f : m) {
    if (f.isDeclaration()) continue;
    f.addFnAttr("target-cpu", t.cpu);
    if (!t.features.empty()) f.addFnAttr("target-features", t.features);
    f.addFnAttr("min-legal-vector-width", std::to_string(bits));
    f.addFnAttr("prefer-vector-width", std::to_string(std::max(bits, 128u)));
  }
}


// Build, verify, optimize one module; then hand it to `lower` (object or text).
void compile_module(const std::string& name, bool keep_names, const std::function<void(llvm::Module&)>& build,
                    const ResolvedTarget& t, const Options& options, Timers& timers,
                    const std::function<void(llvm::Module&, llvm::TargetMachine&)>& lower) {
  llvm::LLVMContext ctx;
  ctx.setDiscardValueNames(!keep_names); // names only matter in printed IR
  std::uint64_t t0 = thread_cpu_ns();
  auto tm = make_target_machine(t, options);
  auto m = std::make_unique<llvm::Module>(name, ctx);
  m->setTargetTriple(t.triple);
  m->setDataLayout(tm->createDataLayout());
  build(*m);
  set_function_attributes(*m, t, options);
  std::string problems;
  llvm::raw_string_ostream os(problems);
  if (llvm::verifyModule(*m, &os))
    throw CodegenError("internal error: generated IR does not verify: " + os.str().substr(0, 2000));
  double ir = cpu_seconds_since(t0);
  t0 = thread_cpu_ns();
  optimize(*m, tm.get(), options.ir_opt_level);
  double opt = cpu_seconds_since(t0);
  std::size_t instructions = 0, functions = 0;
  for (const llvm::Function& f : *m)
    if (!f.isDeclaration()) instructions += f.getInstructionCount(), ++functions;
  t0 = thread_cpu_ns();
  lower(*m, *tm);
  double mc = cpu_seconds_since(t0);
  std::lock_guard lock(timers.mutex);
  timers.times.ir_build += ir;
  timers.times.optimization += opt;
  timers.times.machine_code += mc;
  timers.instructions += instructions;
  timers.functions += functions;
}

void emit_file(llvm::Module& m, llvm::TargetMachine& tm, llvm::CodeGenFileType type, llvm::SmallVector<char, 0>& out) {
  llvm::raw_svector_ostream os(out);
  llvm::legacy::PassManager pm;
  if (tm.addPassesToEmitFile(pm, os, nullptr, type))
    throw CodegenError("LLVM cannot emit this file type for " + tm.getTargetTriple().str());
  pm.run(m);
}

} // namespace

void optimize(llvm::Module& m, llvm::TargetMachine* tm, int level) {
  if (level <= 0) return;
  llvm::LoopAnalysisManager lam;
  llvm::FunctionAnalysisManager fam;
  llvm::CGSCCAnalysisManager cgam;
  llvm::ModuleAnalysisManager mam;
  llvm::PassBuilder pb(tm);
  pb.registerModuleAnalyses(mam);
  pb.registerCGSCCAnalyses(cgam);
  pb.registerFunctionAnalyses(fam);
  pb.registerLoopAnalyses(lam);
  pb.crossRegisterProxies(lam, fam, cgam, mam);
  llvm::OptimizationLevel ol = level == 1   ? llvm::OptimizationLevel::O1
                               : level == 2 ? llvm::OptimizationLevel::O2
                                            : llvm::OptimizationLevel::O3;
  llvm::ModulePassManager mpm = pb.buildPerModuleDefaultPipeline(ol);
  mpm.run(m, mam);
}

std::vector<llvm::SmallVector<char, 0>> Pipeline::objects(std::size_t partitions) {
  std::uint64_t wall = now_ns();
  std::vector<Item> all = items();
  partitions = std::clamp<std::size_t>(partitions, 1, all.size());
  // Longest item first into the lightest bin (LPT), so modules take similar time.
  std::vector<std::size_t> order(all.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[a].cost > all[b].cost; });
  std::vector<std::vector<std::size_t>> bins(partitions);
  std::vector<std::size_t> load(partitions, 0);
  for (std::size_t i : order) {
    std::size_t lightest = std::min_element(load.begin(), load.end()) - load.begin();
    bins[lightest].push_back(i);
    load[lightest] += all[i].cost;
  }
  std::vector<std::size_t> bin_order(partitions);
  for (std::size_t i = 0; i < partitions; ++i) bin_order[i] = i;
  std::sort(bin_order.begin(), bin_order.end(), [&](std::size_t a, std::size_t b) { return load[a] > load[b]; });

  std::vector<llvm::SmallVector<char, 0>> objects(partitions);
  Timers timers;
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t n; (n = next.fetch_add(1)) < partitions;) {
      std::size_t bin = bin_order[n];
      try {
        compile_module(
            options_.module_name + "." + std::to_string(bin), false,
            [&](llvm::Module& m) {
          for (std::size_t i : bins[bin]) all[i].emit(m);
            },
            target_, options_, timers,
            [&](llvm::Module& m, llvm::TargetMachine& tm) { emit_file(m, tm, llvm::CGFT_ObjectFile, objects[bin]); });
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = partitions; // stop the others early
      }
      std::size_t d = ++done;
      if (options_.progress) options_.progress(d, partitions);
    }
  };
  unsigned threads = std::clamp<unsigned>(options_.threads, 1, static_cast<unsigned>(partitions));
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);

  report_->times.ir_build += timers.times.ir_build;
  report_->times.optimization += timers.times.optimization;
  report_->times.machine_code += timers.times.machine_code;
  report_->ir_instructions += timers.instructions;
  report_->functions += timers.functions;
  report_->modules += partitions;
  for (const auto& o : objects) report_->object_bytes += o.size();
  report_->times.total += report_->times.plan + seconds_since(wall);
  return objects;
}

std::string Pipeline::single(EmitKind kind) {
  std::uint64_t wall = now_ns();
  std::vector<Item> all = items(kind == EmitKind::llvm);
  Timers timers;
  llvm::SmallVector<char, 0> out;
  compile_module(
      options_.module_name, true,
      [&](llvm::Module& m) {
    for (const Item& item : all) item.emit(m);
      },
      target_, options_, timers,
      [&](llvm::Module& m, llvm::TargetMachine& tm) {
    if (kind == EmitKind::llvm) {
      llvm::raw_svector_ostream os(out);
      m.print(os, nullptr);
    } else {
      emit_file(m, tm, kind == EmitKind::assembly ? llvm::CGFT_AssemblyFile : llvm::CGFT_ObjectFile, out);
    }
  });
  report_->times.ir_build += timers.times.ir_build;
  report_->times.optimization += timers.times.optimization;
  report_->times.machine_code += timers.times.machine_code;
  report_->ir_instructions += timers.instructions;
  report_->functions += timers.functions;
  report_->modules += 1;
  report_->object_bytes += out.size();
  report_->times.total += report_->times.plan + seconds_since(wall);
  return std::string(out.begin(), out.end());
}

} // namespace polyc::codegen
