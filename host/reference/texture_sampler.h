// The reference's texture filters (SPEC §5), in double, on the reference's
// own pyramid (mip_pyramid.h). (s, t) are level texel coordinates: s = u·W_k,
// t = v·H_k; texel (i, r) has its centre at (i + ½, r + ½), r from the bottom
// row. Integer indices are wrapped by image/texel_sampler.h's wrap_index (the
// host's one definition of repeat, clamp and mirror; it shares nothing with
// the kernels). A non-finite s or t is taken as 0.
//
//   nearest:   texel (⌊s⌋, ⌊t⌋) of level 0;
//   bilinear:  the four texels around (s − ½, t − ½), weights by the
//              fractions (OpenGL's rule), level 0;
//   trilinear: λ ≤ 0 bilinear on level 0, λ ≥ L bilinear on the last level L,
//              else levels ⌊λ⌋ and ⌊λ⌋+1 blended by λ − ⌊λ⌋ (a NaN λ is +∞);
//   area:      the mean of level 0 over a quadrilateral in (s, t), every
//              texel weighted by the area of its overlap (AreaFilter).
#pragma once
#include <array>
#include <vector>
#include <glm/glm.hpp>
#include "reference/mip_pyramid.h"
#include "scene/scene.h"

namespace clshade::ref {

// Texel (⌊s⌋, ⌊t⌋) after wrapping.
glm::dvec3 sample_nearest(const MipLevel& level, double s, double t, Wrap wrap);
// OpenGL's bilinear rule at (s, t).
glm::dvec3 sample_bilinear(const MipLevel& level, double s, double t, Wrap wrap);
// Bilinear on pyramid level k at (u, v): (s, t) = (u·W_k, v·H_k).
glm::dvec3 sample_level_uv(const MipPyramid& pyramid, int k, const glm::dvec2& uv, Wrap wrap);
// Trilinear at (u, v) with level of detail λ (rules above).
glm::dvec3 sample_trilinear(const MipPyramid& pyramid, const glm::dvec2& uv, double lambda, Wrap wrap);

// The exact area filter on level 0. The integral of the piecewise-constant
// texture over the quadrilateral is taken with Green's theorem,
// ∬ f dA = ∮ F(s, t) dt with F(s, t) = ∫ f(ξ, t) dξ along the row: each edge
// is cut where it crosses a row boundary, and along each piece F is
// integrated exactly cell by cell (it is piecewise linear in s). The cost
// grows with the quadrilateral's perimeter in texels, not its area; per-row
// prefix sums (built once) give F at a piece's start. Repeat and mirror
// shift the quadrilateral by whole periods first, so uv of 1e6 keeps the
// precision of uv near 0. The result is divided by the quadrilateral's
// area, so either winding gives the same value. A self-intersecting
// footprint (a "bow-tie": two opposite edges cross, where a computed
// mapping bends a footprint thinner than its bend) is the two triangles
// meeting at the crossing, each counted positively: the weights are the
// areas it covers, so the result stays a mean of texels (with winding
// numbers the two parts cancel, and the quotient of two near-zero areas
// took values far outside the texture's range). A footprint with
// (nearly) no area — a degenerate uv triangle — takes the texel under its
// centroid (the limit of the mean), and one with a non-finite corner the
// texture's mean (the horizon rule is the caller's: it passes no
// quadrilateral there and takes pyramid.mean()).
// The parts a footprint quadrilateral covers: itself when it is simple
// (convex or not), else its two triangles on either side of the point where
// two opposite edges cross (at most one pair can).
std::vector<std::vector<glm::dvec2>> footprint_parts(const std::array<glm::dvec2, 4>& quad);

class AreaFilter {
 public:
  explicit AreaFilter(const MipLevel& level0);
  glm::dvec3 mean(const std::array<glm::dvec2, 4>& quad, Wrap wrap) const;
  const MipLevel& level() const { return level_; }
  // The mean of every texel of level 0.
  glm::dvec3 texture_mean() const;

 private:
  // ∮ F dt around `polygon` from x_ref: its integral weighted by winding number.
  glm::dvec3 boundary_integral(const std::vector<glm::dvec2>& polygon, double x_ref, Wrap wrap) const;
  double period_s(Wrap w) const;
  double period_t(Wrap w) const;
  // ∫_a^b f_r(ξ) dξ along row r (a wrapped row index), columns wrapped by `wrap`.
  glm::dvec3 row_integral(int r, double a, double b, Wrap wrap) const;
  // ∫_0^x f_r for x within one period's reach (repeat, mirror) or anywhere (clamp).
  glm::dvec3 row_prefix(int r, double x, Wrap wrap) const;
  // ∫_0^x over row r's texels for 0 ≤ x ≤ W.
  glm::dvec3 prefix_in_row(int r, double x) const;

  const MipLevel& level_;
  std::vector<glm::dvec3> prefix_;  // per row, (W + 1) partial sums of the row's texels
};

}  // namespace clshade::ref
