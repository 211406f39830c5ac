// SPEC §7's exact definition as a ray test over a BVH of the casting
// triangles (reference/shadow_rays.h).
#include "reference/shadow_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clshade::ref {

namespace {

constexpr uint32_t kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

glm::dvec3 centroid(const CasterTriangle& t) { return (t.p[0] + t.p[1] + t.p[2]) / 3.0; }

}  // namespace

double shadow_epsilon(const SceneGeometry& geometry) {
  if (geometry.triangles.empty()) return 0;
  glm::dvec3 lo(kInf), hi(-kInf);
  for (const DrawTriangle& t : geometry.triangles)
    for (uint32_t v : t.v) {
      lo = glm::min(lo, geometry.vertices[v].position);
      hi = glm::max(hi, geometry.vertices[v].position);
    }
  return 1e-6 * glm::length(hi - lo);
}

ShadowSegment shadow_segment(const Light& light, const glm::dvec3& P, double epsilon) {
  ShadowSegment s;
  if (light.type == LightType::Directional) {
    s.u = -glm::normalize(light.direction);
    s.t_max = kInf;
    s.valid = true;
    return s;
  }
  const glm::dvec3 toward = light.position - P;
  const double d = glm::length(toward);
  if (d == 0) return s;
  s.u = toward / d;
  s.t_max = d - epsilon;
  s.valid = true;
  return s;
}

bool intersect(const CasterTriangle& tri, const glm::dvec3& o, const glm::dvec3& u, double* t) {
  // The ray's dominant axis becomes z; swapping x and y keeps the winding.
  const glm::dvec3 a = glm::abs(u);
  const int kz = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (u[kz] < 0) std::swap(kx, ky);
  const double Sx = u[kx] / u[kz], Sy = u[ky] / u[kz], Sz = 1.0 / u[kz];
  // Vertices relative to the origin, sheared so the ray runs along +z.
  glm::dvec3 A = tri.p[0] - o, B = tri.p[1] - o, C = tri.p[2] - o;
  const double Ax = A[kx] - Sx * A[kz], Ay = A[ky] - Sy * A[kz];
  const double Bx = B[kx] - Sx * B[kz], By = B[ky] - Sy * B[kz];
  const double Cx = C[kx] - Sx * C[kz], Cy = C[ky] - Sy * C[kz];
  double U = Cx * By - Cy * Bx, V = Ax * Cy - Ay * Cx, W = Bx * Ay - By * Ax;
  if (U == 0 || V == 0 || W == 0) {
    using ld = long double;
    U = double(ld(Cx) * ld(By) - ld(Cy) * ld(Bx));
    V = double(ld(Ax) * ld(Cy) - ld(Ay) * ld(Cx));
    W = double(ld(Bx) * ld(Ay) - ld(By) * ld(Ax));
  }
  // Inside (edges inclusive) when no edge value has the other's sign.
  if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0)) return false;
  const double det = U + V + W;
  if (det == 0) return false;
  const double T = U * (Sz * A[kz]) + V * (Sz * B[kz]) + W * (Sz * C[kz]);
  *t = T / det;
  return true;
}

ShadowCasters::ShadowCasters(const Scene& scene, const SceneGeometry& geometry)
    : epsilon_(shadow_epsilon(geometry)) {
  for (size_t t = 0; t < geometry.triangles.size(); ++t) {
    const DrawTriangle& tri = geometry.triangles[t];
    if (!scene.objects[tri.object].casts_shadows) continue;
    CasterTriangle c;
    for (int k = 0; k < 3; ++k) c.p[k] = geometry.vertices[tri.v[k]].position;
    c.triangle = uint32_t(t);
    triangles_.push_back(c);
  }
  if (!triangles_.empty()) {
    nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
    build(0, uint32_t(triangles_.size()));
  }
}

