// Work-item kernel wrapper: global ids select rays and the table slot, structure-of-arrays
// loads and stores in __global memory, the body shared with the CPU JIT in between.
#include "compiler/codegen/opencl/work_item_kernel.h"

#include "compiler/codegen/cpu_kernel.h"

#include <llvm/IR/CallingConv.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/Metadata.h>

namespace polyc::codegen::opencl {

std::vector<KernelArgument> kernel_arguments(Precision p) {
  const char* ptr = p == Precision::f64 ? "double*" : "float*";
  return {{"in", 1, ptr, "restrict const"}, {"out", 1, ptr, "restrict"}, {"tables", 1, ptr, "restrict const"},
          {"stride", 0, "uint", ""},        {"count", 0, "uint", ""},    {"table_stride", 0, "uint", ""},
          {"out_row", 0, "uint", ""}};
}

TargetDescription spir_target(Precision p, unsigned vector_width) {
  TargetDescription t;
  t.precision = p;
  t.vector_width = std::max(1u, vector_width);
  t.pointer_address_space = 1;
  t.calling_convention = CallingConvention::spir_kernel;
  t.multiply_add = MultiplyAdd::fmuladd; // as the CPU JIT, so both round alike
  return t;
}

namespace {

// size_t get_global_id(uint) and friends, as the OpenCL C compiler mangles them; SPIR consumers
// link their own definitions, the SPIR-V writer turns them into built-in variables.
llvm::Value* work_item_query(llvm::IRBuilder<>& b, llvm::Module& m, const char* mangled, unsigned dimension) {
  llvm::LLVMContext& ctx = m.getContext();
  llvm::Function* f = m.getFunction(mangled);
  if (!f) {
    auto* type = llvm::FunctionType::get(llvm::Type::getInt64Ty(ctx), {llvm::Type::getInt32Ty(ctx)}, false);
    f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, mangled, m);
    f->setCallingConv(llvm::CallingConv::SPIR_FUNC);
    f->addFnAttr(llvm::Attribute::NoUnwind);
    f->addFnAttr(llvm::Attribute::WillReturn);
    f->setDoesNotAccessMemory();
  }
  llvm::CallInst* call = b.CreateCall(f, {b.getInt32(dimension)});
  call->setCallingConv(llvm::CallingConv::SPIR_FUNC);
  call->setDoesNotAccessMemory();
  return call;
}

void attach_argument_metadata(llvm::Function* f, const std::vector<KernelArgument>& args) {
  llvm::LLVMContext& ctx = f->getContext();
  llvm::Type* i32 = llvm::Type::getInt32Ty(ctx);
  std::vector<llvm::Metadata*> space, access, type, base, qual;
  for (const KernelArgument& a : args) {
    space.push_back(llvm::ConstantAsMetadata::get(llvm::ConstantInt::get(i32, a.address_space)));
    access.push_back(llvm::MDString::get(ctx, "none"));
    type.push_back(llvm::MDString::get(ctx, a.type));
    base.push_back(llvm::MDString::get(ctx, a.type));
    qual.push_back(llvm::MDString::get(ctx, a.qualifiers));
  }
  f->setMetadata("kernel_arg_addr_space", llvm::MDNode::get(ctx, space));
  f->setMetadata("kernel_arg_access_qual", llvm::MDNode::get(ctx, access));
  f->setMetadata("kernel_arg_type", llvm::MDNode::get(ctx, type));
  f->setMetadata("kernel_arg_base_type", llvm::MDNode::get(ctx, base));
  f->setMetadata("kernel_arg_type_qual", llvm::MDNode::get(ctx, qual));
}

} // namespace

