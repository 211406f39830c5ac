// Displacement mapping (SPEC §6), done once per object on the host before
// upload, so both backends draw the same displaced triangles through
// SceneGeometry (docs/decisions.md).
//
// The steps, each a function below so that tests can check each one:
//  1. triangulated_corner_mesh: the loaded mesh's polygons triangulated as
//     for drawing (SPEC §3), each corner keeping its mesh vertex (a shared
//     position), its normal (SPEC §4, the object's options) and its uv.
//  2. subdivide: k times, every triangle (a, b, c) becomes (a, ab, ca),
//     (b, bc, ab), (c, ca, bc), (ab, bc, ca) in that order (face f → faces
//     4f … 4f+3); one midpoint position per edge, shared by the edge's
//     triangles, numbered after all older positions as the faces, in order,
//     first need it (edges ab, bc, ca of each face in turn); each corner's
//     normal and uv the mean of its edge's two corners in that triangle
//     (linear interpolation, so a uv seam or crease stays one).
//  3. displace: every position used by a triangle moves P′ = P + B·N/|N|,
//     with B and N those of its corner in the lowest-numbered face using it
//     (one choice per position, so no crack opens at seams or creases). N
//     of zero length falls back to that face's unit normal before moving;
//     a zero-area face there leaves the position where it is.
//  4. recompute_normals: the moved triangles put into OpenMesh and their
//     corner normals computed as any mesh's (SPEC §4: the object's weighting
//     and crease angle; "source": "file" normals only say where to move,
//     since they describe the surface before displacement).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/mesh_loader.h"
#include "geometry/uv_mapping.h"
#include "image/texture_file.h"
#include "scene/scene.h"

namespace clshade {

// SPEC §6's budget, "16 M" read as 16 × 2^20 triangles per object.
constexpr uint64_t kMaxDisplacedTriangles = uint64_t(16) << 20;

// Triangles over shared positions; every corner has its own normal and uv.
struct CornerMesh {
  struct Corner {
    uint32_t position;  // index into positions
    glm::dvec3 normal;
    glm::dvec2 uv;
  };
  using Triangle = std::array<Corner, 3>;
  std::vector<glm::dvec3> positions;
  std::vector<Triangle> triangles;
};

// t · 4^levels, saturating at UINT64_MAX.
uint64_t subdivided_triangle_count(uint64_t triangles, int levels);

// Σ (corners − 2) over the mesh's faces: the triangles the mesh draws at
// most (triangulation leaves zero-area triangles out), known before any work.
uint64_t triangle_bound(const PolyMesh& mesh);

// The box of every vertex of the mesh as loaded.
MappingBox mesh_box(const PolyMesh& mesh);

// Step 1. Zero-area polygons give no triangles.
CornerMesh triangulated_corner_mesh(const LoadedMesh& mesh, const NormalOptions& options);

// Step 2 (levels ≥ 0).
CornerMesh subdivide(CornerMesh mesh, int levels);

// Step 3. height(p, corner) is B at the position p whose chosen corner is
// `corner`.
using HeightAt = std::function<double(const glm::dvec3& p, const CornerMesh::Corner& corner)>;
void displace(CornerMesh& mesh, const HeightAt& height);

// Step 4. Returns each triangle's unit normal after moving (0 for a triangle
// that moving left of zero area: it is not drawn) and sets every corner's
// normal (SPEC §4; (0, 0, 1) at corners of zero-area triangles).
struct MovedFaces {
  std::vector<glm::dvec3> unit;
  std::vector<char> zero_area;
};
MovedFaces recompute_normals(CornerMesh& mesh, const NormalOptions& options, const std::string& source);

// The object's checks before any work (exit 2, naming scene file, place and
// problem): a uv mapping on a mesh without texture coordinates (naming the
// mesh), a box of zero extent the mapping divides by, more than
// kMaxDisplacedTriangles after the split.
void check_displacement(const Scene& scene, size_t object, const LoadedMesh& mesh);

// Everything a displacement reads, bit-exact, for keys of shared geometry
// ("" without displacement).
std::string displacement_key(const std::optional<Displacement>& d);

// Steps 1–4 for one object: the height map is read, B(u, v) = scale ×
// bilinear(u·W, v·H) with the object's wrap (image/texel_sampler.h) at the
// mapping of each vertex (on the box of the mesh as loaded).
// Runs check_displacement first; throws InputError for a bad height map or
// a move beyond float range (a huge scale).
CornerMesh displaced_corner_mesh(const Scene& scene, size_t object, const LoadedMesh& mesh, MovedFaces& faces);

}  // namespace clshade
