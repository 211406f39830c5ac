// The exact definition of S_L (SPEC §7) tested directly, in double, for the
// peer's self-check: S_L = 0 where the segment from P toward the light meets
// a casting triangle farther than ε = 1e-6·D from P (D the diagonal of the
// bounding box of every object's drawn triangles) and, for point and spot
// lights, nearer than d − ε. A median-split BVH over the casting triangles
// (the peer's own: it shares no code with clshade's backends).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::peer {

struct Bounds {
  glm::dvec3 lo{0}, hi{0};
  double diagonal() const { return glm::length(hi - lo); }
};
// Every object's drawn triangles (lights, camera and details do not count).
Bounds drawn_bounds(const SceneGeometry& geometry);

class ShadowRayTest {
 public:
  ShadowRayTest(const Scene& scene, const SceneGeometry& geometry);
  double epsilon() const { return epsilon_; }
  // True where `light` is blocked at P, a point of global triangle `own`
  // (-1: none). The definition's ε keeps the own triangle out for an exact
  // P; P read back from the GL is a float, off the plane by up to ~1e-7 of
  // its coordinates, which at grazing light (N·L → 0) puts the own triangle
  // farther than ε along the ray. So it is left out by name.
  bool blocked(const Light& light, const glm::dvec3& P, int32_t own = -1) const;

 private:
  struct Node {
    glm::dvec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: triangles [first, first + count)
    uint32_t left = 0, right = 0;   // inner (count 0): the children
  };
  bool any_hit(const glm::dvec3& o, const glm::dvec3& dir, double t_min, double t_max, int32_t own) const;
  uint32_t build(uint32_t first, uint32_t count, const std::vector<glm::dvec3>& centroids);

  std::vector<uint32_t> order_;  // triangle indices, grouped by leaf

  std::vector<std::array<glm::dvec3, 3>> triangles_;
  std::vector<int32_t> global_;  // each one's global triangle index
  std::vector<Node> nodes_;
  double epsilon_ = 0;
};

}  // namespace clshade::peer
