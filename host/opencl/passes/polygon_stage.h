// kernels/polygon_stage.cl: per polygon, every frame.
#pragma once
#include "opencl/device_scene.h"
#include "opencl/frame_buffers.h"
#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

// "light_polygons": light_polygons, flat shading's one colour per polygon
// (SPEC §3, at its centroid): centroids, poly_normals, polygon_object,
// objects, materials, lights, frame → poly_colour (front and back).
class LightPolygonsPass : public Pass {
 public:
  static bool enabled(const Features& f) { return f.lights_polygons(); }
  LightPolygonsPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers);
  void enqueue(FrameContext& frame) override;

 private:
  cl::Kernel kernel_;
  const DeviceScene& scene_;
  FrameBuffers& buffers_;  // writes poly_colour
};

}  // namespace clshade::cl_runtime
