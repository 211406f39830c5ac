// The bench's textured armadillo (tools/bench/armadillo.json with the
// overrides of tools/bench/suite.json's textured cases) under `clshade
// check`'s rule, for the three cases issue 9 left failing:
//  - the area filter with a spherical mapping at 480×270, whose footprints
//    include self-intersecting ones (AreaFilter::mean: both parts count
//    positively; with winding numbers 12 of its pixels were off by up to 16),
//    and at 1920×1080, whose edge-on footprints need the corners formed
//    without cancellation;
//  - marble (f = 8, a = 6) at 1920×1080, whose pixels seen within a few
//    degrees of edge-on need the solid texture's point from the exact ray
//    (kernels/solid_point.h; docs/accuracy.md, "The bench's textured
//    armadillo under clshade check").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "scene/loader.h"
#include "support/backend_harness.h"
#include "support/cgal_data.h"
#include "verify/check.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

// The bench scene with its mesh from the build's data folder.
Scene armadillo(int width, int height) {
  const std::string mesh = clshade::testing::cgal_mesh("armadillo.off");
  EXPECT_FALSE(mesh.empty()) << "needs " << clshade::testing::kCgalArchive << " (Debian's libcgal-demo)";
  Scene s = load_scene_file(CLSHADE_SOURCE_DIR "/tools/bench/armadillo.json");
  s.objects[0].mesh = MeshFile{mesh};
  s.image.width = width;
  s.image.height = height;
  return s;
}

CheckResult check(const Scene& scene) {
  SceneGeometry geometry = build_scene_geometry(scene);
  return check_scene(clshade::testing::opencl_backend(), scene, geometry, KernelOptions{});
}

void print(const char* what, const CheckResult& r) {
  std::printf("[%s, %s] all: max %.3g RMSE %.3g, %zu values off by >1; smooth: max %.3g, worst 8-bit %d\n", what,
              r.variant.c_str(), r.comparison.all.max_abs, r.comparison.all.rmse, r.comparison.all.count_8bit_off,
              r.comparison.smooth.max_abs, r.worst_smooth_8bit);
}

}  // namespace

// The bench's area-filtered armadillo: its 2048² colour texture, made as
// tools/bench.sh makes it, through the spherical mapping.
Scene area_armadillo(int width, int height) {
  const fs::path data = fs::path(CLSHADE_BINARY_DIR) / "data";
  if (!fs::exists(data / "bench_colour_2048.png")) {
    const std::string cmd = "python3 " CLSHADE_SOURCE_DIR "/tools/bench/make_bench_textures.py '" + data.string() + "' > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  Scene scene = armadillo(width, height);
  Texture t;
  t.file = (data / "bench_colour_2048.png").string();
  t.coordinates.mapping = UvMapping::Spherical;
  t.filter = TextureFilter::Area;
  scene.materials[0].textures.push_back(t);
  return scene;
}

TEST(TexturedArmadillo, AreaFilterPassesCheckAt480x270) {
  const CheckResult r = check(area_armadillo(480, 270));
  print("armadillo, area filter, 480x270", r);
  EXPECT_LE(r.worst_smooth_8bit, 1);
  EXPECT_EQ(r.comparison.all.count_8bit_off, 0u);  // was 17 values
  EXPECT_LT(r.comparison.smooth.max_abs, 0.01);     // was 0.065
}

// At 1920×1080 the footprints seen edge-on from the mapping's centre are up
// to 70 000× longer than wide; with each corner formed as the difference of
// two float mappings (ulp(v) ≈ 1.2e-4 texels at v ≈ 0.9, their width) 38
// values were off, worst 16 levels. tex_corner_change now forms the change
// itself (computed_uv_delta, texture_lanes_test).
TEST(TexturedArmadillo, AreaFilterPassesCheckAt1920x1080) {
  const CheckResult r = check(area_armadillo(1920, 1080));
  print("armadillo, area filter, 1920x1080", r);
  EXPECT_LE(r.worst_smooth_8bit, 1);  // was 16
  EXPECT_EQ(r.comparison.all.count_8bit_off, 0u);  // was 38 values
}

// Marble at f = 8 changes by up to 90 per object unit where the surface is
// seen edge-on, and the float ray/plane point lies ~½ε·|P − eye|/|cos θ|
// from the exact one along the ray: with p = to_object · P, 5 values (3
// pixels within 2° of edge-on) were 2 levels off, max 0.0083 away from
// discontinuities, RMSE 4.1e-5. kernels/solid_point.h finds p from the exact
// ray in double (texture_test's SolidPointIsTheExactHitPoint).
TEST(TexturedArmadillo, MarblePassesCheckAt1920x1080) {
  Scene scene = armadillo(1920, 1080);
  SolidTexture m;
  m.pattern = SolidPattern::Marble;
  m.colors[0] = glm::dvec3(0.85, 0.8, 0.7);
  m.colors[1] = glm::dvec3(0.3, 0.25, 0.35);
  m.frequency = 8;
  m.turbulence = 6;
  scene.materials[0].solid = m;
  const CheckResult r = check(scene);
  print("armadillo, marble, 1920x1080", r);
  EXPECT_LE(r.worst_smooth_8bit, 1);               // was 2
  EXPECT_EQ(r.comparison.all.count_8bit_off, 0u);  // was 15 values (5 away from discontinuities)
  EXPECT_LT(r.comparison.smooth.max_abs, 0.003);   // was 0.0083
}
