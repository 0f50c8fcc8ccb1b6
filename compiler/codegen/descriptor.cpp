// Descriptor globals matching polyc/polyc.h; checked against the C struct sizes at build time.
#include "compiler/codegen/descriptor.h"

#include "compiler/codegen/codegen.h"
#include "compiler/codegen/cpu_kernel.h"
#include "polyc/polyc.h"

#include <llvm/ADT/StringMap.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/IRBuilder.h>

#include <map>

namespace polyc::codegen {

namespace {

class DescriptorBuilder {
public:
  DescriptorBuilder(llvm::Module& m) : m_(m), ctx_(m.getContext()) {
    ptr_ = llvm::PointerType::get(ctx_, 0);
    i32_ = llvm::Type::getInt32Ty(ctx_);
    i64_ = llvm::Type::getInt64Ty(ctx_);
    f64_ = llvm::Type::getDoubleTy(ctx_);
    input_ty_ = llvm::StructType::create(ctx_, {ptr_, f64_, f64_}, "polyc_input");
    path_ty_ = llvm::StructType::create(
        ctx_, {ptr_, ptr_, ptr_, ptr_, ptr_, i32_, i32_, i32_, i32_, i32_, i32_, ptr_, f64_, f64_, i64_}, "polyc_path");
    kernel_ty_ = llvm::StructType::create(ctx_, {ptr_, ptr_, ptr_, ptr_, ptr_, i32_, i32_, i32_, i32_, i32_, i32_},
                                          "polyc_kernel");
    module_ty_ = llvm::StructType::create(ctx_, {i32_, i32_, i32_, i32_, i32_, i32_, ptr_, ptr_, ptr_, ptr_, ptr_},
                                          "polyc_module");
    check_layout();
  }

  llvm::Constant* string(const std::string& s) {
    auto [it, inserted] = strings_.try_emplace(s, nullptr);
    if (inserted) {
      auto* init = llvm::ConstantDataArray::getString(ctx_, s, true);
      auto* g = new llvm::GlobalVariable(m_, init->getType(), true, llvm::GlobalValue::PrivateLinkage, init, ".str");
      g->setUnnamedAddr(llvm::GlobalValue::UnnamedAddr::Global);
      g->setAlignment(llvm::Align(1));
      it->second = g;
    }
    return it->second;
  }

  llvm::Constant* private_array(llvm::Type* elem, std::vector<llvm::Constant*> values, const char* name) {
    auto* type = llvm::ArrayType::get(elem, values.size());
    auto* g = new llvm::GlobalVariable(m_, type, true, llvm::GlobalValue::PrivateLinkage,
                                       llvm::ConstantArray::get(type, values), name);
    g->setAlignment(llvm::Align(8));
    return g;
  }

  llvm::Constant* data_array(llvm::Constant* init, const char* name, unsigned align) {
    auto* g = new llvm::GlobalVariable(m_, init->getType(), true, llvm::GlobalValue::PrivateLinkage, init, name);
    g->setAlignment(llvm::Align(align));
    return g;
  }

  llvm::Constant* u32(std::uint64_t v) { return llvm::ConstantInt::get(i32_, v); }

