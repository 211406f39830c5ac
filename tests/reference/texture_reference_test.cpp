// The reference's texture functions (SPEC §5, §6) against closed forms and
// independent computations: the MIP pyramid, each wrap mode and filter, the
// exact area filter, the LOD derivatives, Perlin's noise and the patterns,
// bump mapping. Each randomized check prints its worst error against its
// tolerance; devtex's kernel twins compare against these same functions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "geometry/uv_mapping.h"
#include "reference/bump.h"
#include "reference/mip_pyramid.h"
#include "reference/solid_noise.h"
#include "reference/texture_lod.h"
#include "reference/texture_sampler.h"
#include "scene/camera.h"

using namespace clshade;
using namespace clshade::ref;
using glm::dvec2;
using glm::dvec3;

namespace {

MipLevel make_level(int w, int h, const std::function<dvec3(int, int)>& f) {
  MipLevel l;
  l.width = w;
  l.height = h;
  for (int r = 0; r < h; ++r)
    for (int i = 0; i < w; ++i) l.texels.push_back(f(i, r));
  return l;
}

double max_abs(const dvec3& a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }

// The worst error of a randomized check, printed beside its tolerance.
struct Worst {
  const char* what;
  double tolerance;
  double worst = 0;
  void add(double e) { worst = std::max(worst, std::isnan(e) ? INFINITY : e); }
  ~Worst() { std::printf("[ worst    ] %s: %.3g (tolerance %.3g)\n", what, worst, tolerance); }
  void check() const { EXPECT_LE(worst, tolerance) << what; }
};

// SPEC §5's wrap, written independently of wrap_index with integer arithmetic.
long long wrap_closed(long long i, long long n, Wrap w) {
  switch (w) {
    case Wrap::Repeat: return ((i % n) + n) % n;
    case Wrap::Clamp: return std::clamp(i, 0LL, n - 1);
    case Wrap::Mirror: {
      const long long k = ((i % (2 * n)) + 2 * n) % (2 * n);
      return k < n ? k : 2 * n - 1 - k;
    }
  }
  return 0;
}

const Wrap kWraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};

// ------------------------------------------------------------ MIP pyramid --

TEST(MipPyramid, LevelSizesFollowSpec) {
  const MipPyramid p = build_mip_pyramid(make_level(5, 3, [](int, int) { return dvec3(1); }));
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ(p.levels[1].width, 2);
  EXPECT_EQ(p.levels[1].height, 1);
  EXPECT_EQ(p.levels[2].width, 1);
  EXPECT_EQ(p.levels[2].height, 1);
  const MipPyramid q = build_mip_pyramid(make_level(256, 1, [](int, int) { return dvec3(1); }));
  EXPECT_EQ(q.levels.size(), 9u);  // 256, 128, …, 1 wide, all 1 high
  for (const MipLevel& l : q.levels) EXPECT_EQ(l.height, 1);
}

TEST(MipPyramid, ConstantStaysConstant) {
  Worst worst{"constant texture, every level of 37x23", 1e-15};
  const MipPyramid p = build_mip_pyramid(make_level(37, 23, [](int, int) { return dvec3(0.25, 0.5, 0.75); }));
  for (const MipLevel& l : p.levels)
    for (const dvec3& t : l.texels) worst.add(max_abs(t - dvec3(0.25, 0.5, 0.75)));
  worst.check();
}

TEST(MipPyramid, PowerOfTwoRampIsTheRampAtFootprintCentres) {
  // T(i, r) = (i + ½, r + ½, 0) in level-0 texels: level k's texel i is the
  // mean over [i·2^k, (i+1)·2^k), i.e. (i + ½)·2^k.
  Worst worst{"ramp 64x16, level k texel = (i + 1/2) 2^k", 1e-12};
  const MipPyramid p = build_mip_pyramid(make_level(64, 16, [](int i, int r) { return dvec3(i + 0.5, r + 0.5, 0); }));
  for (size_t k = 0; k < p.levels.size(); ++k) {
    const MipLevel& l = p.levels[k];
    const double fx = 64.0 / l.width, fy = 16.0 / l.height;
    for (int r = 0; r < l.height; ++r)
      for (int i = 0; i < l.width; ++i) worst.add(max_abs(l.at(i, r) - dvec3((i + 0.5) * fx, (r + 0.5) * fy, 0)));
  }
  worst.check();
}

TEST(MipPyramid, OddSizeFiveByThreeByHand) {
  // 5 → 2 texels of 2.5: weights (0.4, 0.4, 0.2) and (0.2, 0.4, 0.4); 3 → 1: ⅓ each.
  const MipPyramid p = build_mip_pyramid(make_level(5, 3, [](int i, int r) { return dvec3(i + 10.0 * r, 0, 0); }));
  EXPECT_NEAR(p.levels[1].at(0, 0).x, 0.8 + 10, 1e-13);
  EXPECT_NEAR(p.levels[1].at(1, 0).x, 3.2 + 10, 1e-13);
  EXPECT_NEAR(p.levels[2].at(0, 0).x, 12.0, 1e-13);
  const AxisWeights w = footprint_weights(1, 5, 2);
  ASSERT_EQ(w.first, 2);
  ASSERT_EQ(w.weights.size(), 3u);
  EXPECT_DOUBLE_EQ(w.weights[0], 0.2);
  EXPECT_DOUBLE_EQ(w.weights[1], 0.4);
  EXPECT_DOUBLE_EQ(w.weights[2], 0.4);
}

