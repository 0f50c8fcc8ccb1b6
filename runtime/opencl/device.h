// OpenCL platforms and devices as the ICD loader reports them, and the device choice of
// `polyc eval --device opencl[:SPEC]`: by index ("1", "0:2") or by a name fragment ("pocl").
#pragma once
#include "runtime/opencl/program_image.h"

#include <string>
#include <vector>

namespace polyc::runtime::opencl {

struct DeviceInfo {
  unsigned platform = 0, device = 0; // indices in the loader's order
  std::string platform_name, platform_version;
  std::string name, version, driver, type; // type: "CPU", "GPU", "accelerator", "other"
  std::string extensions, il_version;      // il_version: "SPIR-V_1.2 ..." or empty
  bool spir = false;                       // cl_khr_spir: takes SPIR 1.2 bitcode
  bool il = false;                         // takes SPIR-V through clCreateProgramWithIL
  bool fp64 = false;
  unsigned compute_units = 0;
  unsigned base_address_align_bits = 0;
  std::size_t max_work_group_size = 0;

  // "0:0 pthread-skylake-avx512 (Portable Computing Language, OpenCL 3.0 PoCL 3.1)"
  std::string label() const;
};

// Every device of every platform. Throws NoPlatformError when there is no platform.
std::vector<DeviceInfo> list_devices();

// The device `spec` names: "" the first device, "P" the first device of platform P, "P:D",
// or a case-insensitive fragment of a platform or device name or version. Throws OpenCLError (listing
// the devices) when nothing matches.
DeviceInfo select_device(const std::string& spec);

// The code a device takes best: SPIR when it reports cl_khr_spir (no source compile), SPIR-V
// when it takes IL, OpenCL C otherwise.
CodeFormat preferred_format(const DeviceInfo& device);
bool accepts(const DeviceInfo& device, CodeFormat format);

} // namespace polyc::runtime::opencl
