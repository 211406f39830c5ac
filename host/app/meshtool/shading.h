// Per-vertex shading of a mesh (`clshade mesh`): the illumination equation
// (SPEC §2) at every vertex of a VertexLayout, the way Gouraud shading
// (SPEC §3) evaluates it, on the OpenCL device and, as its twin, in the
// double-precision host reference.
//
// Device: the mesh is one front-facing Gouraud object and the render
// program's own `light_vertices` kernel (kernels/vertex_stage.cl) computes
// D and Sp per vertex, specialised for the lights and material; the vertices
// stream through fixed-size buffers (kChunkVertices), so device memory does
// not grow with the mesh. The host then forms I = Od ⊙ D + Sp and applies
// depth cueing at the vertex's view distance, in float, as shade.cl does per
// pixel. Reference: ref::illuminate and ref::apply_depth_cue in double.
//
// Both return unmapped linear colours, one per output vertex. V points from
// the vertex to the camera's eye (constant for an orthographic camera): the
// colours are what Gouraud shading shows seen from there. Each vertex is lit
// on the side its normal faces (a vertex colour has one side).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/mesh_loader.h"
#include "opencl/runtime.h"
#include "scene/scene.h"
#include "app/meshtool/vertex_layout.h"

namespace clshade {

// What lights the vertices: scene.lights, ambient, depth_cue, camera (the
// viewpoint) and image (mapping and encoding; the size only matters for a
// preview). scene.objects and scene.materials are not used.
struct ShadingSetup {
  Scene scene;
  Material material;
};

struct DeviceShadingInfo {
  std::string device, variant;
  double build_ms = 0;     // program build or cache fetch
  double kernel_ms = 0;    // light_vertices, summed over the chunks (device profiling)
  double shade_ms = 0;     // everything after the build: fill, kernel, read back, combine
  std::string program_cache;  // "memory", "disk" or "built"
};

constexpr size_t kChunkVertices = size_t(1) << 18;

std::vector<glm::vec3> shade_vertices_opencl(cl_runtime::Runtime& rt, const ShadingSetup& setup,
                                             const PolyMesh& mesh, const VertexLayout& layout,
                                             DeviceShadingInfo* info = nullptr);
std::vector<glm::vec3> shade_vertices_reference(const ShadingSetup& setup, const PolyMesh& mesh,
                                                const VertexLayout& layout);

// SPEC §2's output mapping and 8-bit encoding with the vertices as the
// pixels (scale_image divides by the largest channel over all vertices):
// three bytes per vertex.
std::vector<uint8_t> encode_vertex_colours(const std::vector<glm::vec3>& linear, const ImageSettings& image);

// Device against reference, after the mapping (max abs, on [0, 1] values)
// and after the encoding (8-bit channels that differ by more than 1).
struct VertexComparison {
  size_t channels = 0;
  double max_abs = 0;
  size_t worst_vertex = 0;   // where max_abs was found
  int worst_8bit = 0;        // largest 8-bit difference
  size_t off_by_more_than_1 = 0;
  bool within(double tolerance) const { return max_abs <= tolerance; }
};
VertexComparison compare_vertex_colours(const std::vector<glm::vec3>& device,
                                        const std::vector<glm::vec3>& reference, const ImageSettings& image);

}  // namespace clshade
