#include "reference/texture_lod.h"

#include <cmath>
#include <limits>

namespace clshade::ref {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

// Inverts the 2×2 matrix of pixel derivatives [∂q/∂a ∂q/∂b] (columns).
WeightDerivatives invert(const glm::dvec2& q_a, const glm::dvec2& q_b) {
  const double det = q_a.x * q_b.y - q_b.x * q_a.y;
  WeightDerivatives out;
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return out;
  // [a b]ᵀ = M⁻¹ q: rows of M⁻¹ are ∂a/∂q and ∂b/∂q.
  out.d_dx = glm::dvec2(q_b.y, -q_a.y) / det;
  out.d_dy = glm::dvec2(-q_b.x, q_a.x) / det;
  out.finite = std::isfinite(out.d_dx.x) && std::isfinite(out.d_dx.y) && std::isfinite(out.d_dy.x) &&
               std::isfinite(out.d_dy.y);
  return out;
}

// Pixel position of a clip-space point: x = (ndc.x + 1)W/2, y = (1 − ndc.y)H/2.
glm::dvec2 pixel_of(const glm::dvec4& c, int width, int height) {
  return {(c.x / c.w + 1) * 0.5 * width, (1 - c.y / c.w) * 0.5 * height};
}

}  // namespace

WeightDerivatives plane_weight_derivatives(const glm::dmat4& vp, const std::array<glm::dvec3, 3>& P,
                                           const glm::dvec2& ab, int width, int height) {
  const glm::dvec3 X = P[0] + ab.x * (P[1] - P[0]) + ab.y * (P[2] - P[0]);
  const glm::dvec4 c = vp * glm::dvec4(X, 1);
  const glm::dvec4 ga = vp * glm::dvec4(P[1] - P[0], 0), gb = vp * glm::dvec4(P[2] - P[0], 0);
  // ∂(c.x/c.w)/∂a = (ga.x·c.w − c.x·ga.w)/c.w²; pixels scale NDC by W/2 and −H/2.
  const double w2 = c.w * c.w;
  const glm::dvec2 q_a(0.5 * width * (ga.x * c.w - c.x * ga.w) / w2, -0.5 * height * (ga.y * c.w - c.y * ga.w) / w2);
  const glm::dvec2 q_b(0.5 * width * (gb.x * c.w - c.x * gb.w) / w2, -0.5 * height * (gb.y * c.w - c.y * gb.w) / w2);
  return invert(q_a, q_b);
}

WeightDerivatives screen_weight_derivatives(const std::array<glm::dvec4, 3>& clip, int width, int height) {
  const glm::dvec2 q0 = pixel_of(clip[0], width, height);
  return invert(pixel_of(clip[1], width, height) - q0, pixel_of(clip[2], width, height) - q0);
}

glm::dvec2 screen_weights_at(const std::array<glm::dvec4, 3>& clip, const glm::dvec2& pixel, int width, int height) {
  const glm::dvec2 q0 = pixel_of(clip[0], width, height);
  const glm::dvec2 e1 = pixel_of(clip[1], width, height) - q0, e2 = pixel_of(clip[2], width, height) - q0;
  const glm::dvec2 d = pixel - q0;
  const double det = e1.x * e2.y - e2.x * e1.y;
  return {(d.x * e2.y - e2.x * d.y) / det, (e1.x * d.y - d.x * e1.y) / det};
}

std::optional<glm::dvec2> plane_weights_at(const CameraMatrices& m, const std::array<glm::dvec3, 3>& P,
                                           const glm::dvec2& pixel, int width, int height) {
  const glm::dvec2 ndc(2 * pixel.x / width - 1, 1 - 2 * pixel.y / height);
  const Ray ray = camera_ray(m, ndc);
  const glm::dvec3 e1 = P[1] - P[0], e2 = P[2] - P[0];
  const glm::dvec3 n = glm::cross(e1, e2);
  const double denom = glm::dot(n, ray.direction);
  if (denom == 0) return std::nullopt;
  const double tau = glm::dot(n, P[0] - ray.origin) / denom;
  // An orthographic ray starts on the near plane, a perspective one at the
  // eye; either way a plane behind its origin is beyond the horizon.
  if (!(tau > 0) || !std::isfinite(tau)) return std::nullopt;
  const glm::dvec3 X = ray.origin + tau * ray.direction - P[0];
  // Solve X = a·e1 + b·e2 in the plane (normal equations of the 2×2 system).
  const double d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
  const double x1 = glm::dot(X, e1), x2 = glm::dot(X, e2);
  const double det = d11 * d22 - d12 * d12;
  return glm::dvec2((x1 * d22 - x2 * d12) / det, (x2 * d11 - x1 * d12) / det);
}

MappingJacobian mapping_jacobian(UvMapping mapping, PlanarAxis axis, const MappingBox& box, const glm::dvec3& p) {
  const glm::dvec3 e = box.extent();
  MappingJacobian J;
  const glm::dvec3 dv_from_y(0, 1 / e.y, 0);
  if (mapping == UvMapping::Planar) {
    switch (axis) {
      case PlanarAxis::X: J.du = {0, 0, -1 / e.z}; J.dv = dv_from_y; break;
      case PlanarAxis::Y: J.du = {1 / e.x, 0, 0}; J.dv = {0, 0, -1 / e.z}; break;
      default: J.du = {1 / e.x, 0, 0}; J.dv = dv_from_y; break;
    }
    return J;
  }
  if (mapping == UvMapping::Uv) return J;
  const glm::dvec3 d = p - box.centre();
  const double rho2 = d.x * d.x + d.z * d.z;  // squared distance from the axis
  if (!(rho2 > 0)) {
    J.infinite = true;
    return J;
  }
  // u = ½ + atan2(d.x, d.z)/2π: ∂u/∂d = (d.z, 0, −d.x)/(2π ρ²).
  J.du = glm::dvec3(d.z, 0, -d.x) / (2 * M_PI * rho2);
  if (mapping == UvMapping::Cylindrical) {
    J.dv = dv_from_y;
    return J;
  }
  // v = ½ + asin(d.y/r)/π: ∂v/∂d = (e_y r² − d.y·d)/(π r² ρ).
  const double r2 = glm::dot(d, d);
  J.dv = (glm::dvec3(0, r2, 0) - d.y * d) / (M_PI * r2 * std::sqrt(rho2));
  return J;
}

double lod_rho(const glm::dvec2& st_dx, const glm::dvec2& st_dy) {
  return std::max(glm::length(st_dx), glm::length(st_dy));
}

double lod_lambda(const glm::dvec2& st_dx, const glm::dvec2& st_dy) {
  const double rho = lod_rho(st_dx, st_dy);
  if (!std::isfinite(rho)) return kInf;
  return std::log2(rho);  // log2(0) = −∞
}

}  // namespace clshade::ref
