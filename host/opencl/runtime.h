// The OpenCL runtime: which platform and device, one context and one
// profiling queue. PoCL's CPU device is the default; CLSHADE_DEVICE or
// --device picks another ("platform substring[:device substring]",
// case-insensitive; the platform name and version are searched, so "pocl"
// finds PoCL).
#pragma once
#include <CL/opencl.hpp>
#include <string>

namespace clshade::cl_runtime {

struct Runtime {
  cl::Platform platform;
  cl::Device device;
  cl::Context context;
  cl::CommandQueue queue;  // in order, profiling enabled
  std::string device_description() const;  // "platform / device (driver version)"
};

// selector: "" = CLSHADE_DEVICE if set, else the PoCL CPU device, else the
// first device found. Throws RenderError listing the devices when none match.
Runtime open_runtime(const std::string& selector = "");

// Turns an OpenCL exception into a message naming the call and the error.
std::string describe(const cl::Error& e);
const char* error_name(cl_int code);

}  // namespace clshade::cl_runtime
