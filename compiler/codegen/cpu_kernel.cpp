// CPU kernel wrapper: ray loop, vector tail through stack buffers (so the body is emitted once,
// which halves compile time against a separate scalar tail), chunk calls for large kernels. On
// targets without broadcast operands (AVX2) the table is broadcast into vectors per call, large
// kernels run tiled, and the many-paths entry takes two ray vectors per step.
#include "compiler/codegen/cpu_kernel.h"

#include <llvm/IR/Constants.h>
#include <llvm/IR/GlobalVariable.h>

#include <functional>

namespace polyc::codegen {

namespace {
llvm::Function* declare_kernel_function(llvm::Module& m, const std::string& name) {
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, ptr, llvm::Type::getInt64Ty(ctx), ptr}, false);
  llvm::Function* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->setVisibility(llvm::GlobalValue::HiddenVisibility); // reached through the descriptor only
  f->addFnAttr(llvm::Attribute::NoUnwind);
  return f;
}

// Calls of fewer than kDirectVectors ray vectors to `direct` (when there is one); the builder
// goes on in the block for the others.
void hand_small_calls(llvm::IRBuilder<>& b, llvm::Function* f, llvm::Function* direct, unsigned W) {
  if (!direct) return;
  llvm::LLVMContext& ctx = b.getContext();
  llvm::BasicBlock* small = llvm::BasicBlock::Create(ctx, "small", f);
  llvm::BasicBlock* large = llvm::BasicBlock::Create(ctx, "large", f);
  b.CreateCondBr(b.CreateICmpULT(f->getArg(2), b.getInt64(static_cast<std::uint64_t>(kDirectVectors) * W)), small,
                 large);
  b.SetInsertPoint(small);
  b.CreateCall(direct, {f->getArg(0), f->getArg(1), f->getArg(2), f->getArg(3)});
  b.CreateRetVoid();
  b.SetInsertPoint(large);
}

std::string direct_symbol(const KernelSpec& k) { return kernel_symbol(k) + kDirectSuffix; }
} // namespace

llvm::Function* declare_cpu_kernel(llvm::Module& m, const KernelSpec& k) {
  return declare_kernel_function(m, kernel_symbol(k));
}

namespace {
// The normalization header is loaded once before the ray loop; terms come from `rest`.
class PrefetchedHeader final : public CoefficientSource {
public:
  PrefetchedHeader(std::vector<llvm::Value*> header, CoefficientSource& rest)
      : header_(std::move(header)), rest_(rest) {}
  llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) override {
    return index < header_.size() ? header_[index] : rest_.get(b, index);
  }

private:
  std::vector<llvm::Value*> header_;
  CoefficientSource& rest_;
};

// The table broadcast into full vectors on the stack: each multiply-add reads its coefficient as a
// plain vector memory operand (folded into the vfmadd), not through a vbroadcastss of its own.
class ExpandedTable final : public CoefficientSource {
public:
  ExpandedTable(llvm::Type* lane, llvm::Value* vectors, llvm::Align align)
      : lane_(lane), vectors_(vectors), align_(align) {}
  llvm::Value* get(llvm::IRBuilder<>& b, std::size_t index) override {
    return b.CreateAlignedLoad(lane_, b.CreateConstInBoundsGEP1_64(lane_, vectors_, index), align_);
  }

private:
  llvm::Type* lane_;
  llvm::Value* vectors_;
  llvm::Align align_;
};

// Half of a 32 KiB L1D: the ray buffers stream through the other half.
constexpr std::size_t kExpandedTableBytes = 16 * 1024;
} // namespace

std::size_t table_entries(const KernelSpec& k) {
  return 2 * static_cast<std::size_t>(k.pattern.num_inputs) + k.pattern.num_terms();
}

unsigned function_ops(const TargetDescription& t, unsigned max_function_ops) {
  // A multiply-add costs 2 operations: 1000 operations hold at most 500 terms, 16 KiB of vectors.
  return !t.broadcast_operands && t.vector_width > 1 ? std::min(max_function_ops, 1000u) : max_function_ops;
}

bool tiles_chunks(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks) {
  return !t.broadcast_operands && !k.folded && t.vector_width > 1 && num_chunks > 1;
}