uint32_t ShadowCasters::build(uint32_t first, uint32_t count) {
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.push_back({});
  glm::dvec3 lo(kInf), hi(-kInf), clo(kInf), chi(-kInf);
  for (uint32_t k = first; k < first + count; ++k) {
    for (int v = 0; v < 3; ++v) {
      lo = glm::min(lo, triangles_[k].vertex(v));
      hi = glm::max(hi, triangles_[k].vertex(v));
    }
    clo = glm::min(clo, centroid(triangles_[k]));
    chi = glm::max(chi, centroid(triangles_[k]));
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const glm::dvec3 extent = chi - clo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  const uint32_t half = count / 2;
  std::nth_element(triangles_.begin() + first, triangles_.begin() + first + half,
                   triangles_.begin() + first + count, [axis](const CasterTriangle& a, const CasterTriangle& b) {
                     return centroid(a)[axis] < centroid(b)[axis];
                   });
  build(first, half);
  const uint32_t right = build(first + half, count - half);
  nodes_[index].first = right;
  return index;
}

// The slab test; the exit distance is widened by a few ulps so that rounding
// in the box never loses a hit the triangle test would find (Ize, "Robust BVH
// Ray Traversal", 2013). An axis the ray runs parallel to is tested directly.
bool ShadowCasters::box_hit(const Node& n, const glm::dvec3& o, const glm::dvec3& inv, double t_min,
                            double t_max) const {
  (void)t_min;  // boxes are entered from 0: a hit just beyond t_min must not be lost to rounding
  double t0 = 0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (std::isinf(inv[a])) {
      if (o[a] < n.lo[a] || o[a] > n.hi[a]) return false;
      continue;
    }
    double near = (n.lo[a] - o[a]) * inv[a], far = (n.hi[a] - o[a]) * inv[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1 + 1e-15 * std::abs(t1)) return false;
  }
  return true;
}

// visit(triangle) returns true to stop.
template <typename Visit>
void ShadowCasters::traverse(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max,
                             Visit visit) const {
  if (nodes_.empty() || !(t_max > t_min)) return;
  const glm::dvec3 inv(1.0 / u.x, 1.0 / u.y, 1.0 / u.z);
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!box_hit(n, o, inv, t_min, t_max)) continue;
    if (n.count > 0) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (visit(triangles_[k])) return;
      continue;
    }
    const uint32_t self = uint32_t(&n - nodes_.data());
    stack[top++] = n.first;
    stack[top++] = self + 1;
  }
}

bool ShadowCasters::any_hit(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max) const {
  bool hit = false;
  traverse(o, u, t_min, t_max, [&](const CasterTriangle& tri) {
    double t;
    hit = intersect(tri, o, u, &t) && t > t_min && t < t_max;
    return hit;
  });
  return hit;
}

size_t ShadowCasters::count_hits(const glm::dvec3& o, const glm::dvec3& u, double t_min, double t_max) const {
  size_t hits = 0;
  traverse(o, u, t_min, t_max, [&](const CasterTriangle& tri) {
    double t;
    if (intersect(tri, o, u, &t) && t > t_min && t < t_max) ++hits;
    return false;
  });
  return hits;
}

bool ShadowCasters::blocked(const Light& light, const glm::dvec3& P) const {
  const ShadowSegment s = shadow_segment(light, P, epsilon_);
  return s.valid && any_hit(P, s.u, epsilon_, s.t_max);
}

size_t ShadowCasters::crossings(const Light& light, const glm::dvec3& P) const {
  const ShadowSegment s = shadow_segment(light, P, epsilon_);
  return s.valid ? count_hits(P, s.u, epsilon_, s.t_max) : 0;
}

std::vector<uint32_t> ShadowCasters::in_region(const std::vector<HalfSpace>& region, const glm::dvec3& lo,
                                               const glm::dvec3& hi) const {
  std::vector<uint32_t> out;
  if (nodes_.empty()) return out;
  // A box is outside m·x ≥ c when its corner farthest along m is.
  auto box_outside = [&](const Node& n) {
    if (glm::any(glm::lessThan(n.hi, lo)) || glm::any(glm::greaterThan(n.lo, hi))) return true;
    for (const HalfSpace& h : region) {
      const glm::dvec3 far(h.m.x >= 0 ? n.hi.x : n.lo.x, h.m.y >= 0 ? n.hi.y : n.lo.y,
                           h.m.z >= 0 ? n.hi.z : n.lo.z);
      if (h.at(far) < 0) return true;
    }
    return false;
  };
  auto triangle_outside = [&](const CasterTriangle& t) {
    const glm::dvec3 a = t.vertex(0), b = t.vertex(1), c = t.vertex(2);
    if (glm::any(glm::lessThan(glm::max(a, glm::max(b, c)), lo)) ||
        glm::any(glm::greaterThan(glm::min(a, glm::min(b, c)), hi)))
      return true;
    for (const HalfSpace& h : region)
      if (h.at(t.vertex(0)) < 0 && h.at(t.vertex(1)) < 0 && h.at(t.vertex(2)) < 0) return true;
    return false;
  };
  std::vector<uint32_t> stack = {0};
  while (!stack.empty()) {
    const uint32_t index = stack.back();
    stack.pop_back();
    const Node& n = nodes_[index];
    if (box_outside(n)) continue;
    if (n.count > 0) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (!triangle_outside(triangles_[k])) out.push_back(k);
      continue;
    }
    stack.push_back(n.first);
    stack.push_back(index + 1);
  }
  return out;
}

}  // namespace clshade::ref
