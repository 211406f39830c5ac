#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

namespace {

size_t round_up(size_t n, size_t m) { return n == 0 ? m : (n + m - 1) / m * m; }

}  // namespace

double event_ms(const cl::Event& e) {
  const cl_ulong a = e.getProfilingInfo<CL_PROFILING_COMMAND_START>();
  const cl_ulong b = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
  return double(b - a) * 1e-6;
}

std::vector<PassTime> PassTimes::resolve() const {
  std::vector<PassTime> out;
  for (const Entry& e : entries_) out.push_back({e.name, e.event() ? event_ms(e.event) : e.ms});
  return out;
}

void FrameContext::launch(const char* name, cl::Kernel& kernel, size_t items) {
  cl::Event ev;
  queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(round_up(items, kLocal)), cl::NDRange(kLocal),
                             nullptr, &ev);
  times.device(name, ev);
}

}  // namespace clshade::cl_runtime
