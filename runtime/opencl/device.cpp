// Platform and device queries through the ICD loader; error names for CL status codes.
#include "runtime/opencl/device.h"

#include "runtime/opencl/cl.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>

namespace polyc::runtime::opencl {

std::string error_name(int code) {
  switch (code) {
#define POLYC_CL_ERROR(name) \
  case name: return #name;
    POLYC_CL_ERROR(CL_DEVICE_NOT_FOUND)
    POLYC_CL_ERROR(CL_DEVICE_NOT_AVAILABLE)
    POLYC_CL_ERROR(CL_COMPILER_NOT_AVAILABLE)
    POLYC_CL_ERROR(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    POLYC_CL_ERROR(CL_OUT_OF_RESOURCES)
    POLYC_CL_ERROR(CL_OUT_OF_HOST_MEMORY)
    POLYC_CL_ERROR(CL_BUILD_PROGRAM_FAILURE)
    POLYC_CL_ERROR(CL_INVALID_VALUE)
    POLYC_CL_ERROR(CL_INVALID_PLATFORM)
    POLYC_CL_ERROR(CL_INVALID_DEVICE)
    POLYC_CL_ERROR(CL_INVALID_CONTEXT)
    POLYC_CL_ERROR(CL_INVALID_COMMAND_QUEUE)
    POLYC_CL_ERROR(CL_INVALID_MEM_OBJECT)
    POLYC_CL_ERROR(CL_INVALID_BINARY)
    POLYC_CL_ERROR(CL_INVALID_BUILD_OPTIONS)
    POLYC_CL_ERROR(CL_INVALID_PROGRAM)
    POLYC_CL_ERROR(CL_INVALID_PROGRAM_EXECUTABLE)
    POLYC_CL_ERROR(CL_INVALID_KERNEL_NAME)
    POLYC_CL_ERROR(CL_INVALID_KERNEL)
    POLYC_CL_ERROR(CL_INVALID_ARG_INDEX)
    POLYC_CL_ERROR(CL_INVALID_ARG_VALUE)
    POLYC_CL_ERROR(CL_INVALID_ARG_SIZE)
    POLYC_CL_ERROR(CL_INVALID_KERNEL_ARGS)
    POLYC_CL_ERROR(CL_INVALID_WORK_DIMENSION)
    POLYC_CL_ERROR(CL_INVALID_WORK_GROUP_SIZE)
    POLYC_CL_ERROR(CL_INVALID_WORK_ITEM_SIZE)
    POLYC_CL_ERROR(CL_INVALID_GLOBAL_OFFSET)
    POLYC_CL_ERROR(CL_INVALID_BUFFER_SIZE)
    POLYC_CL_ERROR(CL_INVALID_GLOBAL_WORK_SIZE)
    POLYC_CL_ERROR(CL_INVALID_OPERATION)
    POLYC_CL_ERROR(CL_INVALID_COMPILER_OPTIONS)
    POLYC_CL_ERROR(CL_INVALID_LINKER_OPTIONS)
    POLYC_CL_ERROR(CL_LINK_PROGRAM_FAILURE)
    POLYC_CL_ERROR(CL_MISALIGNED_SUB_BUFFER_OFFSET)
#undef POLYC_CL_ERROR
  case -1001: return "CL_PLATFORM_NOT_FOUND_KHR";
  default: return "CL error " + std::to_string(code);
  }
}

void check(cl_int code, const char* what) {
  if (code != CL_SUCCESS)
    throw OpenCLError(std::string("OpenCL: ") + what + " failed: " + error_name(code) + " (" + std::to_string(code) +
                      ")");
}

namespace {

std::string platform_string(cl_platform_id p, cl_platform_info what) {
  std::size_t size = 0;
  if (clGetPlatformInfo(p, what, 0, nullptr, &size) != CL_SUCCESS || size == 0) return {};
  std::string s(size, '\0');
  clGetPlatformInfo(p, what, size, s.data(), nullptr);
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string device_string(cl_device_id d, cl_device_info what) {
  std::size_t size = 0;
  if (clGetDeviceInfo(d, what, 0, nullptr, &size) != CL_SUCCESS || size == 0) return {};
  std::string s(size, '\0');
  clGetDeviceInfo(d, what, size, s.data(), nullptr);
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}

template <class T> T device_value(cl_device_id d, cl_device_info what) {
  T value{};
  if (clGetDeviceInfo(d, what, sizeof value, &value, nullptr) != CL_SUCCESS) return T{};
  return value;
}

bool has_word(const std::string& list, const std::string& word) {
  std::istringstream is(list);
  for (std::string w; is >> w;)
    if (w == word) return true;
  return false;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<cl_platform_id> platforms() {
  cl_uint n = 0;
  cl_int status = clGetPlatformIDs(0, nullptr, &n);
  if (status == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || (status == CL_SUCCESS && n == 0))
    throw NoPlatformError("no OpenCL platform: the ICD loader found no OpenCL driver (Debian: install "
                          "pocl-opencl-icd; the loader reads /etc/OpenCL/vendors/*.icd, or the directory in "
                          "OCL_ICD_VENDORS). The CPU JIT does not need OpenCL: use --device cpu");
  check(status, "clGetPlatformIDs");
  std::vector<cl_platform_id> ids(n);
  check(clGetPlatformIDs(n, ids.data(), nullptr), "clGetPlatformIDs");
  return ids;
}

} // namespace

std::string DeviceInfo::label() const {
  return std::to_string(platform) + ":" + std::to_string(device) + " " + name + " (" + platform_name + ", " + version +
         ")";
}

std::vector<DeviceInfo> list_devices() {
  std::vector<DeviceInfo> all;
  std::vector<cl_platform_id> ids = platforms();
  for (unsigned p = 0; p < ids.size(); ++p) {
    cl_uint n = 0;
    if (clGetDeviceIDs(ids[p], CL_DEVICE_TYPE_ALL, 0, nullptr, &n) != CL_SUCCESS || n == 0) continue;
    std::vector<cl_device_id> devices(n);
    check(clGetDeviceIDs(ids[p], CL_DEVICE_TYPE_ALL, n, devices.data(), nullptr), "clGetDeviceIDs");
    for (unsigned d = 0; d < n; ++d) {
      DeviceInfo info;
      info.platform = p;
      info.device = d;
      info.platform_name = platform_string(ids[p], CL_PLATFORM_NAME);
      info.platform_version = platform_string(ids[p], CL_PLATFORM_VERSION);
      info.name = device_string(devices[d], CL_DEVICE_NAME);
      info.version = device_string(devices[d], CL_DEVICE_VERSION);
      info.driver = device_string(devices[d], CL_DRIVER_VERSION);
      info.extensions = device_string(devices[d], CL_DEVICE_EXTENSIONS);
      // Only OpenCL 2.1+ devices know this query; older ones leave it empty.
      info.il_version = device_string(devices[d], CL_DEVICE_IL_VERSION);
      const auto type = device_value<cl_device_type>(devices[d], CL_DEVICE_TYPE);
      info.type = type & CL_DEVICE_TYPE_GPU           ? "GPU"
                  : type & CL_DEVICE_TYPE_CPU         ? "CPU"
                  : type & CL_DEVICE_TYPE_ACCELERATOR ? "accelerator"
                                                      : "other";
      info.spir = has_word(info.extensions, "cl_khr_spir");
      info.il = info.il_version.find("SPIR-V") != std::string::npos;
      info.fp64 = has_word(info.extensions, "cl_khr_fp64") ||
                  device_value<cl_device_fp_config>(devices[d], CL_DEVICE_DOUBLE_FP_CONFIG) != 0;
      info.compute_units = device_value<cl_uint>(devices[d], CL_DEVICE_MAX_COMPUTE_UNITS);
      info.base_address_align_bits = device_value<cl_uint>(devices[d], CL_DEVICE_MEM_BASE_ADDR_ALIGN);
      info.max_work_group_size = device_value<std::size_t>(devices[d], CL_DEVICE_MAX_WORK_GROUP_SIZE);
      all.push_back(std::move(info));
    }
  }
  return all;
}

DeviceInfo select_device(const std::string& spec) {
  std::vector<DeviceInfo> all = list_devices();
  auto listing = [&] {
    std::string s;
    for (const DeviceInfo& d : all) s += "\n  " + d.label();
    return s.empty() ? std::string("\n  (no devices)") : s;
  };
  if (all.empty()) throw OpenCLError("OpenCL: the platforms report no devices");
  if (spec.empty()) return all.front();
  // "P" or "P:D" by index.
  unsigned p = 0, d = 0;
  const char* begin = spec.data();
  const char* end = begin + spec.size();
  auto [after_p, ep] = std::from_chars(begin, end, p);
  if (ep == std::errc{} && after_p != begin) {
    bool has_device = false;
    bool ok = after_p == end;
    if (!ok && *after_p == ':') {
      auto [after_d, ed] = std::from_chars(after_p + 1, end, d);
      ok = ed == std::errc{} && after_d == end && after_d != after_p + 1;
      has_device = ok;
    }
    if (ok) {
      for (const DeviceInfo& info : all)
        if (info.platform == p && (!has_device || info.device == d)) return info;
      throw OpenCLError("OpenCL: no device '" + spec + "'; the devices are:" + listing());
    }
  }
  const std::string want = lower(spec);
  for (const DeviceInfo& info : all)
    for (const std::string* text : {&info.name, &info.platform_name, &info.platform_version, &info.version})
      if (lower(*text).find(want) != std::string::npos) return info;
  throw OpenCLError("OpenCL: no device matches '" + spec + "'; the devices are:" + listing());
}

CodeFormat preferred_format(const DeviceInfo& device) {
  if (device.spir) return CodeFormat::spir;
  if (device.il) return CodeFormat::spirv;
  return CodeFormat::opencl_c;
}

bool accepts(const DeviceInfo& device, CodeFormat format) {
  switch (format) {
  case CodeFormat::spir: return device.spir;
  case CodeFormat::spirv: return device.il;
  case CodeFormat::opencl_c: return true;
  }
  return false;
}

} // namespace polyc::runtime::opencl
