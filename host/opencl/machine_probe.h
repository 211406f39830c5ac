// The machine's ceilings as the passes see them: FP32 FMA throughput at the
// kernels' width and memory bandwidth, measured through the OpenCL device
// that renders (kernels/machine_probe.cl), both cores busy. The bench divides
// each pass's work by them: its floor (docs/performance.md, "Fixed costs per
// frame").
#pragma once
#include <string>

#include "opencl/runtime.h"

namespace clshade::cl_runtime {

struct MachineCeiling {
  double fma_w8_gflops = 0;   // float8 FMA chains (the 8-wide kernels' width), 2 FLOPs per lane
  double fma_w16_gflops = 0;  // float16: what the vector units give at their full width
  double copy_gbs = 0;        // out[i] = in[i], bytes read + bytes written per second (STREAM's copy)
  double fill_gbs = 0;        // out[i] = v, bytes written per second
  std::string method;         // how, in a sentence (for results.md)
};

// Best of `repeats` timed launches each (after one warm-up), by profiling
// events. Takes about a second on the 2-core machine.
MachineCeiling measure_machine_ceiling(Runtime& rt, int repeats = 5);

}  // namespace clshade::cl_runtime
