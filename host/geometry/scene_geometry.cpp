// Scene → draw geometry. Each distinct (mesh source, normal options) is turned
// once into object-space geometry: corner normals, polygons triangulated,
// identical corners shared. Each object then places a copy in world space.
#include "geometry/scene_geometry.h"

#include <cstring>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <fmt/format.h>
#include "base/errors.h"
#include "base/timing.h"
#include "geometry/displacement.h"
#include "geometry/mesh_loader.h"
#include "geometry/polygon.h"
#include "geometry/primitives.h"
#include "geometry/triangulate.h"
#include "geometry/normals.h"
#include "geometry/uv_mapping.h"
#include "image/texture_image_cache.h"

namespace clshade {
namespace {

const glm::dvec3 kNoNormal(0, 0, 1);  // a zero-area polygon's normal: it is never drawn

struct LocalTriangle {
  std::array<uint32_t, 3> v;
  uint32_t polygon;
};

// One mesh with one set of normal options, in object space.
struct LocalGeometry {
  std::vector<DrawVertex> vertices;
  std::vector<LocalTriangle> triangles;
  std::vector<glm::dvec3> polygon_normals;         // unit, or 0 for zero-area polygons
  std::vector<uint32_t> ring_start{0};             // polygon k's corners: ring_points[ring_start[k] ..
  std::vector<glm::dvec3> ring_points;             //   ring_start[k+1])
  MeshLoadReport report;
};

// A draw vertex is a mesh vertex with one normal and one uv: corners equal
// in all three, bit for bit, become one vertex.
struct CornerKey {
  uint32_t vertex;
  uint64_t bits[5];
  bool operator==(const CornerKey& o) const {
    return vertex == o.vertex && std::memcmp(bits, o.bits, sizeof bits) == 0;
  }
};

struct CornerKeyHash {
  size_t operator()(const CornerKey& k) const {
    uint64_t h = k.vertex * 0x9E3779B97F4A7C15ull;
    for (uint64_t b : k.bits) h = (h ^ b) * 0x100000001B3ull;
    return size_t(h ^ (h >> 29));
  }
};

CornerKey corner_key(uint32_t vertex, const glm::dvec3& n, const glm::dvec2& uv) {
  CornerKey k{vertex, {}};
  const double d[5] = {n.x, n.y, n.z, uv.x, uv.y};
  std::memcpy(k.bits, d, sizeof d);
  return k;
}

class LocalBuilder {
 public:
  LocalBuilder(const LoadedMesh& m, const NormalOptions& options)
      : m_(m), faces_(face_normals(m.mesh)), normals_(corner_normals(m, faces_, options)) {
    out_.report = m.report;
  }

  LocalGeometry build() {
    for (OpenMesh::FaceHandle f : m_.mesh.faces()) polygon(f);
    return std::move(out_);
  }

 private:
  void polygon(OpenMesh::FaceHandle f) {
    const std::vector<glm::dvec3> ring = face_ring(m_.mesh, f);
    std::vector<OpenMesh::HalfedgeHandle> corners;
    for (OpenMesh::HalfedgeHandle h : m_.mesh.fh_range(f)) corners.push_back(h);
    out_.polygon_normals.push_back(faces_.unit[f.idx()]);
    out_.ring_points.insert(out_.ring_points.end(), ring.begin(), ring.end());
    out_.ring_start.push_back(uint32_t(out_.ring_points.size()));
    if (faces_.zero_area[f.idx()]) {
      ++out_.report.zero_area_faces;
      return;
    }
    for (const CornerTriangle& t : triangulate_polygon(ring))
      out_.triangles.push_back({{vertex(f, corners[t[0]]), vertex(f, corners[t[1]]), vertex(f, corners[t[2]])},
                                uint32_t(f.idx())});
  }