llvm::Function* emit_work_item_kernel(llvm::Module& m, const TargetDescription& t, const KernelSpec& k,
                                      const KernelBody& body, const std::vector<NodeRange>& chunks,
                                      std::span<const double> folded_table) {
  llvm::LLVMContext& ctx = m.getContext();
  const unsigned W = std::max(1u, t.vector_width);
  const int n_in = k.pattern.num_inputs;
  const int n_out = static_cast<int>(k.pattern.outputs.size());
  llvm::Type* T = scalar_type(ctx, t.precision);
  llvm::Type* lane = lane_type(ctx, t);
  llvm::Type* global = llvm::PointerType::get(ctx, 1);
  llvm::Type* i32 = llvm::Type::getInt32Ty(ctx);
  llvm::Type* i64 = llvm::Type::getInt64Ty(ctx);
  const llvm::Align elem_align(scalar_bytes(t.precision));
  const llvm::Align lane_align(scalar_bytes(t.precision) * W);

  const std::vector<KernelArgument> args = kernel_arguments(t.precision);
  auto* type = llvm::FunctionType::get(llvm::Type::getVoidTy(ctx), {global, global, global, i32, i32, i32, i32}, false);
  llvm::Function* f = llvm::Function::Create(type, llvm::Function::ExternalLinkage, kernel_symbol(k), m);
  f->setCallingConv(llvm::CallingConv::SPIR_KERNEL);
  f->addFnAttr(llvm::Attribute::NoUnwind);
  for (unsigned a = 0; a < args.size(); ++a) f->getArg(a)->setName(args[a].name);
  for (unsigned a = 0; a < 3; ++a) f->addParamAttr(a, llvm::Attribute::NoAlias);
  attach_argument_metadata(f, args);

  auto* entry = llvm::BasicBlock::Create(ctx, "entry", f);
  auto* rays = llvm::BasicBlock::Create(ctx, "rays", f);
  llvm::IRBuilder<> b(entry);
  const bool chunked = chunks.size() > 1;
  llvm::Value *u_mem = nullptr, *slot_mem = nullptr;
  if (chunked) { // private arrays the chunk functions read and update
    // Array types rather than a count operand: SPIR-V has no dynamic alloca without an extension.
    auto* u_alloca = b.CreateAlloca(llvm::ArrayType::get(lane, n_in), nullptr, "u.mem");
    auto* slot_alloca = b.CreateAlloca(llvm::ArrayType::get(lane, body.num_accumulator_slots()), nullptr, "acc.mem");
    u_alloca->setAlignment(lane_align);
    slot_alloca->setAlignment(lane_align);
    u_mem = u_alloca;
    slot_mem = slot_alloca;
  }
  // No `ray < count` test: a branch on the work-item id keeps PoCL from packing work-items into
  // SIMD lanes (25x slower measured); the host pads the buffers to whole work-groups instead.
  llvm::Value* item = work_item_query(b, m, "_Z13get_global_idj", 0);
  llvm::Value* first_ray = W > 1 ? b.CreateMul(item, b.getInt64(W), "ray") : item;
  b.CreateBr(rays);

  b.SetInsertPoint(rays);
  llvm::Value* slot = work_item_query(b, m, "_Z13get_global_idj", 1);
  llvm::Value* slot_base = work_item_query(b, m, "_Z17get_global_offsetj", 1);
  llvm::Value* stride = b.CreateZExt(f->getArg(3), i64, "stride");
  llvm::Value* table_stride = b.CreateZExt(f->getArg(5), i64, "table.stride");
  llvm::Value* table = b.CreateInBoundsGEP(T, f->getArg(2), b.CreateMul(slot, table_stride), "table");
  llvm::Value* row = b.CreateAdd(b.CreateZExt(f->getArg(6), i64),
                                 b.CreateMul(b.CreateSub(slot, slot_base), b.getInt64(static_cast<unsigned>(n_out))),
                                 "out.row");
  llvm::Value* out = b.CreateInBoundsGEP(T, f->getArg(1), b.CreateMul(row, stride), "out.path");

  auto element = [&](llvm::Value* base, int row) {
    llvm::Value* index = b.CreateAdd(b.CreateMul(stride, b.getInt64(static_cast<unsigned>(row))), first_ray);
    return b.CreateInBoundsGEP(T, base, index);
  };
  std::vector<llvm::Value*> physical;
  for (int v = 0; v < n_in; ++v)
    physical.push_back(b.CreateAlignedLoad(lane, element(f->getArg(0), v), elem_align, "in." + std::to_string(v)));

  TableCoefficients from_table(t, table);
  FoldedCoefficients folded(t, folded_table);
  CoefficientSource& source = k.folded ? static_cast<CoefficientSource&>(folded) : from_table;
  const std::vector<llvm::Value*> results = body.evaluate(b, m, physical, source, chunks, u_mem, slot_mem, table);
  for (int o = 0; o < n_out; ++o) b.CreateAlignedStore(results[o], element(out, o), elem_align);
  b.CreateRetVoid();
  return f;
}

} // namespace polyc::codegen::opencl
