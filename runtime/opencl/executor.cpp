// Executor and Program: context, program cache, coefficient tables and ray buffers on the
// device, launches grouped so that consecutive table slots of one kernel run in one NDRange.
#include "runtime/opencl/executor.h"

#define CL_USE_DEPRECATED_OPENCL_1_2_APIS // clCreateCommandQueue works on 1.2 and 3.0 alike
#include "runtime/opencl/cl.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <mutex>
#include <numeric>
#include <vector>

namespace polyc::runtime::opencl {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

cl_device_id device_id(const DeviceInfo& info) {
  cl_uint n = 0;
  check(clGetPlatformIDs(0, nullptr, &n), "clGetPlatformIDs");
  std::vector<cl_platform_id> platforms(n);
  check(clGetPlatformIDs(n, platforms.data(), nullptr), "clGetPlatformIDs");
  if (info.platform >= n) throw OpenCLError("OpenCL: platform " + std::to_string(info.platform) + " vanished");
  cl_uint m = 0;
  check(clGetDeviceIDs(platforms[info.platform], CL_DEVICE_TYPE_ALL, 0, nullptr, &m), "clGetDeviceIDs");
  std::vector<cl_device_id> devices(m);
  check(clGetDeviceIDs(platforms[info.platform], CL_DEVICE_TYPE_ALL, m, devices.data(), nullptr), "clGetDeviceIDs");
  if (info.device >= m) throw OpenCLError("OpenCL: device " + info.label() + " vanished");
  return devices[info.device];
}

std::string build_log(cl_program program, cl_device_id device) {
  std::size_t size = 0;
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size) != CL_SUCCESS)
    return "(no build log)";
  std::string log(size, '\0');
  clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log.empty() ? "(empty build log)" : log;
}

const char* format_title(CodeFormat f) {
  switch (f) {
  case CodeFormat::spir: return "SPIR";
  case CodeFormat::spirv: return "SPIR-V";
  case CodeFormat::opencl_c: return "OpenCL C";
  }
  return "?";
}

} // namespace

// ---- Executor ---------------------------------------------------------------------------

struct Executor::State {
  DeviceInfo info;
  ExecutorOptions options;
  cl_device_id device = nullptr;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;
  std::mutex mutex; // the cache, and builds
  struct Cached {
    std::string key;
    cl_program program;
  };
  std::vector<Cached> cache;

  ~State() {
    for (Cached& c : cache) clReleaseProgram(c.program);
    if (queue) clReleaseCommandQueue(queue);
    if (context) clReleaseContext(context);
  }
};

Executor::Executor(const ExecutorOptions& options) : state_(std::make_shared<State>()) {
  state_->options = options;
  state_->info = select_device(options.device);
  state_->device = device_id(state_->info);
  cl_int status = CL_SUCCESS;
  state_->context = clCreateContext(nullptr, 1, &state_->device, nullptr, nullptr, &status);
  check(status, "clCreateContext");
  state_->queue = clCreateCommandQueue(state_->context, state_->device, 0, &status);
  check(status, "clCreateCommandQueue");
}

Executor::~Executor() = default;

const DeviceInfo& Executor::device() const { return state_->info; }

// ---- Program ----------------------------------------------------------------------------

struct Program::State {
  std::shared_ptr<Executor::State> exec;
  ProgramImage image;
  cl_program program = nullptr;
  std::size_t scalar_bytes = 4;
  struct Kernel {
    cl_kernel kernel = nullptr;
    cl_mem tables = nullptr;
    std::uint32_t table_stride = 0;
    std::size_t work_group = 1;
  };
  std::vector<Kernel> kernels;
  cl_mem in = nullptr, out = nullptr;
  std::size_t in_bytes = 0, out_bytes = 0;
  std::size_t stride = 0, count = 0, inputs = 0; // of the uploaded rays
  std::vector<std::uint32_t> last_paths;         // of the last run
  std::mutex mutex;