namespace {

// A loop `index` = 0 .. bound - 1 (bound >= 1) from the builder's block, `emit` filling its body
// (which may add blocks); the builder ends in the block after it.
void counted_loop(llvm::IRBuilder<>& b, llvm::Function* f, const std::string& name, const char* index,
                  llvm::Value* bound, const std::function<void(llvm::Value*)>& emit) {
  llvm::LLVMContext& ctx = b.getContext();
  llvm::BasicBlock* pre = b.GetInsertBlock();
  llvm::BasicBlock* loop = llvm::BasicBlock::Create(ctx, name, f);
  b.CreateBr(loop);
  b.SetInsertPoint(loop);
  llvm::PHINode* i = b.CreatePHI(b.getInt64Ty(), 2, index);
  i->addIncoming(b.getInt64(0), pre);
  emit(i);
  llvm::Value* next = b.CreateAdd(i, b.getInt64(1));
  i->addIncoming(next, b.GetInsertBlock());
  llvm::BasicBlock* done = llvm::BasicBlock::Create(ctx, name + ".done", f);
  b.CreateCondBr(b.CreateICmpULT(next, bound), loop, done);
  b.SetInsertPoint(done);
}

// The tiled form of a chunked kernel: per tile of kTileVectors ray vectors, each chunk run on
// every vector of the tile with its coefficients broadcast once into a buffer of vectors (its code
// and coefficients stay hot in the op cache and L1). Two buffers: while chunk c runs on one, its
// vector loop broadcasts the next chunk's coefficients into the other, a slice per ray vector, so
// that those loads and stores overlap the multiply-adds instead of idling the FMA pipes between
// the chunks (the last tile of a call skips the next tile's first chunk); the normalization runs
// in the first chunk's loop (Zen 3, both shapes timed interleaved in one process: about 2 %
// faster at image degrees 5, 7). The first chunk starts the
// sums from the constant terms and the last stores them to the outputs itself, sparing two loads
// and two stores per sum and ray vector (1-3 % at degree 5: these kernels are bound by the vector
// loads and stores beside their multiply-adds). The count % W last rays run as one more vector of
// the last tile, zero-padded in staging buffers.
void emit_tiled_kernel(llvm::Function* f, const TargetDescription& t, const KernelSpec& k, const KernelBody& body,
                       const std::vector<NodeRange>& chunks, llvm::Function* direct) {
  llvm::Module& m = *f->getParent();
  llvm::LLVMContext& ctx = m.getContext();
  const unsigned W = t.vector_width;
  const int n_in = k.pattern.num_inputs;
  const int n_out = static_cast<int>(k.pattern.outputs.size());
  const std::size_t n_slots = body.num_accumulator_slots();
  llvm::Type* T = scalar_type(ctx, t.precision);
  llvm::Type* lane = lane_type(ctx, t);
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  llvm::Type* i32 = llvm::Type::getInt32Ty(ctx);
  const llvm::Align elem_align(scalar_bytes(t.precision));
  const llvm::Align lane_align(scalar_bytes(t.precision) * W);
  llvm::Value* inputs = f->getArg(0);
  llvm::Value* outputs = f->getArg(1);
  llvm::Value* count = f->getArg(2);
  llvm::Value* table_arg = f->getArg(3);

  auto block = [&](const std::string& name) { return llvm::BasicBlock::Create(ctx, name, f); };
  llvm::IRBuilder<> b(block("entry"));
  std::vector<llvm::Value*> in_ptr, out_ptr;
  for (int i = 0; i < n_in; ++i)
    in_ptr.push_back(b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, inputs, i), llvm::Align(8)));
  for (int o = 0; o < n_out; ++o)
    out_ptr.push_back(b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, outputs, o), llvm::Align(8)));
  auto stack = [&](llvm::Type* type, std::size_t n, const char* name, llvm::Align align) {
    llvm::AllocaInst* a = b.CreateAlloca(type, b.getInt32(static_cast<unsigned>(n)), name);
    a->setAlignment(align);
    return a;
  };
  std::vector<std::vector<std::size_t>> terms;
  std::size_t most = 1;
  for (const NodeRange& r : chunks) {
    terms.push_back(body.chunk_terms(r, terms.empty()));
    most = std::max(most, terms.back().size());
  }
  llvm::Value* u_mem = stack(lane, kTileVectors * n_in, "u.tile", lane_align);
  llvm::Value* slot_mem = stack(lane, kTileVectors * n_slots, "acc.tile", lane_align);
  llvm::Value* vectors = stack(lane, most, "chunk.vectors.a", lane_align);
  llvm::Value* vectors_b = stack(lane, most, "chunk.vectors.b", lane_align);
  TableCoefficients table(t, table_arg);
  std::vector<llvm::Value*> header;
  for (int i = 0; i < 2 * n_in; ++i) header.push_back(table.get(b, i));
  PrefetchedHeader source(header, table);
  // The tiles run the full vectors and, when count % W rays are left, one more: those rays
  // zero-padded in staging vectors, whose outputs are copied out after the tiles.
  llvm::Value* full = b.CreateAnd(count, b.getInt64(~static_cast<std::uint64_t>(W - 1)), "full");
  llvm::Value* rem = b.CreateSub(count, full, "rem");
  llvm::Value* padded = b.CreateAdd(
      full, b.CreateSelect(b.CreateICmpEQ(rem, b.getInt64(0)), b.getInt64(0), b.getInt64(W)), "padded");
  llvm::Value* in_stage = stack(lane, n_in, "in.stage", lane_align);
  llvm::Value* out_stage = stack(lane, n_out, "out.stage", lane_align);
  llvm::Value* out_list = stack(ptr, n_out, "out.list", llvm::Align(8));
  llvm::BasicBlock* prologue = block("prologue");
  llvm::BasicBlock* tile = block("tile");
  llvm::BasicBlock* after = block("tiles.done");
  llvm::BasicBlock* exit = block("exit");
  hand_small_calls(b, f, direct, W);
  b.CreateCondBr(b.CreateICmpEQ(padded, b.getInt64(0)), exit, prologue);

  // A loop v = 0 .. nv over the vectors of the tile; `emit` fills its body.
  llvm::Value* nv = nullptr;
  auto vector_loop = [&](const std::string& name, const std::function<void(llvm::Value*)>& emit) {
    counted_loop(b, f, name, "v", nv, emit);
  };

  // The chunks' term indices as constant arrays (what the broadcast loops read).
  std::vector<llvm::GlobalVariable*> index_arrays;
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    std::vector<std::uint32_t> idx(terms[c].begin(), terms[c].end());
    auto* data = llvm::ConstantDataArray::get(ctx, idx);
    index_arrays.push_back(new llvm::GlobalVariable(m, data->getType(), true, llvm::GlobalValue::PrivateLinkage, data,
                                                    chunk_symbol(k, c) + ".terms"));
  }
  // Broadcast entries [lo, hi) of chunk c's coefficients into `dst` (nothing when lo >= hi).
  auto broadcast = [&](std::size_t c, llvm::Value* dst, llvm::Value* lo, llvm::Value* hi, const std::string& name) {
    llvm::BasicBlock* pre = b.GetInsertBlock();
    llvm::BasicBlock* loop = block(name);
    llvm::BasicBlock* done = block(name + ".done");
    b.CreateCondBr(b.CreateICmpULT(lo, hi), loop, done);
    b.SetInsertPoint(loop);
    llvm::PHINode* j = b.CreatePHI(i64, 2, "j");
    j->addIncoming(lo, pre);
    llvm::Value* at = b.CreateZExt(
        b.CreateAlignedLoad(i32, b.CreateInBoundsGEP(i32, index_arrays[c], j), llvm::Align(4)), i64);
    llvm::Value* coefficient = b.CreateAlignedLoad(T, b.CreateInBoundsGEP(T, table_arg, at), elem_align);
    b.CreateAlignedStore(b.CreateVectorSplat(W, coefficient), b.CreateInBoundsGEP(lane, dst, j), lane_align);
    llvm::Value* j1 = b.CreateAdd(j, b.getInt64(1));
    j->addIncoming(j1, b.GetInsertBlock());
    b.CreateCondBr(b.CreateICmpULT(j1, hi), loop, done);
    b.SetInsertPoint(done);
  };
  // prologue: the staged last rays, and the first chunk's coefficients for the first tile.
  b.SetInsertPoint(prologue);
  // Rays [full, full + rem) of the caller's arrays to the zeroed staging vectors (`in`) or back
  // (nothing when rem is 0).
  auto stage = [&](const std::string& name, bool in) {
    llvm::BasicBlock* copy = block(name);
    llvm::BasicBlock* done = block(name + ".done");
    b.CreateCondBr(b.CreateICmpEQ(rem, b.getInt64(0)), done, copy);
    b.SetInsertPoint(copy);
    if (in) {
      for (int i = 0; i < n_in; ++i)
        b.CreateAlignedStore(llvm::ConstantFP::get(lane, 0.0), b.CreateConstInBoundsGEP1_64(lane, in_stage, i),
                             lane_align);
      for (int o = 0; o < n_out; ++o)
        b.CreateAlignedStore(b.CreateConstInBoundsGEP1_64(lane, out_stage, o),
                             b.CreateConstInBoundsGEP1_64(ptr, out_list, o), llvm::Align(8));
    }
    counted_loop(b, f, name + ".ray", "j", rem, [&](llvm::Value* j) {
      llvm::Value* r = b.CreateAdd(full, j);
      for (int a = 0; a < (in ? n_in : n_out); ++a) {
        llvm::Value* user = b.CreateInBoundsGEP(T, in ? in_ptr[a] : out_ptr[a], r);
        llvm::Value* staged = b.CreateInBoundsGEP(T, b.CreateConstInBoundsGEP1_64(lane, in ? in_stage : out_stage, a),
                                                  j);
        b.CreateAlignedStore(b.CreateAlignedLoad(T, in ? user : staged, elem_align), in ? staged : user, elem_align);
      }
    });
    b.CreateBr(done);
    b.SetInsertPoint(done);
  };
  stage("stage.in", true);
  broadcast(0, vectors, b.getInt64(0), b.getInt64(terms[0].size()), "expand.first");
  llvm::BasicBlock* ready = b.GetInsertBlock();
  b.CreateBr(tile);
  b.SetInsertPoint(tile);
  llvm::PHINode* base = b.CreatePHI(i64, 2, "base");
  base->addIncoming(b.getInt64(0), ready);
  llvm::PHINode* parity = b.CreatePHI(b.getInt1Ty(), 2, "parity");
  parity->addIncoming(b.getFalse(), ready);
  llvm::Value* left = b.CreateUDiv(b.CreateSub(padded, base), b.getInt64(W));
  nv = b.CreateSelect(b.CreateICmpULT(left, b.getInt64(kTileVectors)), left, b.getInt64(kTileVectors), "nv");
  auto ray = [&](llvm::Value* v) { return b.CreateAdd(base, b.CreateMul(v, b.getInt64(W))); };
  llvm::Value* next = b.CreateAdd(base, b.getInt64(static_cast<std::uint64_t>(kTileVectors) * W), "next");
  llvm::Value* more = b.CreateICmpULT(next, padded, "more"); // another tile follows this one
  llvm::Value* p = parity;
  const std::size_t n_chunks = chunks.size();
  for (std::size_t c = 0; c < n_chunks; ++c) {
    llvm::Value* cur = b.CreateSelect(p, vectors_b, vectors);
    llvm::Value* other = b.CreateSelect(p, vectors, vectors_b);
    const std::size_t following = (c + 1) % n_chunks; // chunk 0 again for the next tile, if any
    llvm::Value* n_next = b.getInt64(terms[following].size());
    if (following == 0) n_next = b.CreateSelect(more, n_next, b.getInt64(0));
    // Entries per vector: the next chunk's broadcast spread evenly over this tile's vectors.
    llvm::Value* per = b.CreateUDiv(b.CreateAdd(n_next, b.CreateSub(nv, b.getInt64(1))), nv);
    llvm::Function* fn = body.declare_chunk_function(m, chunk_symbol(k, c), true);
    vector_loop("chunk." + std::to_string(c), [&](llvm::Value* v) {
      llvm::Value* u_v = b.CreateInBoundsGEP(lane, u_mem, b.CreateMul(v, b.getInt64(n_in)));
      llvm::Value* s_v = b.CreateInBoundsGEP(lane, slot_mem, b.CreateMul(v, b.getInt64(n_slots)));
      llvm::Value* r = ray(v);
      llvm::Value* staged = b.CreateICmpEQ(r, full); // the zero-padded last rays
      if (c == 0) {
        std::vector<llvm::Value*> physical;
        for (int i = 0; i < n_in; ++i) {
          llvm::Value* src = b.CreateSelect(staged, b.CreateConstInBoundsGEP1_64(lane, in_stage, i),
                                            b.CreateInBoundsGEP(T, in_ptr[i], r));
          physical.push_back(b.CreateAlignedLoad(lane, src, elem_align));
        }
        std::vector<llvm::Value*> u = body.normalize(b, physical, source);
        for (int i = 0; i < n_in; ++i)
          b.CreateAlignedStore(u[i], b.CreateConstInBoundsGEP1_64(lane, u_v, i), lane_align);
      }
      // The first chunk starts the sums from the constant terms, the last stores them to `outputs`.
      llvm::CallInst* call = b.CreateCall(
          fn, {u_v, s_v, cur, b.CreateSelect(staged, out_list, outputs), b.CreateSelect(staged, b.getInt64(0), r)});
      call->setCallingConv(fn->getCallingConv());
      llvm::Value* lo = b.CreateMul(v, per);
      llvm::Value* hi = b.CreateAdd(lo, per);
      hi = b.CreateSelect(b.CreateICmpULT(hi, n_next), hi, n_next);
      broadcast(following, other, lo, hi, "expand." + std::to_string(following));
    });
    p = b.CreateNot(p);
  }
  base->addIncoming(next, b.GetInsertBlock());
  parity->addIncoming(p, b.GetInsertBlock());
  b.CreateCondBr(more, tile, after);

  // tiles.done: the staged rays' outputs to the caller's arrays.
  b.SetInsertPoint(after);
  stage("stage.out", false);
  b.CreateBr(exit);
  b.SetInsertPoint(exit);
  b.CreateRetVoid();
}
} // namespace

