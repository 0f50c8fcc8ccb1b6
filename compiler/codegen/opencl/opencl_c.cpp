// OpenCL C writer. Multiply-adds are written `c * m + a` under FP_CONTRACT ON, which the OpenCL
// C compiler turns into llvm.fmuladd exactly as the IR builder writes them; the monomials come in
// the tree's emission order (not depth first), so each product is a local of the function.
#include "compiler/codegen/opencl/opencl_c.h"

#include "compiler/codegen/cpu_kernel.h"
#include "compiler/codegen/opencl/work_item_kernel.h"

#include <cstdio>
#include <sstream>

namespace polyc::codegen::opencl {

namespace {

class KernelWriter {
public:
  KernelWriter(std::ostringstream& os, const KernelSpec& k, const DeviceOptions& options,
               std::span<const double> folded)
      : os_(os), k_(k), options_(options), folded_(folded) {
    const bool f64 = options.precision == Precision::f64;
    scalar_ = f64 ? "double" : "float";
    width_ = std::max(1u, options.vector_width);
    lane_ = width_ > 1 ? scalar_ + std::to_string(width_) : scalar_;
    header_ = 2 * static_cast<std::size_t>(k.pattern.num_inputs);
    acc_ = k.accumulators;
  }

  void write() {
    const int n_in = k_.pattern.num_inputs;
    const std::size_t n_out = k_.pattern.outputs.size();
    const auto args = kernel_arguments(options_.precision);
    os_ << "kernel void " << kernel_symbol(k_) << "(";
    for (std::size_t a = 0; a < args.size(); ++a) {
      const KernelArgument& arg = args[a];
      std::string type = arg.type;
      if (a) os_ << ", ";
      if (arg.address_space == 1) {
        type.pop_back(); // "float*" → "float"
        os_ << "global " << (std::string(arg.qualifiers).find("const") != std::string::npos ? "const " : "") << type
            << "* restrict " << arg.name;
      } else {
        os_ << arg.type << " " << arg.name;
      }
    }
    os_ << ") {\n";
    os_ << "  const size_t r = get_global_id(0)" << (width_ > 1 ? " * " + std::to_string(width_) : "") << ";\n";
    os_ << "  global const " << scalar_ << "* restrict c = tables + get_global_id(1) * table_stride;\n";
    os_ << "  global " << scalar_ << "* restrict o = out + (out_row + (get_global_id(1) - "
        << "get_global_offset(1)) * " << n_out << ") * (size_t)stride;\n";
    for (int v = 0; v < n_in; ++v)
      os_ << "  const " << lane_ << " u" << v << " = " << load("in", v) << " * " << coefficient(2 * v) << " + "
          << coefficient(2 * v + 1) << ";\n";
    // Accumulators, the constant terms first (KernelBody::start).
    std::vector<std::string> init(n_out * acc_, zero());
    for (const MonomialNode::Use& use : k_.tree.nodes()[0].uses)
      init[use.output * acc_] = coefficient(header_ + use.term);
    for (std::size_t s = 0; s < init.size(); ++s) os_ << "  " << lane_ << " a" << s << " = " << init[s] << ";\n";
    walk();
    // Pairwise sums of the partial accumulators (KernelBody::finish).
    for (std::size_t out = 0; out < n_out; ++out) {
      std::vector<std::string> part;
      for (unsigned a = 0; a < acc_; ++a) part.push_back("a" + std::to_string(out * acc_ + a));
      while (part.size() > 1) {
        std::vector<std::string> next;
        for (std::size_t i = 0; i + 1 < part.size(); i += 2) next.push_back("(" + part[i] + " + " + part[i + 1] + ")");
        if (part.size() % 2) next.push_back(part.back());
        part = std::move(next);
      }
      store(static_cast<int>(out), part[0]);
    }
    os_ << "}\n";
  }

private:
  std::string load(const char* base, int row) const {
    std::string index = std::to_string(row) + " * (size_t)stride + r";
    if (width_ > 1) return "vload" + std::to_string(width_) + "(0, " + base + " + " + index + ")";
    return std::string(base) + "[" + index + "]";
  }

