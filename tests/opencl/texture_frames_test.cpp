// Whole textured frames, kernels against the reference: every scene of
// scenes/texturing/ under `clshade check`'s rule (away from discontinuities
// no 8-bit value off by more than 1, fewer than 0.1 % of all values off by
// more), 8-wide and one pixel per work-item, in each texel format; and the
// specialisation: a scene compiles only the filters, wraps and mappings it
// uses, and an untextured one none of the texturing stage.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "opencl/specialisation.h"
#include "scene/loader.h"
#include "support/backend_harness.h"
#include "verify/check.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> texture_scenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/scenes/texturing"))
    if (e.path().extension() == ".json") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_passes(const std::string& name, const KernelOptions& options) {
  Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/texturing/" + name);
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, options);
  const auto& a = r.comparison.all;
  std::printf("[texture scene %s, %s] all: max %.3g RMSE %.3g, %zu values off by >1; smooth: worst 8-bit %d (tolerance 1)\n",
              name.c_str(), r.variant.c_str(), a.max_abs, a.rmse, a.count_8bit_off, r.worst_smooth_8bit);
  EXPECT_LE(r.worst_smooth_8bit, 1) << name;
  EXPECT_LT(a.share_8bit_off, 0.001) << name;
}

class TextureScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(TextureScene, KernelsMatchReference) { expect_passes(GetParam(), {}); }

TEST_P(TextureScene, ScalarShadingMatchesReference) {
  KernelOptions o;
  o.simd = false;
  expect_passes(GetParam(), o);
}

TEST_P(TextureScene, FloatAndSrgb8TexelsMatchReference) {
  for (TexelFormat f : {TexelFormat::Float, TexelFormat::Srgb8}) {
    KernelOptions o;
    o.texels = f;
    expect_passes(GetParam(), o);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, TextureScene, ::testing::ValuesIn(texture_scenes()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 5);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

// A scene with one filter and wrap compiles only those; one without
// textures has none of the texturing defines, so its program is unchanged.
TEST(TextureSpecialisation, OnlyWhatTheSceneUses) {
  using cl_runtime::program_defines;
  using cl_runtime::scene_features;
  const Scene perspective = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/texturing/perspective.json");
  const std::string d = program_defines(scene_features(perspective), KernelOptions{}, true);
  EXPECT_NE(d.find("#define HAS_TEXTURING 1"), std::string::npos);
  EXPECT_NE(d.find("#define TEX_FILTER_ONLY 2"), std::string::npos) << d;  // trilinear alone
  EXPECT_NE(d.find("#define TEX_WRAP_ONLY 0"), std::string::npos) << d;    // repeat alone
  EXPECT_NE(d.find("#define HAS_BUMP 0"), std::string::npos);
  EXPECT_NE(d.find("#define HAS_SOLID 0"), std::string::npos);
  const Scene plain = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/lights_point.json");
  const std::string p = program_defines(scene_features(plain), KernelOptions{}, true);
  EXPECT_EQ(p.find("TEX"), std::string::npos) << p;
  EXPECT_EQ(p.find("FLAT_SPLIT"), std::string::npos) << p;
}
