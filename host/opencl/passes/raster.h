// kernels/raster.cl: the visibility buffer's two kernels.
#pragma once
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// "clear": clear_visibility, vis ← background everywhere. Only where the
// previous frame's shade did not leave it clear (the first frame, or
// KernelOptions::keep_visibility).
class ClearPass : public ScenePass {
 public:
  static bool enabled(const Features&) { return true; }
  ClearPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "clear_visibility", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
};

// "raster": raster_tiles, one work-item per triangle-tile pair: setup,
// offsets, pair_triangle, clip, triangles, frame → the stream's target
// (atomic min of depth bits << 32 | triangle per covered pixel centre).
// Skipped when no triangle touches a tile.
class RasterPass : public Pass {
 public:
  RasterPass(const cl::Program& program, RasterStream& stream);
  void enqueue(FrameContext& frame) override;

 private:
  cl::Kernel kernel_;
  RasterStream& stream_;
};

}  // namespace clshade::cl_runtime