  ~State() {
    for (Kernel& k : kernels) {
      if (k.kernel) clReleaseKernel(k.kernel);
      if (k.tables) clReleaseMemObject(k.tables);
    }
    if (in) clReleaseMemObject(in);
    if (out) clReleaseMemObject(out);
    if (program) clReleaseProgram(program);
  }

  std::string where() const {
    return std::string(format_title(image.format)) + " program '" + image.name + "' on " + exec->info.label();
  }

  // A buffer of at least `bytes` (grown, never shrunk).
  void reserve(cl_mem& buffer, std::size_t& capacity, std::size_t bytes, cl_mem_flags flags) {
    if (buffer && capacity >= bytes) return;
    if (buffer) clReleaseMemObject(buffer);
    buffer = nullptr;
    cl_int status = CL_SUCCESS;
    buffer = clCreateBuffer(exec->context, flags, std::max<std::size_t>(bytes, 64), nullptr, &status);
    check(status, "clCreateBuffer (rays)");
    capacity = std::max<std::size_t>(bytes, 64);
  }

  void upload(const void* const* host, std::size_t inputs_count, std::size_t rays) {
    if (rays > 0xffffffffu / 2)
      throw OpenCLError("OpenCL: " + std::to_string(rays) + " rays in one batch; at most 2^31-1");
    const std::size_t W = std::max<std::uint32_t>(1, image.vector_width);
    // Rows aligned to the device's base address alignment and padded to whole work-groups of
    // every kernel (kernels compute every launched lane, see program_image.h).
    std::size_t unit = std::max<std::size_t>(16, exec->info.base_address_align_bits / 8 / scalar_bytes);
    for (const Kernel& k : kernels) unit = std::lcm(unit, k.work_group * W);
    stride = round_up(std::max<std::size_t>(rays, 1), unit);
    count = rays;
    inputs = inputs_count;
    const std::size_t bytes = inputs_count * stride * scalar_bytes;
    reserve(in, in_bytes, bytes, CL_MEM_READ_ONLY);
    if (bytes == 0) return;
    // Mapped rather than written row by row: one command, and no copy at all on CPU devices.
    cl_int status = CL_SUCCESS;
    auto* mapped = static_cast<unsigned char*>(clEnqueueMapBuffer(
        exec->queue, in, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, bytes, 0, nullptr, nullptr, &status));
    check(status, "clEnqueueMapBuffer (rays)");
    for (std::size_t v = 0; v < inputs_count; ++v) {
      unsigned char* row = mapped + v * stride * scalar_bytes;
      if (rays) std::memcpy(row, host[v], rays * scalar_bytes);
      std::memset(row + rays * scalar_bytes, 0, (stride - rays) * scalar_bytes); // finite padding
    }
    check(clEnqueueUnmapMemObject(exec->queue, in, mapped, 0, nullptr, nullptr), "clEnqueueUnmapMemObject");
  }

  std::size_t rows_of(std::span<const std::uint32_t> paths) const {
    std::size_t rows = 0;
    for (std::uint32_t p : paths) rows += image.kernels[image.paths[p].kernel].num_outputs;
    return rows;
  }

  void launch(std::uint32_t k, std::uint32_t first_slot, std::uint32_t slots, std::uint32_t out_row) {
    Kernel& kn = kernels[k];
    const std::size_t W = std::max<std::uint32_t>(1, image.vector_width);
    const cl_uint args[] = {static_cast<cl_uint>(stride), static_cast<cl_uint>(count), kn.table_stride, out_row};
    check(clSetKernelArg(kn.kernel, 0, sizeof(cl_mem), &in), "clSetKernelArg");
    check(clSetKernelArg(kn.kernel, 1, sizeof(cl_mem), &out), "clSetKernelArg");
    check(clSetKernelArg(kn.kernel, 2, sizeof(cl_mem), &kn.tables), "clSetKernelArg");
    for (cl_uint a = 0; a < 4; ++a)
      check(clSetKernelArg(kn.kernel, 3 + a, sizeof(cl_uint), &args[a]), "clSetKernelArg");
    const std::size_t items = (std::max<std::size_t>(count, 1) + W - 1) / W;
    const std::size_t offset[2] = {0, first_slot};
    const std::size_t global[2] = {round_up(items, kn.work_group), slots};
    const std::size_t local[2] = {kn.work_group, 1};
    cl_int status = clEnqueueNDRangeKernel(exec->queue, kn.kernel, 2, offset, global, local, 0, nullptr, nullptr);
    if (status != CL_SUCCESS)
      throw OpenCLError("OpenCL: launching " + image.kernels[k].name + " of " + where() +
                        " failed: " + error_name(status));
  }