bool has_direct_form(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks, bool small_calls) {
  return small_calls && (tiles_chunks(t, k, num_chunks) || expands_table(t, k, num_chunks));
}

bool expands_table(const TargetDescription& t, const KernelSpec& k, std::size_t num_chunks) {
  const std::size_t lane_bytes = scalar_bytes(t.precision) * std::max(1u, t.vector_width);
  return !t.broadcast_operands && !k.folded && t.vector_width > 1 && num_chunks <= 1 &&
         table_entries(k) * lane_bytes <= kExpandedTableBytes;
}

namespace {
// The ray loop around the body: vectors straight from the caller's arrays, the last partial one
// through staging vectors; with `expand`, the table broadcast into vectors first.
void emit_loop_kernel(llvm::Function* f, const TargetDescription& t, const KernelSpec& k, const KernelBody& body,
                      const std::vector<NodeRange>& chunks, std::span<const double> folded_table, bool expand,
                      llvm::Function* direct, const std::string& chunk_suffix) {
  llvm::Module& m = *f->getParent();
  llvm::LLVMContext& ctx = m.getContext();
  const unsigned W = std::max(1u, t.vector_width);
  const int n_in = k.pattern.num_inputs;
  const int n_out = static_cast<int>(k.pattern.outputs.size());
  llvm::Type* T = scalar_type(ctx, t.precision);
  llvm::Type* lane = lane_type(ctx, t);
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  const llvm::Align elem_align(scalar_bytes(t.precision));
  const llvm::Align lane_align(scalar_bytes(t.precision) * W);

  llvm::Value* inputs = f->getArg(0);
  llvm::Value* outputs = f->getArg(1);
  llvm::Value* count = f->getArg(2);
  llvm::Value* table_arg = f->getArg(3);
  inputs->setName("inputs");
  outputs->setName("outputs");
  count->setName("count");
  table_arg->setName("table");

  auto* entry = llvm::BasicBlock::Create(ctx, "entry", f);
  auto* head = llvm::BasicBlock::Create(ctx, "head", f);
  auto* tail_in = W > 1 ? llvm::BasicBlock::Create(ctx, "tail.in", f) : nullptr;
  auto* body_bb = llvm::BasicBlock::Create(ctx, "body", f);
  auto* latch = llvm::BasicBlock::Create(ctx, "latch", f);
  auto* tail_out = W > 1 ? llvm::BasicBlock::Create(ctx, "tail.out", f) : nullptr;
  auto* exit = llvm::BasicBlock::Create(ctx, "exit", f);

  llvm::IRBuilder<> b(entry);
  std::vector<llvm::Value*> in_ptr, out_ptr, in_buf, out_buf;
  for (int i = 0; i < n_in; ++i)
    in_ptr.push_back(b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, inputs, i), llvm::Align(8),
                                         "in." + std::to_string(i)));
  for (int o = 0; o < n_out; ++o)
    out_ptr.push_back(b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, outputs, o), llvm::Align(8),
                                          "out." + std::to_string(o)));
  if (W > 1) {
    auto staging = [&](const char* name) {
      llvm::AllocaInst* a = b.CreateAlloca(lane, nullptr, name);
      a->setAlignment(lane_align);
      return a;
    };
    for (int i = 0; i < n_in; ++i) in_buf.push_back(staging("in.buf"));
    for (int o = 0; o < n_out; ++o) out_buf.push_back(staging("out.buf"));
  }
  const bool chunked = chunks.size() > 1;
  llvm::Value *u_mem = nullptr, *slot_mem = nullptr;
  if (chunked) {
    u_mem = b.CreateAlloca(lane, b.getInt32(n_in), "u.mem");
    slot_mem = b.CreateAlloca(lane, b.getInt32(static_cast<unsigned>(body.num_accumulator_slots())), "acc.mem");
    llvm::cast<llvm::AllocaInst>(u_mem)->setAlignment(lane_align);
    llvm::cast<llvm::AllocaInst>(slot_mem)->setAlignment(lane_align);
  }
  TableCoefficients table(t, table_arg);
  FoldedCoefficients folded(t, folded_table);
  llvm::AllocaInst* vectors = nullptr;
  if (expand) {
    vectors = b.CreateAlloca(lane, b.getInt32(static_cast<unsigned>(table_entries(k))), "table.vectors");
    vectors->setAlignment(lane_align);
  }
  ExpandedTable expanded(lane, vectors, lane_align);
  CoefficientSource& terms = k.folded ? static_cast<CoefficientSource&>(folded)
                             : expand ? static_cast<CoefficientSource&>(expanded)
                                      : table;
  // The header is broadcast once here, before the loop, whatever the shape.
  CoefficientSource& header_source = k.folded ? static_cast<CoefficientSource&>(folded) : table;
  std::vector<llvm::Value*> header;
  for (int i = 0; i < 2 * n_in; ++i) header.push_back(header_source.get(b, i));
  PrefetchedHeader source(header, terms);
  hand_small_calls(b, f, direct, W);
  llvm::BasicBlock* pre_head = b.GetInsertBlock();
  if (expand) {
    // expand: once per call, every table entry broadcast into a vector (an IR loop, so the
    // compile time does not grow with the terms).
    auto* loop = llvm::BasicBlock::Create(ctx, "expand", f, head);
    b.CreateCondBr(b.CreateICmpEQ(count, b.getInt64(0)), exit, loop);
    b.SetInsertPoint(loop);
    llvm::PHINode* j = b.CreatePHI(i64, 2, "j");
    j->addIncoming(b.getInt64(0), pre_head);
    llvm::Value* v = b.CreateAlignedLoad(T, b.CreateInBoundsGEP(T, table_arg, j), elem_align);
    b.CreateAlignedStore(b.CreateVectorSplat(W, v), b.CreateInBoundsGEP(lane, vectors, j), lane_align);
    llvm::Value* j1 = b.CreateAdd(j, b.getInt64(1));
    j->addIncoming(j1, loop);
    b.CreateCondBr(b.CreateICmpULT(j1, b.getInt64(table_entries(k))), loop, head);
    pre_head = loop;
  } else {
    b.CreateCondBr(b.CreateICmpEQ(count, b.getInt64(0)), exit, head);
  }

  // head: i, and whether a full vector of rays remains.
  b.SetInsertPoint(head);
  llvm::PHINode* i = b.CreatePHI(i64, 2, "i");
  i->addIncoming(b.getInt64(0), pre_head);
  llvm::Value* rem = b.CreateSub(count, i, "rem");
  llvm::BasicBlock* tail_copy = nullptr;
  if (W > 1) {
    b.CreateCondBr(b.CreateICmpUGE(rem, b.getInt64(W)), body_bb, tail_in);
    // tail.in: zero the staging vectors, then copy the remaining rays in.
    b.SetInsertPoint(tail_in);
    for (llvm::Value* buf : in_buf) b.CreateAlignedStore(llvm::ConstantFP::get(lane, 0.0), buf, lane_align);
    tail_copy = llvm::BasicBlock::Create(ctx, "tail.in.copy", f, body_bb);
    b.CreateBr(tail_copy);
    b.SetInsertPoint(tail_copy);
    llvm::PHINode* j = b.CreatePHI(i64, 2, "j");
    j->addIncoming(b.getInt64(0), tail_in);
    llvm::Value* ij = b.CreateAdd(i, j);
    for (int k2 = 0; k2 < n_in; ++k2) {
      llvm::Value* v = b.CreateAlignedLoad(T, b.CreateInBoundsGEP(T, in_ptr[k2], ij), elem_align);
      b.CreateAlignedStore(v, b.CreateInBoundsGEP(T, in_buf[k2], j), elem_align);
    }
    llvm::Value* j1 = b.CreateAdd(j, b.getInt64(1));
    j->addIncoming(j1, tail_copy);
    b.CreateCondBr(b.CreateICmpULT(j1, rem), tail_copy, body_bb);
  } else {
    b.CreateBr(body_bb);
  }

  // body: the polynomial on one vector of rays, from the buffers or the staging vectors.
  b.SetInsertPoint(body_bb);
  std::vector<llvm::Value*> src, dst;
  llvm::PHINode* is_tail = nullptr;
  if (W > 1) {
    for (int k2 = 0; k2 < n_in; ++k2) {
      llvm::PHINode* p = b.CreatePHI(ptr, 2);
      src.push_back(p);
    }
    for (int o = 0; o < n_out; ++o) dst.push_back(b.CreatePHI(ptr, 2));
    is_tail = b.CreatePHI(b.getInt1Ty(), 2, "is.tail");
    // Incoming values are created in their blocks.
    llvm::IRBuilder<> hb(head->getTerminator());
    llvm::IRBuilder<> tb(tail_copy->getTerminator());
    for (int k2 = 0; k2 < n_in; ++k2) {
      auto* p = llvm::cast<llvm::PHINode>(src[k2]);
      p->addIncoming(hb.CreateInBoundsGEP(T, in_ptr[k2], i), head);
      p->addIncoming(in_buf[k2], tail_copy);
    }
    for (int o = 0; o < n_out; ++o) {
      auto* p = llvm::cast<llvm::PHINode>(dst[o]);
      p->addIncoming(hb.CreateInBoundsGEP(T, out_ptr[o], i), head);
      p->addIncoming(out_buf[o], tail_copy);
    }
    is_tail->addIncoming(b.getFalse(), head);
    is_tail->addIncoming(b.getTrue(), tail_copy);
  } else {
    for (int k2 = 0; k2 < n_in; ++k2) src.push_back(b.CreateInBoundsGEP(T, in_ptr[k2], i));
    for (int o = 0; o < n_out; ++o) dst.push_back(b.CreateInBoundsGEP(T, out_ptr[o], i));
  }
  std::vector<llvm::Value*> physical;
  for (int k2 = 0; k2 < n_in; ++k2) physical.push_back(b.CreateAlignedLoad(lane, src[k2], elem_align));
  const std::vector<llvm::Value*> results = body.evaluate(b, m, physical, source, chunks, u_mem, slot_mem, table_arg,
                                                          chunk_suffix);
  for (int o = 0; o < n_out; ++o) b.CreateAlignedStore(results[o], dst[o], elem_align);
  if (W > 1) b.CreateCondBr(is_tail, tail_out, latch);
  else b.CreateBr(latch);

  b.SetInsertPoint(latch);
  llvm::Value* next = b.CreateAdd(i, b.getInt64(W), "i.next");
  i->addIncoming(next, latch);
  b.CreateCondBr(b.CreateICmpULT(next, count), head, exit);

  if (W > 1) {
    // tail.out: copy the valid lanes of the staged results out.
    b.SetInsertPoint(tail_out);
    auto* copy = llvm::BasicBlock::Create(ctx, "tail.out.copy", f, exit);
    b.CreateBr(copy);
    b.SetInsertPoint(copy);
    llvm::PHINode* j = b.CreatePHI(i64, 2, "j");
    j->addIncoming(b.getInt64(0), tail_out);
    llvm::Value* ij = b.CreateAdd(i, j);
    for (int o = 0; o < n_out; ++o) {
      llvm::Value* v = b.CreateAlignedLoad(T, b.CreateInBoundsGEP(T, out_buf[o], j), elem_align);
      b.CreateAlignedStore(v, b.CreateInBoundsGEP(T, out_ptr[o], ij), elem_align);
    }
    llvm::Value* j1 = b.CreateAdd(j, b.getInt64(1));
    j->addIncoming(j1, copy);
    b.CreateCondBr(b.CreateICmpULT(j1, rem), copy, exit);
  }

  b.SetInsertPoint(exit);
  b.CreateRetVoid();
}
} // namespace

