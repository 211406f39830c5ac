#include "opencl/runtime.h"

#include <cctype>
#include <cstdlib>
#include <fmt/format.h>
#include <vector>

#include "base/errors.h"

namespace clshade::cl_runtime {

std::string Runtime::device_description() const {
  return fmt::format("{} / {} ({})", platform.getInfo<CL_PLATFORM_NAME>(), device.getInfo<CL_DEVICE_NAME>(),
                     device.getInfo<CL_DRIVER_VERSION>());
}

// Case-insensitive substring test ("pocl" finds "PoCL").
static bool contains(std::string hay, std::string needle) {
  for (auto* s : {&hay, &needle})
    for (auto& c : *s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return needle.empty() || hay.find(needle) != std::string::npos;
}

namespace {

struct Candidate {
  cl::Platform platform;
  cl::Device device;
  std::string platform_name, device_name;
  bool pocl_cpu = false;
};

// Every device of every platform; platforms that fail to answer are skipped.
std::vector<Candidate> list_devices() {
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return {};
  }
  std::vector<Candidate> out;
  for (auto& p : platforms) {
    std::vector<cl::Device> devices;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;
    }
    // the version names the implementation too ("OpenCL 3.0 PoCL 3.1+debian ...")
    const std::string pname = p.getInfo<CL_PLATFORM_NAME>() + " (" + p.getInfo<CL_PLATFORM_VERSION>() + ")";
    for (auto& d : devices)
      out.push_back({p, d, pname, d.getInfo<CL_DEVICE_NAME>(),
                     pname.find("Portable Computing Language") != std::string::npos &&
                         (d.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0});
  }
  return out;
}

}  // namespace

Runtime open_runtime(const std::string& selector_in) {
  std::string selector = selector_in;
  if (selector.empty())
    if (const char* env = std::getenv("CLSHADE_DEVICE")) selector = env;
  std::string want_platform = selector, want_device;
  if (auto colon = selector.find(':'); colon != std::string::npos) {
    want_platform = selector.substr(0, colon);
    want_device = selector.substr(colon + 1);
  }
  const std::vector<Candidate> all = list_devices();
  if (all.empty())
    throw RenderError("no OpenCL device found: is an ICD such as pocl-opencl-icd installed? (apt-get install pocl-opencl-icd)");
  const Candidate* chosen = nullptr;
  for (const auto& c : all) {
    const bool match = selector.empty() ? c.pocl_cpu
                                        : contains(c.platform_name, want_platform) && contains(c.device_name, want_device);
    if (match) {
      chosen = &c;
      break;
    }
  }
  if (!chosen && selector.empty()) chosen = &all.front();  // no PoCL: the first device there is
  if (!chosen) {
    std::string listing;
    for (const auto& c : all) listing += fmt::format("\n  {}:{}", c.platform_name, c.device_name);
    throw RenderError(fmt::format("no OpenCL device matches \"{}\"; devices are:{}", selector, listing));
  }
  Runtime rt;
  rt.platform = chosen->platform;
  rt.device = chosen->device;
  try {
    rt.context = cl::Context(rt.device);
    rt.queue = cl::CommandQueue(rt.context, rt.device, CL_QUEUE_PROFILING_ENABLE);
  } catch (const cl::Error& e) {
    throw RenderError("cannot open the OpenCL device " + rt.device_description() + ": " + describe(e));
  }
  return rt;
}

const char* error_name(cl_int code) {
  switch (code) {
#define CASE(x) case x: return #x;
    CASE(CL_SUCCESS) CASE(CL_DEVICE_NOT_FOUND) CASE(CL_DEVICE_NOT_AVAILABLE) CASE(CL_COMPILER_NOT_AVAILABLE)
    CASE(CL_MEM_OBJECT_ALLOCATION_FAILURE) CASE(CL_OUT_OF_RESOURCES) CASE(CL_OUT_OF_HOST_MEMORY)
    CASE(CL_BUILD_PROGRAM_FAILURE) CASE(CL_INVALID_VALUE) CASE(CL_INVALID_DEVICE) CASE(CL_INVALID_BINARY)
    CASE(CL_INVALID_BUILD_OPTIONS) CASE(CL_INVALID_PROGRAM) CASE(CL_INVALID_KERNEL_NAME) CASE(CL_INVALID_KERNEL)
    CASE(CL_INVALID_ARG_INDEX) CASE(CL_INVALID_ARG_VALUE) CASE(CL_INVALID_ARG_SIZE) CASE(CL_INVALID_KERNEL_ARGS)
    CASE(CL_INVALID_WORK_DIMENSION) CASE(CL_INVALID_WORK_GROUP_SIZE) CASE(CL_INVALID_WORK_ITEM_SIZE)
    CASE(CL_INVALID_GLOBAL_OFFSET) CASE(CL_INVALID_BUFFER_SIZE) CASE(CL_INVALID_MEM_OBJECT)
    CASE(CL_INVALID_COMMAND_QUEUE) CASE(CL_INVALID_CONTEXT) CASE(CL_INVALID_OPERATION)
    CASE(CL_MAP_FAILURE) CASE(CL_INVALID_EVENT_WAIT_LIST) CASE(CL_INVALID_PROGRAM_EXECUTABLE)
#undef CASE
    default: return "unknown OpenCL error";
  }
}

std::string describe(const cl::Error& e) {
  return fmt::format("{} failed with {} ({})", e.what(), error_name(e.err()), e.err());
}

}  // namespace clshade::cl_runtime
