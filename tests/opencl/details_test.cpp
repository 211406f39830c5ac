// Detail polygons (SPEC §6) on the kernels (kernels/details.cl and the
// copies of opencl/detail_copies.h) against the reference
// (host/reference/details.cpp): each shading model under `clshade check`'s
// rule, at both shade widths and generic; the no-flicker test (a
// detail exactly coplanar and one 1e-7 off, at grazing angles: every pixel
// inside a detail shows it and every pixel outside shows the base, on both
// backends); the visibility buffer still naming the base triangle; and a
// scene without details running no details pass; the containment test
// against its host twin on random triangles and points, and the records'
// layout on both sides.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <random>
#include <string>
#include "backend/backend.h"
#include "kernels/clshade_types.h"
#include "kernels/detail_types.h"  // after clshade_types.h
#include "reference/details.h"
#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "support/backend_harness.h"
#include "support/detail_scenes.h"
#include "support/kernel_harness.h"
#include "verify/check.h"

using namespace clshade;
using namespace clshade::testing;

namespace {

struct Model {
  const char* shading;
  double elevation;  // negative: from below, two-sided
};

Scene scene_for(const Model& m, int W, int H, const std::vector<SquareDetail>& squares, double fovy = 35,
                bool caster = false) {
  Scene s = detail_plane_scene(m.shading, m.elevation, W, H, squares, /*spot=*/true, fovy, caster);
  if (m.elevation < 0) s.objects[0].cull = Cull::None;
  return s;
}

Image kernel_frame(const Scene& scene, const SceneGeometry& g, const KernelOptions& options = {}) {
  auto r = opencl_backend().load(scene, g, options);
  r->prepare(FrameOutput::Linear);
  return r->render(FrameOutput::Linear).linear;
}

class KernelDetails : public ::testing::TestWithParam<Model> {};

}  // namespace

TEST_P(KernelDetails, MatchTheReference) {
  const std::vector<SquareDetail> squares = {
      {-1.5, 1.0, -1.0, 1.0, 0, 1}, {-0.8, 0.4, -0.5, 0.6, 1e-7, 2}, {0.0, 0.6, 0.2, 0.9, 0, 1}};
  const Scene scene = scene_for(GetParam(), 160, 120, squares, 35, /*caster=*/true);
  const SceneGeometry g = build_scene_geometry(scene);
  for (int variant = 0; variant < 3; ++variant) {
    KernelOptions o;
    o.simd = variant != 1;
    o.specialise = variant != 2;
    const CheckResult r = check_scene(opencl_backend(), scene, g, o);
    std::printf("[details %s %g° %s] all: max %.3g, %zu values off by >1 (%.4f%%); smooth: max %.3g, worst 8-bit "
                "difference %d (tolerance 1)\n",
                GetParam().shading, GetParam().elevation, r.variant.c_str(), r.comparison.all.max_abs,
                r.comparison.all.count_8bit_off, 100 * r.comparison.all.share_8bit_off, r.comparison.smooth.max_abs,
                r.worst_smooth_8bit);
    EXPECT_NE(r.variant.find(":details"), std::string::npos) << r.variant;
    EXPECT_TRUE(r.passes(1, 0.001)) << r.variant;
    EXPECT_GT(r.comparison.smooth.values, r.comparison.all.values / 2);
  }
}

