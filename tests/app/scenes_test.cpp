// Whole frames, kernels against the reference, for every shipped scene (and
// the built-in default): the acceptance rule of `clshade check` — away from
// discontinuities no 8-bit value differs by more than 1, and fewer than 0.1 %
// of all values do. Covers flat, Gouraud (perspective and screen), Phong,
// every light kind, depth cueing and every mapping mode, as the scenes do.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fmt/format.h>

#include "verify/check.h"
#include "opencl/renderer.h"
#include "support/backend_harness.h"
#include "support/cgal_data.h"
#include "support/kernel_harness.h"
#include "kernels/clshade_types.h"
#include "scene/loader.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

// A scene shipped to show a method's failure (named *_fails.json): it must
// fail `clshade check` (ShadowScenes below), so it is not among the scenes
// that must pass.
bool expected_to_fail(const std::string& name) {
  return name.size() > 11 && name.compare(name.size() - 11, 11, "_fails.json") == 0;
}

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out = {"(default)"};
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/scenes"))
    if (e.path().extension() == ".json" && !expected_to_fail(e.path().filename().string()))
      out.push_back(e.path().filename().string());
  // SPEC §8's scenes: a subfolder, since the binaries before transparency
  // (tools/compare_builds.sh's baseline) refuse them
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/scenes/transparency"))
    if (e.path().extension() == ".json") out.push_back("transparency/" + e.path().filename().string());
  std::sort(out.begin() + 1, out.end());
  return out;
}

void expect_scene_passes(const std::string& name, const cl_runtime::KernelOptions& options) {
  Scene scene = name == "(default)" ? default_scene() : load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, options);
  const auto& a = r.comparison.all;
  const auto& s = r.comparison.smooth;
  std::printf("[scene %s, %s] all: max %.3g RMSE %.3g, %zu values off by >1 (%.4f%%); smooth: max %.3g, worst 8-bit "
              "difference %d (tolerance 1)\n",
              name.c_str(), r.variant.c_str(), a.max_abs, a.rmse, a.count_8bit_off, 100 * a.share_8bit_off,
              s.max_abs, r.worst_smooth_8bit);
  EXPECT_LE(r.worst_smooth_8bit, 1) << name;
  EXPECT_LT(a.share_8bit_off, 0.001) << name;
  EXPECT_GT(s.values, a.values / 2) << name << ": most pixels should be away from discontinuities";
}

class ShippedScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ShippedScene, KernelsMatchReference) { expect_scene_passes(GetParam(), {}); }

// One pixel per work-item instead of the 8-wide kernel.
TEST_P(ShippedScene, ScalarShadingMatchesReference) {
  cl_runtime::KernelOptions o;
  o.simd = false;
  expect_scene_passes(GetParam(), o);
}

TEST_P(ShippedScene, GenericKernelsMatchReference) {
  cl_runtime::KernelOptions o;
  o.specialise = false;
  expect_scene_passes(GetParam(), o);
}

// The 8-bit path (mapping and encoding on the device, fused into shade or,
// for scale_image, after a max reduction) against the host's mapping and
// encoding of the same kernels' linear frame.
TEST_P(ShippedScene, EightBitOutputMatchesHostMapping) {
  const std::string name = GetParam();
  Scene scene = name == "(default)" ? default_scene() : load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
  SceneGeometry geometry = build_scene_geometry(scene);
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry);
  Frame linear = r.render(FrameOutput::Linear), ldr = r.render(FrameOutput::Rgba8);
  const std::vector<uint8_t> host = encode_8bit(apply_mapping(linear.linear, scene.image.mapping), scene.image.encoding);
  ASSERT_EQ(ldr.rgba8.size(), host.size() / 3 * 4);
  int worst = 0;
  size_t differ = 0;
  for (size_t p = 0; p < host.size() / 3; ++p)
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(ldr.rgba8[4 * p + c]) - int(host[3 * p + c]));
      worst = std::max(worst, d);
      differ += d != 0;
    }
  EXPECT_LE(worst, 1) << name;
  // two_polygons' composites are exact halves of an 8-bit step (0.5·255 =
  // 127.5, 0.7·255 = 178.5), which float and double round either way
  if (name != "transparency/two_polygons.json") EXPECT_LT(differ, host.size() / 100) << name;
}