  void run(std::span<const std::uint32_t> paths) {
    if (!in) throw OpenCLError("OpenCL: run() before upload()");
    for (std::uint32_t p : paths) {
      if (p >= image.paths.size())
        throw OpenCLError("OpenCL: path index " + std::to_string(p) + " out of range (" +
                          std::to_string(image.paths.size()) + " paths)");
      const KernelImage& k = image.kernels[image.paths[p].kernel];
      if (k.num_inputs != inputs)
        throw OpenCLError("OpenCL: path '" + image.paths[p].name + "' has " + std::to_string(k.num_inputs) +
                          " inputs but " + std::to_string(inputs) + " were uploaded");
    }
    reserve(out, out_bytes, rows_of(paths) * stride * scalar_bytes, CL_MEM_WRITE_ONLY);
    // Consecutive slots of one kernel become one launch.
    std::uint32_t row = 0;
    for (std::size_t i = 0; i < paths.size();) {
      const PathImage& first = image.paths[paths[i]];
      std::size_t j = i + 1;
      while (j < paths.size() && image.paths[paths[j]].kernel == first.kernel &&
             image.paths[paths[j]].slot == first.slot + (j - i))
        ++j;
      launch(first.kernel, first.slot, static_cast<std::uint32_t>(j - i), row);
      row += static_cast<std::uint32_t>((j - i) * image.kernels[first.kernel].num_outputs);
      i = j;
    }
    check(clFinish(exec->queue), "clFinish (kernels)");
    last_paths.assign(paths.begin(), paths.end());
  }

  void download(void* const* host) {
    const std::size_t rows = rows_of(last_paths);
    if (rows == 0 || count == 0) return;
    cl_int status = CL_SUCCESS;
    const std::size_t bytes = rows * stride * scalar_bytes;
    auto* mapped = static_cast<const unsigned char*>(
        clEnqueueMapBuffer(exec->queue, out, CL_TRUE, CL_MAP_READ, 0, bytes, 0, nullptr, nullptr, &status));
    check(status, "clEnqueueMapBuffer (outputs)");
    for (std::size_t r = 0; r < rows; ++r)
      std::memcpy(host[r], mapped + r * stride * scalar_bytes, count * scalar_bytes);
    check(clEnqueueUnmapMemObject(exec->queue, out, const_cast<unsigned char*>(mapped), 0, nullptr, nullptr),
          "clEnqueueUnmapMemObject");
    check(clFinish(exec->queue), "clFinish (outputs)");
  }
};

Program::Program(std::unique_ptr<State> state) : state_(std::move(state)) {}
Program::~Program() = default;

const ProgramImage& Program::image() const { return state_->image; }
const DeviceInfo& Program::device() const { return state_->exec->info; }

void Program::eval(std::span<const std::uint32_t> paths, const void* const* inputs, void* const* outputs,
                   std::size_t count) {
  if (paths.empty()) return;
  std::lock_guard lock(state_->mutex);
  const auto& image = state_->image;
  if (paths[0] >= image.paths.size())
    throw OpenCLError("OpenCL: path index " + std::to_string(paths[0]) + " out of range");
  state_->upload(inputs, image.kernels[image.paths[paths[0]].kernel].num_inputs, count);
  state_->run(paths);
  state_->download(outputs);
}