TEST(MipPyramid, OneByNKeepsTheMeanOfEveryFootprint) {
  // 1×7 → 1×3 (footprints of 7/3 texels) → 1×1.
  const MipPyramid p = build_mip_pyramid(make_level(1, 7, [](int, int r) { return dvec3(r * r, 0, 0); }));
  ASSERT_EQ(p.levels.size(), 3u);
  // Texel 0 over [0, 7/3): 0, 1 and ⅓ of 4 → (0 + 1 + 4/3)·3/7.
  EXPECT_NEAR(p.levels[1].at(0, 0).x, (1 + 4.0 / 3) * 3 / 7, 1e-13);
  // Texel 1 over [7/3, 14/3): ⅔ of 4, 9, ⅔ of 16.
  EXPECT_NEAR(p.levels[1].at(0, 1).x, (8.0 / 3 + 9 + 32.0 / 3) * 3 / 7, 1e-13);
  EXPECT_NEAR(p.levels[2].at(0, 0).x, (0 + 1 + 4 + 9 + 16 + 25 + 36) / 7.0, 1e-12);
}

TEST(MipPyramid, CheckerboardAveragesToHalf) {
  const MipPyramid p = build_mip_pyramid(make_level(32, 32, [](int i, int r) { return dvec3((i + r) % 2); }));
  for (size_t k = 1; k < p.levels.size(); ++k)
    for (const dvec3& t : p.levels[k].texels) EXPECT_NEAR(t.x, 0.5, 1e-15);
  // 3×3 (five 1s, four 0s) → 1×1: its mean.
  const MipPyramid q = build_mip_pyramid(make_level(3, 3, [](int i, int r) { return dvec3((i + r + 1) % 2); }));
  EXPECT_NEAR(q.mean().x, 5.0 / 9, 1e-15);
}

TEST(MipPyramid, EveryLevelKeepsTheMeanForOddSizes) {
  // Footprints tile their parent, so every level's mean is level 0's.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  Worst worst{"level means vs level 0's mean, random sizes up to 67", 1e-13};
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + int(rng() % 67), h = 1 + int(rng() % 67);
    const MipPyramid p = build_mip_pyramid(make_level(w, h, [&](int, int) { return dvec3(U(rng), U(rng), U(rng)); }));
    auto mean = [](const MipLevel& l) {
      dvec3 s(0);
      for (const dvec3& t : l.texels) s += t;
      return s / double(l.texels.size());
    };
    const dvec3 m0 = mean(p.levels[0]);
    for (const MipLevel& l : p.levels) worst.add(max_abs(mean(l) - m0));
  }
  worst.check();
}

// ---------------------------------------------------------------- filters --

TEST(TextureSampler, NearestAtRandomCentresEdgesNegativeAndHuge) {
  const int W = 7, H = 5;
  const MipLevel l = make_level(W, H, [](int i, int r) { return dvec3(i, r, i + 100 * r); });
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-40, 40);
  std::uniform_int_distribution<long long> I(-1000000, 1000000);
  size_t checked = 0;
  for (Wrap wrap : kWraps)
    for (int n = 0; n < 4000; ++n) {
      double s, t;
      switch (n % 4) {
        case 0: s = U(rng); t = U(rng); break;                                 // anywhere
        case 1: s = double(I(rng)) + 0.5; t = double(I(rng)) + 0.5; break;     // texel centres
        case 2: s = double(I(rng)); t = double(I(rng)); break;                 // texel edges
        default: s = double(I(rng)) * 1e6 + 0.25; t = -double(I(rng)) * 1e5; break;  // huge
      }
      const dvec3 got = sample_nearest(l, s, t, wrap);
      const long long i = wrap_closed((long long)std::floor(s), W, wrap), r = wrap_closed((long long)std::floor(t), H, wrap);
      ASSERT_EQ(got, dvec3(i, r, i + 100 * r)) << "s " << s << " t " << t;
      ++checked;
    }
  EXPECT_EQ(checked, 12000u);
}

TEST(TextureSampler, BilinearOfARampIsTheClampedRamp) {
  // Texels (i, r) = a·i + b·r + c: bilinear with clamp is a·clamp(s − ½, 0, W − 1) + … exactly.
  const int W = 9, H = 4;
  const MipLevel l = make_level(W, H, [](int i, int r) { return dvec3(0.5 * i + 0.25 * r + 1, i, r); });
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-20, 30);
  Worst worst{"bilinear of a ramp (clamp) vs closed form", 1e-13};
  for (int n = 0; n < 5000; ++n) {
    double s = U(rng), t = U(rng);
    if (n % 3 == 0) s = std::round(s) + 0.5;  // exact centres
    if (n % 5 == 0) t = std::round(t);         // edges
    const double x = std::clamp(s - 0.5, 0.0, W - 1.0), y = std::clamp(t - 0.5, 0.0, H - 1.0);
    worst.add(max_abs(sample_bilinear(l, s, t, Wrap::Clamp) - dvec3(0.5 * x + 0.25 * y + 1, x, y)));
  }
  worst.check();
}

