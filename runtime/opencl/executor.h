// The OpenCL executor: one context and queue on a chosen device, programs built once from a
// ProgramImage (SPIR bitcode with -x spir, SPIR-V IL, or OpenCL C source) and cached, path
// kernels run on batches of rays held in device buffers. OpenCL types stay out of this header.
#pragma once
#include "runtime/opencl/device.h"
#include "runtime/opencl/opencl_error.h"
#include "runtime/opencl/program_image.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace polyc::runtime::opencl {

struct ExecutorOptions {
  std::string device;         // select_device() spec; "" the first device
  std::size_t work_group = 0; // work-items per group along the rays; 0: chosen per kernel
  bool warm_up = true;        // run every kernel once at build (PoCL compiles at first launch)
};

// Seconds of each step from image to a program that has run: create (clCreateProgramWith*),
// build (clBuildProgram), kernels (clCreateKernel, tables uploaded) and first_run (each kernel
// launched once on one work-group: PoCL generates the machine code of a kernel here).
struct BuildTimes {
  double create = 0, build = 0, kernels = 0, first_run = 0, total = 0;
  bool cached = false; // the cl_program came from this executor's cache
};

class Program;

class Executor {
public:
  // Opens the device (NoPlatformError when there is no OpenCL platform at all).
  explicit Executor(const ExecutorOptions& options = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  const DeviceInfo& device() const;

  // The program for `image`. The cl_program is built once per distinct code and options and
  // kept for the executor's lifetime; each call gets its own coefficient tables (a refit with
  // the same structure reuses the built code). Build failures throw OpenCLError with the log.
  std::shared_ptr<Program> build(const ProgramImage& image, BuildTimes* times = nullptr);

  struct State;

private:
  std::shared_ptr<State> state_;
};

// A built program with its tables on the device. eval() is thread-safe (calls are serialized);
// the upload/run/download steps share the program's ray buffers and are not.
class Program {
public:
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  const ProgramImage& image() const;
  const DeviceInfo& device() const;

  // Evaluate `paths` (indices into image().paths, all with the same inputs) on `count` rays.
  // inputs[v][r]: input v of ray r in physical units; outputs are the paths' outputs one after
  // another: outputs[row(k) + o][r] receives output o of paths[k], row(k) the sum of the output
  // counts of paths[0..k). Arrays hold the image's scalar type (float or double).
  void eval(std::span<const std::uint32_t> paths, const void* const* inputs, void* const* outputs, std::size_t count);
  void eval(std::uint32_t path, const void* const* inputs, void* const* outputs, std::size_t count);

  // The same in steps, for rays that stay on the device: upload, run any number of times,
  // download the outputs of the last run.
  void upload(const void* const* inputs, std::size_t inputs_count, std::size_t count);
  void run(std::span<const std::uint32_t> paths);
  void download(void* const* outputs);

  struct State;
  explicit Program(std::unique_ptr<State> state);

private:
  std::unique_ptr<State> state_;
};

} // namespace polyc::runtime::opencl
