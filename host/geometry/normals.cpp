#include "geometry/normals.h"

#include <cmath>
#include <fmt/format.h>
#include "base/errors.h"
#include "base/parallel_for.h"
#include "geometry/polygon.h"

namespace clshade {
namespace {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;

const glm::dvec3 kUnused(0, 0, 1);  // corners of zero-area faces and boundary halfedges

glm::dvec3 to_glm(const PolyMesh::Point& p) { return {p[0], p[1], p[2]}; }

// Interior angle of the corner at to_vertex(h) of its face (normal n): in
// (π, 2π) at a reflex corner. Zero for a corner with a zero-length edge.
double interior_angle(const PolyMesh& mesh, HalfedgeHandle h, const glm::dvec3& n) {
  const glm::dvec3 v = to_glm(mesh.point(mesh.to_vertex_handle(h)));
  const glm::dvec3 a = to_glm(mesh.point(mesh.from_vertex_handle(h))) - v;
  const glm::dvec3 b = to_glm(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)))) - v;
  const glm::dvec3 c = glm::cross(b, a);  // along n at a convex corner of a CCW polygon
  const double angle = std::atan2(glm::length(c), glm::dot(a, b));
  return glm::dot(c, n) < 0 ? 2 * M_PI - angle : angle;
}

// w(g, v) of one corner (halfedge h of face g).
double corner_weight(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting, FaceHandle g,
                     HalfedgeHandle h) {
  switch (weighting) {
    case NormalWeighting::Angle: return interior_angle(mesh, h, faces.unit[g.idx()]);
    case NormalWeighting::Area: return faces.area[g.idx()];
    case NormalWeighting::Uniform: return 1.0;
  }
  return 1.0;
}

// w(g, v) for every corner (halfedge with a face).
std::vector<double> corner_weights(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting) {
  std::vector<double> w(mesh.n_halfedges(), 0.0);
  parallel_for(mesh.n_faces(), [&](size_t i) {  // each face writes its own corners
    const FaceHandle g(static_cast<int>(i));
    if (mesh.status(g).deleted() || faces.zero_area[g.idx()]) return;
    for (HalfedgeHandle h : mesh.fh_range(g)) w[h.idx()] = corner_weight(mesh, faces, weighting, g, h);
  });
  return w;
}

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// The weighted sum at one vertex, over its incoming corners in OpenMesh's
// circulator order (the order fixes the rounding: every caller sums alike).
glm::dvec3 vertex_sum(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting,
                      OpenMesh::VertexHandle v) {
  glm::dvec3 sum(0.0);
  for (HalfedgeHandle h : mesh.vih_range(v)) {
    const FaceHandle g = mesh.face_handle(h);
    if (g.is_valid() && !faces.zero_area[g.idx()]) sum += corner_weight(mesh, faces, weighting, g, h) * faces.unit[g.idx()];
  }
  return sum;
}

// θ ≥ 180: every face around a vertex counts, so one sum per vertex.
void smooth_normals(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting,
                    std::vector<glm::dvec3>& out) {
  parallel_for(mesh.n_vertices(), [&](size_t i) {  // each vertex writes its own incoming corners
    const OpenMesh::VertexHandle v(static_cast<int>(i));
    if (mesh.status(v).deleted()) return;
    const glm::dvec3 sum = vertex_sum(mesh, faces, weighting, v);
    for (HalfedgeHandle h : mesh.vih_range(v)) {
      const FaceHandle f = mesh.face_handle(h);
      if (f.is_valid() && !faces.zero_area[f.idx()]) out[h.idx()] = normalised_or(sum, faces.unit[f.idx()]);
    }
  });
}

// θ < 180: each corner (f, v) sums the faces around v within θ of f.
void creased_normals(const PolyMesh& mesh, const FaceNormals& faces, const std::vector<double>& w,
                     double crease_degrees, std::vector<glm::dvec3>& out) {
  const double limit = (crease_degrees + 1e-9) * M_PI / 180;
  parallel_for(mesh.n_faces(), [&](size_t i) {  // each face writes its own corners
    const FaceHandle f(static_cast<int>(i));
    if (mesh.status(f).deleted() || faces.zero_area[f.idx()]) return;
    const glm::dvec3& nf = faces.unit[f.idx()];
    for (HalfedgeHandle corner : mesh.fh_range(f)) {
      glm::dvec3 sum(0.0);
      for (HalfedgeHandle h : mesh.vih_range(mesh.to_vertex_handle(corner))) {
        const FaceHandle g = mesh.face_handle(h);
        if (!g.is_valid() || faces.zero_area[g.idx()]) continue;
        const glm::dvec3& ng = faces.unit[g.idx()];
        if (g == f || angle_between(nf, ng) <= limit) sum += w[h.idx()] * ng;
      }
      out[corner.idx()] = normalised_or(sum, nf);
    }
  });
}

