// Displacement mapping; geometry/displacement.h states each step exactly.
#include "geometry/displacement.h"

#include <limits>
#include <unordered_map>
#include <fmt/format.h>
#include "base/errors.h"
#include "geometry/normals.h"
#include "geometry/polygon.h"
#include "geometry/triangulate.h"
#include "image/texel_sampler.h"

namespace clshade {
namespace {

using Corner = CornerMesh::Corner;

glm::dvec3 to_glm(const PolyMesh::Point& p) { return {p[0], p[1], p[2]}; }

// One level of the split. Midpoints are found by their edge's two positions.
CornerMesh subdivide_once(const CornerMesh& in) {
  CornerMesh out;
  out.positions = in.positions;
  out.triangles.reserve(in.triangles.size() * 4);
  std::unordered_map<uint64_t, uint32_t> midpoints;
  midpoints.reserve(in.triangles.size() * 2);
  auto mid = [&](const Corner& x, const Corner& y) {
    const uint64_t key = uint64_t(std::min(x.position, y.position)) << 32 | std::max(x.position, y.position);
    const auto [it, added] = midpoints.try_emplace(key, uint32_t(out.positions.size()));
    if (added) out.positions.push_back(0.5 * (out.positions[x.position] + out.positions[y.position]));
    return Corner{it->second, 0.5 * (x.normal + y.normal), 0.5 * (x.uv + y.uv)};
  };
  for (const CornerMesh::Triangle& t : in.triangles) {
    const Corner &a = t[0], &b = t[1], &c = t[2];
    const Corner ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.triangles.push_back({a, ab, ca});
    out.triangles.push_back({b, bc, ab});
    out.triangles.push_back({c, ca, bc});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace

uint64_t subdivided_triangle_count(uint64_t triangles, int levels) {
  for (int k = 0; k < levels; ++k) {
    if (triangles > UINT64_MAX / 4) return UINT64_MAX;
    triangles *= 4;
  }
  return triangles;
}

uint64_t triangle_bound(const PolyMesh& mesh) {
  uint64_t n = 0;
  for (OpenMesh::FaceHandle f : mesh.faces()) n += mesh.valence(f) - 2;
  return n;
}

MappingBox mesh_box(const PolyMesh& mesh) {
  MappingBox box;
  bool first = true;
  for (OpenMesh::VertexHandle v : mesh.vertices()) {
    const glm::dvec3 p = to_glm(mesh.point(v));
    box.lo = first ? p : glm::min(box.lo, p);
    box.hi = first ? p : glm::max(box.hi, p);
    first = false;
  }
  return box;
}

CornerMesh triangulated_corner_mesh(const LoadedMesh& m, const NormalOptions& options) {
  const FaceNormals faces = face_normals(m.mesh);
  const std::vector<glm::dvec3> normals = corner_normals(m, faces, options);
  CornerMesh out;
  for (OpenMesh::VertexHandle v : m.mesh.vertices()) out.positions.push_back(to_glm(m.mesh.point(v)));
  for (OpenMesh::FaceHandle f : m.mesh.faces()) {
    if (faces.zero_area[f.idx()]) continue;
    std::vector<Corner> corners;
    for (OpenMesh::HalfedgeHandle h : m.mesh.fh_range(f))
      corners.push_back({uint32_t(m.mesh.to_vertex_handle(h).idx()), normals[h.idx()], corner_uv(m, f, h)});
    for (const CornerTriangle& t : triangulate_polygon(face_ring(m.mesh, f)))
      out.triangles.push_back({corners[t[0]], corners[t[1]], corners[t[2]]});
  }
  return out;
}

CornerMesh subdivide(CornerMesh mesh, int levels) {
  for (int k = 0; k < levels; ++k) mesh = subdivide_once(mesh);
  return mesh;
}

void displace(CornerMesh& mesh, const HeightAt& height) {
  std::vector<char> chosen(mesh.positions.size(), 0);
  std::vector<glm::dvec3> moved = mesh.positions;
  for (const CornerMesh::Triangle& t : mesh.triangles) {  // in face order: the lowest face chooses
    for (const Corner& corner : t) {
      if (chosen[corner.position]) continue;
      chosen[corner.position] = 1;
      const glm::dvec3& p = mesh.positions[corner.position];
      glm::dvec3 direction(0.0);
      const double length = glm::length(corner.normal);
      if (length > 0 && std::isfinite(length)) {
        direction = corner.normal / length;
      } else {
        const glm::dvec3 face = glm::cross(mesh.positions[t[1].position] - mesh.positions[t[0].position],
                                           mesh.positions[t[2].position] - mesh.positions[t[0].position]);
        if (glm::length(face) > 0) direction = face / glm::length(face);
      }
      moved[corner.position] = p + height(p, corner) * direction;
    }
  }
  mesh.positions = std::move(moved);
}

MovedFaces recompute_normals(CornerMesh& mesh, const NormalOptions& options, const std::string& source) {
  LoadedMesh moved;
  moved.report.source = source;
  PolyMesh& pm = moved.mesh;
  for (const glm::dvec3& p : mesh.positions) pm.add_vertex(PolyMesh::Point(p.x, p.y, p.z));
  // A triangle OpenMesh refuses (a complex edge or vertex, as folds or
  // self-intersecting polygons can make) is kept on copies of its vertices,
  // as the mesh loader keeps such faces; so face t is triangle t.
  std::vector<std::array<OpenMesh::VertexHandle, 3>> handles(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    auto& vh = handles[t];
    for (int j = 0; j < 3; ++j) vh[j] = OpenMesh::VertexHandle(int(mesh.triangles[t][j].position));
    if (!pm.add_face(vh[0], vh[1], vh[2]).is_valid()) {
      for (int j = 0; j < 3; ++j) vh[j] = pm.add_vertex(pm.point(vh[j]));
      pm.add_face(vh[0], vh[1], vh[2]);
    }
  }
  NormalOptions computed = options;
  computed.source = NormalSource::Computed;
  const FaceNormals faces = face_normals(pm);
  const std::vector<glm::dvec3> normals = corner_normals(moved, faces, computed);
  for (OpenMesh::FaceHandle f : pm.faces()) {
    CornerMesh::Triangle& t = mesh.triangles[size_t(f.idx())];
    for (OpenMesh::HalfedgeHandle h : pm.fh_range(f))
      for (int j = 0; j < 3; ++j)
        if (pm.to_vertex_handle(h) == handles[size_t(f.idx())][j]) t[j].normal = normals[h.idx()];
  }
  return {faces.unit, faces.zero_area};
}

void check_displacement(const Scene& scene, size_t object, const LoadedMesh& mesh) {
  const Displacement& d = *scene.objects[object].displacement;
  const std::string place = fmt::format("/objects/{}/displacement", object);
  const uint64_t before = triangle_bound(mesh.mesh);
  const uint64_t after = subdivided_triangle_count(before, d.subdivide);
  if (after > kMaxDisplacedTriangles)
    throw InputError(scene.path, place + "/subdivide",
                     fmt::format("subdividing the {} triangles of {} {} times would make {} triangles, over the "
                                 "budget of {} (16 M) per object",
                                 before, mesh.report.source, d.subdivide,
                                 after == UINT64_MAX ? std::string("more than 2^64") : std::to_string(after),
                                 kMaxDisplacedTriangles));
  if (d.coordinates.mapping == UvMapping::Uv) {
    const std::string hint = "; \"mapping\": \"uv\" (the default) needs them: give \"planar\", \"cylindrical\" or "
                             "\"spherical\"";
    if (mesh.uv == AttributeSource::None)
      throw InputError(scene.path, place + "/mapping",
                       fmt::format("the mesh {} has no texture coordinates{}", mesh.report.source, hint));
    if (mesh.uv == AttributeSource::PerCorner)
      for (OpenMesh::FaceHandle f : mesh.mesh.faces())
        if (!mesh.face_has_uv[f.idx()])
          throw InputError(scene.path, place + "/mapping",
                           fmt::format("face {} of the mesh {} has no texture coordinates{}", f.idx(),
                                       mesh.report.source, hint));
  }
  const std::string problem = mapping_box_problem(d.coordinates, mesh_box(mesh.mesh));
  if (!problem.empty()) throw InputError(scene.path, place + "/mapping", problem);
}

std::string displacement_key(const std::optional<Displacement>& d) {
  if (!d) return "";
  const TextureCoordinates& c = d->coordinates;
  return fmt::format("{}|{:a}|{}|{}|{}|{}|{:a},{:a}|{:a},{:a}", d->file, d->scale, d->subdivide, int(d->wrap),
                     int(c.mapping), int(c.axis), c.scale_uv.x, c.scale_uv.y, c.offset.x, c.offset.y);
}

CornerMesh displaced_corner_mesh(const Scene& scene, size_t object, const LoadedMesh& mesh, MovedFaces& faces) {
  const Object& o = scene.objects[object];
  const Displacement& d = *o.displacement;
  check_displacement(scene, object, mesh);
  const HeightMap map = read_height_map(d.file);
  const UvMapper mapper(d.coordinates, mesh_box(mesh.mesh));
  CornerMesh cm = subdivide(triangulated_corner_mesh(mesh, o.normals), d.subdivide);
  displace(cm, [&](const glm::dvec3& p, const Corner& corner) {
    return d.scale * sample_bilinear_uv(map, mapper.at(p, corner.uv), d.wrap);
  });
  // The kernels draw in float, and normals of points near double's limit
  // would overflow: a move beyond float range is refused (NaN fails too).
  for (size_t i = 0; i < cm.positions.size(); ++i) {
    const glm::dvec3& p = cm.positions[i];
    const double limit = std::numeric_limits<float>::max();
    if (!(std::abs(p.x) <= limit && std::abs(p.y) <= limit && std::abs(p.z) <= limit))
      throw InputError(scene.path, fmt::format("/objects/{}/displacement/scale", object),
                       fmt::format("the displacement moves vertex {} of {} beyond float range (to ({}, {}, {}))", i,
                                   mesh.report.source, p.x, p.y, p.z));
  }
  faces = recompute_normals(cm, o.normals, mesh.report.source);
  return cm;
}

}  // namespace clshade
