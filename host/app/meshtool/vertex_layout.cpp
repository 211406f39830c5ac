#include "app/meshtool/vertex_layout.h"

#include <atomic>
#include <limits>
#include <stdexcept>
#include <unordered_map>
#include "geometry/normals.h"
#include "geometry/polygon.h"
#include "base/parallel_for.h"

namespace clshade {
namespace {

constexpr uint32_t kUnset = std::numeric_limits<uint32_t>::max();

// Hands out output vertices for (mesh vertex, normal) pairs in the order
// they are asked for.
class Splitter {
 public:
  explicit Splitter(VertexLayout& layout) : out_(layout), assigned_(layout.mesh_vertices, 0) {}

  // v keeps the normal already in layout.normals[v] for all its corners.
  void assign(uint32_t v) { assigned_[v] = 1; }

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

// Smooth computed normals (crease 180): a vertex whose sum normalises has
// that one normal at every corner, so it is never split and its corners
// are laid out in parallel; only the vertices whose sum is zero (the
// fallback to each face's normal, which may split them) go through the
// splitter, in face order as ever. The same layout, bit for bit, as the
// per-corner path below.
void lay_out_smooth(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting, VertexLayout& layout) {
  const std::vector<glm::dvec3> sums = smooth_vertex_sums(mesh, faces, weighting);
  std::vector<char> single(mesh.n_vertices(), 0);  // the sum normalises: one normal for all corners
  parallel_for(mesh.n_vertices(), [&](size_t v) {
    const glm::dvec3 n = normalised_or(sums[v], glm::dvec3(0.0));
    if (n != glm::dvec3(0.0)) layout.normals[v] = n, single[v] = 1;
  });
  std::atomic<bool> any_other{false};
  parallel_for(mesh.n_faces(), [&](size_t i) {
    const OpenMesh::FaceHandle f(static_cast<int>(i));
    if (faces.zero_area[i]) return;
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {
      const int v = mesh.to_vertex_handle(h).idx();
      if (single[v]) layout.corner_vertex[h.idx()] = uint32_t(v);
      else any_other.store(true, std::memory_order_relaxed);
    }
  });
  Splitter splitter(layout);
  for (size_t v = 0; v < single.size(); ++v)
    if (single[v]) splitter.assign(uint32_t(v));
  if (any_other)
    for (OpenMesh::FaceHandle f : mesh.faces()) {
      if (faces.zero_area[f.idx()]) continue;
      for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f)) {
        const int v = mesh.to_vertex_handle(h).idx();
        if (!single[v]) layout.corner_vertex[h.idx()] = splitter.place(uint32_t(v), faces.unit[f.idx()]);
      }
    }
  splitter.finish();
}

}  // namespace

VertexLayout build_vertex_layout(const LoadedMesh& m, const NormalOptions& options) {
  const PolyMesh& mesh = m.mesh;
  if (mesh.n_vertices() >= kUnset) throw std::length_error("too many vertices for 32-bit indices");
  VertexLayout layout;
  layout.mesh_vertices = mesh.n_vertices();
  layout.normals.assign(mesh.n_vertices(), glm::dvec3(0.0));
  layout.corner_vertex.assign(mesh.n_halfedges(), kUnset);
  const FaceNormals faces = face_normals(mesh, options.weighting == NormalWeighting::Area);
  if (options.source == NormalSource::Computed && options.crease_angle >= 180) {
    lay_out_smooth(mesh, faces, options.weighting, layout);
  } else {
    const std::vector<glm::dvec3> corners = corner_normals(m, faces, options);
    Splitter splitter(layout);
    // Faces in order, so the lowest-numbered face decides a vertex's own normal.
    for (OpenMesh::FaceHandle f : mesh.faces()) {
      if (faces.zero_area[f.idx()]) continue;
      for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f))
        layout.corner_vertex[h.idx()] = splitter.place(uint32_t(mesh.to_vertex_handle(h).idx()), corners[h.idx()]);
    }
    splitter.finish();
  }
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    if (!faces.zero_area[f.idx()]) continue;
    ++layout.zero_area_faces;
    for (OpenMesh::HalfedgeHandle h : mesh.fh_range(f))
      layout.corner_vertex[h.idx()] = uint32_t(mesh.to_vertex_handle(h).idx());
  }
  return layout;
}

}  // namespace clshade