void Program::eval(std::uint32_t path, const void* const* inputs, void* const* outputs, std::size_t count) {
  eval(std::span<const std::uint32_t>(&path, 1), inputs, outputs, count);
}

void Program::upload(const void* const* inputs, std::size_t inputs_count, std::size_t count) {
  state_->upload(inputs, inputs_count, count);
  check(clFinish(state_->exec->queue), "clFinish (rays)");
}
void Program::run(std::span<const std::uint32_t> paths) { state_->run(paths); }
void Program::download(void* const* outputs) { state_->download(outputs); }

// ---- building ---------------------------------------------------------------------------

std::shared_ptr<Program> Executor::build(const ProgramImage& image, BuildTimes* times) {
  BuildTimes local;
  BuildTimes& t = times ? *times : local;
  t = BuildTimes{};
  const double start = now_s();
  State& s = *state_;
  auto ps = std::make_unique<Program::State>();
  ps->exec = state_;
  ps->image = image;
  ps->scalar_bytes = image.scalar == POLYC_FLOAT64 ? 8 : 4;
  if (image.scalar == POLYC_FLOAT64 && !s.info.fp64)
    throw OpenCLError("OpenCL: " + s.info.label() +
                      " has no double precision (cl_khr_fp64); "
                      "compile with float precision");
  {
    std::lock_guard lock(s.mutex);
    const std::string key = std::string(format_name(image.format)) + '\n' + image.build_options + '\n' + image.code;
    for (const State::Cached& c : s.cache)
      if (c.key == key) {
        ps->program = c.program;
        clRetainProgram(ps->program);
        t.cached = true;
        break;
      }
    if (!ps->program) {
      if (!accepts(s.info, image.format))
        throw OpenCLError(
            std::string("OpenCL: ") + s.info.label() + " does not take " + format_title(image.format) +
            (image.format == CodeFormat::spir ? " (it reports no cl_khr_spir)" : " (it reports no SPIR-V IL version)") +
            "; compile for --target=" + format_name(preferred_format(s.info)) + " instead");
      double t0 = now_s();
      cl_int status = CL_SUCCESS;
      cl_program program = nullptr;
      const std::size_t length = image.code.size();
      switch (image.format) {
      case CodeFormat::spir: {
        const auto* bytes = reinterpret_cast<const unsigned char*>(image.code.data());
        cl_int binary_status = CL_SUCCESS;
        program = clCreateProgramWithBinary(s.context, 1, &s.device, &length, &bytes, &binary_status, &status);
        if (status == CL_SUCCESS) status = binary_status;
        break;
      }
      case CodeFormat::spirv: program = clCreateProgramWithIL(s.context, image.code.data(), length, &status); break;
      case CodeFormat::opencl_c: {
        const char* text = image.code.c_str();
        program = clCreateProgramWithSource(s.context, 1, &text, &length, &status);
        break;
      }
      }
      if (status != CL_SUCCESS) {
        if (program) clReleaseProgram(program);
        throw OpenCLError(std::string("OpenCL: ") + s.info.label() + " rejected the " + format_title(image.format) +
                          " of '" + image.name + "': " + error_name(status));
      }
      t.create = now_s() - t0;
      t0 = now_s();
      status = clBuildProgram(program, 1, &s.device, image.build_options.c_str(), nullptr, nullptr);
      if (status != CL_SUCCESS) {
        std::string log = build_log(program, s.device);
        clReleaseProgram(program);
        throw OpenCLError(std::string("OpenCL: building the ") + format_title(image.format) + " program '" +
                          image.name + "' for " + s.info.label() + " failed (" + error_name(status) +
                          "); build log:\n" + log);
      }
      t.build = now_s() - t0;
      clRetainProgram(program);
      s.cache.push_back({key, program});
      ps->program = program;
    }
  }

  double t0 = now_s();
  const std::size_t elem = ps->scalar_bytes;
  ps->kernels.resize(image.kernels.size());
  std::vector<std::vector<const PathImage*>> slots(image.kernels.size());
  for (const PathImage& p : image.paths) {
    if (p.kernel >= image.kernels.size())
      throw OpenCLError("OpenCL: path '" + p.name + "' names kernel " + std::to_string(p.kernel) + " of " +
                        std::to_string(image.kernels.size()));
    auto& list = slots[p.kernel];
    if (list.size() <= p.slot) list.resize(p.slot + 1, nullptr);
    list[p.slot] = &p;
  }
  for (std::size_t k = 0; k < image.kernels.size(); ++k) {
    const KernelImage& ki = image.kernels[k];
    Program::State::Kernel& kn = ps->kernels[k];
    cl_int status = CL_SUCCESS;
    kn.kernel = clCreateKernel(ps->program, ki.name.c_str(), &status);
    if (status != CL_SUCCESS)
      throw OpenCLError("OpenCL: kernel '" + ki.name + "' of " + ps->where() + ": " + error_name(status));
    std::size_t max_group = 1, multiple = 1;
    clGetKernelWorkGroupInfo(kn.kernel, s.device, CL_KERNEL_WORK_GROUP_SIZE, sizeof max_group, &max_group, nullptr);
    clGetKernelWorkGroupInfo(kn.kernel, s.device, CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE, sizeof multiple,
                             &multiple, nullptr);
    // Large enough groups for PoCL to pack work-items into SIMD lanes (and for GPUs to fill a
    // warp), small enough that short batches are not mostly padding.
    std::size_t want = s.options.work_group ? s.options.work_group
                                            : std::max<std::size_t>(64, std::max<std::size_t>(multiple, 1));
    kn.work_group = std::max<std::size_t>(1, std::min(want, max_group));
    // Tables of the kernel's paths, slot by slot, rows padded to 16 scalars.
    kn.table_stride = static_cast<std::uint32_t>(round_up(std::max<std::uint32_t>(ki.table_length, 1), 16));
    const std::size_t n_slots = std::max<std::size_t>(slots[k].size(), 1);
    std::vector<unsigned char> data(n_slots * kn.table_stride * elem, 0);
    for (std::size_t slot = 0; slot < slots[k].size(); ++slot) {
      const PathImage* p = slots[k][slot];
      if (!p) continue;
      if (p->table.size() != ki.table_length)
        throw OpenCLError("OpenCL: path '" + p->name + "' has a table of " + std::to_string(p->table.size()) +
                          " entries; kernel '" + ki.name + "' reads " + std::to_string(ki.table_length));
      unsigned char* row = data.data() + slot * kn.table_stride * elem;
      for (std::size_t i = 0; i < p->table.size(); ++i) {
        if (elem == 8) {
          std::memcpy(row + 8 * i, &p->table[i], 8);
        } else {
          const float f = static_cast<float>(p->table[i]);
          std::memcpy(row + 4 * i, &f, 4);
        }
      }
    }
    kn.tables = clCreateBuffer(s.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, data.size(), data.data(), &status);
    check(status, "clCreateBuffer (coefficient tables)");
  }
  t.kernels = now_s() - t0;

  if (s.options.warm_up) {
    t0 = now_s();
    std::lock_guard lock(ps->mutex);
    for (std::size_t k = 0; k < image.kernels.size(); ++k) {
      if (slots[k].empty()) continue;
      const std::size_t rays = ps->kernels[k].work_group * std::max<std::uint32_t>(1, image.vector_width);
      std::vector<double> zeros(rays, 0.0); // as float or double: all bits zero either way
      std::vector<const void*> in(image.kernels[k].num_inputs, zeros.data());
      ps->upload(in.data(), in.size(), rays);
      const std::uint32_t first = slots[k][0] ? static_cast<std::uint32_t>(slots[k][0] - image.paths.data()) : 0;
      ps->run(std::span<const std::uint32_t>(&first, 1));
    }
    t.first_run = now_s() - t0;
  }
  t.total = now_s() - start;
  return std::make_shared<Program>(std::move(ps));
}

} // namespace polyc::runtime::opencl
