// kernels/texture_lanes.h at both widths against the host in double: the
// polynomial atan2 against std::atan2 (worst error in radians and degrees,
// IEEE's signed zeros and NaN), and the computed mappings built on it against
// host/geometry/uv_mapping.h's (worst error in uv and in texels of a 2048²
// texture). Each check prints its worst case beside its tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "geometry/uv_mapping.h"
#include "support/texture_probe_harness.h"

using namespace clshade;
using namespace clshade::cl_runtime;
using clshade::testing::KernelCall;
using clshade::testing::output_buffer;
using clshade::testing::read_back;
using clshade::testing::texture_probe_program;
using clshade::testing::Worst;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct LaneCase {
  float y, x;
  glm::vec3 p;
  uint32_t mapping;
  int axis;
};

struct LaneResult {
  float atan_w1, atan_w8;
  glm::vec2 uv_w1, uv_w8;
};

// Runs probe_texture_lanes on the cases (a multiple of 8; one mapping per 8).
std::vector<LaneResult> run_lanes(const std::vector<LaneCase>& cases, const ClsObjectSpace& os) {
  static cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::vector<glm::vec4> in, in2;
  for (const LaneCase& c : cases) {
    in.push_back(glm::vec4(c.y, c.x, c.p.x, c.p.y));
    in2.push_back(glm::vec4(c.p.z, float(c.mapping), float(c.axis), 0));
  }
  const size_t n = cases.size();
  cl::Buffer out = output_buffer<glm::vec4>(n), out2 = output_buffer<glm::vec4>(n);
  KernelCall call(prog, "probe_texture_lanes");
  call.in(std::vector<ClsObjectSpace>{os}).in(in).in(in2).buffer(out).buffer(out2).count(n).run(n / 8);
  const auto a = read_back<glm::vec4>(out, n), b = read_back<glm::vec4>(out2, n);
  std::vector<LaneResult> r(n);
  for (size_t k = 0; k < n; ++k) r[k] = LaneResult{a[k].x, a[k].y, glm::vec2(a[k].z, a[k].w), glm::vec2(b[k].x, b[k].y)};
  return r;
}

ClsObjectSpace unit_object_space(const glm::dvec3& lo, const glm::dvec3& hi) {
  ObjectRange range;
  range.box_lo = lo;
  range.box_hi = hi;
  return make_object_space(Object{}, range);
}

}  // namespace

TEST(TextureLanes, PolynomialAtan2MatchesTheLibraryInDouble) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1, 1), expo(-30, 30);
  std::vector<LaneCase> cases;
  auto add = [&](float y, float x) { cases.push_back(LaneCase{y, x, glm::vec3(0), 1, 2}); };
  for (int k = 0; k < 40000; ++k) add(float(unit(rng)), float(unit(rng)));
  for (int k = 0; k < 20000; ++k)  // magnitudes 1e-30 … 1e30, independently
    add(float(std::copysign(std::pow(10.0, expo(rng)), unit(rng))),
        float(std::copysign(std::pow(10.0, expo(rng)), unit(rng))));
  for (float s : {1.0f, -1.0f}) {  // the axes and diagonals, where the octants meet
    add(0, s), add(s, 0), add(s, s), add(s, -s), add(s * 1e-38f, s), add(s, s * 1e-38f);
  }
  while (cases.size() % 8) add(0.5f, 0.25f);
  const auto got = run_lanes(cases, unit_object_space(glm::dvec3(-1), glm::dvec3(1)));
  Worst w1{"poly_atan2 width 1 vs std::atan2 (double), radians", 4e-7};
  Worst w8{"poly_atan2 width 8 vs std::atan2 (double), radians", 4e-7};
  for (size_t k = 0; k < cases.size(); ++k) {
    const double want = std::atan2(double(cases[k].y), double(cases[k].x));
    char at[96];
    std::snprintf(at, sizeof at, "atan2(%.9g, %.9g)", cases[k].y, cases[k].x);
    w1.add(std::abs(got[k].atan_w1 - want), at);
    w8.add(std::abs(got[k].atan_w8 - want), at);
  }
  std::printf("[info] worst atan2 error in degrees: width 1 %.3g, width 8 %.3g\n", w1.value * 180 / kPi,
              w8.value * 180 / kPi);
  EXPECT_TRUE(w1.ok());
  EXPECT_TRUE(w8.ok());
}

