#include "opencl/passes/vertex_stage.h"

namespace clshade::cl_runtime {

void TransformPass::enqueue(FrameContext& frame) {
  set_args(kernel_, scene_.positions, scene_.frame, buffers_.clip, scene_.vertices);
  frame.launch("transform", kernel_, scene_.vertices);
}

void LightVerticesPass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  set_args(kernel_, s.positions, s.normals, s.vertex_object, s.objects, s.materials, s.lights, s.frame,
           buffers_.vertex_lit, s.vertices);
  frame.launch("light_vertices", kernel_, s.vertices);
}

}  // namespace clshade::cl_runtime
