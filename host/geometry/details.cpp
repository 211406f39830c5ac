#include "geometry/details.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <fmt/format.h>
#include "base/errors.h"
#include "geometry/mesh_loader.h"
#include "geometry/normals.h"
#include "geometry/polygon.h"
#include "geometry/primitives.h"
#include "geometry/triangulate.h"

namespace clshade {
namespace {

std::string detail_place(size_t object, size_t detail) { return fmt::format("/objects/{}/details/{}", object, detail); }

LoadedMesh load_detail(const Scene& scene, size_t object, size_t detail) {
  const MeshSource& source = scene.objects[object].details[detail].mesh;
  if (const auto* file = std::get_if<MeshFile>(&source)) return load_mesh_file(file->path);
  try {
    return make_primitive(std::get<Primitive>(source));
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.path, detail_place(object, detail) + "/mesh", e.what());
  }
}

// One base face in object space, and its frame in world space.
struct BaseFace {
  uint32_t local = 0;                  // polygon index within the object
  glm::dvec3 centroid{0}, normal{0};   // object space, unit normal
  glm::dvec2 lo{0}, hi{0};             // its corners' extent in the world frame
  DetailFace frame;
};

// An orthonormal frame of the plane with unit normal n: the axis least
// aligned with n, made orthogonal to it, and n × that.
void plane_axes(const glm::dvec3& n, glm::dvec3& u, glm::dvec3& v) {
  const glm::dvec3 a = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z) ? glm::dvec3(1, 0, 0)
                       : std::abs(n.y) <= std::abs(n.z)                           ? glm::dvec3(0, 1, 0)
                                                                                  : glm::dvec3(0, 0, 1);
  u = glm::normalize(glm::cross(n, a));
  v = glm::cross(n, u);
}

std::vector<BaseFace> base_faces(const BasePolygons& base, const SceneGeometry& g, size_t object,
                                 const glm::dmat4& M) {
  std::vector<BaseFace> faces;
  const ObjectRange& r = g.objects[object];
  for (uint32_t k = 0; k < base.unit_normals.size(); ++k) {
    if (base.unit_normals[k] == glm::dvec3(0)) continue;  // zero area: never drawn
    BaseFace f;
    f.local = k;
    glm::dvec3 sum(0);
    for (uint32_t c = base.ring_start[k]; c < base.ring_start[k + 1]; ++c) sum += base.ring_points[c];
    f.centroid = sum / double(base.ring_start[k + 1] - base.ring_start[k]);
    f.normal = base.unit_normals[k];
    const DrawPolygon& world = g.polygons[r.first_polygon + k];
    f.frame.polygon = r.first_polygon + k;
    f.frame.object = uint32_t(object);
    f.frame.origin = world.centroid;
    plane_axes(world.normal, f.frame.axis_u, f.frame.axis_v);
    f.lo = glm::dvec2(std::numeric_limits<double>::infinity());
    f.hi = -f.lo;
    for (uint32_t c = base.ring_start[k]; c < base.ring_start[k + 1]; ++c) {
      const glm::dvec2 q = detail_plane_point(f.frame, glm::dvec3(M * glm::dvec4(base.ring_points[c], 1)));
      f.lo = glm::min(f.lo, q);
      f.hi = glm::max(f.hi, q);
    }
    faces.push_back(std::move(f));
  }
  return faces;
}

void check_materials(const Scene& scene, size_t object) {
  const Object& o = scene.objects[object];
  const Material& base = scene.materials[size_t(o.material)];
  if (is_transparent(base))
    throw InputError(scene.path, fmt::format("/objects/{}/details", object),
                     fmt::format("details on an object with a transparent material ('{}') are not supported: SPEC "
                                 "§6 shades a detail as its opaque base would be", base.name));
  for (size_t d = 0; d < o.details.size(); ++d) {
    const Material& m = scene.materials[size_t(o.details[d].material)];
    if (is_transparent(m))
      throw InputError(scene.path, detail_place(object, d) + "/material",
                       fmt::format("the detail material '{}' is transparent (SPEC §6: a detail material must be "
                                   "opaque)", m.name));
  }
}

}  // namespace

