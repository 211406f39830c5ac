// The exact definition of SPEC §7 in double (the host twin of
// kernels/shadow_raycast.cl): per visible point and light, brute force over
// the casting triangles; and how near a segment is to changing its verdict
// for a triangle, which tells a boundary pixel from a wrong one.
#pragma once
#include <algorithm>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>
#include <vector>

#include "geometry/scene_geometry.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace clshade::testing {

using glm::dvec3;

dvec3 position(const SceneGeometry& g, uint32_t t, int k) { return g.vertices[g.triangles[t].v[k]].position; }

// The visible point as shade finds it: the pixel's ray on the triangle's plane.
inline dvec3 visible_point(const CameraMatrices& m, const Scene& s, const SceneGeometry& g, uint32_t t, int i, int j) {
  const Ray r = camera_ray(m, pixel_ndc(i, j, s.image.width, s.image.height));
  const dvec3 P0 = position(g, t, 0), e1 = position(g, t, 1) - P0, e2 = position(g, t, 2) - P0;
  const dvec3 pv = glm::cross(r.direction, e2), tv = r.origin - P0;
  const double det = glm::dot(e1, pv);
  const double b1 = glm::dot(tv, pv) / det, b2 = glm::dot(r.direction, glm::cross(tv, e1)) / det;
  return P0 + b1 * e1 + b2 * e2;
}

// The segment of the exact definition: from P toward the light, the part at
// distance in (ε, d − ε) — for a directional light up to `far`.
struct Segment {
  dvec3 a, b;
  bool empty = false;
};

inline Segment shadow_segment(const Light& l, dvec3 P, double eps, double far) {
  if (l.type == LightType::Directional) {
    const dvec3 u = -glm::normalize(l.direction);
    return {P + eps * u, P + far * u};
  }
  const double d = glm::length(l.position - P);
  const dvec3 u = (l.position - P) / d;
  return {P + eps * u, l.position - eps * u, d <= 2 * eps};
}

// Whether the open segment meets the closed triangle (Möller–Trumbore, double).
inline bool segment_meets(const Segment& s, dvec3 A, dvec3 B, dvec3 C) {
  if (s.empty) return false;
  const dvec3 d = s.b - s.a, e1 = B - A, e2 = C - A, pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0) return false;
  const dvec3 tv = s.a - A, qv = glm::cross(tv, e1);
  const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
  return u >= 0 && v >= 0 && u + v <= 1 && t > 0 && t < 1;
}

// Ericson, Real-Time Collision Detection 5.1.5 and 5.1.9.
inline dvec3 closest_on_triangle(dvec3 p, dvec3 a, dvec3 b, dvec3 c) {
  const dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

inline double segment_distance(dvec3 p1, dvec3 q1, dvec3 p2, dvec3 q2) {
  const dvec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s, t;
  if (a <= 0 && e <= 0) return glm::length(r);
  if (a <= 0) {
    s = 0, t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= 0) {
      t = 0, s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), den = a * e - b * b;
      s = den != 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
      else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
  return glm::length((p1 + d1 * s) - (p2 + d2 * t));
}

// How far the segment is from changing its verdict for this triangle.
inline double verdict_margin(const Segment& s, dvec3 A, dvec3 B, dvec3 C) {
  double m = std::min(glm::length(s.a - closest_on_triangle(s.a, A, B, C)),
                      glm::length(s.b - closest_on_triangle(s.b, A, B, C)));
  m = std::min({m, segment_distance(s.a, s.b, A, B), segment_distance(s.a, s.b, B, C),
                segment_distance(s.a, s.b, C, A)});
  return m;
}

inline double diagonal(const SceneGeometry& g) {
  dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const DrawVertex& v : g.vertices) lo = glm::min(lo, v.position), hi = glm::max(hi, v.position);
  return glm::length(hi - lo);
}

// The casting triangles' indices (objects with casts_shadows).
inline std::vector<uint32_t> casters_of(const Scene& s, const SceneGeometry& g) {
  std::vector<uint32_t> c;
  for (uint32_t t = 0; t < g.triangles.size(); ++t)
    if (s.objects[g.triangles[t].object].casts_shadows) c.push_back(t);
  return c;
}

// The exact answer for one visible point and light.
inline bool exactly_shadowed(const SceneGeometry& g, const std::vector<uint32_t>& casters, const Segment& s) {
  for (uint32_t t : casters)
    if (segment_meets(s, position(g, t, 0), position(g, t, 1), position(g, t, 2))) return true;
  return false;
}

// The smallest verdict margin over the casters but the visible point's own.
inline double boundary_margin(const SceneGeometry& g, const std::vector<uint32_t>& casters, const Segment& s,
                              uint32_t own) {
  double margin = std::numeric_limits<double>::infinity();
  for (uint32_t t : casters)
    if (t != own) margin = std::min(margin, verdict_margin(s, position(g, t, 0), position(g, t, 1), position(g, t, 2)));
  return margin;
}

}  // namespace clshade::testing
