// Detail polygons (SPEC §6) in the host reference: which pixels show a
// detail (against the closed form: where the pixel's ray meets the base
// plane, object space), that such a pixel is exactly the base shaded with
// the detail's material (Phong per pixel, Gouraud at the base's vertices,
// flat at the base's centroid — the same bits as the scene whose base has
// that material), the later-wins rule, and the discontinuity mask at detail
// edges.
#include <gtest/gtest.h>

#include <cstdio>
#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "support/detail_scenes.h"
#include "verify/reference_comparison.h"

using namespace clshade;
using namespace clshade::testing;

namespace {

const int kW = 96, kH = 72;

struct Rendered {
  Scene scene;
  SceneGeometry geometry;
  ReferenceFrame frame;
};

Rendered render(Scene scene) {
  Rendered r{std::move(scene), {}, {}};
  r.geometry = build_scene_geometry(r.scene);
  r.frame = render_reference(r.scene, r.geometry);
  return r;
}

// The same scene without details, its base drawn with material `material`.
Rendered plain(const Scene& with_details, int material) {
  Scene s = with_details;
  s.objects[0].details.clear();
  s.objects[0].material = material;
  return render(s);
}

struct Case {
  const char* shading;
  double elevation;  // negative: seen from below, the back face drawn two-sided
};

class DetailShading : public ::testing::TestWithParam<Case> {};

Scene scene_for(const Case& c, const std::vector<SquareDetail>& squares, bool caster = false) {
  Scene s = detail_plane_scene(c.shading, c.elevation, kW, kH, squares, /*spot=*/true, 35, caster);
  if (c.elevation < 0) s.objects[0].cull = Cull::None;
  return s;
}

}  // namespace

TEST_P(DetailShading, ShownWhereTheRayMeetsTheDetail) {
  const std::vector<SquareDetail> squares = {{-1.2, 0.8, -0.6, 0.9}};
  const Rendered r = render(scene_for(GetParam(), squares));
  const std::vector<int> expected = expected_details(r.scene, squares);
  ASSERT_EQ(r.frame.detail.size(), expected.size());
  size_t inside = 0, outside = 0, checked = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const size_t p = size_t(j) * kW + i;
      if (!interior(expected, kW, kH, i, j)) continue;
      ++checked;
      if (expected[p] == -2) {
        EXPECT_EQ(r.frame.triangle[p], -1) << i << "," << j;
        continue;
      }
      EXPECT_EQ(r.frame.detail[p], expected[p]) << i << "," << j;
      (expected[p] == 0 ? inside : outside)++;
    }
  std::printf("[details %s %g°] %zu pixels checked: %zu inside the detail, %zu on the base outside\n",
              GetParam().shading, GetParam().elevation, checked, inside, outside);
  EXPECT_GT(inside, 300u);
  EXPECT_GT(outside, 300u);
}

// With a cube casting a shadow across the detail: the detail receives the
// base's shadow (SPEC §6), so the twin's pixels match there too.
TEST_P(DetailShading, DetailPixelIsTheBaseWithTheDetailsMaterial) {
  const std::vector<SquareDetail> squares = {{-1.2, 0.8, -0.6, 0.9}};
  const Rendered r = render(scene_for(GetParam(), squares, /*caster=*/true));
  const Rendered as_detail = plain(r.scene, 1), as_base = plain(r.scene, 0);
  size_t compared[2] = {0, 0}, differ_from_base = 0, shadowed_detail = 0;
  for (size_t p = 0; p < size_t(kW) * kH; ++p) {
    if (r.frame.triangle[p] < 0) continue;
    const bool detail = r.frame.detail[p] == 0;
    const Rendered& twin = detail ? as_detail : as_base;
    ASSERT_EQ(r.frame.triangle[p], twin.frame.triangle[p]);  // details never change visibility
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(r.frame.frame.linear.rgb[3 * p + c], twin.frame.frame.linear.rgb[3 * p + c])
          << "pixel " << p << " channel " << c << (detail ? " (detail)" : " (base)");
    ++compared[detail ? 1 : 0];
    if (detail && r.frame.shadow[p] != 0) ++shadowed_detail;
    if (detail && r.frame.frame.linear.rgb[3 * p + 1] != as_base.frame.frame.linear.rgb[3 * p + 1]) ++differ_from_base;
  }
  EXPECT_GT(compared[0], 300u);
  EXPECT_GT(compared[1], 300u);
  EXPECT_EQ(differ_from_base, compared[1]);  // the detail's material shows
  if (GetParam().elevation > 0) EXPECT_GT(shadowed_detail, 20u);  // the shadow falls on the detail
}

TEST_P(DetailShading, LaterDetailWins) {
  // 0: a large square (material 1); 1: a smaller one overlapping it (material
  // 2); 2: another of material 1 over part of 1. Each pixel shows the last
  // containing its point.
  const std::vector<SquareDetail> squares = {
      {-1.5, 1.0, -1.0, 1.0, 0, 1}, {-0.8, 0.4, -0.5, 0.6, 0, 2}, {0.0, 0.6, 0.2, 0.9, 0, 1}};
  const Rendered r = render(scene_for(GetParam(), squares));
  const Rendered m1 = plain(r.scene, 1), m2 = plain(r.scene, 2);
  const std::vector<int> expected = expected_details(r.scene, squares);
  size_t shown[3] = {0, 0, 0};
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const size_t p = size_t(j) * kW + i;
      if (!interior(expected, kW, kH, i, j) || expected[p] < 0) continue;
      ASSERT_EQ(r.frame.detail[p], expected[p]) << i << "," << j;
      ++shown[expected[p]];
      const Rendered& twin = squares[size_t(expected[p])].material == 1 ? m1 : m2;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(r.frame.frame.linear.rgb[3 * p + c], twin.frame.frame.linear.rgb[3 * p + c]);
    }
  for (int k = 0; k < 3; ++k) EXPECT_GT(shown[k], 20u) << "detail " << k;
}

INSTANTIATE_TEST_SUITE_P(Models, DetailShading,
                         ::testing::Values(Case{"phong", 30}, Case{"gouraud", 30}, Case{"flat", 30},
                                           Case{"phong", -25}, Case{"gouraud", -25}, Case{"flat", -25}),
                         [](const auto& info) {
                           return std::string(info.param.shading) + (info.param.elevation < 0 ? "_below" : "_above");
                         });

TEST(DetailMask, DetailEdgesAreDiscontinuities) {
  const std::vector<SquareDetail> squares = {{-1.2, 0.8, -0.6, 0.9}};
  const Rendered r = render(detail_plane_scene("phong", 30, kW, kH, squares));
  const ReferenceComparison c = compare_with_reference(r.scene, r.geometry, r.frame, r.frame.frame.linear);
  size_t edges = 0, unmasked_interior = 0;
  for (int j = 1; j + 1 < kH; ++j)
    for (int i = 1; i + 1 < kW; ++i) {
      const size_t p = size_t(j) * kW + i;
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) edge |= r.frame.detail[size_t(j + dj) * kW + i + di] != r.frame.detail[p];
      if (edge && r.frame.triangle[p] >= 0) {
        ++edges;
        EXPECT_TRUE(c.mask[p]) << i << "," << j;
      }
      if (!edge && r.frame.detail[p] == 0 && !c.mask[p]) ++unmasked_interior;
    }
  EXPECT_GT(edges, 40u);
  EXPECT_GT(unmasked_interior, 200u);  // the detail's inside stays smooth
}
