// kernels/vertex_stage.cl: per vertex, every frame.
#pragma once
#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

// "transform": transform_vertices, positions → clip (clip-space position per vertex).
class TransformPass : public ScenePass {
 public:
  static bool enabled(const Features&) { return true; }
  TransformPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "transform_vertices", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
};

// "light_vertices": light_vertices, Gouraud's illumination at each vertex
// (SPEC §3): positions, normals, vertex_object, objects, materials, lights,
// frame → vertex_lit (D and Sp for the front and the back side).
class LightVerticesPass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.lights_vertices(); }
  LightVerticesPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "light_vertices", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
};

}  // namespace clshade::cl_runtime
