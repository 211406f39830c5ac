#include "opencl/passes/output.h"

#include <algorithm>

namespace clshade::cl_runtime {

void ImageMaxPass::enqueue(FrameContext& frame) {
  set_args(kernel_, buffers_.hdr, scene_.pixels(), buffers_.partial);
  frame.launch("image_max", kernel_, kImageMaxGroups * kLocal);  // a fixed grid: each item strides over the image
}

void ImageMaxHostPass::enqueue(FrameContext& frame) {
  cl::CommandQueue& q = frame.queue;
  const auto t0 = Clock::now();
  auto* part = static_cast<float*>(
      q.enqueueMapBuffer(buffers_.partial, CL_TRUE, CL_MAP_READ, 0, sizeof(float) * kImageMaxGroups));
  float peak = 0;
  for (size_t g = 0; g < kImageMaxGroups; ++g) peak = std::max(peak, part[g]);
  q.enqueueUnmapMemObject(buffers_.partial, part);
  scene_.frame_host.output_scale = peak > 1.0f ? 1.0f / peak : 1.0f;
  q.enqueueWriteBuffer(scene_.frame, CL_TRUE, 0, sizeof(ClsFrame), &scene_.frame_host);
  frame.times.host("image_max_host", ms_since(t0));
}

void MapEncodePass::enqueue(FrameContext& frame) {
  set_args(kernel_, buffers_.hdr, scene_.frame, buffers_.ldr, scene_.pixels());
  frame.launch("map_encode", kernel_, scene_.pixels());
}

}  // namespace clshade::cl_runtime
