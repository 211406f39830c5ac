// Detail polygons (SPEC §6) as both backends test them: per base polygon that
// carries details, a 2D frame in its world-space plane and the details'
// triangles in that frame, in the order of the object's `details` list.
//
// A detail polygon lies within 1e-6 of the base object's box diagonal of its
// face's plane, not exactly on it; it is projected onto the plane (in object
// space, along the face's normal) before it is placed, so that the question
// "does the pixel's ray meet the detail?" becomes "does the visible point of
// the base face, where that ray meets it, lie inside the projected detail?" —
// one point, one 2D test, no depth involved: details never depth-fight.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

// One triangle of a detail polygon (triangulated like any polygon, SPEC §3)
// in its face's 2D frame. Containment is inclusive of the edges.
struct DetailTriangle {
  std::array<glm::dvec2, 3> corner;
  uint32_t detail = 0;        // index into the base Object::details
  uint32_t detail_polygon = 0;  // the polygon's face index in the detail mesh
};

struct DetailFace {
  uint32_t polygon = 0;  // global index into SceneGeometry::polygons
  uint32_t object = 0;
  // World space: a point P of the face's plane is (P − origin)·axis_u,
  // (P − origin)·axis_v in 2D; origin is the face's centroid, the axes unit
  // and orthogonal to each other and to the face's normal.
  glm::dvec3 origin{0}, axis_u{0}, axis_v{0};
  // Ascending by detail: where several contain a point, the last one wins.
  std::vector<DetailTriangle> triangles;
  // The distinct detail indices of `triangles`, ascending.
  std::vector<uint32_t> details;
};

// The point of the face's 2D frame where world point P projects.
inline glm::dvec2 detail_plane_point(const DetailFace& face, const glm::dvec3& P) {
  const glm::dvec3 d = P - face.origin;
  return {glm::dot(d, face.axis_u), glm::dot(d, face.axis_v)};
}

}  // namespace clshade