// Every pixel whose 3×3 neighbourhood lies inside one detail (or outside all)
// by the closed form shows exactly that surface: the kernels' pixel equals,
// bit for bit, the kernels' pixel of the scene whose base has that material
// (the reference's likewise, and its detail index is the closed form's).
TEST_P(KernelDetails, NoFlickerAtGrazingAngles) {
  const int W = 200, H = 100;
  // 0 exactly in the plane, 1 lifted 1e-7 (well within 1e-6 of the diagonal, 5.7e-6).
  const std::vector<SquareDetail> squares = {{-1.6, -0.2, -1.2, 1.4, 0, 1}, {0.1, 1.7, -1.5, 1.0, 1e-7, 2}};
  const double sign = GetParam().elevation < 0 ? -1 : 1;
  size_t checked = 0, shown[3] = {0, 0, 0};
  for (double elevation : {0.5, 1.0, 2.0, 3.5, 6.0}) {
    // A narrow field so that the plane, seen nearly edge-on, still covers rows.
    const Scene scene = scene_for(Model{GetParam().shading, sign * elevation}, W, H, squares, 8);
    const SceneGeometry g = build_scene_geometry(scene);
    const std::vector<int> expected = expected_details(scene, squares);
    const ReferenceFrame ref = render_reference(scene, g);
    Image kernel[2] = {kernel_frame(scene, g)};
    KernelOptions scalar;
    scalar.simd = false;
    kernel[1] = kernel_frame(scene, g, scalar);
    // The plain scenes: the base with each material, no details.
    Image plain[3][2];
    ReferenceFrame plain_ref[3];
    for (int m = 0; m < 3; ++m) {
      Scene s = scene;
      s.objects[0].details.clear();
      s.objects[0].material = m;
      const SceneGeometry pg = build_scene_geometry(s);
      plain[m][0] = kernel_frame(s, pg);
      plain[m][1] = kernel_frame(s, pg, scalar);
      plain_ref[m] = render_reference(s, pg);
    }
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const size_t p = size_t(j) * W + i;
        if (!interior(expected, W, H, i, j) || expected[p] == -2) continue;
        const int material = expected[p] < 0 ? 0 : squares[size_t(expected[p])].material;
        ++checked;
        ++shown[material];
        ASSERT_EQ(ref.detail[p], expected[p]) << "reference, elevation " << elevation << ", pixel " << i << "," << j;
        for (int c = 0; c < 3; ++c) {
          ASSERT_EQ(ref.frame.linear.rgb[3 * p + c], plain_ref[material].frame.linear.rgb[3 * p + c]);
          for (int w = 0; w < 2; ++w)
            ASSERT_EQ(kernel[w].rgb[3 * p + c], plain[material][w].rgb[3 * p + c])
                << (w ? "--no-simd" : "8-wide") << ", elevation " << elevation << ", pixel " << i << "," << j
                << ": expected material " << material;
        }
      }
  }
  std::printf("[no flicker, %s] %zu pixels checked over 5 grazing angles: %zu base, %zu coplanar detail, %zu detail "
              "1e-7 off; every one shows its surface on both backends\n",
              GetParam().shading, checked, shown[0], shown[1], shown[2]);
  for (int m = 0; m < 3; ++m) EXPECT_GT(shown[m], 400u) << m;
}

INSTANTIATE_TEST_SUITE_P(Models, KernelDetails,
                         ::testing::Values(Model{"phong", 30}, Model{"gouraud", 30}, Model{"flat", 30},
                                           Model{"phong", -25}, Model{"gouraud", -25}, Model{"flat", -25}),
                         [](const auto& info) {
                           return std::string(info.param.shading) + (info.param.elevation < 0 ? "_below" : "_above");
                         });

TEST(KernelDetailsPass, VisibilityNamesTheBaseTriangle) {
  const std::vector<SquareDetail> squares = {{-1.2, 0.8, -0.6, 0.9}};
  const Scene scene = detail_plane_scene("gouraud", 30, 64, 48, squares);
  const SceneGeometry g = build_scene_geometry(scene);
  Scene bare = scene;
  bare.objects[0].details.clear();
  const SceneGeometry bg = build_scene_geometry(bare);
  KernelOptions keep;
  keep.keep_visibility = true;
  auto with = opencl_backend().load(scene, g, keep);
  auto without = opencl_backend().load(bare, bg, keep);
  with->render(FrameOutput::Linear);
  without->render(FrameOutput::Linear);
  EXPECT_EQ(with->visibility(), without->visibility());
}

TEST(KernelDetailsPass, RunsOnlyWithDetails) {
  auto has_pass = [](const Frame& f) {
    for (const PassTime& p : f.passes)
      if (p.name == "details") return true;
    return false;
  };
  const Scene with = detail_plane_scene("phong", 30, 32, 24, {{-1, 1, -1, 1}});
  Scene without = with;
  without.objects[0].details.clear();
  const SceneGeometry gw = build_scene_geometry(with), go = build_scene_geometry(without);
  auto rw = opencl_backend().load(with, gw);
  auto ro = opencl_backend().load(without, go);
  EXPECT_TRUE(has_pass(rw->render(FrameOutput::Linear)));
  EXPECT_FALSE(has_pass(ro->render(FrameOutput::Linear)));
  EXPECT_EQ(ro->variant().find(":details"), std::string::npos);
}

namespace {

cl::Program detail_probes() {
  static const cl::Program program =
      probe_program(detail_plane_scene("phong", 30, 8, 8, {{-1, 1, -1, 1}}), {}, "#define DETAIL_PROBES 1\n");
  return program;
}

// The distance from p to the nearest of the triangle's edge lines.
double edge_distance(const DetailTriangle& t, const glm::dvec2& p) {
  double d = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 a = t.corner[k], b = t.corner[(k + 1) % 3];
    const glm::dvec2 e = b - a;
    d = std::min(d, std::abs(e.x * (p.y - a.y) - e.y * (p.x - a.x)) / glm::length(e));
  }
  return d;
}

}  // namespace

