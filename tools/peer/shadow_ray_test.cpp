#include "shadow_ray_test.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numeric>

namespace clshade::peer {

Bounds drawn_bounds(const SceneGeometry& g) {
  if (g.triangles.empty()) return Bounds{};
  Bounds b{glm::dvec3(DBL_MAX), glm::dvec3(-DBL_MAX)};
  for (const DrawTriangle& t : g.triangles)
    for (uint32_t v : t.v) {
      b.lo = glm::min(b.lo, g.vertices[v].position);
      b.hi = glm::max(b.hi, g.vertices[v].position);
    }
  return b;
}

ShadowRayTest::ShadowRayTest(const Scene& scene, const SceneGeometry& g)
    : epsilon_(1e-6 * drawn_bounds(g).diagonal()) {
  // The triangles as the GL draws them: float positions, widened exactly.
  for (size_t i = 0; i < g.triangles.size(); ++i)
    if (const DrawTriangle& t = g.triangles[i]; scene.objects[t.object].casts_shadows) {
      global_.push_back(int32_t(i));
      std::array<glm::dvec3, 3> tri;
      for (int k = 0; k < 3; ++k) tri[size_t(k)] = glm::dvec3(glm::vec3(g.vertices[t.v[size_t(k)]].position));
      triangles_.push_back(tri);
    }
  if (triangles_.empty()) return;
  std::vector<glm::dvec3> centroids;
  for (const auto& t : triangles_) centroids.push_back((t[0] + t[1] + t[2]) / 3.0);
  order_.resize(triangles_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * triangles_.size());
  build(0, uint32_t(triangles_.size()), centroids);
}

// Median split on the longest axis of the centroids' box, leaves of ≤ 4.
uint32_t ShadowRayTest::build(uint32_t first, uint32_t count, const std::vector<glm::dvec3>& centroids) {
  const uint32_t self = uint32_t(nodes_.size());
  nodes_.push_back({});
  Node n;
  n.lo = glm::dvec3(DBL_MAX);
  n.hi = glm::dvec3(-DBL_MAX);
  glm::dvec3 clo(DBL_MAX), chi(-DBL_MAX);
  for (uint32_t k = first; k < first + count; ++k) {
    for (const auto& p : triangles_[order_[k]]) {
      n.lo = glm::min(n.lo, p);
      n.hi = glm::max(n.hi, p);
    }
    clo = glm::min(clo, centroids[order_[k]]);
    chi = glm::max(chi, centroids[order_[k]]);
  }
  if (count <= 4) {
    n.first = first;
    n.count = count;
  } else {
    const glm::dvec3 ext = chi - clo;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
    const uint32_t half = count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                     [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    n.left = build(first, half, centroids);
    n.right = build(first + half, count - half, centroids);
  }
  nodes_[self] = n;
  return self;
}

namespace {

bool hits_box(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& o, const glm::dvec3& inv, double t0,
              double t1) {
  for (int a = 0; a < 3; ++a) {
    double n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
    if (std::isnan(n) || std::isnan(f)) continue;  // 0·∞: the origin on a slab plane, parallel to it: keep
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
  }
  return t0 <= t1;
}

// Möller–Trumbore with the closed triangle (edges and corners count).
bool hits_triangle(const std::array<glm::dvec3, 3>& t, const glm::dvec3& o, const glm::dvec3& d, double t0,
                   double t1) {
  const glm::dvec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  const glm::dvec3 p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (det == 0) return false;  // parallel (or degenerate): a segment in its plane meets it in measure zero
  const double inv = 1.0 / det;
  const glm::dvec3 s = o - t[0];
  const double u = glm::dot(s, p) * inv;
  if (u < 0 || u > 1) return false;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) * inv;
  if (v < 0 || u + v > 1) return false;
  const double t_hit = glm::dot(e2, q) * inv;
  return t_hit > t0 && t_hit < t1;
}

}  // namespace

bool ShadowRayTest::any_hit(const glm::dvec3& o, const glm::dvec3& d, double t0, double t1, int32_t own) const {
  if (nodes_.empty() || !(t0 < t1)) return false;
  const glm::dvec3 inv = 1.0 / d;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!hits_box(n.lo, n.hi, o, inv, t0, t1)) continue;
    if (n.count > 0) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k)
        if (global_[order_[k]] != own && hits_triangle(triangles_[order_[k]], o, d, t0, t1)) return true;
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return false;
}

bool ShadowRayTest::blocked(const Light& light, const glm::dvec3& P, int32_t own) const {
  if (light.type == LightType::Directional)
    return any_hit(P, -glm::normalize(light.direction), epsilon_, DBL_MAX, own);
  const glm::dvec3 to_light = light.position - P;
  const double d = glm::length(to_light);
  if (!(d > 0)) return false;
  return any_hit(P, to_light / d, epsilon_, d - epsilon_, own);
}

}  // namespace clshade::peer
