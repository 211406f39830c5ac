// The mesh tool's per-vertex shading on the OpenCL device: the vertices as
// one front-facing Gouraud object lit by the render program's own
// `light_vertices` kernel (kernels/vertex_stage.cl), specialised for the
// lights and material, streamed through fixed-size buffers
// (kChunkVertices). The host then forms I = Od ⊙ D + Sp and applies depth
// cueing at the vertex's view distance, in float, as shade does per pixel.
#pragma once
#include <vector>
#include <glm/glm.hpp>

#include "backend/vertex_shading.h"
#include "opencl/runtime.h"

namespace clshade::cl_runtime {

std::vector<glm::vec3> shade_vertices(Runtime& rt, const ShadingSetup& setup, const VertexSource& vertices,
                                      VertexShadingInfo* info = nullptr);

}  // namespace clshade::cl_runtime
