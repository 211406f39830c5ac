// kernels/polygon_stage.cl: per polygon, every frame.
#pragma once
#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

// "light_polygons": light_polygons, flat shading's one colour per polygon
// (SPEC §3, at its centroid): centroids, poly_normals, polygon_object,
// objects, materials, lights, frame → poly_colour (front and back).
class LightPolygonsPass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.lights_polygons(); }
  LightPolygonsPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "light_polygons", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
};

}  // namespace clshade::cl_runtime
