// kernels/details.cl: detail polygons (SPEC §6). Per visible pixel of a base
// polygon with details, the key's triangle becomes the copy for the detail
// that shows there (opencl/detail_copies.h). Runs after raster and the
// shadow passes (which need the drawn triangle), right before shade.
#pragma once
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

class DetailsPass : public ScenePass {
 public:
  // Not in a coverage-count frame (a raster test's): vis holds no keys there.
  static bool enabled(const Features& f) { return f.uses.details && !f.options.coverage_count; }
  DetailsPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers, const RasterStream& stream);
  void enqueue(FrameContext& frame) override;

 private:
  const RasterStream& stream_;
};

}  // namespace clshade::cl_runtime
