// The reference's level of detail (SPEC §5): the exact derivatives of the
// texel coordinates (s, t) with respect to pixel columns x and rows y at a
// pixel centre, and λ = log2 ρ, ρ = max(|(s_x, t_x)|, |(s_y, t_y)|) (OpenGL's
// rule, for every texture size).
//
// A point of the visible triangle's plane is X(a, b) = P0 + a(P1 − P0) +
// b(P2 − P0) (a, b the weights of vertices 1 and 2). The pixel it projects to
// is a projective function of (a, b); its Jacobian is analytic, and its
// inverse is ∂(a, b)/∂(x, y) — the ray differentials through the plane,
// exact for perspective and orthographic cameras alike. Everything linear in
// (a, b) (uv, the object-space point) follows by the chain rule; the
// computed mappings multiply ∂p/∂x by their analytic Jacobian J(p)
// (mapping_jacobian). "screen" interpolation's weights are affine in (x, y),
// so their derivatives are constant per triangle.
#pragma once
#include <array>
#include <optional>
#include <glm/glm.hpp>
#include "geometry/uv_mapping.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace clshade::ref {

// ∂(a, b)/∂x and ∂(a, b)/∂y (x: columns to the right, y: rows down).
struct WeightDerivatives {
  glm::dvec2 d_dx{0}, d_dy{0};
  bool finite = false;  // false where the plane is seen edge-on (the Jacobian is singular)
};

// At the point (a, b) of the plane of world-space triangle P, under
// `view_projection` (OpenGL clip space) and a W×H image.
WeightDerivatives plane_weight_derivatives(const glm::dmat4& view_projection, const std::array<glm::dvec3, 3>& P,
                                           const glm::dvec2& ab, int width, int height);
// The affine screen-space weights' derivatives of the triangle with these
// clip-space vertices (all with w > 0).
WeightDerivatives screen_weight_derivatives(const std::array<glm::dvec4, 3>& clip, int width, int height);

// Pixel positions are continuous: pixel (i, j) spans [i, i+1] × [j, j+1]
// (its centre (i + ½, j + ½), SPEC §1's sample; its corners integers).
// (a, b) where the ray through pixel position (x, y) meets the triangle's plane; empty where it meets it behind the
// ray's origin or not at all (the footprint reaches the horizon).
std::optional<glm::dvec2> plane_weights_at(const CameraMatrices& m, const std::array<glm::dvec3, 3>& P,
                                           const glm::dvec2& pixel, int width, int height);
// The affine screen-space weights at pixel position (x, y).
glm::dvec2 screen_weights_at(const std::array<glm::dvec4, 3>& clip, const glm::dvec2& pixel, int width, int height);

// ∂u/∂p and ∂v/∂p of a computed mapping (before scale_uv) at object-space p;
// `axis` resolved. `infinite` on the cylinder's or sphere's axis, where the
// Jacobian does not exist (λ = +∞ there). The atan2 seam is not
// differentiated: u's derivative is that of atan2 on either side.
struct MappingJacobian {
  glm::dvec3 du{0}, dv{0};
  bool infinite = false;
};
MappingJacobian mapping_jacobian(UvMapping mapping, PlanarAxis axis, const MappingBox& box, const glm::dvec3& p);

// ρ and λ from the texel-coordinate derivatives; λ = −∞ for ρ = 0, +∞ for a
// non-finite ρ.
double lod_rho(const glm::dvec2& st_dx, const glm::dvec2& st_dy);
double lod_lambda(const glm::dvec2& st_dx, const glm::dvec2& st_dy);

}  // namespace clshade::ref
