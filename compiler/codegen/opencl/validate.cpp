// SPIR module checks: triple, version metadata, kernel calling convention and signature, the
// five kernel_arg_* nodes against the arguments, calling conventions of every call.
#include "compiler/codegen/opencl/validate.h"

#include "compiler/codegen/opencl/opencl.h"

#include <llvm/AsmParser/Parser.h>
#include <llvm/Bitcode/BitcodeReader.h>
#include <llvm/IR/CallingConv.h>
#include <llvm/IR/Constants.h>
#include <llvm/IR/Instructions.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Support/SourceMgr.h>
#include <llvm/Support/raw_ostream.h>

#include <set>
#include <sstream>

namespace polyc::codegen::opencl {

namespace {

const char* const kArgumentNodes[] = {"kernel_arg_addr_space", "kernel_arg_access_qual", "kernel_arg_type",
                                      "kernel_arg_base_type", "kernel_arg_type_qual"};

std::string string_operand(const llvm::MDNode* node, unsigned i, bool& ok) {
  if (auto* s = llvm::dyn_cast_or_null<llvm::MDString>(node->getOperand(i).get())) return s->getString().str();
  ok = false;
  return {};
}

bool int_operand(const llvm::MDNode* node, unsigned i, std::uint64_t& value) {
  auto* c = llvm::dyn_cast_or_null<llvm::ConstantAsMetadata>(node->getOperand(i).get());
  if (!c) return false;
  auto* ci = llvm::dyn_cast<llvm::ConstantInt>(c->getValue());
  if (!ci) return false;
  value = ci->getZExtValue();
  return true;
}

void check_version(const llvm::Module& m, const char* name, std::ostream& problems) {
  const llvm::NamedMDNode* md = m.getNamedMetadata(name);
  if (!md || md->getNumOperands() == 0) {
    problems << "module: no !" << name << " metadata\n";
    return;
  }
  const llvm::MDNode* v = md->getOperand(0);
  std::uint64_t major = 0, minor = 0;
  if (v->getNumOperands() != 2 || !int_operand(v, 0, major) || !int_operand(v, 1, minor))
    problems << "module: !" << name << " is not {i32 major, i32 minor}\n";
}

void check_kernel(const llvm::Function& f, std::ostream& problems) {
  const std::string where = "kernel '" + f.getName().str() + "': ";
  if (!f.getReturnType()->isVoidTy()) problems << where << "does not return void\n";
  if (f.hasLocalLinkage()) problems << where << "has local linkage, the runtime cannot find it\n";
  if (f.isVarArg()) problems << where << "is variadic\n";
  const unsigned n = static_cast<unsigned>(f.arg_size());
  for (const char* name : kArgumentNodes) {
    const llvm::MDNode* node = f.getMetadata(name);
    if (!node) {
      problems << where << "has no !" << name << " metadata\n";
      continue;
    }
    if (node->getNumOperands() != n) {
      problems << where << "!" << name << " has " << node->getNumOperands() << " entries for " << n << " arguments\n";
      continue;
    }
    for (unsigned a = 0; a < n; ++a) {
      const llvm::Argument* arg = f.getArg(a);
      const std::string arg_where = where + "argument " + std::to_string(a) + ": ";
      if (std::string(name) == "kernel_arg_addr_space") {
        std::uint64_t space = 0;
        if (!int_operand(node, a, space)) {
          problems << arg_where << "kernel_arg_addr_space entry is not an integer\n";
          continue;
        }
        if (auto* p = llvm::dyn_cast<llvm::PointerType>(arg->getType())) {
          if (p->getAddressSpace() == 0)
            problems << arg_where
                     << "points to private memory (address space 0), which a kernel "
                        "argument cannot\n";
          if (p->getAddressSpace() != space)
            problems << arg_where << "is in address space " << p->getAddressSpace()
                     << " but kernel_arg_addr_space says " << space << "\n";
        } else if (space != 0) {
          problems << arg_where << "is passed by value but kernel_arg_addr_space says " << space << "\n";
        }
      } else {
        bool ok = true;
        std::string s = string_operand(node, a, ok);
        if (!ok) {
          problems << arg_where << name << " entry is not a string\n";
          continue;
        }
        if (std::string(name) == "kernel_arg_access_qual") {
          static const std::set<std::string> valid = {"none", "read_only", "write_only", "read_write"};
          if (!valid.count(s)) problems << arg_where << "access qualifier '" << s << "' is invalid\n";
        } else if (std::string(name) != "kernel_arg_type_qual") {
          const bool pointer = arg->getType()->isPointerTy();
          if (s.empty()) problems << arg_where << name << " is empty\n";
          else if (pointer != (s.back() == '*'))
            problems << arg_where << name << " '" << s << "' does not match the IR type\n";
        }
      }
    }
  }
}

void check_calls(const llvm::Function& f, std::ostream& problems) {
  for (const llvm::BasicBlock& bb : f)
    for (const llvm::Instruction& i : bb) {
      auto* call = llvm::dyn_cast<llvm::CallBase>(&i);
      if (!call) continue;
      const llvm::Function* callee = call->getCalledFunction();
      if (!callee) {
        problems << "function '" << f.getName().str() << "': indirect call\n";
        continue;
      }
      if (callee->isIntrinsic()) continue;
      if (callee->getCallingConv() == llvm::CallingConv::SPIR_KERNEL)
        problems << "function '" << f.getName().str() << "': calls kernel '" << callee->getName().str() << "'\n";
      else if (call->getCallingConv() != callee->getCallingConv())
        // The optimizer replaces such calls with unreachable.
        problems << "function '" << f.getName().str() << "': call of '" << callee->getName().str()
                 << "' with a calling convention other than the callee's\n";
    }
}

} // namespace

std::string validate_spir_module(const llvm::Module& m) {
  std::ostringstream problems;
  const std::string triple = m.getTargetTriple();
  if (triple.rfind("spir64-", 0) != 0 && triple.rfind("spir-", 0) != 0)
    problems << "module: target triple '" << triple << "' is not spir or spir64\n";
  if (m.getDataLayoutStr().empty()) problems << "module: no data layout\n";
  check_version(m, "opencl.ocl.version", problems);
  check_version(m, "opencl.spir.version", problems);
  std::size_t kernels = 0;
  for (const llvm::Function& f : m) {
    if (f.isIntrinsic()) continue;
    const unsigned cc = f.getCallingConv();
    if (cc == llvm::CallingConv::SPIR_KERNEL) {
      ++kernels;
      if (f.isDeclaration()) problems << "kernel '" << f.getName().str() << "': not defined\n";
      check_kernel(f, problems);
    } else if (cc != llvm::CallingConv::SPIR_FUNC) {
      problems << "function '" << f.getName().str() << "': calling convention is neither spir_kernel nor spir_func\n";
    } else {
      for (const char* name : kArgumentNodes)
        if (f.getMetadata(name))
          problems << "function '" << f.getName().str() << "': has !" << name << " but is not a kernel\n";
    }
    if (!f.isDeclaration()) check_calls(f, problems);
  }
  if (kernels == 0) problems << "module: no spir_kernel function\n";
  std::string verifier;
  llvm::raw_string_ostream os(verifier);
  if (llvm::verifyModule(m, &os)) problems << "LLVM verifier: " << os.str();
  return problems.str();
}

std::string validate_spir(const std::string& code) {
  llvm::LLVMContext ctx;
  auto buffer = llvm::MemoryBuffer::getMemBuffer(llvm::StringRef(code.data(), code.size()), "spir", false);
  if (code.size() >= 4 && code.compare(0, 4, "BC\xc0\xde") == 0) {
    auto m = llvm::parseBitcodeFile(buffer->getMemBufferRef(), ctx);
    if (!m) return "not valid LLVM bitcode: " + llvm::toString(m.takeError()) + "\n";
    return validate_spir_module(**m);
  }
  llvm::SMDiagnostic error;
  std::unique_ptr<llvm::Module> m = llvm::parseAssembly(buffer->getMemBufferRef(), error, ctx);
  if (!m) return "not LLVM IR: line " + std::to_string(error.getLineNo()) + ": " + error.getMessage().str() + "\n";
  return validate_spir_module(*m);
}

} // namespace polyc::codegen::opencl