TEST(TextureSampler, BilinearRepeatIsPeriodicAndMirrorIsSymmetric) {
  const int W = 6, H = 5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1), S(-50, 50);
  const MipLevel l = make_level(W, H, [&](int, int) { return dvec3(U(rng), U(rng), U(rng)); });
  Worst periodic{"bilinear repeat: T(s + kW, t + mH) vs T(s, t)", 1e-12};
  Worst mirror{"bilinear mirror: T(-s, t), T(2W - s, t) vs T(s, t)", 1e-12};
  Worst centres{"bilinear at texel centres vs the texel", 1e-15};
  for (int n = 0; n < 5000; ++n) {
    const double s = S(rng), t = S(rng);
    const double k = std::round(S(rng)) * W, m = std::round(S(rng)) * H;
    periodic.add(max_abs(sample_bilinear(l, s + k, t + m, Wrap::Repeat) - sample_bilinear(l, s, t, Wrap::Repeat)));
    const dvec3 here = sample_bilinear(l, s, t, Wrap::Mirror);
    mirror.add(max_abs(sample_bilinear(l, -s, t, Wrap::Mirror) - here));
    mirror.add(max_abs(sample_bilinear(l, 2.0 * W - s, t, Wrap::Mirror) - here));
    const long long i = (long long)std::floor(s), r = (long long)std::floor(t);
    for (Wrap w : kWraps)
      centres.add(max_abs(sample_bilinear(l, i + 0.5, r + 0.5, w) - l.at(int(wrap_closed(i, W, w)), int(wrap_closed(r, H, w)))));
  }
  periodic.check();
  mirror.check();
  centres.check();
}

TEST(TextureSampler, TrilinearBlendsLevelsByLambda) {
  // A 1-texel checkerboard: level 0 is 0/1, every coarser level 0.5.
  const MipPyramid p = build_mip_pyramid(make_level(16, 16, [](int i, int r) { return dvec3((i + r) % 2); }));
  const dvec2 white((1 + 0.5) / 16, (0 + 0.5) / 16);  // texel (1, 0) = 1
  EXPECT_DOUBLE_EQ(sample_trilinear(p, white, -3, Wrap::Repeat).x, 1.0);
  EXPECT_DOUBLE_EQ(sample_trilinear(p, white, 0, Wrap::Repeat).x, 1.0);
  EXPECT_NEAR(sample_trilinear(p, white, 0.3, Wrap::Repeat).x, 0.7 * 1 + 0.3 * 0.5, 1e-15);
  EXPECT_NEAR(sample_trilinear(p, white, 2.5, Wrap::Repeat).x, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(sample_trilinear(p, white, 4, Wrap::Repeat).x, 0.5);
  EXPECT_DOUBLE_EQ(sample_trilinear(p, white, 1e300, Wrap::Repeat).x, 0.5);
  EXPECT_DOUBLE_EQ(sample_trilinear(p, white, NAN, Wrap::Repeat).x, 0.5);
  // Between two levels of a ramp, the blend is linear in λ's fraction.
  const MipPyramid q = build_mip_pyramid(make_level(8, 8, [](int i, int) { return dvec3(i + 0.5); }));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0, 1), L(0, 3);
  Worst worst{"trilinear vs (1 - f) level k + f level k+1", 1e-14};
  for (int n = 0; n < 2000; ++n) {
    const dvec2 uv(U(rng), U(rng));
    const double lambda = L(rng);
    const int k = int(std::floor(lambda));
    const double f = lambda - k;
    const dvec3 expect = (1 - f) * sample_level_uv(q, k, uv, Wrap::Mirror) + f * sample_level_uv(q, k + 1, uv, Wrap::Mirror);
    worst.add(max_abs(sample_trilinear(q, uv, lambda, Wrap::Mirror) - expect));
  }
  worst.check();
}

// The area filter against clipping each texel cell (Sutherland–Hodgman), an
// independent computation of the same integral for a convex footprint.
double polygon_area(const std::vector<dvec2>& p) {
  double a = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const dvec2 &u = p[k], &v = p[(k + 1) % p.size()];
    a += u.x * v.y - v.x * u.y;
  }
  return 0.5 * a;
}
std::vector<dvec2> clip_half(const std::vector<dvec2>& in, int axis, double bound, bool keep_below) {
  std::vector<dvec2> out;
  auto inside = [&](const dvec2& p) { return keep_below ? p[axis] <= bound : p[axis] >= bound; };
  for (size_t k = 0; k < in.size(); ++k) {
    const dvec2 &a = in[k], &b = in[(k + 1) % in.size()];
    if (inside(a)) out.push_back(a);
    if (inside(a) != inside(b)) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
  }
  return out;
}
dvec3 brute_area_mean(const MipLevel& l, const std::array<dvec2, 4>& quad, Wrap wrap) {
  std::vector<dvec2> poly(quad.begin(), quad.end());
  dvec2 lo = quad[0], hi = quad[0];
  for (const dvec2& c : quad) {
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }
  dvec3 sum(0);
  for (double r = std::floor(lo.y); r < hi.y; ++r)
    for (double i = std::floor(lo.x); i < hi.x; ++i) {
      std::vector<dvec2> c = clip_half(poly, 0, i, false);
      c = clip_half(c, 0, i + 1, true);
      c = clip_half(c, 1, r, false);
      c = clip_half(c, 1, r + 1, true);
      if (c.size() < 3) continue;
      sum += polygon_area(c) * l.at(int(wrap_closed((long long)i, l.width, wrap)), int(wrap_closed((long long)r, l.height, wrap)));
    }
  return sum / polygon_area(poly);
}

