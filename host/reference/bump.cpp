#include "reference/bump.h"

#include <cmath>
#include "reference/texture_sampler.h"

namespace clshade::ref {

TriangleTangents triangle_tangents(const std::array<glm::dvec3, 3>& p, const std::array<glm::dvec2, 3>& uv) {
  const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const glm::dvec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
  const double det = d1.x * d2.y - d2.x * d1.y;
  TriangleTangents t;
  if (!(det != 0) || !std::isfinite(det)) return t;
  // e1 = Pu·d1.x + Pv·d1.y, e2 = Pu·d2.x + Pv·d2.y.
  t.Pu = (e1 * d2.y - e2 * d1.y) / det;
  t.Pv = (e2 * d1.x - e1 * d2.x) / det;
  t.singular = !(std::isfinite(t.Pu.x) && std::isfinite(t.Pu.y) && std::isfinite(t.Pu.z) && std::isfinite(t.Pv.x) &&
                 std::isfinite(t.Pv.y) && std::isfinite(t.Pv.z));
  return t;
}

void unwrap_seam(std::array<glm::dvec2, 3>& raw_uv) {
  for (int k = 1; k < 3; ++k) raw_uv[size_t(k)].x += std::round(raw_uv[0].x - raw_uv[size_t(k)].x);
}

double bump_height(const MipLevel& height, const glm::dvec2& uv, double scale, Wrap wrap) {
  return scale * sample_bilinear(height, uv.x * height.width, uv.y * height.height, wrap).x;
}

glm::dvec2 bump_gradient(const MipLevel& height, const glm::dvec2& uv, double scale, Wrap wrap) {
  const double W = height.width, H = height.height;
  const double Bu = (bump_height(height, uv + glm::dvec2(1 / W, 0), scale, wrap) -
                     bump_height(height, uv - glm::dvec2(1 / W, 0), scale, wrap)) * W / 2;
  const double Bv = (bump_height(height, uv + glm::dvec2(0, 1 / H), scale, wrap) -
                     bump_height(height, uv - glm::dvec2(0, 1 / H), scale, wrap)) * H / 2;
  return {Bu, Bv};
}

glm::dvec3 perturbed_normal(const glm::dvec3& n_hat, const TriangleTangents& t, const glm::dvec2& g) {
  if (t.singular) return n_hat;
  const glm::dvec3 cross = glm::cross(t.Pu, t.Pv);
  const double area = glm::length(cross);
  if (!(area > 0)) return n_hat;
  const double sigma = glm::dot(cross, n_hat) >= 0 ? 1.0 : -1.0;
  const glm::dvec3 N = n_hat * area;
  const glm::dvec3 Np = N + sigma * (g.x * glm::cross(N, t.Pv) - g.y * glm::cross(N, t.Pu)) / area;
  const double length = glm::length(Np);
  if (!(length > 0) || !std::isfinite(length)) return n_hat;
  return Np / length;
}

}  // namespace clshade::ref