void check_finite(const LoadedMesh& m, const glm::dvec3& n, const std::string& place) {
  if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
    throw InputError(m.report.source, place, "a normal in the file is not finite");
}

void file_normals(const LoadedMesh& m, const FaceNormals& faces, std::vector<glm::dvec3>& out) {
  const PolyMesh& mesh = m.mesh;
  if (m.normals == AttributeSource::None)
    throw InputError(m.report.source, "", "the mesh has no normals, but normals.source is \"file\"");
  for (FaceHandle f : mesh.faces()) {
    if (faces.zero_area[f.idx()]) continue;
    const bool per_corner = m.normals == AttributeSource::PerCorner;
    if (per_corner && !m.face_has_normals[f.idx()])
      throw InputError(m.report.source, fmt::format("face {}", f.idx()),
                       "the file gives this face no normals, but normals.source is \"file\"");
    for (HalfedgeHandle h : mesh.fh_range(f)) {
      const auto v = mesh.to_vertex_handle(h);
      const PolyMesh::Normal& raw = per_corner ? mesh.normal(h) : mesh.normal(v);
      const glm::dvec3 n(raw[0], raw[1], raw[2]);
      check_finite(m, n, per_corner ? fmt::format("face {}", f.idx()) : fmt::format("vertex {}", v.idx()));
      out[h.idx()] = normalised_or(n, faces.unit[f.idx()]);
    }
  }
}

}  // namespace

std::vector<glm::dvec3> face_ring(const PolyMesh& mesh, FaceHandle f) {
  std::vector<glm::dvec3> ring;
  for (HalfedgeHandle h : mesh.fh_range(f)) ring.push_back(to_glm(mesh.point(mesh.to_vertex_handle(h))));
  return ring;
}

FaceNormals face_normals(const PolyMesh& mesh, bool with_area) {
  FaceNormals out;
  out.unit.assign(mesh.n_faces(), glm::dvec3(0.0));
  if (with_area) out.area.assign(mesh.n_faces(), 0.0);
  out.zero_area.assign(mesh.n_faces(), 0);
  parallel_for(mesh.n_faces(), [&](size_t i) {  // each face writes its own entries
    const FaceHandle f(static_cast<int>(i));
    if (mesh.status(f).deleted()) return;
    thread_local std::vector<glm::dvec3> ring;  // no allocation per face
    ring.clear();
    for (HalfedgeHandle h : mesh.fh_range(f)) ring.push_back(to_glm(mesh.point(mesh.to_vertex_handle(h))));
    const glm::dvec3 n = newell_vector(ring);
    if (is_zero_area(ring, n)) {
      out.zero_area[f.idx()] = 1;
      return;
    }
    out.unit[f.idx()] = n * (1.0 / glm::length(n));
    if (with_area) out.area[f.idx()] = glm::length(n) / 2;
  });
  return out;
}

std::vector<glm::dvec3> corner_normals(const LoadedMesh& m, const FaceNormals& faces, const NormalOptions& options) {
  std::vector<glm::dvec3> out(m.mesh.n_halfedges(), kUnused);
  if (options.source == NormalSource::File) {
    file_normals(m, faces, out);
    return out;
  }
  if (options.crease_angle >= 180) {
    smooth_normals(m.mesh, faces, options.weighting, out);
    return out;
  }
  creased_normals(m.mesh, faces, corner_weights(m.mesh, faces, options.weighting), options.crease_angle, out);
  return out;
}

}  // namespace clshade

namespace clshade {

std::vector<glm::dvec3> smooth_vertex_sums(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting) {
  std::vector<glm::dvec3> sums(mesh.n_vertices(), glm::dvec3(0.0));
  parallel_for(mesh.n_vertices(), [&](size_t i) {
    const OpenMesh::VertexHandle v(static_cast<int>(i));
    if (!mesh.status(v).deleted()) sums[i] = vertex_sum(mesh, faces, weighting, v);
  });
  return sums;
}

}  // namespace clshade