TEST(AreaFilter, MatchesCellClippingOnRandomConvexQuads) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1), C(-30, 30), R(0.01, 12), A(0, 2 * M_PI);
  const MipLevel l = make_level(13, 9, [&](int, int) { return dvec3(U(rng), U(rng), U(rng)); });
  const AreaFilter filter(l);
  Worst worst{"area filter vs per-cell clipping, random convex quads (rounding grows as extent²/area)", 1e-10};
  for (int n = 0; n < 3000; ++n) {
    // A convex quad: four points on an ellipse at increasing angles, either winding.
    const dvec2 c(C(rng), C(rng));
    const double rx = R(rng), ry = R(rng);
    std::array<double, 4> ang{A(rng), A(rng), A(rng), A(rng)};
    std::sort(ang.begin(), ang.end());
    std::array<dvec2, 4> quad;
    for (int k = 0; k < 4; ++k) quad[size_t(k)] = c + dvec2(rx * std::cos(ang[size_t(k)]), ry * std::sin(ang[size_t(k)]));
    if (n % 2) std::reverse(quad.begin(), quad.end());
    if (std::abs(polygon_area({quad.begin(), quad.end()})) < 1e-3) continue;
    const Wrap wrap = kWraps[n % 3];
    worst.add(max_abs(filter.mean(quad, wrap) - brute_area_mean(l, quad, wrap)) );
  }
  worst.check();
}

TEST(AreaFilter, ClosedFormsConstantRectanglesAndSymmetry) {
  const MipLevel flat = make_level(4, 4, [](int, int) { return dvec3(0.3); });
  const AreaFilter f_flat(flat);
  EXPECT_NEAR(f_flat.mean({dvec2(-3.3, 1.1), dvec2(7.2, -0.4), dvec2(9.9, 6.5), dvec2(0.2, 8.8)}, Wrap::Mirror).x, 0.3, 1e-14);
  // A ramp T(i) = i + ½ over [x0, x1] × [0, 1]: ∫ staircase / (x1 − x0),
  // with ∫_0^x (⌊ξ⌋ + ½) dξ = n²/2 + (x − n)(n + ½), n = ⌊x⌋.
  const MipLevel ramp = make_level(64, 1, [](int i, int) { return dvec3(i + 0.5); });
  const AreaFilter f_ramp(ramp);
  auto G = [](double x) {
    const double n = std::floor(x);
    return n * n / 2 + (x - n) * (n + 0.5);
  };
  for (auto [x0, x1] : {std::pair{0.0, 64.0}, {3.25, 3.75}, {1.1, 40.9}, {10.0, 11.0}}) {
    const double expect = (G(x1) - G(x0)) / (x1 - x0);
    EXPECT_NEAR(f_ramp.mean({dvec2(x0, 0), dvec2(x1, 0), dvec2(x1, 1), dvec2(x0, 1)}, Wrap::Clamp).x, expect, 1e-12);
  }
  // A 45° square centred on a corner of a 2×2 checkerboard covers each colour equally.
  const MipLevel checker = make_level(2, 2, [](int i, int r) { return dvec3((i + r) % 2); });
  const AreaFilter f_checker(checker);
  EXPECT_NEAR(f_checker.mean({dvec2(1, 0.2), dvec2(1.8, 1), dvec2(1, 1.8), dvec2(0.2, 1)}, Wrap::Repeat).x, 0.5, 1e-14);
  // A quad covering exactly whole periods gives the texture's mean.
  EXPECT_NEAR(f_checker.mean({dvec2(-4, -2), dvec2(6, -2), dvec2(6, 4), dvec2(-4, 4)}, Wrap::Repeat).x, 0.5, 1e-14);
  // No area: the texel under it; a non-finite corner: the mean.
  EXPECT_EQ(f_checker.mean({dvec2(1.5, 0.5), dvec2(1.5, 0.5), dvec2(1.5, 0.5), dvec2(1.5, 0.5)}, Wrap::Repeat).x, 1.0);
  EXPECT_NEAR(f_checker.mean({dvec2(INFINITY, 0), dvec2(1, 0), dvec2(1, 1), dvec2(0, 1)}, Wrap::Repeat).x, 0.5, 1e-15);
}

