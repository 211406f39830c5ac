// Whole frames, kernels against the reference, for every shipped scene (and
// the built-in default): the acceptance rule of `clshade check` — away from
// discontinuities no 8-bit value differs by more than 1, and fewer than 0.1 %
// of all values do. Covers flat, Gouraud (perspective and screen), Phong,
// every light kind, depth cueing and every mapping mode, as the scenes do.
#include <gtest/gtest.h>

#include <filesystem>

#include "check.h"
#include "opencl/opencl_renderer.h"
#include "kernel_harness.h"
#include "scene_loader.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out = {"(default)"};
  for (const auto& e : fs::directory_iterator(CLSHADE_SOURCE_DIR "/scenes"))
    if (e.path().extension() == ".json") out.push_back(e.path().filename().string());
  std::sort(out.begin() + 1, out.end());
  return out;
}

void expect_scene_passes(const std::string& name, const cl_runtime::KernelOptions& options) {
  Scene scene = name == "(default)" ? default_scene() : load_scene_file(CLSHADE_SOURCE_DIR "/scenes/" + name);
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::runtime(), scene, geometry, options);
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

// One pixel per work-item where the 8-wide kernel would serve (Phong scenes).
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
  EXPECT_LT(differ, host.size() / 100) << name;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, ::testing::ValuesIn(shipped_scenes()), [](const auto& info) {
  std::string n = info.param == "(default)" ? "default_builtin" : info.param.substr(0, info.param.size() - 5);
  for (auto& c : n)
    if (!isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

// A real mesh: CGAL's armadillo (52k triangles), when tools/bench_armadillo.sh
// has extracted it from Debian's libcgal-demo; at a quarter of its pixels.
TEST(RealMesh, ArmadilloMatchesReference) {
  if (!fs::exists(CLSHADE_SOURCE_DIR "/build/data/armadillo.off"))
    GTEST_SKIP() << "build/data/armadillo.off not extracted (tools/bench_armadillo.sh does it)";
  Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/tools/bench/armadillo.json");
  scene.image.width = 960;
  scene.image.height = 540;
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::runtime(), scene, geometry);
  std::printf("[armadillo 960x540] worst 8-bit difference away from discontinuities %d, %.4f%% of values off by >1\n",
              r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
  EXPECT_TRUE(r.passes(1, 0.001));
}
