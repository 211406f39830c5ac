#include "opencl/passes/raster.h"

namespace clshade::cl_runtime {

void ClearPass::enqueue(FrameContext& frame) {
  if (!buffers_.vis_clear) {
    set_args(kernel_, buffers_.vis, scene_.pixels());
    frame.launch("clear", kernel_, scene_.pixels());
  }
  buffers_.vis_clear = false;  // raster draws into it now
}

RasterPass::RasterPass(const cl::Program& program, RasterStream& stream)
    : kernel_(program, "raster_tiles"), stream_(stream) {}

void RasterPass::enqueue(FrameContext& frame) {
  RasterStream& s = stream_;
  if (s.pairs == 0) return;
  set_args(kernel_, s.setup_, s.offsets, s.pair_triangle, s.pairs, s.input.clip, s.input.triangles, s.input.frame,
           s.target);
  frame.launch("raster", kernel_, s.pairs);
}

}  // namespace clshade::cl_runtime
