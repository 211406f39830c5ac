#include "opencl/passes/polygon_stage.h"

namespace clshade::cl_runtime {

void LightPolygonsPass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  set_args(kernel_, s.centroids, s.poly_normals, s.polygon_object, s.objects, s.materials, s.lights, s.frame,
           buffers_.poly_colour, s.polygons);
  frame.launch("light_polygons", kernel_, s.polygons);
}

}  // namespace clshade::cl_runtime
