#include "app/meshtool/vertex_layout.h"

#include <limits>
#include <stdexcept>
#include <unordered_map>
#include "geometry/normals.h"
#include "geometry/polygon.h"

namespace clshade {
namespace {

constexpr uint32_t kUnset = std::numeric_limits<uint32_t>::max();

// Hands out output vertices for (mesh vertex, normal) pairs in the order
// they are asked for.
class Splitter {
 public:
  explicit Splitter(VertexLayout& layout) : out_(layout), assigned_(layout.mesh_vertices, 0) {}

  uint32_t place(uint32_t v, const glm::dvec3& n) {
    if (!assigned_[v]) {
      assigned_[v] = 1;
      out_.normals[v] = n;
      return v;
    }
    if (out_.normals[v] == n) return v;
    std::vector<uint32_t>& copies = copies_[v];
    for (uint32_t c : copies)
      if (out_.normals[c] == n) return c;
    if (out_.normals.size() >= kUnset) throw std::length_error("too many vertices for 32-bit indices");
    const uint32_t c = uint32_t(out_.normals.size());
    out_.normals.push_back(n);
    out_.copy_of.push_back(v);
    copies.push_back(c);
    return c;
  }

  void finish() {
    out_.split_vertices = copies_.size();
    out_.unlit_vertices = 0;
    for (char a : assigned_) out_.unlit_vertices += !a;
  }

 private:
  VertexLayout& out_;
  std::vector<char> assigned_;
  std::unordered_map<uint32_t, std::vector<uint32_t>> copies_;  // only vertices that were split
};

}  // namespace

VertexLayout build_vertex_layout(const LoadedMesh& m, const NormalOptions& options) {
  const PolyMesh& mesh = m.mesh;
  if (mesh.n_vertices() >= kUnset) throw std::length_error("too many vertices for 32-bit indices");
  VertexLayout layout;
  layout.mesh_vertices = mesh.n_vertices();
  layout.normals.assign(mesh.n_vertices(), glm::dvec3(0.0));
  layout.corner_vertex.assign(mesh.n_halfedges(), kUnset);
  const FaceNormals faces = face_normals(mesh);
  // Smooth computed normals need one sum per vertex, not a normal per
  // corner (geometry/normals.h): the same bits at a sixth of the memory.
  const bool smooth = options.source == NormalSource::Computed && options.crease_angle >= 180;
  const std::vector<glm::dvec3> sums = smooth ? smooth_vertex_sums(mesh, faces, options.weighting)
                                              : std::vector<glm::dvec3>();
  const std::vector<glm::dvec3> corners = smooth ? std::vector<glm::dvec3>() : corner_normals(m, faces, options);
  Splitter splitter(layout);
  // Faces in order, so the lowest-numbered face decides a vertex's own normal.
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    if (faces.zero_area[f.idx()]) continue;
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {
      const int v = mesh.to_vertex_handle(h).idx();
      const glm::dvec3 n = smooth ? normalised_or(sums[v], faces.unit[f.idx()]) : corners[h.idx()];
      layout.corner_vertex[h.idx()] = splitter.place(uint32_t(v), n);
    }
  }
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    if (!faces.zero_area[f.idx()]) continue;
    ++layout.zero_area_faces;
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f))
      layout.corner_vertex[h.idx()] = uint32_t(mesh.to_vertex_handle(h).idx());
  }
  splitter.finish();
  return layout;
}

}  // namespace clshade
