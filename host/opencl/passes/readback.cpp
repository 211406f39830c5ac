#include "opencl/passes/readback.h"

namespace clshade::cl_runtime {

void ReadbackPass::enqueue(FrameContext& ctx) {
  cl::CommandQueue& q = ctx.queue;
  q.finish();
  const auto t0 = Clock::now();
  const size_t pixels = scene_.pixels();
  Frame& frame = ctx.frame;
  if (linear_) {
    frame.linear = Image(scene_.width, scene_.height);
    auto* src = static_cast<const cls_float4*>(
        q.enqueueMapBuffer(buffers_.hdr, CL_TRUE, CL_MAP_READ, 0, sizeof(cls_float4) * pixels));
    for (size_t i = 0; i < pixels; ++i) {
      frame.linear.rgb[3 * i] = src[i].x;
      frame.linear.rgb[3 * i + 1] = src[i].y;
      frame.linear.rgb[3 * i + 2] = src[i].z;
    }
    q.enqueueUnmapMemObject(buffers_.hdr, const_cast<cls_float4*>(src));
  } else {
    // Mapping a host-allocated buffer is free on a CPU device; one copy out.
    auto* src = static_cast<const uint8_t*>(q.enqueueMapBuffer(buffers_.ldr, CL_TRUE, CL_MAP_READ, 0, 4 * pixels));
    frame.rgba8.assign(src, src + 4 * pixels);
    q.enqueueUnmapMemObject(buffers_.ldr, const_cast<uint8_t*>(src));
  }
  q.finish();
  ctx.times.host("readback", ms_since(t0));
}

}  // namespace clshade::cl_runtime