// kernels/details.cl's detail_contains against reference/details.cpp's, on
// the same float corners and points: 60 000 cases (triangles at scales 1e-2,
// 1 and 1e2, slivers among them; points in the box, exact corners, points
// on edges rounded to float). They may disagree only where float rounding
// of the edge functions can flip a sign: within 1e-6 of the triangle's
// longest side of an edge. Corners are inside on both.
TEST(DetailContainment, KernelMatchesTheHostTwin) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(-1, 1), t01(0, 1);
  const size_t n = 60000;
  std::vector<ClsDetailTriangle> tris(n);
  std::vector<DetailTriangle> host(n);
  std::vector<glm::dvec2> at(n);
  std::vector<int> kind(n);
  for (size_t i = 0; i < n; ++i) {
    const double scale = std::pow(10.0, 2.0 * double(i % 3) - 2.0);
    glm::dvec2 c[3];
    for (auto& v : c) v = glm::dvec2(float(scale * u(rng)), float(scale * u(rng)));
    if (i % 10 == 0) c[2] = glm::dvec2(glm::vec2(c[0] + (c[1] - c[0]) * 0.5 + glm::dvec2(1e-4 * scale)));  // sliver
    for (int k = 0; k < 3; ++k) host[i].corner[k] = c[k];
    tris[i].ab = cls_float4{float(c[0].x), float(c[0].y), float(c[1].x), float(c[1].y)};
    tris[i].cx = float(c[2].x);
    tris[i].cy = float(c[2].y);
    tris[i].box = cls_float4{float(std::min({c[0].x, c[1].x, c[2].x})), float(std::min({c[0].y, c[1].y, c[2].y})),
                             float(std::max({c[0].x, c[1].x, c[2].x})), float(std::max({c[0].y, c[1].y, c[2].y}))};
    kind[i] = int(i % 5);  // 0-2: in the box, 3: a corner, 4: on an edge
    glm::dvec2 p;
    if (kind[i] == 3) p = c[i % 3];
    else if (kind[i] == 4) p = c[i % 3] + t01(rng) * (c[(i + 1) % 3] - c[i % 3]);
    else {
      const glm::dvec2 lo = glm::min(c[0], glm::min(c[1], c[2])), hi = glm::max(c[0], glm::max(c[1], c[2]));
      p = lo + glm::dvec2(t01(rng), t01(rng)) * (hi - lo) * 1.2 - 0.1 * (hi - lo);
    }
    at[i] = glm::dvec2(glm::vec2(p));  // as the kernel sees it
  }
  std::vector<float> flat(2 * n);
  for (size_t i = 0; i < n; ++i) {
    flat[2 * i] = float(at[i].x);
    flat[2 * i + 1] = float(at[i].y);
  }
  cl::Kernel k(detail_probes(), "probe_detail_contains");
  cl::Buffer tb = buffer_of(tris), pb = buffer_of(flat), out = output_buffer<uint32_t>(n);
  k.setArg(0, tb);
  k.setArg(1, pb);
  k.setArg(2, out);
  k.setArg(3, cl_uint(n));
  run_1d(k, n);
  const std::vector<uint32_t> got = read_back<uint32_t>(out, n);
  size_t inside = 0, disagree = 0;
  double worst = 0;  // relative distance from an edge of a disagreement
  for (size_t i = 0; i < n; ++i) {
    const bool want = ref::detail_triangle_contains(host[i], at[i]);
    inside += want;
    if (kind[i] == 3) EXPECT_EQ(got[i], 1u) << "corner, case " << i;
    if (bool(got[i]) == want) continue;
    ++disagree;
    double longest = 0;
    for (int e = 0; e < 3; ++e) longest = std::max(longest, glm::length(host[i].corner[(e + 1) % 3] - host[i].corner[e]));
    worst = std::max(worst, edge_distance(host[i], at[i]) / longest);
  }
  std::printf("[detail containment] %zu cases, %zu inside; %zu disagree with the double twin, the worst %.3g of the "
              "longest side from an edge (tolerance 1e-6)\n",
              n, inside, disagree, worst);
  EXPECT_LE(worst, 1e-6);
  EXPECT_GT(inside, n / 4);
  EXPECT_LT(inside, 3 * n / 4 + n / 5);
}

TEST(DetailContainment, RecordLayoutsAgree) {
  cl::Kernel k(detail_probes(), "probe_detail_layout");
  cl::Buffer out = output_buffer<uint32_t>(6);
  k.setArg(0, out);
  run_1d(k, 1);
  const std::vector<uint32_t> got = read_back<uint32_t>(out, 6);
  EXPECT_EQ(got[0], sizeof(ClsDetailFace));
  EXPECT_EQ(got[1], sizeof(ClsDetailTriangle));
  EXPECT_EQ(got[2], offsetof(ClsDetailFace, first_triangle));
  EXPECT_EQ(got[3], offsetof(ClsDetailFace, first_copy));
  EXPECT_EQ(got[4], offsetof(ClsDetailTriangle, cx));
  EXPECT_EQ(got[5], offsetof(ClsDetailTriangle, slot));
}
