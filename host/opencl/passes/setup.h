// kernels/setup.cl: per triangle, the first pass of a raster stream.
#pragma once
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// "setup": setup_triangles, clip, positions, triangles, objects, frame →
// setup (ClsSetup: edges, depth plane, tile box; culled and clipped
// triangles get none) and tile_count (tiles each triangle touches).
class SetupPass : public Pass {
 public:
  SetupPass(const cl::Program& program, RasterStream& stream);
  void enqueue(FrameContext& frame) override;

 private:
  cl::Kernel kernel_;
  RasterStream& stream_;
};

}  // namespace clshade::cl_runtime
