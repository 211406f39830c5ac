// The exact definition of SPEC §7 as a ray test, in double precision: the
// casting triangles (every triangle of an object with casts_shadows, whichever
// way it faces) in a bounding-volume hierarchy, and the segment from a point
// toward a light tested against them. The reference's shadows above 100 000
// casting triangles, the yardstick for the scan-line method below that, and
// the structure that method finds its candidate casters in. Shares no code
// with the kernels.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::ref {

// ε = 1e-6·D, D the diagonal of the bounding box of every object's triangles
// as drawn (SceneGeometry world positions; lights and camera do not count).
// 0 for a scene without triangles.
double shadow_epsilon(const SceneGeometry& geometry);

// One casting triangle: its vertices exactly as drawn (so that triangles
// sharing an edge share its coordinates bit for bit) and its global index in
// SceneGeometry::triangles.
struct CasterTriangle {
  glm::dvec3 p[3];
  uint32_t triangle = 0;
  const glm::dvec3& vertex(int k) const { return p[k]; }
};

// A closed half-space m·x ≥ c; a region is the intersection of a few.
struct HalfSpace {
  glm::dvec3 m{0};
  double c = 0;
  double at(const glm::dvec3& x) const { return glm::dot(m, x) - c; }
};

// The casting triangles of a scene in a BVH (median splits on the longest
// centroid axis, at most 4 triangles a leaf). Built once per scene: it
// depends on the geometry only, not on the lights or the camera.
class ShadowCasters {
 public:
  ShadowCasters(const Scene& scene, const SceneGeometry& geometry);

  size_t size() const { return triangles_.size(); }
  double epsilon() const { return epsilon_; }
  const CasterTriangle& caster(size_t k) const { return triangles_[k]; }

  // SPEC §7's S_L = 0: the segment from P to a point or spot light (the ray
  // toward −direction for a directional light) meets a casting triangle at a
  // distance from P greater than ε and, for point and spot lights, less than
  // d − ε. False for a point or spot light exactly at P (it lights nothing).
  bool blocked(const Light& light, const glm::dvec3& P) const;
  // How many casting triangles that same segment crosses (each triangle once,
  // with the same ε): §7's shadow-volume count, and the eye-inside test.
  size_t crossings(const Light& light, const glm::dvec3& P) const;

  // The raw tests: origin o, unit direction u, hits at distances t with
  // t_min < t < t_max (t_max may be infinite).
  bool any_hit(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max) const;
  size_t count_hits(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max) const;

  // Indices (into caster()) of the casting triangles not wholly outside any
  // of the half-spaces nor wholly outside the box [lo, hi]: a node's box or a
  // triangle with every point on the outside of one of them is skipped.
  // Conservative (box tests), exact for the triangles against the planes.
  std::vector<uint32_t> in_region(const std::vector<HalfSpace>& region, const glm::dvec3& lo,
                                  const glm::dvec3& hi) const;

 private:
  struct Node {
    glm::dvec3 lo, hi;
    uint32_t first = 0;  // leaf: first triangle; inner: the right child (left is the next node)
    uint32_t count = 0;  // triangles in a leaf; 0 for an inner node
  };
  uint32_t build(uint32_t first, uint32_t count);
  bool box_hit(const Node& n, const glm::dvec3& o, const glm::dvec3& inv, double t_min, double t_max) const;
  template <typename Visit>
  void traverse(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max, Visit visit) const;

  std::vector<CasterTriangle> triangles_;
  std::vector<Node> nodes_;
  double epsilon_ = 0;
};

// The segment of §7 for one light: P + t·u with ε < t < t_max.
struct ShadowSegment {
  glm::dvec3 u{0};
  double t_max = 0;
  bool valid = false;  // false for a point or spot light exactly at P
};
ShadowSegment shadow_segment(const Light& light, const glm::dvec3& P, double epsilon);

// The watertight ray/triangle test of Woop, Benthin and Wald (JCGT 2013) in
// double, with inclusive edges: the vertices are sheared into the ray's frame
// and the three edge functions are computed from the shared vertices alone,
// so a ray through an edge shared by two triangles gets the same edge value,
// negated, from both — it can never slip between them — and an edge value of
// exactly 0 counts as inside (the ray hits every triangle that has the edge or
// vertex). Edge values of 0 are recomputed in long double, as the paper
// recomputes in higher precision. A ray in the triangle's plane (determinant
// 0) misses. Sets *t to the hit distance along the unit direction u.
bool intersect(const CasterTriangle& tri, const glm::dvec3& o, const glm::dvec3& u, double* t);

}  // namespace clshade::ref
