#include "opencl/runtime.h"

#include <cstdlib>
#include <fmt/format.h>
#include <vector>

#include "errors.h"

namespace clshade::cl_runtime {

std::string Runtime::device_description() const {
  return fmt::format("{} / {} ({})", platform.getInfo<CL_PLATFORM_NAME>(), device.getInfo<CL_DEVICE_NAME>(),
                     device.getInfo<CL_DRIVER_VERSION>());
}

static bool contains(const std::string& hay, const std::string& needle) {
  return needle.empty() || hay.find(needle) != std::string::npos;
}

Runtime open_runtime(const std::string& selector_in) {
  std::string selector = selector_in;
  if (selector.empty())
    if (const char* env = std::getenv("CLSHADE_DEVICE")) selector = env;
  std::string want_platform = selector, want_device;
  if (auto colon = selector.find(':'); colon != std::string::npos) {
    want_platform = selector.substr(0, colon);
    want_device = selector.substr(colon + 1);
  }
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    platforms.clear();
  }
  std::string listing;
  Runtime rt;
  bool found = false;
  for (auto& p : platforms) {
    std::vector<cl::Device> devices;
    try {
      p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error&) {
      continue;
    }
    const std::string pname = p.getInfo<CL_PLATFORM_NAME>();
    for (auto& d : devices) {
      const std::string dname = d.getInfo<CL_DEVICE_NAME>();
      listing += fmt::format("\n  {}:{}", pname, dname);
      if (found) continue;
      bool match = selector.empty() ? (pname.find("Portable Computing Language") != std::string::npos &&
                                       (d.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU))
                                    : (contains(pname, want_platform) && contains(dname, want_device));
      if (match) {
        rt.platform = p;
        rt.device = d;
        found = true;
      }
    }
  }
  if (!found && selector.empty() && !platforms.empty()) {
    // No PoCL: take the first device of any platform.
    for (auto& p : platforms) {
      std::vector<cl::Device> devices;
      try {
        p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
      } catch (const cl::Error&) {
        continue;
      }
      if (!devices.empty()) {
        rt.platform = p;
        rt.device = devices[0];
        found = true;
        break;
      }
    }
  }
  if (!found) {
    if (listing.empty())
      throw RenderError("no OpenCL device found: is an ICD such as pocl-opencl-icd installed? (apt-get install pocl-opencl-icd)");
    throw RenderError(fmt::format("no OpenCL device matches \"{}\"; devices are:{}", selector, listing));
  }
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