  uint32_t vertex(OpenMesh::FaceHandle f, OpenMesh::HalfedgeHandle h) {
    const auto v = m_.mesh.to_vertex_handle(h);
    const glm::dvec3& n = normals_[h.idx()];
    const glm::dvec2 uv = corner_uv(m_, f, h);
    const auto [it, added] = index_.try_emplace(corner_key(uint32_t(v.idx()), n, uv), uint32_t(out_.vertices.size()));
    if (added) {
      const PolyMesh::Point& p = m_.mesh.point(v);
      out_.vertices.push_back({glm::dvec3(p[0], p[1], p[2]), n, uv});
    }
    return it->second;
  }

  const LoadedMesh& m_;
  const FaceNormals faces_;
  const std::vector<glm::dvec3> normals_;
  std::unordered_map<CornerKey, uint32_t, CornerKeyHash> index_;
  LocalGeometry out_;
};

// A displaced object (geometry/displacement.h): the moved triangles, each
// its own polygon (a split polygon is no longer planar), with the corners
// equal in position, normal and uv made one vertex as above.
LocalGeometry displaced_local(const Scene& scene, size_t object, const LoadedMesh& mesh) {
  const Clock::time_point start = Clock::now();
  MovedFaces faces;
  const CornerMesh moved = displaced_corner_mesh(scene, object, mesh, faces);
  LocalGeometry out;
  out.report = mesh.report;
  DisplacementReport d;
  std::unordered_map<CornerKey, uint32_t, CornerKeyHash> index;
  auto vertex = [&](const CornerMesh::Corner& c) {
    const auto [it, added] = index.try_emplace(corner_key(c.position, c.normal, c.uv), uint32_t(out.vertices.size()));
    if (added) out.vertices.push_back({moved.positions[c.position], c.normal, c.uv});
    return it->second;
  };
  for (size_t t = 0; t < moved.triangles.size(); ++t) {
    const CornerMesh::Triangle& tri = moved.triangles[t];
    out.polygon_normals.push_back(faces.unit[t]);
    for (const CornerMesh::Corner& c : tri) out.ring_points.push_back(moved.positions[c.position]);
    out.ring_start.push_back(uint32_t(out.ring_points.size()));
    if (faces.zero_area[t]) {
      ++d.zero_area_after;
      continue;
    }
    out.triangles.push_back({{vertex(tri[0]), vertex(tri[1]), vertex(tri[2])}, uint32_t(t)});
  }
  d.triangles_after = moved.triangles.size();
  d.triangles_before = d.triangles_after >> (2 * scene.objects[object].displacement->subdivide);
  d.ms = ms_since(start);
  out.report.displacement = d;
  return out;
}

// MeshFile::path is already resolved against the scene's folder (by the
// scene loader); it is used as it is.
std::string source_key(const MeshSource& source) {
  if (const auto* file = std::get_if<MeshFile>(&source)) return "file:" + file->path;
  return "primitive:" + primitive_name(std::get<Primitive>(source));
}

std::string options_key(const NormalOptions& o) {
  return fmt::format("{}/{}/{}", int(o.source), int(o.weighting), o.crease_angle);
}

LoadedMesh load(const Scene& scene, size_t object) {
  const MeshSource& source = scene.objects[object].mesh;
  if (const auto* file = std::get_if<MeshFile>(&source)) return load_mesh_file(file->path);
  try {
    return make_primitive(std::get<Primitive>(source));
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.path, fmt::format("/objects/{}/mesh", object), e.what());
  }
}

// Object space → world: positions by M, normals by the inverse transpose of
// M's upper 3×3, renormalised.
class Placement {
 public:
  Placement(const Scene& scene, size_t object) : m_(scene.objects[object].transform.matrix()) {
    const glm::dmat3 upper(m_);
    const double det = glm::determinant(upper);
    if (!(std::isfinite(det) && det != 0))
      throw InputError(scene.path, fmt::format("/objects/{}/transform", object),
                       "the transform is singular (a zero scale?)");
    normal_matrix_ = glm::transpose(glm::inverse(upper));
    mirrored_ = det < 0;
  }
  glm::dvec3 point(const glm::dvec3& p) const { return glm::dvec3(m_ * glm::dvec4(p, 1.0)); }
  glm::dvec3 normal(const glm::dvec3& n, const glm::dvec3& fallback) const {
    return normalised_or(normal_matrix_ * n, fallback);
  }
  // A mirroring transform (negative determinant) reverses the winding seen
  // from outside; the triangles are re-wound so that culling and two-sided
  // lighting still agree with the (inverse-transposed, still outward) normals.
  bool mirrored() const { return mirrored_; }

