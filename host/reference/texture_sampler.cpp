#include "reference/texture_sampler.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "image/texel_sampler.h"

namespace clshade::ref {
namespace {

double finite_or_zero(double x) { return std::isfinite(x) ? x : 0.0; }

const glm::dvec3& wrapped(const MipLevel& level, double i, double r, Wrap wrap) {
  return level.at(wrap_index(i, level.width, wrap), wrap_index(r, level.height, wrap));
}

}  // namespace

glm::dvec3 sample_nearest(const MipLevel& level, double s, double t, Wrap wrap) {
  return wrapped(level, std::floor(finite_or_zero(s)), std::floor(finite_or_zero(t)), wrap);
}

glm::dvec3 sample_bilinear(const MipLevel& level, double s, double t, Wrap wrap) {
  const double x = finite_or_zero(s) - 0.5, y = finite_or_zero(t) - 0.5;
  const double i0 = std::floor(x), r0 = std::floor(y);
  const double a = x - i0, b = y - r0;
  const glm::dvec3 bottom = (1 - a) * wrapped(level, i0, r0, wrap) + a * wrapped(level, i0 + 1, r0, wrap);
  const glm::dvec3 top = (1 - a) * wrapped(level, i0, r0 + 1, wrap) + a * wrapped(level, i0 + 1, r0 + 1, wrap);
  return (1 - b) * bottom + b * top;
}

glm::dvec3 sample_level_uv(const MipPyramid& pyramid, int k, const glm::dvec2& uv, Wrap wrap) {
  const MipLevel& level = pyramid.levels[size_t(k)];
  return sample_bilinear(level, uv.x * level.width, uv.y * level.height, wrap);
}

glm::dvec3 sample_trilinear(const MipPyramid& pyramid, const glm::dvec2& uv, double lambda, Wrap wrap) {
  const int L = pyramid.last();
  if (std::isnan(lambda) || lambda >= L) return sample_level_uv(pyramid, L, uv, wrap);
  if (lambda <= 0) return sample_level_uv(pyramid, 0, uv, wrap);
  const int k = int(std::floor(lambda));
  const double f = lambda - k;
  return (1 - f) * sample_level_uv(pyramid, k, uv, wrap) + f * sample_level_uv(pyramid, k + 1, uv, wrap);
}

// ------------------------------------------------------------ area filter --

AreaFilter::AreaFilter(const MipLevel& level0) : level_(level0) {
  const size_t W = size_t(level_.width);
  prefix_.assign((W + 1) * size_t(level_.height), glm::dvec3(0));
  for (int r = 0; r < level_.height; ++r) {
    glm::dvec3* row = prefix_.data() + size_t(r) * (W + 1);
    for (size_t i = 0; i < W; ++i) row[i + 1] = row[i] + level_.at(int(i), r);
  }
}

double AreaFilter::period_s(Wrap w) const { return w == Wrap::Mirror ? 2.0 * level_.width : level_.width; }
double AreaFilter::period_t(Wrap w) const { return w == Wrap::Mirror ? 2.0 * level_.height : level_.height; }

glm::dvec3 AreaFilter::texture_mean() const {
  glm::dvec3 sum(0);
  for (int r = 0; r < level_.height; ++r) sum += prefix_in_row(r, level_.width);
  return sum / (double(level_.width) * double(level_.height));
}

glm::dvec3 AreaFilter::prefix_in_row(int r, double x) const {
  const int W = level_.width;
  const glm::dvec3* row = prefix_.data() + size_t(r) * size_t(W + 1);
  x = std::clamp(x, 0.0, double(W));
  const int i = std::min(int(x), W - 1);
  return row[i] + (x - i) * level_.at(i, r);
}

glm::dvec3 AreaFilter::row_prefix(int r, double x, Wrap wrap) const {
  const double W = level_.width;
  const glm::dvec3 S = prefix_in_row(r, W);
  switch (wrap) {
    case Wrap::Clamp:
      if (x < 0) return x * level_.at(0, r);
      if (x > W) return S + (x - W) * level_.at(level_.width - 1, r);
      return prefix_in_row(r, x);
    case Wrap::Repeat: {
      const double q = std::floor(x / W);
      return q * S + prefix_in_row(r, x - q * W);
    }
    case Wrap::Mirror: {
      const double q = std::floor(x / (2 * W));
      const double rem = x - q * 2 * W;
      return q * 2.0 * S + (rem <= W ? prefix_in_row(r, rem) : 2.0 * S - prefix_in_row(r, 2 * W - rem));
    }
  }
  return glm::dvec3(0);
}

glm::dvec3 AreaFilter::row_integral(int r, double a, double b, Wrap wrap) const {
  if (b - a <= 4) {  // a few cells: summed directly, exact to rounding at any size
    glm::dvec3 sum(0);
    double x = a;
    while (x < b) {
      const double cell = std::floor(x);
      const double next = std::min(b, cell + 1);
      sum += (next - x) * level_.at(wrap_index(cell, level_.width, wrap), r);
      x = next;
    }
    return sum;
  }
  return row_prefix(r, b, wrap) - row_prefix(r, a, wrap);
}

namespace {

double orientation(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Where segments ab and cd cross (each end strictly on either side of the
// other's line); empty where they do not.
std::optional<glm::dvec2> crossing(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
  const double oc = orientation(a, b, c), od = orientation(a, b, d);
  const double oa = orientation(c, d, a), ob = orientation(c, d, b);
  if (!(oc * od < 0 && oa * ob < 0)) return std::nullopt;
  return c + (d - c) * (oc / (oc - od));
}

}  // namespace

std::vector<std::vector<glm::dvec2>> footprint_parts(const std::array<glm::dvec2, 4>& q) {
  // Of a quadrilateral's two pairs of opposite edges at most one can cross.
  if (const auto x = crossing(q[0], q[1], q[2], q[3])) return {{q[0], *x, q[3]}, {*x, q[1], q[2]}};
  if (const auto x = crossing(q[1], q[2], q[3], q[0])) return {{q[0], q[1], *x}, {*x, q[2], q[3]}};
  return {{q[0], q[1], q[2], q[3]}};
}

glm::dvec3 AreaFilter::boundary_integral(const std::vector<glm::dvec2>& polygon, double x_ref, Wrap wrap) const {
  // ∮ F dt with F(s, t) = ∫_{x_ref}^{s} f(ξ, t) dξ: the integral of f over the
  // polygon, weighted by its winding number (positive counter-clockwise).
  glm::dvec3 loop(0);
  const size_t n = polygon.size();
  for (size_t k = 0; k < n; ++k) {
    const glm::dvec2 A = polygon[k], B = polygon[(k + 1) % n];
    if (A.y == B.y) continue;  // dt = 0: no contribution
    const double dir = B.y > A.y ? 1.0 : -1.0;
    double ya = A.y;
    while (dir * (B.y - ya) > 0) {
      const double boundary = dir > 0 ? std::floor(ya) + 1 : std::ceil(ya) - 1;
      const double yb = dir > 0 ? std::min(B.y, boundary) : std::max(B.y, boundary);
      const double row_index = std::floor(0.5 * (ya + yb));
      const int r = wrap_index(row_index, level_.height, wrap);
      auto x_at = [&](double y) { return A.x + (B.x - A.x) * ((y - A.y) / (B.y - A.y)); };
      const double xa = ya == A.y ? A.x : x_at(ya), xb = yb == B.y ? B.x : x_at(yb);
      // The mean of F over [x0, x1] (x is linear in t along the piece).
      const double x0 = std::min(xa, xb), x1 = std::max(xa, xb);
      glm::dvec3 F = row_integral(r, x_ref, x0, wrap);
      glm::dvec3 meanF = F;
      if (x1 > x0) {
        glm::dvec3 sum(0);
        double x = x0;
        while (x < x1) {
          const double cell = std::floor(x);
          const double next = std::min(x1, cell + 1);
          const glm::dvec3 value = level_.at(wrap_index(cell, level_.width, wrap), r);
          const glm::dvec3 F1 = F + (next - x) * value;
          sum += ((next - x) / (x1 - x0)) * 0.5 * (F + F1);
          F = F1;
          x = next;
        }
        meanF = sum;
      }
      loop += (yb - ya) * meanF;
      ya = yb;
    }
  }
  return loop;
}

glm::dvec3 AreaFilter::mean(const std::array<glm::dvec2, 4>& quad_in, Wrap wrap) const {
  std::array<glm::dvec2, 4> q = quad_in;
  for (const glm::dvec2& c : q)
    if (!std::isfinite(c.x) || !std::isfinite(c.y)) return texture_mean();
  glm::dvec2 lo = q[0], hi = q[0];
  for (const glm::dvec2& c : q) {
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }
  if (wrap != Wrap::Clamp) {  // whole periods change nothing; keep the numbers small
    const glm::dvec2 shift(std::floor(lo.x / period_s(wrap)) * period_s(wrap),
                           std::floor(lo.y / period_t(wrap)) * period_t(wrap));
    for (glm::dvec2& c : q) c -= shift;
    lo -= shift;
    hi -= shift;
  }
  // Each part counts positively, whatever its winding: the weights are the
  // areas the footprint covers, so the result is a mean of texels.
  const std::vector<std::vector<glm::dvec2>> parts = footprint_parts(q);
  std::vector<double> part_area;
  double area = 0;
  for (const auto& part : parts) {
    double a = 0;
    for (size_t k = 0; k < part.size(); ++k) {
      const glm::dvec2 &u = part[k], &v = part[(k + 1) % part.size()];
      a += (u.x - lo.x) * (v.y - lo.y) - (v.x - lo.x) * (u.y - lo.y);
    }
    part_area.push_back(0.5 * a);
    area += 0.5 * std::abs(a);
  }
  const double extent = (hi.x - lo.x) + (hi.y - lo.y);
  if (!(area > 1e-12 * extent * extent)) {
    const glm::dvec2 c = 0.25 * (q[0] + q[1] + q[2] + q[3]);
    return sample_nearest(level_, c.x, c.y, wrap);
  }
  const double x_ref = std::floor(lo.x);  // F's origin: the box's left edge (small values)
  glm::dvec3 sum(0);
  for (size_t k = 0; k < parts.size(); ++k)
    if (part_area[k] != 0) sum += (part_area[k] > 0 ? 1.0 : -1.0) * boundary_integral(parts[k], x_ref, wrap);
  return sum / area;
}

}  // namespace clshade::ref