// A self-intersecting footprint (two opposite edges cross: a computed
// mapping bending a thin footprint) covers its two triangles, each counted
// positively: a mean of texels. With winding numbers the parts cancel; on the
// textured armadillo that gave means up to 18 from texels in [0, 1].
TEST(AreaFilter, SelfIntersectingFootprintIsTheAreaItCovers) {
  // Texels 0 left of s = 4, 1 right of it. Edges 0–1 and 2–3 cross at (3, 1.1/3):
  // the left triangle (area 0.2) lies on 0, the right one (0.8) has 0.75 on 1.
  const MipLevel half = make_level(8, 1, [](int i, int) { return dvec3(i < 4 ? 0 : 1); });
  const AreaFilter f_half(half);
  const std::array<dvec2, 4> bow{dvec2(1, 0.1), dvec2(7, 0.9), dvec2(7, 0.5), dvec2(1, 0.3)};
  const auto parts = footprint_parts(bow);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_NEAR(parts[0][1].x, 3.0, 1e-14);
  EXPECT_NEAR(parts[0][1].y, 1.1 / 3, 1e-14);
  EXPECT_NEAR(std::abs(polygon_area(parts[0])) + std::abs(polygon_area(parts[1])), 1.0, 1e-14);
  for (Wrap wrap : kWraps) EXPECT_NEAR(f_half.mean(bow, wrap).x, 0.75, 1e-14) << int(wrap);  // winding numbers: 0.75 / 0.6
  std::array<dvec2, 4> other = bow;  // the other pair of edges crossing: the same footprint from corner 1
  std::rotate(other.begin(), other.begin() + 1, other.end());
  EXPECT_EQ(footprint_parts(other).size(), 2u);
  EXPECT_NEAR(f_half.mean(other, Wrap::Clamp).x, 0.75, 1e-14);
  // A simple quadrilateral, convex or not, is its own single part.
  EXPECT_EQ(footprint_parts({dvec2(0, 0), dvec2(4, 0), dvec2(1, 1), dvec2(0, 4)}).size(), 1u);

  // Random bow-ties (a convex quad with two corners swapped), thin ones
  // too: within the texels' range, and the parts' integrals by clipping.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(0, 1), C(-20, 20), R(0.01, 10), A(0, 2 * M_PI);
  const MipLevel l = make_level(13, 9, [&](int, int) { return dvec3(U(rng), U(rng), U(rng)); });
  const AreaFilter filter(l);
  Worst worst{"area filter, self-intersecting quads vs per-part cell clipping", 1e-10};
  int outside = 0, tested = 0;
  for (int n = 0; n < 3000; ++n) {
    const dvec2 c(C(rng), C(rng));
    const double rx = R(rng), ry = R(rng) * (n % 3 == 0 ? 0.01 : 1.0);
    std::array<double, 4> ang{A(rng), A(rng), A(rng), A(rng)};
    std::sort(ang.begin(), ang.end());
    std::array<dvec2, 4> quad;
    for (int k = 0; k < 4; ++k) quad[size_t(k)] = c + dvec2(rx * std::cos(ang[size_t(k)]), ry * std::sin(ang[size_t(k)]));
    std::swap(quad[1], quad[2]);
    const auto p = footprint_parts(quad);
    ASSERT_EQ(p.size(), 2u);
    const double a0 = std::abs(polygon_area(p[0])), a1 = std::abs(polygon_area(p[1]));
    if (a0 + a1 < 1e-3) continue;
    const Wrap wrap = kWraps[n % 3];
    auto part_integral = [&](const std::vector<dvec2>& part, double a) {
      return a == 0 ? dvec3(0) : brute_area_mean(l, {part[0], part[1], part[2], part[2]}, wrap) * a;
    };
    const dvec3 got = filter.mean(quad, wrap);
    worst.add(max_abs(got - (part_integral(p[0], a0) + part_integral(p[1], a1)) / (a0 + a1)));
    ++tested;
    for (int k = 0; k < 3; ++k) outside += got[k] < -1e-12 || got[k] > 1 + 1e-12;
  }
  worst.check();
  EXPECT_GT(tested, 2500);
  EXPECT_EQ(outside, 0);
}

TEST(AreaFilter, FarCoordinatesKeepTheirPrecision) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> U(0, 1);
  const MipLevel l = make_level(8, 8, [&](int, int) { return dvec3(U(rng)); });
  const AreaFilter filter(l);
  const std::array<dvec2, 4> near{dvec2(1.3, 2.1), dvec2(3.9, 1.7), dvec2(4.4, 5.2), dvec2(0.8, 4.4)};
  for (Wrap wrap : {Wrap::Repeat, Wrap::Mirror}) {
    const double period = wrap == Wrap::Mirror ? 16 : 8;
    std::array<dvec2, 4> far = near;
    for (dvec2& c : far) c += dvec2(period * 1e6 * 8, -period * 3e6 * 8);  // uv ≈ 1e7 periods away
    EXPECT_NEAR(filter.mean(far, wrap).x, filter.mean(near, wrap).x, 1e-8);
  }
}

// -------------------------------------------------------------------- LOD --

