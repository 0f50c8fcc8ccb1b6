// Module loading (dlopen) and checked evaluation over the polyc C ABI.
#include "polyc/module.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <thread>
#include <vector>

namespace polyc::runtime {

namespace {
std::size_t scalar_size(polyc_scalar s) { return s == POLYC_FLOAT64 ? 8 : 4; }

void validate(const polyc_module* info, const std::string& origin) {
  if (!info) throw ModuleError(origin + ": " POLYC_MODULE_SYMBOL "() returned no module");
  if (info->abi_version != POLYC_ABI_VERSION)
    throw ModuleError(origin + ": built for polyc ABI version " + std::to_string(info->abi_version) +
                      ", this runtime reads version " + std::to_string(POLYC_ABI_VERSION) +
                      "; recompile it with this polyc");
  if (info->scalar != POLYC_FLOAT32 && info->scalar != POLYC_FLOAT64)
    throw ModuleError(origin + ": unknown scalar type " + std::to_string(info->scalar));
  for (std::uint32_t i = 0; i < info->num_paths; ++i)
    if (info->paths[i].kernel >= info->num_kernels || !info->paths[i].eval)
      throw ModuleError(origin + ": path " + std::to_string(i) + " has no kernel (corrupt module)");
}
} // namespace

Module Module::open(const std::string& path) {
  // RTLD_LOCAL: two modules of different lenses export the same descriptor symbol.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw ModuleError(path + ": cannot load polyc module: " + (why ? why : "unknown dlopen error"));
  }
  std::shared_ptr<void> owner(handle, [](void* h) { dlclose(h); });
  auto entry = reinterpret_cast<polyc_module_fn>(dlsym(handle, POLYC_MODULE_SYMBOL));
  if (!entry)
    throw ModuleError(path + ": not a polyc module (no " POLYC_MODULE_SYMBOL " symbol); build it with 'polyc compile'");
  return adopt(entry(), std::move(owner), path);
}

Module Module::adopt(const polyc_module* info, std::shared_ptr<void> owner, std::string origin) {
  validate(info, origin);
  Module m;
  m.owner_ = std::move(owner);
  m.info_ = info;
  m.origin_ = std::move(origin);
  return m;
}

const polyc_path* Module::find(std::string_view name) const {
  for (const polyc_path& p : paths())
    if (name == p.name) return &p;
  return nullptr;
}

const polyc_path& Module::path(std::string_view name) const {
  if (const polyc_path* p = find(name)) return *p;
  std::string known;
  for (std::size_t i = 0; i < std::min<std::size_t>(paths().size(), 5); ++i)
    known += std::string(i ? ", " : "") + paths()[i].name;
  if (paths().size() > 5) known += ", ...";
  throw ModuleError(origin_ + ": no path '" + std::string(name) + "' (paths: " + known + ")");
}

void Module::check_scalar(polyc_scalar wanted) const {
  if (scalar() != wanted)
    throw ModuleError(origin_ + ": module evaluates " + (scalar() == POLYC_FLOAT32 ? "float" : "double") +
                      ", called with " + (wanted == POLYC_FLOAT32 ? "float" : "double") + " buffers");
}

void Module::eval(const polyc_path& path, const float* const* inputs, float* const* outputs, std::size_t count) const {
  check_scalar(POLYC_FLOAT32);
  path.eval(reinterpret_cast<const void* const*>(inputs), reinterpret_cast<void* const*>(outputs), count, path.table);
}

void Module::eval(const polyc_path& path, const double* const* inputs, double* const* outputs,
                  std::size_t count) const {
  check_scalar(POLYC_FLOAT64);
  path.eval(reinterpret_cast<const void* const*>(inputs), reinterpret_cast<void* const*>(outputs), count, path.table);
}

void Module::eval_paths(std::span<const std::uint32_t> which, const void* const* inputs, void* const* outputs,
                        std::size_t count) const {
  const std::size_t es = scalar_size(scalar());
  // Output pointer offset of each requested path inside `outputs`.
  std::vector<std::size_t> offset(which.size() + 1, 0);
  for (std::size_t j = 0; j < which.size(); ++j) {
    if (which[j] >= info_->num_paths)
      throw ModuleError(origin_ + ": path index " + std::to_string(which[j]) + " out of range");
    offset[j + 1] = offset[j] + info_->paths[which[j]].num_outputs;
  }
  std::vector<bool> done(which.size(), false);
  std::vector<const void*> tables;
  std::vector<void*> outs;
  for (std::size_t j = 0; j < which.size(); ++j) {
    if (done[j]) continue;
    const polyc_path& lead = info_->paths[which[j]];
    const polyc_kernel& k = info_->kernels[lead.kernel];
    const std::size_t header = 2 * static_cast<std::size_t>(k.num_inputs) * es;
    tables.clear();
    outs.clear();
    for (std::size_t i = j; i < which.size(); ++i) {
      const polyc_path& p = info_->paths[which[i]];
      bool joins = i == j || (k.eval_paths && p.kernel == lead.kernel && p.table && lead.table &&
                              std::memcmp(p.table, lead.table, header) == 0);
      if (!joins || done[i]) continue;
      done[i] = true;
      tables.push_back(p.table);
      outs.insert(outs.end(), outputs + offset[i], outputs + offset[i + 1]);
    }
    if (k.eval_paths && lead.table) k.eval_paths(inputs, outs.data(), count, tables.data(), tables.size());
    else lead.eval(inputs, outs.data(), count, lead.table);
  }
}

void Module::eval_parallel(const polyc_path& path, const void* const* inputs, void* const* outputs, std::size_t count,
                           unsigned threads) const {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // Blocks are multiples of 64 rays so that only the last block runs a vector tail.
  std::size_t block = (count + threads - 1) / threads;
  block = (block + 63) / 64 * 64;
  if (threads == 1 || count <= block) {
    path.eval(inputs, outputs, count, path.table);
    return;
  }
  std::size_t es = scalar_size(scalar());
  std::vector<std::thread> workers;
  for (std::size_t begin = 0; begin < count; begin += block) {
    std::size_t n = std::min(block, count - begin);
    workers.emplace_back([&, begin, n] {
      std::vector<const void*> in(path.num_inputs);
      std::vector<void*> out(path.num_outputs);
      for (std::uint32_t i = 0; i < path.num_inputs; ++i) in[i] = static_cast<const char*>(inputs[i]) + begin * es;
      for (std::uint32_t o = 0; o < path.num_outputs; ++o) out[o] = static_cast<char*>(outputs[o]) + begin * es;
      path.eval(in.data(), out.data(), n, path.table);
    });
  }
  for (std::thread& t : workers) t.join();
}

} // namespace polyc::runtime
