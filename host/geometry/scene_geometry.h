// Draw geometry: every object's mesh loaded, normals computed (SPEC §4),
// polygons triangulated and everything moved to world space. This is the input
// both backends rasterize; it holds no camera- or light-dependent data.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "image/texture_image.h"
#include "scene/scene.h"

namespace clshade {

struct DrawVertex {
  glm::dvec3 position;  // world space
  glm::dvec3 normal;    // world space, unit, never NaN
  glm::dvec2 uv{0};
};

// Triangles are sorted by (object, polygon): a lower global triangle index
// means a lower object index, then a lower face index — SPEC §1's tie order.
struct DrawTriangle {
  std::array<uint32_t, 3> v;  // global indices into SceneGeometry::vertices
  uint32_t object;
  uint32_t polygon;           // global index into SceneGeometry::polygons
};

// One original polygon (before triangulation), for flat shading.
struct DrawPolygon {
  glm::dvec3 normal;    // world space, unit (Newell's method)
  glm::dvec3 centroid;  // world space, vertex average
  uint32_t object;
};

struct ObjectRange {
  uint32_t first_vertex = 0, vertex_count = 0;
  uint32_t first_triangle = 0, triangle_count = 0;
  uint32_t first_polygon = 0, polygon_count = 0;
  // The object-space bounding box of the mesh as drawn (after displacement):
  // the [lo, hi] and centre of SPEC §5's computed mappings. The object-space
  // point of a world point P is inverse(transform.matrix())·P.
  glm::dvec3 box_lo{0}, box_hi{0};
};

// The texture files a material uses, as indices into SceneGeometry::images
// (SPEC §5, §6): one image per distinct (file, colorspace), read once and
// shared by every material that names it.
struct MaterialImages {
  std::vector<int> textures;  // parallel to Material::textures
  int bump = -1;              // the bump map's image (first channel used as stored, never decoded), or -1
};

// What displacement (SPEC §6) did to an object's mesh.
struct DisplacementReport {
  size_t triangles_before = 0;    // the mesh's triangles as drawn without displacement
  size_t triangles_after = 0;     // after subdivision
  size_t zero_area_after = 0;     // of those, left of zero area by the move (not drawn)
  double ms = 0;                  // height map read, split, move and normals, wall clock
};

// What loading did to a mesh, so nothing is lost silently.
struct MeshLoadReport {
  std::string source;             // path or primitive name
  size_t file_vertices = 0, file_faces = 0;
  size_t faces_kept = 0;
  size_t faces_split = 0;         // non-manifold faces kept by duplicating vertices
  size_t faces_dropped = 0;       // faces with fewer than 3 distinct vertices
  size_t zero_area_faces = 0;     // kept as polygons, not drawn
  std::optional<DisplacementReport> displacement;  // objects with "displacement" only
};

struct SceneGeometry {
  std::vector<DrawVertex> vertices;
  std::vector<DrawTriangle> triangles;
  std::vector<DrawPolygon> polygons;
  std::vector<ObjectRange> objects;       // one per Scene::objects entry
  std::vector<MeshLoadReport> reports;    // one per Scene::objects entry
  // Textures and bump maps, read once per distinct file (SPEC §5, §6).
  std::vector<std::shared_ptr<const TextureImage>> images;
  std::vector<MaterialImages> material_images;  // one per Scene::materials entry
};

// Loads every object's mesh (meshes used by several objects are read once),
// computes normals and triangulates; a displaced object's mesh is split and
// moved here (geometry/displacement.h), once per distinct displacement, so
// that both backends draw the same triangles. Throws InputError for bad
// meshes and height maps.
//
// It also reads every material's textures and bump map into `images`
// (material_images says which is whose), and checks each object's mappings
// against its mesh: a "uv" mapping needs the mesh's texture coordinates, a
// computed one a box of nonzero extent where it divides (InputError naming
// the object).
SceneGeometry build_scene_geometry(const Scene& scene);

// The same, with texture images read through `images` (image/texture_image_cache.h),
// which a batch shares across renders so that each file is read once.
class TextureImageCache;
SceneGeometry build_scene_geometry(const Scene& scene, TextureImageCache& images);

}  // namespace clshade