TEST(TextureLod, FrontalAndTiltedPlanesMatchTheClosedForm) {
  // Camera at the origin looking down −z; a plane through (0, 0, −d) tilted
  // by θ about x; uv = world position / side on it, a T-texel texture.
  // At the image centre: s_x = T·d·k/side, t_y = T·d·k/(side·cos θ), with k
  // = 2 tan(fovy/2)/H world units per pixel at distance 1 (square pixels).
  const int W = 320, H = 240, T = 256;
  Scene scene;
  scene.camera.eye = dvec3(0);
  scene.camera.target = dvec3(0, 0, -1);
  scene.camera.fovy = 50;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const double k = 2 * std::tan(glm::radians(50.0) / 2) / H;
  Worst worst{"lambda on planes at known distances and angles", 1e-9};
  for (double d : {0.5, 2.0, 10.0, 137.0})
    for (double theta_deg : {0.0, 30.0, 60.0, 80.0, 89.0}) {
      const double th = glm::radians(theta_deg), side = 3.0;
      const dvec3 origin(0, 0, -d), ex(1, 0, 0), ey(0, std::cos(th), -std::sin(th));
      const std::array<dvec3, 3> P{origin, origin + ex, origin + ey};  // a = x, b = along ey
      const WeightDerivatives w = plane_weight_derivatives(m.view_projection, P, dvec2(0), W, H);
      ASSERT_TRUE(w.finite);
      // uv = (a, b)/side; s = u·T.
      const dvec2 st_dx = w.d_dx * (double(T) / side), st_dy = w.d_dy * (double(T) / side);
      const double expect = std::log2(T * d * k / (side * std::cos(th)));
      worst.add(std::abs(lod_lambda(st_dx, st_dy) - expect));
      EXPECT_NEAR(st_dx.x, T * d * k / side, 1e-9 * T * d * k / side);
      EXPECT_NEAR(std::abs(st_dy.y), T * d * k / (side * std::cos(th)), 1e-9 * T * d * k / (side * std::cos(th)));
    }
  worst.check();
  // Edge-on: no finite derivatives.
  const std::array<dvec3, 3> edge_on{dvec3(0, 0, -2), dvec3(1, 0, -2), dvec3(0, 0, -3)};
  EXPECT_FALSE(plane_weight_derivatives(m.view_projection, edge_on, dvec2(0), W, H).finite);
  // Orthographic: independent of distance, height/H per pixel.
  scene.camera.projection = Projection::Orthographic;
  scene.camera.height = 4;
  const CameraMatrices o = camera_matrices(scene.camera, W, H);
  for (double d : {1.0, 50.0}) {
    const std::array<dvec3, 3> P{dvec3(0, 0, -d), dvec3(1, 0, -d), dvec3(0, 1, -d)};
    const WeightDerivatives w = plane_weight_derivatives(o.view_projection, P, dvec2(0.2, 0.3), W, H);
    EXPECT_NEAR(w.d_dx.x, 4.0 / H, 1e-12);
    EXPECT_NEAR(w.d_dy.y, -4.0 / H, 1e-12);
  }
  EXPECT_EQ(lod_lambda(dvec2(0), dvec2(0)), -INFINITY);
  EXPECT_EQ(lod_lambda(dvec2(INFINITY, 0), dvec2(0)), INFINITY);
  EXPECT_DOUBLE_EQ(lod_lambda(dvec2(3, 4), dvec2(0, 2)), std::log2(5.0));
}

TEST(TextureLod, DerivativesMatchFiniteDifferencesOfTheRayHit) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(-1, 1), Wt(0.1, 0.8);
  Scene scene;
  scene.camera.eye = dvec3(0.3, 1.2, 5);
  scene.camera.fovy = 40;
  const int W = 200, H = 150;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  Worst worst{"plane weight derivatives vs central differences of plane_weights_at", 1e-6};
  Worst screen{"screen weights: derivatives vs differences", 1e-9};
  for (int n = 0; n < 500; ++n) {
    const std::array<dvec3, 3> P{dvec3(U(rng), U(rng), U(rng)), dvec3(U(rng), U(rng), U(rng)), dvec3(U(rng), U(rng), U(rng))};
    const dvec2 ab(Wt(rng) * 0.5, Wt(rng) * 0.5);
    const dvec3 X = P[0] + ab.x * (P[1] - P[0]) + ab.y * (P[2] - P[0]);
    const glm::dvec4 c = m.view_projection * glm::dvec4(X, 1);
    const dvec2 pix((c.x / c.w + 1) * 0.5 * W, (1 - c.y / c.w) * 0.5 * H);
    const WeightDerivatives w = plane_weight_derivatives(m.view_projection, P, ab, W, H);
    if (!w.finite) continue;
    const double h = 1e-4;
    auto at = [&](dvec2 q) { return plane_weights_at(m, P, q, W, H); };
    const auto xp = at(pix + dvec2(h, 0)), xm = at(pix - dvec2(h, 0)), yp = at(pix + dvec2(0, h)), ym = at(pix - dvec2(0, h));
    if (!xp || !xm || !yp || !ym) continue;
    const double scale = 1 + glm::length(w.d_dx) + glm::length(w.d_dy);
    worst.add(glm::length((*xp - *xm) / (2 * h) - w.d_dx) / scale);
    worst.add(glm::length((*yp - *ym) / (2 * h) - w.d_dy) / scale);
    const auto ctr = at(pix);
    if (ctr) worst.add(glm::length(*ctr - ab));
    std::array<glm::dvec4, 3> clip;
    for (int k = 0; k < 3; ++k) clip[size_t(k)] = m.view_projection * glm::dvec4(P[size_t(k)], 1);
    if (clip[0].w <= 0 || clip[1].w <= 0 || clip[2].w <= 0) continue;
    const WeightDerivatives s = screen_weight_derivatives(clip, W, H);
    if (!s.finite) continue;
    const dvec2 s0 = screen_weights_at(clip, pix, W, H);
    screen.add(glm::length(screen_weights_at(clip, pix + dvec2(1, 0), W, H) - s0 - s.d_dx) / (1 + glm::length(s.d_dx)));
    screen.add(glm::length(screen_weights_at(clip, pix + dvec2(0, 1), W, H) - s0 - s.d_dy) / (1 + glm::length(s.d_dy)));
  }
  worst.check();
  screen.check();
}

