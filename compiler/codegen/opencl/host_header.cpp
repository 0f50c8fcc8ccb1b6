// The C header that goes with a device-code file (`polyc compile --target=spir --emit-header`):
// what a host needs to launch the kernels without polyc — names, shapes and the tables.
#include "compiler/codegen/opencl/opencl.h"
#include "compiler/poly/print.h"

#include <cctype>
#include <cstdio>
#include <sstream>

namespace polyc::codegen::opencl {

std::optional<CodeFormat> format_for_target(std::string_view target) {
  if (target == "spir") return CodeFormat::spir;
  if (target == "spirv") return CodeFormat::spirv;
  if (target == "opencl-c") return CodeFormat::opencl_c;
  return std::nullopt;
}

const char* file_extension(CodeFormat format) {
  switch (format) {
  case CodeFormat::spir: return ".bc";
  case CodeFormat::spirv: return ".spv";
  case CodeFormat::opencl_c: return ".cl";
  }
  return "";
}

namespace {

std::string identifier(const std::string& s) {
  std::string id;
  for (char c : s) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
  return id;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

} // namespace

std::string host_header(const ProgramImage& image) {
  const bool f64 = image.scalar == POLYC_FLOAT64;
  const char* T = f64 ? "double" : "float";
  const std::string guard = "POLYC_DEVICE_" + identifier(image.name) + "_H";
  std::ostringstream os;
  os << "/* " << image.name << ": host description of polyc " << runtime::opencl::format_name(image.format)
     << " device code (" << image.kernels.size() << " kernels, " << image.paths.size() << " paths).\n"
     << " * Every kernel: kernel void NAME(global const " << T << "* in, global " << T << "* out,\n"
     << " *   global const " << T << "* tables, uint stride, uint count, uint table_stride, uint out_row)\n"
     << " * work-item (i, j): rays [i*W, i*W+W) with W = " << image.vector_width
     << ", table slot j (get_global_id(1)); input v of ray r\n"
     << " * at in[v*stride + r], output o at out[(out_row + (j - get_global_offset(1))*num_outputs + o)*stride + r].\n"
     << " * Tables: the slots of a kernel one after another, table_stride scalars apart; layout as\n"
     << " * polyc_kernel in polyc.h: {1/scale, -offset/scale} per input, then the term coefficients.\n"
     << " * Build options: " << (image.build_options.empty() ? "(none)" : image.build_options) << " */\n"
     << "#ifndef " << guard << "\n#define " << guard << "\n\n";
  os << "typedef struct { const char* name; unsigned num_inputs, num_outputs, table_length; } "
     << identifier(image.name) << "_kernel;\n";
  os << "typedef struct { const char* name; unsigned kernel, slot; const " << T << "* table; } "
     << identifier(image.name) << "_path;\n\n";
  os << "static const " << identifier(image.name) << "_kernel " << identifier(image.name) << "_kernels["
     << image.kernels.size() << "] = {\n";
  for (const auto& k : image.kernels)
    os << "  {" << quoted(k.name) << ", " << k.num_inputs << ", " << k.num_outputs << ", " << k.table_length << "},\n";
  os << "};\n\n";
  char buffer[64];
  for (std::size_t p = 0; p < image.paths.size(); ++p) {
    const auto& path = image.paths[p];
    if (path.table.empty()) continue;
    os << "static const " << T << " " << identifier(image.name) << "_table_" << p << "[" << path.table.size()
       << "] = { /* " << path.name << " */\n ";
    for (std::size_t i = 0; i < path.table.size(); ++i) {
      if (f64) std::snprintf(buffer, sizeof buffer, " %a,", path.table[i]);
      else std::snprintf(buffer, sizeof buffer, " %af,", static_cast<double>(static_cast<float>(path.table[i])));
      os << buffer << ((i % 6 == 5) ? "\n " : "");
    }
    os << "\n};\n";
  }
  os << "\nstatic const " << identifier(image.name) << "_path " << identifier(image.name) << "_paths["
     << image.paths.size() << "] = {\n";
  for (std::size_t p = 0; p < image.paths.size(); ++p) {
    const auto& path = image.paths[p];
    os << "  {" << quoted(path.name) << ", " << path.kernel << ", " << path.slot << ", "
       << (path.table.empty() ? std::string("0") : identifier(image.name) + "_table_" + std::to_string(p)) << "}, /* "
       << poly::to_text(poly::Accuracy{path.method, path.max_error, path.rms_error, path.error_rays}) << " */\n";
  }
  os << "};\n\n#endif\n";
  return os.str();
}

} // namespace polyc::codegen::opencl