llvm::Function* emit_cpu_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                const KernelBody& body, const std::vector<NodeRange>& chunks,
                                std::span<const double> folded_table, bool small_calls) {
  llvm::Function* f = declare_cpu_kernel(m, k);
  llvm::Function* direct = has_direct_form(t, k, chunks.size(), small_calls)
                               ? declare_kernel_function(m, direct_symbol(k))
                               : nullptr;
  if (tiles_chunks(t, k, chunks.size())) emit_tiled_kernel(f, t, k, body, chunks, direct);
  else emit_loop_kernel(f, t, k, body, chunks, folded_table, expands_table(t, k, chunks.size()), direct, "");
  return f;
}

llvm::Function* emit_cpu_direct_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                       const KernelBody& body, const std::vector<NodeRange>& chunks) {
  llvm::Function* f = declare_kernel_function(m, direct_symbol(k));
  emit_loop_kernel(f, t, k, body, chunks, {}, false, nullptr, chunks.size() > 1 ? kDirectSuffix : "");
  return f;
}

std::string paths_kernel_symbol(const KernelSpec& k) { return "polyc_" + k.name + ".paths"; }

llvm::Function* declare_cpu_paths_kernel(llvm::Module& m, const KernelSpec& k) {
  std::string name = paths_kernel_symbol(k);
  if (llvm::Function* f = m.getFunction(name)) return f;
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {ptr, ptr, i64, ptr, i64}, false);
  llvm::Function* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, name, m);
  f->setVisibility(llvm::GlobalValue::HiddenVisibility);
  f->addFnAttr(llvm::Attribute::NoUnwind);
  return f;
}