  void store(int row, const std::string& value) {
    std::string index = std::to_string(row) + " * (size_t)stride + r";
    if (width_ > 1) os_ << "  vstore" << width_ << "(" << value << ", 0, o + " << index << ");\n";
    else os_ << "  o[" << index << "] = " << value << ";\n";
  }

  std::string zero() const { return options_.precision == Precision::f64 ? "0.0" : "0.0f"; }

  // Table entry `index`, or its value as an exact hexadecimal literal when folded.
  std::string coefficient(std::size_t index) const {
    if (!k_.folded) return "c[" + std::to_string(index) + "]";
    char buffer[64];
    if (options_.precision == Precision::f64) std::snprintf(buffer, sizeof buffer, "%a", folded_[index]);
    else std::snprintf(buffer, sizeof buffer, "%af", static_cast<double>(static_cast<float>(folded_[index])));
    return std::string("(") + buffer + ")";
  }

  // The walk of KernelBody::accumulate in the tree's emission order: each product declared where
  // it is computed, then the multiply-adds of its terms round robin over each output's
  // accumulators.
  void walk() {
    const auto& nodes = k_.tree.nodes();
    std::vector<std::string> name(nodes.size());
    std::vector<unsigned> next(k_.pattern.outputs.size(), 0);
    for (int id : k_.tree.emission_order()) {
      if (id == 0) continue;
      const MonomialNode& node = nodes[id];
      if (node.degree == 1) {
        name[id] = "u" + std::to_string(node.variable);
      } else {
        name[id] = "m" + std::to_string(id);
        indent(1);
        os_ << "const " << lane_ << " " << name[id] << " = " << name[node.parent] << " * u" << node.variable << ";\n";
      }
      for (const MonomialNode::Use& use : node.uses) {
        std::size_t slot = use.output * acc_ + next[use.output]++ % acc_;
        indent(1);
        os_ << "a" << slot << " = " << coefficient(header_ + use.term) << " * " << name[id] << " + a" << slot << ";\n";
      }
    }
  }

  void indent(std::size_t depth) { os_ << std::string(2 * depth, ' '); }

  std::ostringstream& os_;
  const KernelSpec& k_;
  const DeviceOptions& options_;
  std::span<const double> folded_;
  std::string scalar_, lane_;
  unsigned width_ = 1, acc_ = 1;
  std::size_t header_ = 0;
};

} // namespace

std::string write_opencl_c(std::span<const poly::PolySystem> systems, const ModulePlan& plan,
                           const DeviceOptions& options) {
  std::ostringstream os;
  os << "// " << options.module_name << ": OpenCL C written by polyc 0.1.0, " << systems.size() << " paths in "
     << plan.kernels.size() << " kernels.\n"
     << "// Kernel signature and table layout: runtime/opencl/program_image.h.\n";
  if (options.precision == Precision::f64) os << "#pragma OPENCL EXTENSION cl_khr_fp64 : enable\n";
  os << "#pragma OPENCL FP_CONTRACT ON\n";
  for (const KernelSpec& k : plan.kernels) {
    os << "\n// " << kernel_symbol(k) << ": " << k.pattern.num_terms() << " terms, " << k.tree.monomials()
       << " monomials, " << flops_per_ray(k) << " flops per ray; paths";
    std::size_t shown = 0;
    for (int p : k.paths) {
      if (shown++ == 8) {
        os << " ... (" << k.paths.size() << " in all)";
        break;
      }
      os << " " << (systems[p].name.empty() ? "#" + std::to_string(p) : systems[p].name);
    }
    os << "\n";
    std::span<const double> folded;
    if (k.folded) folded = plan.paths[k.paths.front()].table;
    KernelWriter(os, k, options, folded).write();
  }
  return os.str();
}

} // namespace polyc::codegen::opencl
