// A polygon mesh as plain arrays — positions and each face's corners — for
// the mesh tool's fast path (app/meshtool/face_list_run.h), which lights a
// large scan without OpenMesh's half-edge mesh: about 44 B per vertex of a
// triangle mesh read from floats (position 12, six corners 24, two face
// starts 8) against OpenMesh's 150.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

struct FaceList {
  // One of the two holds the positions: a float file's stay float (exact in
  // double, half the memory), a double file's double.
  std::vector<glm::vec3> float_positions;
  std::vector<glm::dvec3> double_positions;
  std::vector<uint32_t> face_start;  // face f's corners are corners[face_start[f], face_start[f + 1])
  std::vector<uint32_t> corners;     // vertex indices, in the file's order

  glm::dvec3 position(size_t v) const {
    return float_positions.empty() ? double_positions[v] : glm::dvec3(float_positions[v]);
  }
  size_t vertex_count() const { return float_positions.empty() ? double_positions.size() : float_positions.size(); }
  size_t face_count() const { return face_start.empty() ? 0 : face_start.size() - 1; }
};

}  // namespace clshade
