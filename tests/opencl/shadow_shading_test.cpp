// S_L in the lighting (SPEC §2, §3, §7), whatever pass found it: a shadowed
// light that is blocked everywhere must give the image of the scene without
// that light, bit for bit (the light adds nothing, so the sums are the same
// sums), and one that is blocked nowhere the image of the unshadowed light —
// for Phong, Gouraud (D_L, Sp_L kept per shadowed light) and flat (a colour
// per shadowed light), at both widths, for every kernel shadow method.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "geometry/scene_geometry.h"
#include "opencl/renderer.h"
#include "scene/loader.h"
#include "support/kernel_harness.h"

using namespace clshade;

namespace {

// A floor, a sphere and a cube, lit by light 0 (the one under test, above
// everything) and light 1 (a fill light, never shadowed). `roof`: a wide slab
// between light 0 and everything the camera sees, above the camera's view —
// the eye is in its shadow too, so z-pass (which assumes it is not) is not
// among the methods here; tests/stress/shadow_kernel_stress_test.cpp shows
// it failing where the eye is inside a volume.
std::string scene_text(const char* shading, const char* method, bool roof, bool with_light0, bool shadows,
                       bool casts) {
  std::string lights;
  if (with_light0)
    lights += fmt::format(R"({{ "type": "point", "position": [0.5, 12, 1], "intensity": [0.9, 0.8, 0.7],
                               "shadows": {}, "shadow_method": "{}" }},)",
                          shadows ? "true" : "false", method);
  lights += R"({ "type": "spot", "position": [-3, 2, 4], "direction": [0.6, -0.4, -0.8], "intensity": [0.3, 0.35, 0.4],
                 "exponent": 2, "cutoff": 60 })";
  const std::string cast = casts ? "true" : "false";
  std::string objects = fmt::format(R"(
    {{ "mesh": {{ "primitive": "plane", "size": 10 }}, "material": "floor", "shading": "{0}", "casts_shadows": {1} }},
    {{ "mesh": {{ "primitive": "sphere", "subdivisions": 2 }}, "material": "ball", "shading": "{0}",
      "casts_shadows": {1}, "transform": {{ "translate": [-1, 1, 0] }} }},
    {{ "mesh": {{ "primitive": "cube", "size": 1.2 }}, "material": "ball", "shading": "{0}", "casts_shadows": {1},
      "normals": {{ "crease_angle": 45 }}, "transform": {{ "translate": [1.5, 0.6, 0.5], "rotate": [0, 1, 0, 30] }} }})",
                                    shading, cast);
  if (roof)
    objects += R"(,
    { "mesh": { "primitive": "cube", "size": 1 }, "material": "ball",
      "transform": { "translate": [0, 7, 0], "scale": [60, 0.2, 60] } })";
  return fmt::format(R"({{ "format": "clshade-scene/1",
    "image": {{ "width": 160, "height": 120, "background": [0.1, 0.1, 0.1] }},
    "camera": {{ "eye": [0, 4, 6], "target": [0, 0, 0], "fovy": 40, "near": 0.5, "far": 40 }},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [ {} ],
    "materials": {{ "floor": {{ "ka": 0.2, "kd": 0.7, "ks": 0.1, "n": 5, "Od": [0.6, 0.6, 0.6] }},
                   "ball": {{ "ka": 0.2, "kd": 0.6, "ks": 0.5, "n": 30, "Od": [0.8, 0.3, 0.2] }} }},
    "objects": [ {} ] }})",
                     lights, objects);
}

Frame render(const std::string& text, bool simd, std::vector<uint64_t>* mask = nullptr) {
  Scene scene = parse_scene(text, "shadow_shading_test", ".");
  SceneGeometry geometry = build_scene_geometry(scene);
  cl_runtime::KernelOptions o;
  o.simd = simd;
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
  Frame f = r.render(FrameOutput::Linear);
  if (mask) *mask = r.shadow_masks();
  return f;
}

struct Case {
  const char* shading;
  const char* method;
  bool simd;
};

class ShadowShading : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(ShadowShading, BlockedLightAddsNothing) {
  const Case c = GetParam();
  std::vector<uint64_t> mask;
  const Frame shadowed = render(scene_text(c.shading, c.method, true, true, true, true), c.simd, &mask);
  const Frame without = render(scene_text(c.shading, c.method, true, false, false, true), c.simd);
  ASSERT_EQ(mask.size(), size_t(160 * 120));
  size_t covered = 0;
  for (size_t p = 0; p < mask.size(); ++p) covered += mask[p] & 1u;
  size_t background = 0;  // pixels of exactly the background colour
  for (size_t p = 0; p < mask.size(); ++p)
    background += shadowed.linear.rgb[3 * p] == 0.1f && shadowed.linear.rgb[3 * p + 1] == 0.1f &&
                  shadowed.linear.rgb[3 * p + 2] == 0.1f;
  std::printf("[%s %s %s] %zu of %zu pixels in light 0's shadow\n", c.shading, c.method, c.simd ? "x8" : "x1",
              covered, mask.size());
  EXPECT_GT(covered, mask.size() / 2);
  EXPECT_EQ(covered, mask.size() - background) << "the roof shadows every visible point, and background has no bits";
  ASSERT_EQ(shadowed.linear.rgb.size(), without.linear.rgb.size());
  size_t differ = 0;
  for (size_t i = 0; i < without.linear.rgb.size(); ++i) differ += shadowed.linear.rgb[i] != without.linear.rgb[i];
  EXPECT_EQ(differ, 0u) << "a light in shadow everywhere must add exactly nothing";
}

TEST_P(ShadowShading, UnblockedLightIsTheUnshadowedLight) {
  const Case c = GetParam();
  std::vector<uint64_t> mask;
  // No caster at all: every S_L is 1.
  const Frame lit = render(scene_text(c.shading, c.method, false, true, true, false), c.simd, &mask);
  const Frame plain = render(scene_text(c.shading, c.method, false, true, false, false), c.simd);
  ASSERT_EQ(mask.size(), size_t(160 * 120));
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 0u), std::ptrdiff_t(mask.size()));
  double worst = 0;
  for (size_t i = 0; i < plain.linear.rgb.size(); ++i)
    worst = std::max(worst, double(std::fabs(lit.linear.rgb[i] - plain.linear.rgb[i])));
  std::printf("[%s %s %s] unblocked vs unshadowed light: worst %.3g (tolerance 1e-5)\n", c.shading, c.method,
              c.simd ? "x8" : "x1", worst);
  // Phong evaluates the same terms in the same order; Gouraud and flat add
  // the shadowed light's own terms after the others (another rounding order).
  if (std::string(c.shading) == "phong") EXPECT_EQ(worst, 0.0);
  EXPECT_LE(worst, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(
    Models, ShadowShading,
    ::testing::Values(Case{"phong", "auto", true}, Case{"phong", "auto", false}, Case{"gouraud", "auto", true},
                      Case{"gouraud", "zfail", false}, Case{"flat", "zfail", true}, Case{"flat", "raycast", false},
                      Case{"phong", "raycast", true}, Case{"gouraud", "raycast", true}),
    [](const auto& info) {
      return std::string(info.param.shading) + "_" + info.param.method + (info.param.simd ? "_x8" : "_x1");
    });
