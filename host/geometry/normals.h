// Face and vertex normals (SPEC §4), in object space.
//
// Face normal: Newell's method (geometry/polygon.h). Corner normal of face f at vertex
// v: the normalised sum, over the faces g around v whose unit normals lie
// within the crease angle θ of f's (inclusive, with 1e-9° of slack so that
// "exactly θ" survives rounding; f itself always counts), of w(g, v)·n̂_g with
//   angle:   w = g's interior angle at v (above π at a reflex corner),
//   area:    w = g's area,
//   uniform: w = 1 (for θ = 180 this is OpenMesh's update_vertex_normals).
// Zero-area faces (geometry/polygon.h) contribute nothing. A sum that is exactly zero
// (a two-sided sheet, say) gives n̂_f. θ ≥ 180 computes one normal per vertex.
// Source "file": the file's normal at the corner, normalised; a zero one
// gives n̂_f. Corners of zero-area faces (never drawn) get (0, 0, 1). No
// result is ever NaN.
#pragma once
#include <vector>
#include <glm/glm.hpp>
#include "geometry/mesh_loader.h"
#include "scene/scene.h"

namespace clshade {

struct FaceNormals {
  std::vector<glm::dvec3> unit;   // n̂_f, (0, 0, 0) for a zero-area face
  std::vector<double> area;       // 0 for a zero-area face; empty unless asked for
  std::vector<char> zero_area;
};

// The corners of face f, in order (the positions of its vertices).
std::vector<glm::dvec3> face_ring(const PolyMesh& mesh, OpenMesh::FaceHandle f);

// `with_area`: fill FaceNormals::area (the area weighting needs it; 8 B per
// face otherwise spent for nothing on a scan).
FaceNormals face_normals(const PolyMesh& mesh, bool with_area = true);

// One normal per halfedge h with a face: the corner of face(h) at
// to_vertex(h). Boundary halfedges hold (0, 0, 1). Throws InputError (naming
// mesh.report.source) when the source is "file" and the file gave no normal
// for a corner, or a non-finite one.
std::vector<glm::dvec3> corner_normals(const LoadedMesh& mesh, const FaceNormals& faces,
                                       const NormalOptions& options);

// θ ≥ 180 with computed normals, one value per vertex instead of per corner
// (a scan's 6 halfedges per vertex make the corner array 144 B per vertex):
// the weighted sum at each vertex, summed exactly as corner_normals does, so
// the corner normal of face f at v is normalised_or(sums[v], faces.unit[f])
// (geometry/polygon.h), bit for bit corner_normals' value.
std::vector<glm::dvec3> smooth_vertex_sums(const PolyMesh& mesh, const FaceNormals& faces, NormalWeighting weighting);

}  // namespace clshade