TEST(TextureLod, MappingJacobiansMatchFiniteDifferences) {
  const MappingBox box{dvec3(-1, -2, -0.5), dvec3(3, 1, 1.5)};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3, 3);
  Worst worst{"mapping Jacobian vs central differences (planar x/y/z, cylindrical, spherical)", 1e-6};
  const std::pair<UvMapping, PlanarAxis> kinds[] = {{UvMapping::Planar, PlanarAxis::X}, {UvMapping::Planar, PlanarAxis::Y},
                                                    {UvMapping::Planar, PlanarAxis::Z}, {UvMapping::Cylindrical, PlanarAxis::Z},
                                                    {UvMapping::Spherical, PlanarAxis::Z}};
  for (auto [mapping, axis] : kinds)
    for (int n = 0; n < 1000; ++n) {
      const dvec3 p(U(rng), U(rng), U(rng));
      const dvec3 d = p - box.centre();
      if (d.x * d.x + d.z * d.z < 0.01 || (std::abs(d.x) < 0.05 && d.z < 0)) continue;  // off the axis and the seam
      const MappingJacobian J = mapping_jacobian(mapping, axis, box, p);
      ASSERT_FALSE(J.infinite);
      const double h = 1e-5;
      for (int a = 0; a < 3; ++a) {
        dvec3 e(0);
        e[a] = h;
        const dvec2 diff = (computed_uv(mapping, axis, box, p + e) - computed_uv(mapping, axis, box, p - e)) / (2 * h);
        worst.add(std::abs(diff.x - J.du[a]) / (1 + std::abs(J.du[a])));
        worst.add(std::abs(diff.y - J.dv[a]) / (1 + std::abs(J.dv[a])));
      }
    }
  worst.check();
  EXPECT_TRUE(mapping_jacobian(UvMapping::Spherical, PlanarAxis::Z, box, box.centre() + dvec3(0, 0.4, 0)).infinite);
  EXPECT_TRUE(mapping_jacobian(UvMapping::Cylindrical, PlanarAxis::Z, box, box.centre() + dvec3(0, -0.7, 0)).infinite);
}

// ------------------------------------------------------------------ noise --

TEST(SolidNoise, PerlinReferenceValueLatticeZerosAndRange) {
  EXPECT_NEAR(perlin_noise(dvec3(3.14, 42, 7)), 0.13691995878400012, 1e-16);
  std::set<int> entries(perlin_permutation(), perlin_permutation() + 256);
  EXPECT_EQ(entries.size(), 256u);
  EXPECT_EQ(*entries.begin(), 0);
  EXPECT_EQ(*entries.rbegin(), 255);
  std::mt19937 rng(10);
  std::uniform_int_distribution<int> I(-100000, 100000);
  for (int n = 0; n < 2000; ++n) EXPECT_EQ(perlin_noise(dvec3(I(rng), I(rng), I(rng))), 0.0);
  std::uniform_real_distribution<double> U(-300, 300);
  double lo = 0, hi = 0;
  for (int n = 0; n < 20000; ++n) {
    const double v = perlin_noise(dvec3(U(rng), U(rng), U(rng)));
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, -1.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(lo, -0.5);  // it does vary
  EXPECT_GT(hi, 0.5);
  // Period 256 in every axis (the table is indexed & 255).
  for (int n = 0; n < 200; ++n) {
    const dvec3 p(U(rng), U(rng), U(rng));
    EXPECT_NEAR(perlin_noise(p + dvec3(256, -512, 768)), perlin_noise(p), 1e-11);
  }
}

TEST(SolidNoise, TurbulenceAndPatternsFollowTheirFormulas) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-5, 5);
  SolidTexture s;
  s.colors[0] = dvec3(0.1, 0.2, 0.3);
  s.colors[1] = dvec3(0.9, 0.8, 0.7);
  s.frequency = 2.5;
  s.turbulence = 1.5;
  s.octaves = 4;
  for (int n = 0; n < 1000; ++n) {
    const dvec3 p(U(rng), U(rng), U(rng));
    const dvec3 fp = 2.5 * p;
    double turb = 0;
    for (int k = 0; k < 4; ++k) turb += std::abs(perlin_noise(std::pow(2.0, k) * fp)) / std::pow(2.0, k);
    ASSERT_NEAR(turbulence(fp, 4), turb, 1e-15);
    s.pattern = SolidPattern::Marble;
    ASSERT_NEAR(solid_blend(s, p), 0.5 * (1 + std::sin(2.5 * p.x + 1.5 * turb)), 1e-14);
    s.pattern = SolidPattern::Wood;
    const double r = 2.5 * std::sqrt(p.x * p.x + p.z * p.z) + 1.5 * perlin_noise(fp);
    ASSERT_NEAR(solid_blend(s, p), r - std::floor(r), 1e-14);
    s.pattern = SolidPattern::Noise;
    ASSERT_NEAR(solid_blend(s, p), 0.5 * (1 + perlin_noise(fp)), 1e-15);
    s.pattern = SolidPattern::Turbulence;
    ASSERT_NEAR(solid_blend(s, p), std::min(1.0, turb), 1e-15);
    const double t = solid_blend(s, p);
    ASSERT_LT(max_abs(solid_color(s, p) - ((1 - t) * s.colors[0] + t * s.colors[1])), 1e-15);
  }
}

// ------------------------------------------------------------------- bump --

