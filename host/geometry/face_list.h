// A polygon mesh as plain arrays — positions and each face's corners — for
// the mesh tool's fast path (app/meshtool/face_list_run.h), which lights a
// large scan without OpenMesh's half-edge mesh: about 56 B per triangle-mesh
// vertex (double position 24, six corners 24, two face starts 8) against
// OpenMesh's 150.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

struct FaceList {
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> face_start;  // face f's corners are corners[face_start[f], face_start[f + 1])
  std::vector<uint32_t> corners;     // vertex indices, in the file's order

  size_t vertex_count() const { return positions.size(); }
  size_t face_count() const { return face_start.empty() ? 0 : face_start.size() - 1; }
};

}  // namespace clshade