double detail_plane_tolerance(const glm::dvec3& box_lo, const glm::dvec3& box_hi) {
  return 1e-6 * glm::length(box_hi - box_lo);
}

void attach_details(const Scene& scene, size_t object, const BasePolygons& base, SceneGeometry& g) {
  const Object& o = scene.objects[object];
  if (o.details.empty()) return;
  check_materials(scene, object);
  const glm::dmat4 M = o.transform.matrix();
  const double tolerance = detail_plane_tolerance(base.box_lo, base.box_hi);
  std::vector<BaseFace> faces = base_faces(base, g, object, M);
  std::vector<char> used(faces.size(), 0);

  for (size_t d = 0; d < o.details.size(); ++d) {
    const LoadedMesh mesh = load_detail(scene, object, d);
    for (OpenMesh::FaceHandle fh : mesh.mesh.faces()) {
      const std::vector<glm::dvec3> ring = face_ring(mesh.mesh, fh);
      if (is_zero_area(ring, newell_vector(ring))) continue;  // shows nothing
      const std::vector<CornerTriangle> triangles = triangulate_polygon(ring);
      double nearest = std::numeric_limits<double>::infinity();  // the best face's farthest vertex
      bool matched = false;
      for (size_t k = 0; k < faces.size(); ++k) {
        BaseFace& f = faces[k];
        double farthest = 0;
        for (const glm::dvec3& q : ring) farthest = std::max(farthest, std::abs(glm::dot(q - f.centroid, f.normal)));
        nearest = std::min(nearest, farthest);
        if (!(farthest <= tolerance)) continue;
        // On the plane: project each corner onto it, then into the world frame.
        std::vector<glm::dvec2> flat(ring.size());
        glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
        for (size_t c = 0; c < ring.size(); ++c) {
          const glm::dvec3 on = ring[c] - glm::dot(ring[c] - f.centroid, f.normal) * f.normal;
          flat[c] = detail_plane_point(f.frame, glm::dvec3(M * glm::dvec4(on, 1)));
          lo = glm::min(lo, flat[c]);
          hi = glm::max(hi, flat[c]);
        }
        matched = true;  // in the plane, whether or not it overlaps this face
        const double margin = 1e-6 * std::max({f.hi.x - f.lo.x, f.hi.y - f.lo.y, hi.x - lo.x, hi.y - lo.y});
        if (lo.x > f.hi.x + margin || lo.y > f.hi.y + margin || hi.x < f.lo.x - margin || hi.y < f.lo.y - margin)
          continue;
        for (const CornerTriangle& t : triangles)
          f.frame.triangles.push_back({{flat[t[0]], flat[t[1]], flat[t[2]]}, uint32_t(d), uint32_t(fh.idx())});
        if (f.frame.details.empty() || f.frame.details.back() != d) f.frame.details.push_back(uint32_t(d));
        used[k] = 1;
      }
      if (!matched)
        throw InputError(scene.path, detail_place(object, d),
                         fmt::format("polygon {} of the detail mesh {} lies in no face's plane of object {}: its "
                                     "farthest vertex is {:.3g} from the nearest face's plane, more than 1e-6 of the "
                                     "object's box diagonal ({:.3g}; SPEC §6, measured in object space)",
                                     fh.idx(), mesh.report.source, object, nearest, tolerance));
    }
  }

  if (g.polygon_detail_face.empty()) g.polygon_detail_face.assign(g.polygons.size(), -1);
  g.polygon_detail_face.resize(g.polygons.size(), -1);
  for (size_t k = 0; k < faces.size(); ++k) {
    if (!used[k]) continue;
    g.polygon_detail_face[faces[k].frame.polygon] = int32_t(g.detail_faces.size());
    g.detail_faces.push_back(std::move(faces[k].frame));
  }
}

}  // namespace clshade