TEST(TextureLanes, Atan2KeepsIeeeSignsAndNaN) {
  const float nan = std::nanf("");
  const std::vector<LaneCase> cases{{0.0f, 0.0f, {}, 1, 2},   {-0.0f, 0.0f, {}, 1, 2}, {0.0f, -0.0f, {}, 1, 2},
                                    {-0.0f, -0.0f, {}, 1, 2}, {nan, 1.0f, {}, 1, 2},   {1.0f, nan, {}, 1, 2},
                                    {0.0f, -1.0f, {}, 1, 2},  {-0.0f, -1.0f, {}, 1, 2}};
  const auto got = run_lanes(cases, unit_object_space(glm::dvec3(-1), glm::dvec3(1)));
  for (size_t k = 0; k < 4; ++k) {
    const float want = std::atan2(cases[k].y, cases[k].x);
    for (float v : {got[k].atan_w1, got[k].atan_w8}) {
      EXPECT_EQ(std::signbit(v), std::signbit(want)) << k;
      EXPECT_NEAR(v, want, 1e-6) << k;  // ±0 or ±π (float π rounds up: 3.14159274)
    }
  }
  for (size_t k = 4; k < 6; ++k) EXPECT_TRUE(std::isnan(got[k].atan_w1) && std::isnan(got[k].atan_w8)) << k;
  EXPECT_NEAR(got[6].atan_w1, kPi, 1e-6);
  EXPECT_NEAR(got[7].atan_w8, -kPi, 1e-6);
}

TEST(TextureLanes, ComputedMappingsMatchTheHostInDouble) {
  std::mt19937 rng(10);
  const glm::dvec3 lo(-0.75, -1.25, -0.5), hi(1.25, 1.75, 0.5);  // the centre (0.25, 0.25, 0) exact in float
  std::uniform_real_distribution<double> x(-1.2, 1.4), y(-1.5, 1.7), z(-0.8, 1.0);
  const MappingBox box{lo, hi};
  struct Kind {
    UvMapping mapping;
    PlanarAxis axis;
    int cls_axis;
    const char* name;
  };
  const Kind kinds[] = {{UvMapping::Planar, PlanarAxis::Z, 2, "planar z"},
                        {UvMapping::Planar, PlanarAxis::Y, 1, "planar y"},
                        {UvMapping::Planar, PlanarAxis::X, 0, "planar x"},
                        {UvMapping::Cylindrical, PlanarAxis::Z, 2, "cylindrical"},
                        {UvMapping::Spherical, PlanarAxis::Z, 2, "spherical"}};
  const ClsObjectSpace os = unit_object_space(lo, hi);
  for (const Kind& kind : kinds) {
    std::vector<LaneCase> cases;
    for (int k = 0; k < 16000; ++k)
      cases.push_back(LaneCase{0, 1, glm::vec3(float(x(rng)), float(y(rng)), float(z(rng))),
                               uint32_t(kind.mapping), kind.cls_axis});
    const glm::vec3 c(box.centre());  // the poles and the axis, exactly
    for (float dy : {-1.0f, 0.0f, 1.0f}) cases.push_back(LaneCase{0, 1, c + glm::vec3(0, dy, 0), uint32_t(kind.mapping), kind.cls_axis});
    while (cases.size() % 8) cases.push_back(cases.front());
    const auto got = run_lanes(cases, os);
    // 2048 texels per unit of u or v: the bench's texture
    Worst w1{std::string(kind.name) + " width 1 vs host (double), uv", 2e-6};
    Worst w8{std::string(kind.name) + " width 8 vs host (double), uv", 2e-6};
    for (size_t k = 0; k < cases.size(); ++k) {
      const glm::dvec2 want = computed_uv(kind.mapping, kind.axis, box, glm::dvec3(cases[k].p));
      auto err = [&](glm::vec2 g) {
        double du = std::abs(g.x - want.x), dv = std::abs(g.y - want.y);
        if (kind.mapping != UvMapping::Planar) du = std::min(du, std::abs(1 - du));  // across the seam
        return std::max(du, dv);
      };
      char at[96];
      std::snprintf(at, sizeof at, "p (%.7g, %.7g, %.7g)", cases[k].p.x, cases[k].p.y, cases[k].p.z);
      w1.add(err(got[k].uv_w1), at);
      w8.add(err(got[k].uv_w8), at);
    }
    std::printf("[info] %s: worst %.3g texels (w1), %.3g texels (w8) of a 2048-texel texture\n", kind.name,
                w1.value * 2048, w8.value * 2048);
    EXPECT_TRUE(w1.ok());
    EXPECT_TRUE(w8.ok());
  }
}