llvm::Function* emit_cpu_paths_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                      const KernelBody& body, unsigned block_monomials) {
  llvm::Function* f = declare_cpu_paths_kernel(m, k);
  llvm::LLVMContext& ctx = m.getContext();
  const unsigned W = std::max(1u, t.vector_width);
  const int n_in = k.pattern.num_inputs;
  const int n_out = static_cast<int>(k.pattern.outputs.size());
  llvm::Type* T = scalar_type(ctx, t.precision);
  llvm::Type* lane = lane_type(ctx, t);
  llvm::Type* ptr = llvm::PointerType::get(ctx, 0);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  const llvm::Align elem_align(scalar_bytes(t.precision));
  llvm::Value* inputs = f->getArg(0);
  llvm::Value* outputs = f->getArg(1);
  llvm::Value* count = f->getArg(2);
  llvm::Value* tables = f->getArg(3);
  llvm::Value* num_paths = f->getArg(4);
  inputs->setName("inputs");
  outputs->setName("outputs");
  count->setName("count");
  tables->setName("tables");
  num_paths->setName("num_paths");

  auto* entry = llvm::BasicBlock::Create(ctx, "entry", f);
  auto* check = llvm::BasicBlock::Create(ctx, "check", f);
  auto* ray = llvm::BasicBlock::Create(ctx, "ray", f);
  llvm::IRBuilder<> b(entry);
  std::vector<llvm::Value*> in_ptr;
  for (int i = 0; i < n_in; ++i)
    in_ptr.push_back(b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, inputs, i), llvm::Align(8)));
  llvm::AllocaInst* in_off = b.CreateAlloca(ptr, b.getInt32(n_in), "in.tail");
  llvm::AllocaInst* out_off = b.CreateAlloca(ptr, b.getInt32(n_out), "out.tail");
  llvm::Value* table0 = b.CreateAlignedLoad(ptr, tables, llvm::Align(8), "table0");
  TableCoefficients first(t, table0);
  std::vector<llvm::Value*> header;
  for (int i = 0; i < 2 * n_in; ++i) header.push_back(first.get(b, i));
  std::vector<NodeRange> blocks = body.monomial_blocks(block_monomials);
  // 16-register targets without broadcast operands: two ray vectors per step, so that each
  // coefficient broadcast feeds two multiply-adds, the outputs in groups whose accumulators for
  // both vectors fit the registers (monomials are reloaded from the stack either way).
  const bool paired = !t.broadcast_operands && W > 1 && blocks.size() == 1;
  const unsigned step = paired ? 2 * W : W;
  std::vector<std::vector<bool>> groups;
  if (paired) {
    const unsigned per_group = std::max(1u, (t.vector_registers - 2) /
                                                (2 * std::max(1u, body.accumulators()))); // 2: coefficient, spare
    const unsigned n_groups = (static_cast<unsigned>(n_out) + per_group - 1) / per_group;
    // Outputs dealt round robin (x-like and y-like outputs alternate: measured 83 % of the FMA
    // peak against 79 % for contiguous groups, 861 ghosts on Zen 3).
    for (unsigned g = 0; g < n_groups; ++g) {
      groups.emplace_back(n_out, false);
      for (int o = 0; o < n_out; ++o) groups.back()[o] = static_cast<unsigned>(o) % n_groups == g;
    }
  }
  llvm::Value* full = b.CreateAnd(count, b.getInt64(~static_cast<std::uint64_t>(step - 1)), "full");
  auto* exit = llvm::BasicBlock::Create(ctx, "exit", f);
  b.CreateCondBr(b.CreateICmpEQ(num_paths, b.getInt64(0)), exit, check);
  auto* tail = llvm::BasicBlock::Create(ctx, "tail", f);
  b.SetInsertPoint(check);
  b.CreateCondBr(b.CreateICmpEQ(full, b.getInt64(0)), tail, ray);

  // ray: one vector of rays, block after block, path after path.
  b.SetInsertPoint(ray);
  llvm::PHINode* i = b.CreatePHI(i64, 2, "i");
  i->addIncoming(b.getInt64(0), check);
  std::vector<llvm::Value*> physical;
  for (int v = 0; v < n_in; ++v)
    physical.push_back(b.CreateAlignedLoad(lane, b.CreateInBoundsGEP(T, in_ptr[v], i), elem_align));
  PrefetchedHeader norm(header, first);
  std::vector<llvm::Value*> u = body.normalize(b, physical, norm);
  if (paired) {
    llvm::Value* i_b = b.CreateAdd(i, b.getInt64(W));
    std::vector<llvm::Value*> physical_b;
    for (int v = 0; v < n_in; ++v)
      physical_b.push_back(b.CreateAlignedLoad(lane, b.CreateInBoundsGEP(T, in_ptr[v], i_b), elem_align));
    std::vector<llvm::Value*> u_b = body.normalize(b, physical_b, norm);
    KernelBody::MonomialValues values = body.monomials(b, u, blocks[0]);
    KernelBody::MonomialValues values_b = body.monomials(b, u_b, blocks[0]);
    llvm::BasicBlock* pre = b.GetInsertBlock();
    auto* loop = llvm::BasicBlock::Create(ctx, "paths.pair", f, tail);
    b.CreateBr(loop);
    b.SetInsertPoint(loop);
    llvm::PHINode* p = b.CreatePHI(i64, 2, "p");
    p->addIncoming(b.getInt64(0), pre);
    llvm::Value* table = b.CreateAlignedLoad(ptr, b.CreateInBoundsGEP(ptr, tables, p), llvm::Align(8));
    TableCoefficients terms(t, table);
    llvm::Value* out_base = b.CreateInBoundsGEP(ptr, outputs, b.CreateMul(p, b.getInt64(n_out)));
    const std::size_t header_entries = 2 * static_cast<std::size_t>(n_in);
    for (const std::vector<bool>& group : groups) {
      std::vector<llvm::Value*> slots(body.num_accumulator_slots(), llvm::ConstantFP::get(lane, 0.0));
      for (const MonomialNode::Use& use : k.tree.nodes()[0].uses)
        if (group[use.output]) slots[use.output * body.accumulators()] = terms.get(b, header_entries + use.term);
      std::vector<llvm::Value*> slots_b = slots;
      body.accumulate_terms_pair(b, values, values_b, blocks[0], terms, group, slots, slots_b);
      std::vector<llvm::Value*> results = body.finish(b, slots);
      std::vector<llvm::Value*> results_b = body.finish(b, slots_b);
      for (int o = 0; o < n_out; ++o) {
        if (!group[o]) continue;
        llvm::Value* op = b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, out_base, o), llvm::Align(8));
        b.CreateAlignedStore(results[o], b.CreateInBoundsGEP(T, op, i), elem_align);
        b.CreateAlignedStore(results_b[o], b.CreateInBoundsGEP(T, op, i_b), elem_align);
      }
    }
    llvm::Value* p_next = b.CreateAdd(p, b.getInt64(1));
    p->addIncoming(p_next, b.GetInsertBlock());
    auto* after = llvm::BasicBlock::Create(ctx, "paths.pair.done", f, tail);
    b.CreateCondBr(b.CreateICmpULT(p_next, num_paths), loop, after);
    b.SetInsertPoint(after);
    blocks.clear(); // done: the per-block loops below are the other shape
  }
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    KernelBody::MonomialValues values = body.monomials(b, u, blocks[bi]);
    std::vector<bool> touched = body.outputs_in(blocks[bi]);
    if (bi == 0) touched.assign(n_out, true); // the first block initializes every output
    llvm::BasicBlock* pre = b.GetInsertBlock();
    auto* loop = llvm::BasicBlock::Create(ctx, "paths." + std::to_string(bi), f, tail);
    b.CreateBr(loop);
    b.SetInsertPoint(loop);
    llvm::PHINode* p = b.CreatePHI(i64, 2, "p");
    p->addIncoming(b.getInt64(0), pre);
    llvm::Value* table = b.CreateAlignedLoad(ptr, b.CreateInBoundsGEP(ptr, tables, p), llvm::Align(8));
    TableCoefficients terms(t, table);
    llvm::Value* out_base = b.CreateInBoundsGEP(ptr, outputs, b.CreateMul(p, b.getInt64(n_out)));
    std::vector<llvm::Value*> dst(n_out, nullptr);
    for (int o = 0; o < n_out; ++o)
      if (touched[o]) {
        llvm::Value* op = b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, out_base, o), llvm::Align(8));
        dst[o] = b.CreateInBoundsGEP(T, op, i);
      }
    std::vector<llvm::Value*> slots;
    if (bi == 0) {
      slots = body.start(b, terms);
    } else {
      slots.assign(body.num_accumulator_slots(), llvm::ConstantFP::get(lane, 0.0));
      for (int o = 0; o < n_out; ++o)
        if (touched[o]) slots[o * body.accumulators()] = b.CreateAlignedLoad(lane, dst[o], elem_align);
    }
    body.accumulate_terms(b, values, blocks[bi], terms, slots);
    std::vector<llvm::Value*> results = body.finish(b, slots);
    for (int o = 0; o < n_out; ++o)
      if (touched[o]) b.CreateAlignedStore(results[o], dst[o], elem_align);
    llvm::Value* p_next = b.CreateAdd(p, b.getInt64(1));
    p->addIncoming(p_next, b.GetInsertBlock());
    auto* after = llvm::BasicBlock::Create(ctx, "paths." + std::to_string(bi) + ".done", f, tail);
    b.CreateCondBr(b.CreateICmpULT(p_next, num_paths), loop, after);
    b.SetInsertPoint(after);
  }
  llvm::Value* i_next = b.CreateAdd(i, b.getInt64(step));
  i->addIncoming(i_next, b.GetInsertBlock());
  b.CreateCondBr(b.CreateICmpULT(i_next, full), ray, tail);

  // tail: the remaining count % W rays through the one-path kernel, path by path.
  b.SetInsertPoint(tail);
  llvm::Value* rem = b.CreateSub(count, full, "rem");
  auto* tail_paths = llvm::BasicBlock::Create(ctx, "tail.paths", f, exit);
  auto* tail_setup = llvm::BasicBlock::Create(ctx, "tail.setup", f, tail_paths);
  b.CreateCondBr(b.CreateICmpEQ(rem, b.getInt64(0)), exit, tail_setup);
  b.SetInsertPoint(tail_setup);
  for (int v = 0; v < n_in; ++v)
    b.CreateAlignedStore(b.CreateInBoundsGEP(T, in_ptr[v], full), b.CreateConstInBoundsGEP1_64(ptr, in_off, v),
                         llvm::Align(8));
  b.CreateBr(tail_paths);
  b.SetInsertPoint(tail_paths);
  llvm::PHINode* tp = b.CreatePHI(i64, 2, "p");
  tp->addIncoming(b.getInt64(0), tail_setup);
  llvm::Value* out_base = b.CreateInBoundsGEP(ptr, outputs, b.CreateMul(tp, b.getInt64(n_out)));
  for (int o = 0; o < n_out; ++o) {
    llvm::Value* op = b.CreateAlignedLoad(ptr, b.CreateConstInBoundsGEP1_64(ptr, out_base, o), llvm::Align(8));
    b.CreateAlignedStore(b.CreateInBoundsGEP(T, op, full), b.CreateConstInBoundsGEP1_64(ptr, out_off, o),
                         llvm::Align(8));
  }
  llvm::Value* table = b.CreateAlignedLoad(ptr, b.CreateInBoundsGEP(ptr, tables, tp), llvm::Align(8));
  b.CreateCall(declare_cpu_kernel(m, k), {in_off, out_off, rem, table});
  llvm::Value* tp_next = b.CreateAdd(tp, b.getInt64(1));
  tp->addIncoming(tp_next, tail_paths);
  b.CreateCondBr(b.CreateICmpULT(tp_next, num_paths), tail_paths, exit);

  b.SetInsertPoint(exit);
  b.CreateRetVoid();
  return f;
}

} // namespace polyc::codegen
