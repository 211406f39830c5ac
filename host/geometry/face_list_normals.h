// SPEC §4's smooth vertex normals (crease angle 180, computed) on a
// FaceList, without a half-edge mesh, for the mesh tool's fast path.
//
// Each vertex sums w(g, v)·n̂_g over its faces g in increasing face order
// (the faces are walked in order, each adding to its corners' sums),
// with the same face normals (Newell, from the face's first corner), the
// same weights (geometry/normals.cpp's interior angle, area, 1) and the same
// zero-area test as geometry/normals.h; only the order of the sum differs
// from OpenMesh's circulator order, so a normal may differ from the
// half-edge path's in its last bits (tests/geometry/face_list_normals_test.cpp
// bounds it at 1e-15, and the mesh tool's output bytes are the same).
// Deterministic: the same values on any number of threads.
#pragma once
#include <optional>
#include <vector>
#include "geometry/face_list.h"
#include "scene/scene.h"

namespace clshade {

// The faces around each vertex, ascending: faces[start[v], start[v + 1]).
struct VertexFaces {
  std::vector<uint32_t> start;
  std::vector<uint32_t> faces;
};
VertexFaces vertex_faces(const FaceList& mesh);

// True when OpenMesh would take every face as it is, in any order: each
// directed edge is used by one face at most, and the faces around each
// vertex form one fan (a disk, or a single open fan at the boundary). Such a
// mesh loads without split faces (geometry/mesh_importer.h), so its vertices
// are the file's.
bool is_manifold(const FaceList& mesh, const VertexFaces& around);

struct FaceListNormals {
  std::vector<glm::dvec3> normals;  // unit, or (0, 0, 0) for a vertex on no face of non-zero area
  std::vector<char> zero_area;      // per face
  size_t unlit_vertices = 0;
};

// nullopt when some vertex on a face of non-zero area has a sum of exactly
// zero (geometry/normals.h's fallback to face normals, which splits it:
// the half-edge path handles that).
std::optional<FaceListNormals> smooth_face_list_normals(const FaceList& mesh, NormalWeighting weighting);

}  // namespace clshade
