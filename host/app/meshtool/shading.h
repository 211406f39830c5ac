// Per-vertex shading of a mesh (`clshade mesh`): the illumination equation
// at every vertex of a VertexLayout through a backend (backend/vertex_shading.h:
// the OpenCL kernels' light_vertices, or the double-precision reference as
// its twin), then the output mapping and encoding, and the comparison of the
// two.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "app/meshtool/vertex_layout.h"
#include "backend/backend.h"
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

// A VertexLayout's output vertices: positions from the mesh, the layout's normals.
class LayoutVertices : public VertexSource {
 public:
  // shadows: per output vertex its shadow bits (app/meshtool/vertex_shadows.h), or empty.
  LayoutVertices(const PolyMesh& mesh, const VertexLayout& layout, const std::vector<uint64_t>* shadows = nullptr)
      : mesh_(mesh), layout_(layout), shadows_(shadows) {}
  size_t size() const override { return layout_.size(); }
  glm::dvec3 position(size_t v) const override {
    const PolyMesh::Point& p = mesh_.point(OpenMesh::VertexHandle(int(layout_.source(v))));
    return {p[0], p[1], p[2]};
  }
  glm::dvec3 normal(size_t v) const override { return layout_.normals[v]; }
  uint64_t shadow(size_t v) const override { return shadows_ && !shadows_->empty() ? (*shadows_)[v] : 0u; }

 private:
  const PolyMesh& mesh_;
  const VertexLayout& layout_;
  const std::vector<uint64_t>* shadows_;
};

// Unmapped linear colours, one per output vertex.
// shadows: each vertex's shadow bits (vertex_shadows.h), empty without shadowed lights.
std::vector<glm::vec3> shade_vertices(Backend& backend, const ShadingSetup& setup, const PolyMesh& mesh,
                                      const VertexLayout& layout, VertexShadingInfo* info = nullptr,
                                      const std::vector<uint64_t>& shadows = {});
// The same on the host reference backend.
std::vector<glm::vec3> shade_vertices_reference(const ShadingSetup& setup, const PolyMesh& mesh,
                                                const VertexLayout& layout,
                                                const std::vector<uint64_t>& shadows = {});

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