// The 8-wide kernel (every model: flat, Gouraud perspective and screen,
// Phong, mixed) against the scalar one: the same math on float8, so far
// closer to each other than either is to the reference. A pixel centre on a
// spot's cone or flap edge may land on either side in float: such values
// (beyond 1 level) must stay below 1 in 100 000.
TEST_P(ShippedScene, EightWideMatchesScalarShading) {
  const std::string name = GetParam();
  Scene scene = name == "(default)" ? default_scene() : load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
  SceneGeometry geometry = build_scene_geometry(scene);
  cl_runtime::KernelOptions scalar;
  scalar.simd = false;
  OpenCLRenderer wide(clshade::testing::runtime(), scene, geometry), one(clshade::testing::runtime(), scene, geometry, scalar);
  ASSERT_NE(wide.variant(), one.variant());
  const Frame a = wide.render(FrameOutput::Rgba8), b = one.render(FrameOutput::Rgba8);
  ASSERT_EQ(a.rgba8.size(), b.rgba8.size());
  int worst = 0;
  size_t differ = 0, beyond_one = 0;
  for (size_t i = 0; i < a.rgba8.size(); ++i) {
    const int d = std::abs(int(a.rgba8[i]) - int(b.rgba8[i]));
    worst = std::max(worst, d);
    differ += d != 0;
    beyond_one += d > 1;
  }
  std::printf("[scene %s] 8-wide vs scalar: worst %d, %zu of %zu values differ, %zu by more than 1\n", name.c_str(),
              worst, differ, a.rgba8.size(), beyond_one);
  EXPECT_LT(beyond_one, a.rgba8.size() / 100000 + 1) << name;
  EXPECT_LT(differ, a.rgba8.size() / 10000 + 1) << name;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, ::testing::ValuesIn(shipped_scenes()), [](const auto& info) {
  std::string n = info.param == "(default)" ? "default_builtin" : info.param.substr(0, info.param.size() - 5);
  for (auto& c : n)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

// scenes/displacement.json: the displaced sphere beside the plain one. Its
// silhouette grows by up to scale × the map's largest height (0.15 × 1),
// never shrinks (the heights are ≥ 0), and the split is counted.
TEST(DisplacementScene, DisplacedSphereBesideThePlainOne) {
  const Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/displacement.json");
  const SceneGeometry g = build_scene_geometry(scene);
  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_FALSE(g.reports[0].displacement);
  ASSERT_TRUE(g.reports[1].displacement);
  const DisplacementReport& d = *g.reports[1].displacement;
  EXPECT_EQ(d.triangles_after, 16 * d.triangles_before);
  EXPECT_EQ(g.objects[1].triangle_count, d.triangles_after);
  EXPECT_EQ(g.objects[0].triangle_count, d.triangles_before);
  const auto radii = [&](int o, const glm::dvec3& centre) {
    double lo = 1e9, hi = 0;
    for (uint32_t i = 0; i < g.objects[o].vertex_count; ++i) {
      const double r = glm::length(g.vertices[g.objects[o].first_vertex + i].position - centre);
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    return std::make_pair(lo, hi);
  };
  const auto [plain_lo, plain_hi] = radii(0, {-1.35, 0, 0});
  const auto [bumpy_lo, bumpy_hi] = radii(1, {1.35, 0, 0});
  std::printf("[displacement.json] %zu -> %zu triangles in %.1f ms; radii plain [%.4f, %.4f], displaced [%.4f, %.4f]\n",
              d.triangles_before, d.triangles_after, d.ms, plain_lo, plain_hi, bumpy_lo, bumpy_hi);
  EXPECT_NEAR(plain_hi, 1, 1e-12);
  EXPECT_GT(bumpy_hi, 1.14);
  EXPECT_LE(bumpy_hi, 1.15 + 1e-12);
  EXPECT_GT(bumpy_lo, 0.98);  // midpoints of chords start a little inside the sphere
}

// Every shipped shadow scene with every kernel method (SPEC §7): the kernels'
// shadows against the reference's scan-line shadows, under check's rule
// (shadow boundaries masked, as every discontinuity is). The z-pass failure
// scenes (the eye inside a volume) are the exception the chapter warns of:
// there z-pass must fail.
TEST(ShadowScenes, EveryMethodMatchesTheReference) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/scenes"))
    if (e.path().filename().string().rfind("shadows_", 0) == 0) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_GE(names.size(), 6u);
  for (const std::string& name : names) {
    // the eye sits inside a volume in both eye_inside scenes: z-pass is wrong there
    const bool zpass_fails = name.find("eye_inside") != std::string::npos;
    for (ShadowMethod method : {ShadowMethod::Auto, ShadowMethod::ZPass, ShadowMethod::ZFail, ShadowMethod::Raycast}) {
      Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
      for (Light& l : scene.lights) l.shadow_method = method;
      SceneGeometry geometry = build_scene_geometry(scene);
      CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
      const bool should_pass = !(zpass_fails && method == ShadowMethod::ZPass);
      std::printf("[%s, method %d] worst smooth 8-bit difference %d, %.4f%% of values off by >1%s\n", name.c_str(),
                  int(method), r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off,
                  should_pass ? "" : " (z-pass with the eye inside a volume: must fail)");
      EXPECT_EQ(r.passes(1, 0.001), should_pass) << name << " method " << int(method);
    }
  }
}

// Features meeting (issue 10): displaced geometry casts and receives shadows
// like any mesh — its moved triangles are the casters and the receivers —
// and the kernels still match the reference with each method.
TEST(ShadowScenes, DisplacedMeshesCastAndReceive) {
  for (ShadowMethod method : {ShadowMethod::Auto, ShadowMethod::ZFail, ShadowMethod::Raycast}) {
    Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/displacement.json");
    ASSERT_FALSE(scene.lights.empty());
    for (Light& l : scene.lights) l.shadows = true, l.shadow_method = method;
    SceneGeometry geometry = build_scene_geometry(scene);
    CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
    std::printf("[displacement.json shadowed, method %d] worst smooth 8-bit difference %d, %.4f%% off by >1\n",
                int(method), r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
    EXPECT_TRUE(r.passes(1, 0.001)) << int(method);
  }
}

// A real mesh: CGAL's armadillo (52k triangles, extracted from Debian's
// libcgal-demo into the build tree), at a quarter of the bench's pixels.
TEST(RealMesh, ArmadilloMatchesReference) {
  const std::string mesh = clshade::testing::cgal_mesh("armadillo.off");
  ASSERT_FALSE(mesh.empty()) << "CGAL's armadillo is not available: " << clshade::testing::kCgalArchive
                             << " is missing (tools/install_deps.sh installs Debian's libcgal-demo)";
  Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/tools/bench/armadillo.json");
  std::get<MeshFile>(scene.objects.at(0).mesh).path = mesh;
  scene.image.width = 960;
  scene.image.height = 540;
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
  std::printf("[armadillo 960x540] worst 8-bit difference away from discontinuities %d, %.4f%% of values off by >1\n",
              r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
  EXPECT_TRUE(r.passes(1, 0.001));
}

// ---------------------------------------------------------------------------
// Skipping work (docs/performance.md, "Skipping work"): the exact skips change no bit of
// the image, the approximate one stays within its bound.
// ---------------------------------------------------------------------------

namespace {

Scene shipped(const std::string& name) {
  return name == "(default)" ? default_scene() : load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
}

struct Rendered {
  Frame frame;
  std::string variant;
};

Rendered render_with(const Scene& scene, const SceneGeometry& geometry, const cl_runtime::KernelOptions& options,
                     FrameOutput output = FrameOutput::Linear) {
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, options);
  Rendered out;
  out.frame = r.render(output);
  out.variant = r.variant();
  return out;
}

// Values (floats of the linear frame, or bytes of the 8-bit one) that differ in any bit.
size_t differing_values(const Frame& a, const Frame& b) {
  size_t n = 0;
  EXPECT_EQ(a.linear.rgb.size(), b.linear.rgb.size());
  EXPECT_EQ(a.rgba8.size(), b.rgba8.size());
  for (size_t i = 0; i < std::min(a.linear.rgb.size(), b.linear.rgb.size()); ++i)
    n += std::memcmp(&a.linear.rgb[i], &b.linear.rgb[i], sizeof(float)) != 0;
  for (size_t i = 0; i < std::min(a.rgba8.size(), b.rgba8.size()); ++i) n += a.rgba8[i] != b.rgba8[i];
  return n;
}

Scene with_shading(Scene s, Shading shading) {
  for (auto& o : s.objects) o.shading = shading;
  return s;
}

// Renders with light_cull on and off under `base` and expects the same bits.
void expect_cull_changes_nothing(const std::string& label, const Scene& scene, cl_runtime::KernelOptions base) {
  const SceneGeometry geometry = build_scene_geometry(scene);
  base.light_cull = true;
  const Rendered on = render_with(scene, geometry, base);
  base.light_cull = false;
  const Rendered off = render_with(scene, geometry, base);
  const size_t differ = differing_values(on.frame, off.frame);
  std::printf("[light cull %s] %s vs %s: %zu of %zu values differ in any bit\n", label.c_str(), on.variant.c_str(),
              off.variant.c_str(), differ, on.frame.linear.rgb.size());
  EXPECT_EQ(differ, 0u) << label;
  EXPECT_NE(on.variant, off.variant);  // two programs, not one compared with itself
}

class SkipScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

// Spots with cones and flaps (lights_spot, spots_many) and attenuated point
// lights: 8-wide, one pixel per work-item, and the generic kernel.
TEST_P(SkipScene, LightCullGivesTheSameImage) {
  const Scene scene = shipped(GetParam());
  cl_runtime::KernelOptions o;
  expect_cull_changes_nothing(GetParam() + ", 8-wide", scene, o);
  o.simd = false;
  expect_cull_changes_nothing(GetParam() + ", one pixel per work-item", scene, o);
  o = {};
  o.specialise = false;
  expect_cull_changes_nothing(GetParam() + ", generic", scene, o);
}

INSTANTIATE_TEST_SUITE_P(Scenes, SkipScene,
                         ::testing::Values("lights_spot.json", "spots_many.json", "lights_attenuated_many.json"),
                         [](const auto& info) { return info.param.substr(0, info.param.size() - 5); });

// The per-vertex (Gouraud) and per-polygon (flat) evaluations share
// lighting.cl's accumulate_light; and the threshold's tests sit in both orders.
TEST(SkippingWork, LightCullGivesTheSameImageGouraudFlatAndThreshold) {
  const Scene spots = shipped("spots_many.json");
  expect_cull_changes_nothing("spots_many, Gouraud", with_shading(spots, Shading::Gouraud), {});
  expect_cull_changes_nothing("spots_many, flat", with_shading(spots, Shading::Flat), {});
  cl_runtime::KernelOptions o;
  o.light_threshold = 1e-2f;
  expect_cull_changes_nothing("spots_many, threshold 1e-2, 8-wide", spots, o);
  o.simd = false;
  expect_cull_changes_nothing("spots_many, threshold 1e-2, one pixel per work-item", spots, o);
}

// shade_x8's all-background groups shaded and discarded instead of skipped:
// the same linear and 8-bit frames (linear and sRGB encodings).
TEST(SkippingWork, SkipBackgroundGivesTheSameImage) {
  for (const char* name : {"lights_spot.json", "spots_many.json", "encoding_srgb.json"}) {
    const Scene scene = shipped(name);
    const SceneGeometry geometry = build_scene_geometry(scene);
    for (FrameOutput out : {FrameOutput::Linear, FrameOutput::Rgba8}) {
      cl_runtime::KernelOptions o;
      const Rendered skip = render_with(scene, geometry, o, out);
      o.skip_background = false;
      const Rendered shade = render_with(scene, geometry, o, out);
      ASSERT_NE(skip.variant.find("(x8)"), std::string::npos) << name << ": the 8-wide kernel should serve";
      // groups of 8 pixels of a row that show only background (exactly the background colour)
      size_t groups = 0;
      if (out == FrameOutput::Linear) {
        const int W = scene.image.width, H = scene.image.height;
        const glm::vec3 bg = scene.image.background;
        for (int j = 0; j < H; ++j)
          for (int i0 = 0; i0 < W; i0 += 8) {
            bool all = true;
            for (int i = i0; i < std::min(W, i0 + 8) && all; ++i)
              for (int c = 0; c < 3; ++c) all &= skip.frame.linear.rgb[3 * (size_t(j) * W + i) + c] == bg[c];
            groups += all;
          }
        EXPECT_GT(groups, 100u) << name << ": the test needs all-background groups";
      }
      const size_t differ = differing_values(skip.frame, shade.frame);
      std::printf("[skip background %s, %s] %s%zu values differ in any bit\n", name,
                  out == FrameOutput::Linear ? "linear" : "8-bit",
                  out == FrameOutput::Linear ? fmt::format("{} all-background groups; ", groups).c_str() : "", differ);
      EXPECT_EQ(differ, 0u) << name;
    }
  }
}

// The approximate skip on 16 attenuated point lights: every linear value
// within 16·E of the exact image (each skipped light adds less than E to a
// channel), and the threshold does skip something.
TEST(SkippingWork, LightThresholdWithinLightsTimesThreshold) {
  const Scene scene = shipped("lights_attenuated_many.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  for (bool simd : {true, false}) {
    cl_runtime::KernelOptions o;
    o.simd = simd;
    const Rendered exact = render_with(scene, geometry, o);
    for (float E : {1e-3f, 1e-2f}) {
      o.light_threshold = E;
      const Rendered approx = render_with(scene, geometry, o);
      const double bound = double(scene.lights.size()) * E;
      double worst = 0, sum2 = 0;
      size_t changed = 0, over = 0;
      const auto& a = approx.frame.linear.rgb;
      const auto& b = exact.frame.linear.rgb;
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i) {
        const double d = std::abs(double(a[i]) - double(b[i]));
        worst = std::max(worst, d);
        sum2 += d * d;
        changed += a[i] != b[i];
        over += d > bound + 1e-6 * (1 + std::abs(double(b[i])));
      }
      std::printf("[light threshold %g, %s] %zu lights: largest difference %.3g (bound %.3g), RMSE %.3g, %zu of %zu "
                  "values changed\n",
                  E, approx.variant.c_str(), scene.lights.size(), worst, bound, std::sqrt(sum2 / a.size()), changed,
                  a.size());
      EXPECT_EQ(over, 0u) << "E = " << E;
      EXPECT_GT(changed, 0u) << "E = " << E << ": the threshold skipped nothing: the test would not see a wrong bound";
    }
  }
}

// Every new option at once, with the generic (all-features) kernel and the
// specialised one: squaring powers, double sums, a threshold small enough
// for the check rule (16 lights · 1e-4 < half an 8-bit level), no cull, no
// background skip.
TEST(SkippingWork, AllOptionsTogetherMatchReference) {
  for (bool specialise : {false, true}) {
    cl_runtime::KernelOptions o;
    o.specialise = specialise;
    o.pow_method = cl_runtime::PowMethod::Squaring;
    o.double_accumulation = true;
    o.light_threshold = 1e-4f;
    o.light_cull = false;
    o.skip_background = false;
    for (const char* name : {"spots_many.json", "lights_spot.json"}) expect_scene_passes(name, o);
  }
}

// Squaring on the integer specular exponents of the default scene (n = 3, 5,
// 10, 27, 200) and on Phong and Blinn at n = 10, 40, 160.
TEST(SkippingWork, PowSquaringMatchesReference) {
  cl_runtime::KernelOptions o;
  o.pow_method = cl_runtime::PowMethod::Squaring;
  for (const char* name : {"(default)", "specular_models.json"}) {
    expect_scene_passes(name, o);
    o.simd = false;
    expect_scene_passes(name, o);
    o.simd = true;
  }
}

// The all-lanes exit of shade_x8 is compiled in only for spots that can
// leave a part of the scene dark (CLS_LF_CULL): not for one whose cone,
// flaps and front contain all the geometry (the armadillo's spot), where it
// would only cost.
TEST(SkippingWork, CullFlagOnlyWhereASpotCanLeaveTheSceneDark) {
  Scene scene = parse_scene(R"({
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
    "lights": [
      {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "cutoff": 30},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "cutoff": 5},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "flaps": {"x": [-0.5, 0.5]}},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "flaps": {"x": [-2, 2], "z": [-3, 1.5]}},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, 1, 0], "exponent": 0},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, 1, 0], "exponent": 2},
      {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "cutoff": 120},
      {"type": "point", "position": [0, 5, 0]}
    ],
    "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 2}}]
  })", "cull_flags", "");
  const SceneGeometry geometry = build_scene_geometry(scene);
  cl_runtime::SceneFeatures f = cl_runtime::scene_features(scene);
  for (size_t i = 0; i + 1 < scene.lights.size(); ++i) EXPECT_TRUE(f.light_flags[i] & CLS_LF_CULL) << i;
  cl_runtime::cull_flags_for_geometry(f, scene, geometry);
  const bool expect[] = {false, true, true, false, false, true, true, false};
  for (size_t i = 0; i < scene.lights.size(); ++i)
    EXPECT_EQ(bool(f.light_flags[i] & CLS_LF_CULL), expect[i]) << "light " << i;
  // and the image is the same with and without (the flag only places the exit)
  expect_cull_changes_nothing("cull flags", scene, {});
  const Scene spots = shipped("lights_spot.json");
  cl_runtime::SceneFeatures g = cl_runtime::scene_features(spots);
  cl_runtime::cull_flags_for_geometry(g, spots, build_scene_geometry(spots));
  EXPECT_EQ(cl_runtime::variant_name(g, {}).find("lights=SScxSfx"), std::string("specialised:phong(x8):").size())
      << cl_runtime::variant_name(g, {});
}