 private:
  glm::dmat4 m_;
  glm::dmat3 normal_matrix_;
  bool mirrored_ = false;
};

// The object-space box of the mesh as drawn: the vertices of its drawn
// triangles, after displacement (SPEC §5's [lo, hi]).
MappingBox drawn_box(const LocalGeometry& local) {
  MappingBox box;
  for (size_t i = 0; i < local.vertices.size(); ++i) {
    const glm::dvec3& p = local.vertices[i].position;
    box.lo = i == 0 ? p : glm::min(box.lo, p);
    box.hi = i == 0 ? p : glm::max(box.hi, p);
  }
  return box;
}

void append(SceneGeometry& g, const LocalGeometry& local, const Placement& place, uint32_t object) {
  ObjectRange r;
  const MappingBox box = drawn_box(local);
  r.box_lo = box.lo;
  r.box_hi = box.hi;
  r.first_vertex = uint32_t(g.vertices.size());
  r.first_triangle = uint32_t(g.triangles.size());
  r.first_polygon = uint32_t(g.polygons.size());
  for (const DrawVertex& v : local.vertices)
    g.vertices.push_back({place.point(v.position), place.normal(v.normal, kNoNormal), v.uv});
  for (size_t k = 0; k < local.polygon_normals.size(); ++k) {
    glm::dvec3 sum(0.0);
    const uint32_t a = local.ring_start[k], b = local.ring_start[k + 1];
    for (uint32_t i = a; i < b; ++i) sum += place.point(local.ring_points[i]);
    g.polygons.push_back({place.normal(local.polygon_normals[k], kNoNormal), sum / double(b - a), object});
  }
  for (const LocalTriangle& t : local.triangles) {
    DrawTriangle d{{t.v[0] + r.first_vertex, t.v[1] + r.first_vertex, t.v[2] + r.first_vertex}, object,
                   t.polygon + r.first_polygon};
    if (place.mirrored()) std::swap(d.v[1], d.v[2]);
    g.triangles.push_back(d);
  }
  r.vertex_count = uint32_t(local.vertices.size());
  r.triangle_count = uint32_t(local.triangles.size());
  r.polygon_count = uint32_t(local.polygon_normals.size());
  g.objects.push_back(r);
  g.reports.push_back(local.report);
}


// ---------------------------------------------------------------------------
// Textures and bump maps (SPEC §5, §6)

// "/materials/m/texture" for a material's only texture, ".../texture/k" for one of several.
std::string texture_place(const Material& m, size_t k) {
  return "/materials/" + m.name + "/texture" + (m.textures.size() == 1 ? std::string() : fmt::format("/{}", k));
}

// A mapping an object's surface uses, and where the scene gives it.
struct UsedMapping {
  const TextureCoordinates* coordinates;
  std::string what;  // "material \"m\"'s texture (/materials/m/texture)"
};

std::vector<UsedMapping> mappings_of(const Material& m) {
  std::vector<UsedMapping> out;
  for (size_t k = 0; k < m.textures.size(); ++k)
    out.push_back({&m.textures[k].coordinates,
                   fmt::format("material \"{}\"'s texture ({})", m.name, texture_place(m, k))});
  if (m.bump)
    out.push_back({&m.bump->coordinates, fmt::format("material \"{}\"'s bump map (/materials/{}/bump)", m.name, m.name)});
  return out;
}

// SPEC §5: "uv" needs the mesh's coordinates on every face; a computed
// mapping needs a box of nonzero extent in the directions it divides by.
// A detail's material maps with its base's coordinates, so it is checked
// against the base's mesh too.
void check_mappings(const Scene& scene, size_t object, const LoadedMesh& mesh, const MappingBox& box) {
  const Object& o = scene.objects[object];
  std::vector<UsedMapping> used = mappings_of(scene.materials[size_t(o.material)]);
  for (size_t d = 0; d < o.details.size(); ++d)
    for (UsedMapping& u : mappings_of(scene.materials[size_t(o.details[d].material)])) {
      u.what = fmt::format("detail {}'s {}", d, u.what);
      used.push_back(std::move(u));
    }
  const std::string place = fmt::format("/objects/{}", object);
  for (const UsedMapping& u : used) {
    if (u.coordinates->mapping == UvMapping::Uv) {
      const std::string hint = fmt::format("; {} has \"mapping\": \"uv\" (the default), which needs them: give "
                                           "\"planar\", \"cylindrical\" or \"spherical\" (SPEC §5)",
                                           u.what);
      if (mesh.uv == AttributeSource::None)
        throw InputError(scene.path, place, fmt::format("the mesh {} has no texture coordinates{}", mesh.report.source, hint));
      if (mesh.uv == AttributeSource::PerCorner)
        for (OpenMesh::FaceHandle f : mesh.mesh.faces())
          if (!mesh.face_has_uv[f.idx()])
            throw InputError(scene.path, place,
                             fmt::format("face {} of the mesh {} has no texture coordinates{}", f.idx(),
                                         mesh.report.source, hint));
      continue;
    }
    const std::string problem = mapping_box_problem(*u.coordinates, box);
    if (!problem.empty())
      throw InputError(scene.path, place,
                       fmt::format("{}: {} (the object-space box of the mesh {} as drawn, SPEC §5)", u.what, problem,
                                   mesh.report.source));
  }
}

// One image per distinct (file, colorspace), in the order materials first
// name them; a bump map's is read linear (a height map is data, SPEC §6).
// Every material's files are read, used or not: a scene that names a file
// must be able to read it.
void read_material_images(const Scene& scene, SceneGeometry& g, TextureImageCache& cache) {
  std::map<const TextureImage*, int> index;
  auto add = [&](const std::string& file, std::optional<ColorSpace> cs, const std::string& what) {
    std::shared_ptr<const TextureImage> image;
    try {
      image = cache.get(file, cs);
    } catch (const InputError& e) {
      throw InputError(e.file(), e.place(), fmt::format("{} ({} in {})", e.problem(), what, scene.path));
    }
    const auto [it, added] = index.try_emplace(image.get(), int(g.images.size()));
    if (added) g.images.push_back(std::move(image));
    return it->second;
  };
  for (const Material& m : scene.materials) {
    MaterialImages mi;
    for (size_t k = 0; k < m.textures.size(); ++k)
      mi.textures.push_back(add(m.textures[k].file, m.textures[k].colorspace,
                                fmt::format("the texture {}", texture_place(m, k))));
    if (m.bump) mi.bump = add(m.bump->file, ColorSpace::Linear, fmt::format("the bump map /materials/{}/bump", m.name));
    g.material_images.push_back(std::move(mi));
  }
}

}  // namespace

SceneGeometry build_scene_geometry(const Scene& scene) {
  TextureImageCache images;
  return build_scene_geometry(scene, images);
}

SceneGeometry build_scene_geometry(const Scene& scene, TextureImageCache& images) {
  SceneGeometry g;
  std::map<std::string, LoadedMesh> meshes;        // by source
  std::map<std::string, LocalGeometry> locals;     // by source and normal options
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    const std::string source = source_key(object.mesh);
    const std::string key = source + "|" + options_key(object.normals) + "|" + displacement_key(object.displacement);
    auto mesh = meshes.find(source);
    if (mesh == meshes.end()) mesh = meshes.emplace(source, load(scene, i)).first;
    auto local = locals.find(key);
    if (local == locals.end())
      local = locals.emplace(key, object.displacement ? displaced_local(scene, i, mesh->second)
                                                      : LocalBuilder(mesh->second, object.normals).build())
                  .first;
    check_mappings(scene, i, mesh->second, drawn_box(local->second));
    append(g, local->second, Placement(scene, i), uint32_t(i));
  }
  read_material_images(scene, g, images);
  return g;
}

}  // namespace clshade