TEST(Bump, LinearRampOnAPlaneGivesTheHeightFieldNormal) {
  // Height texels (i + ½)/W·a along u: bilinear (clamp) away from the edges
  // is a·u exactly, so Bu = scale·a, Bv = 0, and the plane z = 0 with
  // uv = (x, y) gets N′ = normalize(−Bu, −Bv, 1).
  const int W = 32, H = 16;
  const MipLevel h = make_level(W, H, [](int i, int r) { return dvec3(0.5 * (i + 0.5) / W + 0.25 * (r + 0.5) / H); });
  const std::array<dvec3, 3> p{dvec3(0, 0, 0), dvec3(2, 0, 0), dvec3(0, 2, 0)};
  const TriangleTangents t = triangle_tangents(p, {dvec2(0, 0), dvec2(2, 0), dvec2(0, 2)});
  ASSERT_FALSE(t.singular);
  EXPECT_NEAR(glm::length(t.Pu - dvec3(1, 0, 0)), 0, 1e-15);
  EXPECT_NEAR(glm::length(t.Pv - dvec3(0, 1, 0)), 0, 1e-15);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(0.1, 0.9);
  Worst worst{"bump normal on a ramp plane vs closed form", 1e-13};
  for (int n = 0; n < 1000; ++n) {
    const dvec2 uv(U(rng), U(rng));
    const dvec2 g = bump_gradient(h, uv, 3.0, Wrap::Clamp);
    worst.add(std::abs(g.x - 1.5) + std::abs(g.y - 0.75));
    worst.add(glm::length(perturbed_normal(dvec3(0, 0, 1), t, g) - glm::normalize(dvec3(-1.5, -0.75, 1))));
    // The mirrored map u = −x: the surface is z = B(−x, y), normal (+Bu, −Bv, 1).
    const TriangleTangents m = triangle_tangents(p, {dvec2(0, 0), dvec2(-2, 0), dvec2(0, 2)});
    worst.add(glm::length(perturbed_normal(dvec3(0, 0, 1), m, g) - glm::normalize(dvec3(1.5, -0.75, 1))));
  }
  worst.check();
}

TEST(Bump, SingularMapsKeepTheNormal) {
  const std::array<dvec3, 3> p{dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(0, 1, 0)};
  const dvec3 n = glm::normalize(dvec3(0.1, 0.2, 1));
  for (const std::array<dvec2, 3>& uv : {std::array<dvec2, 3>{dvec2(0.3), dvec2(0.3), dvec2(0.3)},
                                         std::array<dvec2, 3>{dvec2(0, 0), dvec2(1, 1), dvec2(2, 2)}}) {
    const TriangleTangents t = triangle_tangents(p, uv);
    EXPECT_TRUE(t.singular);
    EXPECT_EQ(perturbed_normal(n, t, dvec2(5, -3)), n);
  }
}

TEST(Bump, TangentsOfEachComputedMappingInvertItsJacobian) {
  // On a small triangle, J·Pu ≈ (1, 0) and J·Pv ≈ (0, 1) (the chain rule):
  // the uv derivatives solved from three vertices agree with the mapping.
  const MappingBox box{dvec3(-1), dvec3(1)};
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(-1, 1);
  Worst worst{"J·Pu, J·Pv vs identity on small triangles (planar, cylindrical, spherical)", 1e-3};
  for (UvMapping mapping : {UvMapping::Planar, UvMapping::Cylindrical, UvMapping::Spherical})
    for (int n = 0; n < 300; ++n) {
      const dvec3 c(U(rng), U(rng), U(rng));
      if (c.x * c.x + c.z * c.z < 0.1) continue;
      const dvec3 nrm = glm::normalize(dvec3(U(rng), U(rng), U(rng)));
      const dvec3 a = glm::normalize(glm::cross(nrm, dvec3(0.3, 1, 0.2))), b = glm::cross(nrm, a);
      const double e = 1e-4;
      const std::array<dvec3, 3> p{c, c + e * a, c + e * b};
      std::array<dvec2, 3> uv;
      for (int k = 0; k < 3; ++k) uv[size_t(k)] = computed_uv(mapping, PlanarAxis::Z, box, p[size_t(k)]);
      unwrap_seam(uv);
      const TriangleTangents t = triangle_tangents(p, uv);
      if (t.singular) continue;
      const MappingJacobian J = mapping_jacobian(mapping, PlanarAxis::Z, box, c);
      const double scale = 1 + glm::length(t.Pu) + glm::length(t.Pv);
      // Only in the triangle's plane: compare J applied to the triangle's edges instead.
      for (const dvec3& edge : {p[1] - p[0], p[2] - p[0]}) {
        const dvec2 via_tangents = dvec2(glm::dot(J.du, edge), glm::dot(J.dv, edge));
        const dvec3 rebuilt = via_tangents.x * t.Pu + via_tangents.y * t.Pv;
        worst.add(glm::length(rebuilt - edge) / (e * scale));
      }
    }
  worst.check();
  // Unwrapping: a triangle across the seam keeps its u within ½ of the first.
  std::array<dvec2, 3> seam{dvec2(0.98, 0.5), dvec2(0.01, 0.5), dvec2(0.97, 0.6)};
  unwrap_seam(seam);
  EXPECT_DOUBLE_EQ(seam[1].x, 1.01);
  EXPECT_DOUBLE_EQ(seam[2].x, 0.97);
}

}  // namespace
