#include "opencl/passes/vertex_stage.h"

namespace clshade::cl_runtime {

TransformPass::TransformPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
    : kernel_(program, "transform_vertices"), scene_(scene), buffers_(buffers) {}

void TransformPass::enqueue(FrameContext& frame) {
  set_args(kernel_, scene_.positions, scene_.frame, buffers_.clip, scene_.vertices);
  frame.launch("transform", kernel_, scene_.vertices);
}

LightVerticesPass::LightVerticesPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
    : kernel_(program, "light_vertices"), scene_(scene), buffers_(buffers) {}

void LightVerticesPass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  set_args(kernel_, s.positions, s.normals, s.vertex_object, s.objects, s.materials, s.lights, s.frame,
           buffers_.vertex_lit, s.vertices);
  frame.launch("light_vertices", kernel_, s.vertices);
}

}  // namespace clshade::cl_runtime
