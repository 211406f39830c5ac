// Two facts about a planar polygon that normals, triangulation and geometry
// must agree on: its Newell vector (SPEC §4's face normal) and whether it has
// zero area (SPEC §4: such a face contributes nothing and is not drawn); and
// the one way they normalise.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

// Newell's method, in the same form and order as OpenMesh's calc_face_normal
// (so "uniform" weighting can match OpenMesh). Not normalised: its length is
// twice the polygon's area, its direction the polygon's normal (right hand).
inline glm::dvec3 newell_vector(const std::vector<glm::dvec3>& ring) {
  glm::dvec3 n(0.0);
  const size_t count = ring.size();
  for (size_t i = 0; i < count; ++i) {
    const glm::dvec3& p = ring[i];
    const glm::dvec3& q = ring[(i + 1) % count];
    const glm::dvec3 a = p - q, b = p + q;
    n.x += a.y * b.z;
    n.y += a.z * b.x;
    n.z += a.x * b.y;
  }
  return n;
}

// Zero area, relative to the polygon's size: twice the area is at most 1e-12
// of the longest edge squared (a sliver thinner than double rounding of its
// own coordinates). An absolute test would call tiny meshes degenerate; an
// exact one would draw rounding noise.
inline bool is_zero_area(const std::vector<glm::dvec3>& ring, const glm::dvec3& newell) {
  double longest2 = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const glm::dvec3 e = ring[(i + 1) % ring.size()] - ring[i];
    longest2 = std::max(longest2, glm::dot(e, e));
  }
  const double twice_area = glm::length(newell);
  return !(twice_area > 1e-12 * longest2);  // also true for NaN and for a point
}

// v scaled to unit length the way OpenMesh does it (times 1/|v|), or
// `fallback` when v is zero or too small to normalise without overflow: no
// NaN ever comes out.
inline glm::dvec3 normalised_or(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double len = glm::length(v);
  if (!(len > 0)) return fallback;
  const glm::dvec3 u = v * (1.0 / len);
  return std::isfinite(u.x) && std::isfinite(u.y) && std::isfinite(u.z) ? u : fallback;
}

}  // namespace clshade
