#include "opencl/machine_probe.h"

#include <algorithm>
#include <fmt/format.h>

#include "opencl/kernel_source.h"
#include "opencl/passes/pass.h"
#include "opencl/program_cache.h"

namespace clshade::cl_runtime {
namespace {

constexpr size_t kFmaItems = 4096;       // 64 work-groups of 64: both cores busy
constexpr cl_uint kFmaIterations = 2048;
constexpr int kChains = 8;               // machine_probe.cl's CHAINS
constexpr size_t kStreamBytes = size_t(128) << 20;  // per buffer: far beyond the caches

// The fastest of `repeats` launches after a warm-up one, in seconds.
double best_seconds(cl::CommandQueue& q, cl::Kernel& k, size_t items, int repeats) {
  double best = 1e30;
  for (int r = 0; r <= repeats; ++r) {
    cl::Event ev;
    q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(items), cl::NDRange(kLocal), nullptr, &ev);
    ev.wait();
    if (r > 0) best = std::min(best, event_ms(ev) * 1e-3);
  }
  return best;
}

}  // namespace

MachineCeiling measure_machine_ceiling(Runtime& rt, int repeats) {
  cl::Program program = get_program(rt, assemble_program("", {"machine_probe.cl"}), "-cl-std=CL1.2");
  cl::CommandQueue& q = rt.queue;
  MachineCeiling m;
  cl::Buffer sums(rt.context, CL_MEM_WRITE_ONLY, sizeof(float) * kFmaItems);
  const double fma_flops = double(kFmaItems) * kFmaIterations * kChains * 2;
  for (int width : {8, 16}) {
    cl::Kernel k(program, width == 8 ? "fma_peak_w8" : "fma_peak_w16");
    set_args(k, sums, kFmaIterations, 0.999f, 0.001f);
    const double gflops = fma_flops * width / best_seconds(q, k, kFmaItems, repeats) * 1e-9;
    (width == 8 ? m.fma_w8_gflops : m.fma_w16_gflops) = gflops;
  }
  const cl_uint chunk = cl_uint(kStreamBytes / 64 / kFmaItems);  // float16s per work-item
  cl::Buffer in(rt.context, CL_MEM_READ_WRITE, kStreamBytes), out(rt.context, CL_MEM_READ_WRITE, kStreamBytes);
  cl::Kernel fill(program, "stream_fill");
  set_args(fill, in, 1.0f, chunk);  // also touches `in`'s pages before the copy
  best_seconds(q, fill, kFmaItems, 0);
  set_args(fill, out, 2.0f, chunk);
  m.fill_gbs = double(kStreamBytes) / best_seconds(q, fill, kFmaItems, repeats) * 1e-9;
  cl::Kernel copy(program, "stream_copy");
  set_args(copy, in, out, chunk);
  m.copy_gbs = 2.0 * double(kStreamBytes) / best_seconds(q, copy, kFmaItems, repeats) * 1e-9;
  m.method = fmt::format(
      "kernels/machine_probe.cl through {}: {} work-items × {} chains of FMA on float8 and float16 ({} iterations); "
      "copy and fill over {} MiB buffers, a contiguous run per work-item; best of {} launches each",
      rt.device.getInfo<CL_DEVICE_NAME>(), kFmaItems, kChains, kFmaIterations, kStreamBytes >> 20, repeats);
  return m;
}

}  // namespace clshade::cl_runtime
