// The reference's bump mapping (SPEC §6), in double and in object space:
// the height B(u, v) = scale × the height map's first channel, bilinear on
// level 0; its central differences Bu, Bv one texel apart; the triangle's
// Pu, Pv solved from its three vertices and their final (u, v); and the
// chapter's N′ = N + σ·(Bu·(N × Pv) − Bv·(N × Pu))/|N| with N = n̂·|Pu × Pv|
// and σ = sign((Pu × Pv)·n̂), renormalised.
#pragma once
#include <array>
#include <glm/glm.hpp>
#include "reference/mip_pyramid.h"
#include "scene/scene.h"

namespace clshade::ref {

// Pu = ∂p/∂u, Pv = ∂p/∂v of the triangle p[0..2] with coordinates uv[0..2].
// `singular` where the uv triangle has zero area (no such derivatives).
struct TriangleTangents {
  glm::dvec3 Pu{0}, Pv{0};
  bool singular = true;
};
TriangleTangents triangle_tangents(const std::array<glm::dvec3, 3>& p, const std::array<glm::dvec2, 3>& uv);

// A triangle across the computed mappings' atan2 seam: u of vertices 1 and 2
// moved by whole turns so that each lies within ½ of vertex 0's (raw mapping
// coordinates, before scale_uv and offset, where one turn is 1).
void unwrap_seam(std::array<glm::dvec2, 3>& raw_uv);

// B(u, v) = scale × first channel of `height`, bilinear at (u·W, v·H).
double bump_height(const MipLevel& height, const glm::dvec2& uv, double scale, Wrap wrap);
// (Bu, Bv): Bu = (B(u + 1/W, v) − B(u − 1/W, v))·W/2, Bv likewise with 1/H, H/2.
glm::dvec2 bump_gradient(const MipLevel& height, const glm::dvec2& uv, double scale, Wrap wrap);

// N′ at unit object-space normal n_hat (renormalised); n_hat itself where the
// tangents are singular or N′ is zero. σ is +1 where (Pu × Pv)·n̂ ≥ 0.
glm::dvec3 perturbed_normal(const glm::dvec3& n_hat, const TriangleTangents& t, const glm::dvec2& gradient);

}  // namespace clshade::ref