  llvm::Module& m_;
  llvm::LLVMContext& ctx_;
  llvm::Type *ptr_, *i32_, *i64_, *f64_;
  llvm::StructType *input_ty_, *path_ty_, *kernel_ty_, *module_ty_;
  llvm::StringMap<llvm::Constant*> strings_;

private:
  // The IR structs must be the C structs byte for byte on the host.
  void check_layout() const {
    const llvm::DataLayout& dl = m_.getDataLayout();
    auto same = [&](llvm::StructType* t, std::size_t c_size, const char* name) {
      if (dl.getTypeAllocSize(t) != c_size)
        throw CodegenError(std::string("internal error: IR layout of ") + name + " differs from polyc.h");
    };
    same(input_ty_, sizeof(polyc_input), "polyc_input");
    same(path_ty_, sizeof(polyc_path), "polyc_path");
    same(kernel_ty_, sizeof(polyc_kernel), "polyc_kernel");
    same(module_ty_, sizeof(polyc_module), "polyc_module");
  }
};

} // namespace

void emit_descriptor(llvm::Module& m, std::span<const poly::PolySystem> systems, const ModulePlan& plan,
                     const DescriptorInfo& info) {
  DescriptorBuilder d(m);
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Constant* null = llvm::ConstantPointerNull::get(llvm::PointerType::get(ctx, 0));
  const bool f64 = info.precision == Precision::f64;

  // All tables in one array: one symbol, paths point into it.
  std::vector<std::size_t> table_offset;
  llvm::Constant* tables = nullptr;
  if (!info.folded) {
    std::vector<double> all_d;
    std::vector<float> all_f;
    for (const PathPlan& p : plan.paths) {
      table_offset.push_back(f64 ? all_d.size() : all_f.size());
      for (double v : p.table) f64 ? all_d.push_back(v) : all_f.push_back(static_cast<float>(v));
    }
    // As raw bytes: the asm printer writes an i8 array in one piece but every element of a
    // float array separately, which made 130k coefficients cost ~150 ms of machine-code time.
    // The module is for the host (descriptor layout is checked against it), so host byte order.
    const char* bytes = f64 ? reinterpret_cast<const char*>(all_d.data()) : reinterpret_cast<const char*>(all_f.data());
    std::size_t size = f64 ? all_d.size() * sizeof(double) : all_f.size() * sizeof(float);
    llvm::Constant* init = info.typed_tables ? (f64 ? llvm::ConstantDataArray::get(ctx, all_d)
                                                    : llvm::ConstantDataArray::get(ctx, all_f))
                                             : llvm::ConstantDataArray::getRaw(llvm::StringRef(bytes, size), size,
                                                                               llvm::Type::getInt8Ty(ctx));
    tables = d.data_array(init, "polyc.tables", 64);
  }
  llvm::Type* table_array = tables ? llvm::cast<llvm::GlobalVariable>(tables)->getValueType() : nullptr;

  // Kernels.
  std::vector<llvm::Constant*> kernels;
  for (const KernelSpec& k : plan.kernels) {
    const int n_in = k.pattern.num_inputs;
    std::vector<std::uint8_t> exps;
    std::vector<std::uint32_t> begin{0};
    for (const auto& out : k.pattern.outputs) {
      for (const poly::Exponents& e : out) exps.insert(exps.end(), e.begin(), e.begin() + n_in);
      begin.push_back(static_cast<std::uint32_t>(begin.back() + out.size()));
    }
    llvm::Constant* exps_g = exps.empty() ? null
                                          : d.data_array(llvm::ConstantDataArray::get(ctx, exps), "polyc.exps", 1);
    llvm::Constant* begin_g = d.data_array(llvm::ConstantDataArray::get(ctx, begin), "polyc.obegin", 4);
    kernels.push_back(llvm::ConstantStruct::get(
        d.kernel_ty_,
        {d.string(k.name), declare_cpu_kernel(m, k), k.multi_path ? declare_cpu_paths_kernel(m, k) : null, exps_g,
         begin_g, d.u32(n_in), d.u32(k.pattern.outputs.size()), d.u32(k.pattern.num_terms()), d.u32(k.tree.monomials()),
         d.u32(flops_per_ray(k)), d.u32(info.folded ? 0 : 2 * n_in + k.pattern.num_terms())}));
  }

  // Paths; input and output name arrays are shared between paths that have the same ones.
  std::map<std::string, llvm::Constant*> input_arrays, output_arrays;
  std::vector<llvm::Constant*> paths;
  for (std::size_t p = 0; p < systems.size(); ++p) {
    const poly::PolySystem& s = systems[p];
    const PathPlan& pp = plan.paths[p];
    const KernelSpec& k = plan.kernels[pp.kernel];
    std::string in_key, out_key;
    for (const poly::Variable& v : s.inputs)
      in_key += v.name + '\x1f' + std::to_string(v.offset) + '\x1f' + std::to_string(v.scale) + '\x1e';
    for (const poly::Output& o : s.outputs) out_key += o.name + '\x1e';
    llvm::Constant*& inputs = input_arrays[in_key];
    if (!inputs) {
      std::vector<llvm::Constant*> items;
      for (const poly::Variable& v : s.inputs)
        items.push_back(
            llvm::ConstantStruct::get(d.input_ty_, {d.string(v.name), llvm::ConstantFP::get(d.f64_, v.offset),
                                                    llvm::ConstantFP::get(d.f64_, v.scale)}));
      inputs = d.private_array(d.input_ty_, items, "polyc.inputs");
    }
    llvm::Constant*& outputs = output_arrays[out_key];
    if (!outputs) {
      std::vector<llvm::Constant*> items;
      for (const poly::Output& o : s.outputs) items.push_back(d.string(o.name));
      outputs = d.private_array(d.ptr_, items, "polyc.outputs");
    }
    llvm::Constant* table = null;
    if (tables)
      table = llvm::ConstantExpr::getInBoundsGetElementPtr(
          table_array, tables,
          llvm::ArrayRef<llvm::Constant*>{d.u32(0), llvm::ConstantInt::get(llvm::Type::getInt64Ty(ctx),
                                                                           table_offset[p] * (info.typed_tables ? 1
                                                                                              : f64 ? sizeof(double)
                                                                                                    : sizeof(float)))});
    std::string name = s.name.empty() ? "path" + std::to_string(p) : s.name;
    const poly::Accuracy& acc = s.accuracy;
    const bool measured = acc.measured();
    paths.push_back(llvm::ConstantStruct::get(
        d.path_ty_,
        {d.string(name), inputs, outputs, declare_cpu_kernel(m, k), table, d.u32(s.inputs.size()),
         d.u32(s.outputs.size()), d.u32(pp.kernel), d.u32(std::max(s.degree, k.pattern.degree)),
         d.u32(pp.nonzero_terms), d.u32(flops_per_ray(k)), d.string(acc.method.empty() ? "taylor" : acc.method),
         llvm::ConstantFP::get(d.f64_, measured ? acc.max_error : -1.0),
         llvm::ConstantFP::get(d.f64_, measured ? acc.rms_error : -1.0),
         llvm::ConstantInt::get(d.i64_, measured ? acc.rays : 0)}));
  }

  llvm::Constant* path_array = d.private_array(d.path_ty_, paths, "polyc.paths");
  llvm::Constant* kernel_array = d.private_array(d.kernel_ty_, kernels, "polyc.kernels");
  auto* descriptor_init = llvm::ConstantStruct::get(
      d.module_ty_,
      {d.u32(POLYC_ABI_VERSION), d.u32(f64 ? POLYC_FLOAT64 : POLYC_FLOAT32), d.u32(info.vector_width),
       d.u32(paths.size()), d.u32(kernels.size()), d.u32(info.folded ? POLYC_MODULE_FOLDED_CONSTANTS : 0),
       d.string(info.module_name), d.string(info.producer), d.string(info.target), path_array, kernel_array});
  auto* descriptor = new llvm::GlobalVariable(m, d.module_ty_, true, llvm::GlobalValue::PrivateLinkage, descriptor_init,
                                              "polyc.module");
  descriptor->setAlignment(llvm::Align(8));

  // const polyc_module* polyc_module_v2(void): the one exported symbol.
  auto* fn_type = llvm::FunctionType::get(d.ptr_, false);
  llvm::Function* entry = llvm::Function::Create(fn_type, llvm::Function::ExternalLinkage, POLYC_MODULE_SYMBOL, m);
  entry->addFnAttr(llvm::Attribute::NoUnwind);
  llvm::IRBuilder<> b(llvm::BasicBlock::Create(ctx, "entry", entry));
  b.CreateRet(descriptor);
}

} // namespace polyc::codegen