// computed_uv_delta (the area filter's corners, tex_corner_change) against
// the host's mapping in double at both ends. Its error is stated in units
// of ε·m (ε = 2^-24, m the mapping's largest change along |dp|: |dp|/(π·ρ)
// for the angles, |dp|/extent for planar, or |Δ| where larger): relative to
// the change itself, so a footprint keeps its width to a few ε times its
// length. The difference of two float mappings, what the kernels formed
// before, is printed beside it: its error is ulp(v), whatever |dp|.
TEST(TextureLanes, MappingChangeMatchesTheHostWithoutCancellation) {
  static cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(11);
  const glm::dvec3 lo(-0.75, -1.25, -0.5), hi(1.25, 1.75, 0.5);
  const MappingBox box{lo, hi};
  const glm::dvec3 c = box.centre();
  std::uniform_real_distribution<double> x(-1.2, 1.4), y(-1.5, 1.7), z(-0.8, 1.0), unit(-1, 1), expo(-7, -0.5),
      thin(1, 5);
  struct Kind {
    UvMapping mapping;
    PlanarAxis axis;
    int cls_axis;
    const char* name;
  };
  const Kind kinds[] = {{UvMapping::Planar, PlanarAxis::Z, 2, "planar z"},
                        {UvMapping::Planar, PlanarAxis::Y, 1, "planar y"},
                        {UvMapping::Planar, PlanarAxis::X, 0, "planar x"},
                        {UvMapping::Cylindrical, PlanarAxis::Z, 2, "cylindrical"},
                        {UvMapping::Spherical, PlanarAxis::Z, 2, "spherical"}};
  const ClsObjectSpace os = unit_object_space(lo, hi);
  auto dir = [&] { return glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)) + glm::dvec3(1e-9)); };
  for (const Kind& kind : kinds) {
    std::vector<glm::vec3> p, dp;
    // random points and changes 1e-7 … 0.3 long in random directions
    for (int k = 0; k < 16000; ++k) {
      p.push_back(glm::vec3(float(x(rng)), float(y(rng)), float(z(rng))));
      dp.push_back(glm::vec3(dir() * std::pow(10.0, expo(rng))));
    }
    // long thin footprints: pairs of corners L·a ± w·b, L/w = 10 … 1e5, at
    // v ≈ 0.9 (q.y/r = sin(0.4π)) where the difference lost the most
    std::vector<size_t> pairs;
    for (int k = 0; k < 4000; ++k) {
      const double phi = 2 * kPi * (unit(rng) + 1) / 2, r = 0.3 + 0.4 * (unit(rng) + 1);
      const double el = kPi * (0.4 + 0.02 * unit(rng));
      const glm::dvec3 q(r * std::cos(el) * std::sin(phi), r * std::sin(el), r * std::cos(el) * std::cos(phi));
      const glm::dvec3 a = dir(), b = glm::normalize(glm::cross(a, dir()));
      const double L = std::pow(10.0, -2.5 + 2 * (unit(rng) + 1) / 2), w = L * std::pow(10.0, -thin(rng));
      pairs.push_back(p.size());
      for (double s : {1.0, -1.0}) {
        p.push_back(glm::vec3(c + q));
        dp.push_back(glm::vec3(L * a + s * w * b));
      }
    }
    while (p.size() % 8) p.push_back(p.front()), dp.push_back(dp.front());
    std::vector<glm::vec4> in, in2;
    for (size_t k = 0; k < p.size(); ++k) {
      in.push_back(glm::vec4(p[k], float(uint32_t(kind.mapping))));
      in2.push_back(glm::vec4(dp[k], float(kind.cls_axis)));
    }
    const size_t n = p.size();
    cl::Buffer out = output_buffer<glm::vec4>(n), out2 = output_buffer<glm::vec4>(n);
    KernelCall call(prog, "probe_uv_delta");
    call.in(std::vector<ClsObjectSpace>{os}).in(in).in(in2).buffer(out).buffer(out2).count(n).run(n / 8);
    const auto got = read_back<glm::vec4>(out, n), old = read_back<glm::vec4>(out2, n);
    std::vector<glm::dvec2> want(n);
    std::vector<double> scales(n);
    const double eps = std::ldexp(1.0, -24);
    Worst w1{std::string(kind.name) + " width 1 vs host (double), in ε·m", 8};
    Worst w8{std::string(kind.name) + " width 8 vs host (double), in ε·m", 8};
    double old_worst_all = 0;
    for (size_t k = 0; k < n; ++k) {
      const glm::dvec3 pk(p[k]), dk(dp[k]), q = pk - c;
      glm::dvec2 d = computed_uv(kind.mapping, kind.axis, box, pk + dk) - computed_uv(kind.mapping, kind.axis, box, pk);
      if (kind.mapping != UvMapping::Planar) d.x -= std::round(d.x);
      want[k] = d;
      const glm::dvec3 ext = hi - lo;
      const double m = kind.mapping == UvMapping::Planar ? glm::length(dk) / std::min({ext.x, ext.y, ext.z})
                                                         : glm::length(dk) / (kPi * std::hypot(q.x, q.z));
      const double scale = scales[k] = eps * std::max({m, std::abs(d.x), std::abs(d.y), 1e-300});
      auto err = [&](double gu, double gv) { return std::max(std::abs(gu - d.x), std::abs(gv - d.y)) / scale; };
      char at[160];
      std::snprintf(at, sizeof at, "p (%.7g, %.7g, %.7g) dp (%.3g, %.3g, %.3g)", p[k].x, p[k].y, p[k].z, dp[k].x,
                    dp[k].y, dp[k].z);
      w1.add(err(got[k].x, got[k].y), at);
      w8.add(err(got[k].z, got[k].w), at);
      old_worst_all = std::max(old_worst_all, err(old[k].x, old[k].y));
    }
    std::printf("[info] %s: the difference of two mappings (before) was off by up to %.3g ε·m\n", kind.name,
                old_worst_all);
    // the thin footprints' width (the two corners' difference) in ε·m of
    // the corners, and relative to the width itself beside the old way's
    Worst ww{std::string(kind.name) + " long thin footprints (L/w 10 … 1e5): width vs host, in ε·m", 16};
    double rel = 0, old_rel = 0;
    for (size_t k : pairs) {
      const glm::dvec2 w = want[k] - want[k + 1];
      const double width = std::max({std::abs(w.x), std::abs(w.y), 1e-300});
      const glm::dvec2 g(got[k].x - got[k + 1].x, got[k].y - got[k + 1].y);
      const glm::dvec2 o(old[k].x - old[k + 1].x, old[k].y - old[k + 1].y);
      const double e = std::max(std::abs(g.x - w.x), std::abs(g.y - w.y));
      ww.add(e / std::max(scales[k], scales[k + 1]), "pair at p " + std::to_string(k));
      rel = std::max(rel, e / width);
      old_rel = std::max(old_rel, std::max(std::abs(o.x - w.x), std::abs(o.y - w.y)) / width);
    }
    std::printf("[info] %s: thin footprints' width, worst error relative to it %.3g (difference of mappings: %.3g)\n",
                kind.name, rel, old_rel);
    EXPECT_TRUE(w1.ok());
    EXPECT_TRUE(w8.ok());
    EXPECT_TRUE(ww.ok());
  }
}
