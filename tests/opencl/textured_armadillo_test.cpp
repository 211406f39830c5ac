// The bench's textured armadillo (tools/bench/armadillo.json with the
// overrides of tools/bench/suite.json's textured cases) under `clshade
// check`'s rule, for the two cases issue 9 left failing:
//  - the area filter with a spherical mapping at 480×270, whose footprints
//    include self-intersecting ones (AreaFilter::mean: both parts count
//    positively; with winding numbers 12 of its pixels were off by up to 16),
//    and at 1920×1080, whose edge-on footprints need the corners formed
//    without cancellation;
//  - marble (f = 8, a = 6) at 1920×1080, where every pixel off by more than
//    one 8-bit level is a surface seen within a few degrees of edge-on: the
//    kernels' float ray/plane hit lies up to ~ε·|P − eye|/|cos θ| along the
//    ray from the exact point, and the marble there changes faster than that
//    (docs/accuracy.md, "Solid textures at 1080p"). The test checks that
//    explanation pixel by pixel against the reference's own pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "image/image.h"
#include "reference/solid_noise.h"
#include "reference/texture_lod.h"
#include "scene/camera.h"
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

TEST(TexturedArmadillo, MarbleDifferencesAreTheFloatHitPointAtGrazingAngles) {
  Scene scene = armadillo(1920, 1080);
  SolidTexture m;
  m.pattern = SolidPattern::Marble;
  m.colors[0] = glm::dvec3(0.85, 0.8, 0.7);
  m.colors[1] = glm::dvec3(0.3, 0.25, 0.35);
  m.frequency = 8;
  m.turbulence = 6;
  scene.materials[0].solid = m;
  const SceneGeometry geometry = build_scene_geometry(scene);
  const CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, KernelOptions{});
  print("armadillo, marble, 1920x1080", r);
  EXPECT_LT(r.comparison.all.share_8bit_off, 1e-5);

  const int W = scene.image.width, H = scene.image.height;
  const CameraMatrices cm = camera_matrices(scene.camera, W, H);
  const glm::dmat4 to_object = glm::inverse(scene.objects[0].transform.matrix());
  const glm::dvec3 eye = scene.camera.eye;
  const double eps = std::ldexp(1.0, -24);
  const auto k8 = encode_8bit(apply_mapping(r.kernel.linear, scene.image.mapping), scene.image.encoding);
  const auto r8 = encode_8bit(apply_mapping(r.reference.frame.linear, scene.image.mapping), scene.image.encoding);
  int explained = 0, off = 0;
  double worst_cos = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t p = size_t(j) * W + i;
      const int32_t tri = r.reference.triangle[p];
      if (r.mask[p] || tri < 0) continue;
      int diff = 0;
      for (size_t c = 3 * p; c < 3 * p + 3; ++c) diff = std::max(diff, std::abs(int(k8[c]) - int(r8[c])));
      if (diff <= 1) continue;  // check's rule holds here
      ++off;
      const DrawTriangle& t = geometry.triangles[size_t(tri)];
      const std::array<glm::dvec3, 3> P{geometry.vertices[t.v[0]].position, geometry.vertices[t.v[1]].position,
                                        geometry.vertices[t.v[2]].position};
      const auto ab = ref::plane_weights_at(cm, P, glm::dvec2(i + 0.5, j + 0.5), W, H);
      ASSERT_TRUE(ab);
      const glm::dvec3 X = P[0] + ab->x * (P[1] - P[0]) + ab->y * (P[2] - P[0]);
      const glm::dvec3 dir = glm::normalize(X - eye), n = glm::normalize(glm::cross(P[1] - P[0], P[2] - P[0]));
      const double cos_theta = std::abs(glm::dot(n, dir));
      worst_cos = std::max(worst_cos, cos_theta);
      // The float hit point's error along the ray (measured: 0.4–0.6 of ε·|X − eye|/|cos θ|), doubled.
      const double reach = 2 * eps * glm::length(X - eye) / cos_theta;
      auto t_at = [&](double s) { return ref::solid_blend(m, glm::dvec3(to_object * glm::dvec4(X + s * dir, 1))); };
      const double t0 = t_at(0);
      double spread = 0;
      for (int k = -32; k <= 32; ++k) spread = std::max(spread, std::abs(t_at(reach * k / 32.0) - t0));
      // Pixel = Od·D + S with S ≥ 0, so D ≤ pixel/Od: a change of t moves the pixel by at most spread·|c1 − c0|·D.
      bool ok = true;
      for (int c = 0; c < 3; ++c) {
        const double od = m.colors[0][c] + t0 * (m.colors[1][c] - m.colors[0][c]);
        const double gain = r.reference.frame.linear.rgb[3 * p + c] / od;
        const double bound = spread * std::abs(m.colors[1][c] - m.colors[0][c]) * gain + 1e-3;
        ok &= std::abs(double(r.kernel.linear.rgb[3 * p + c]) - r.reference.frame.linear.rgb[3 * p + c]) <= bound;
      }
      explained += ok;
      EXPECT_TRUE(ok) << "pixel (" << i << ", " << j << "): |cos θ| " << cos_theta << ", t spread " << spread;
    }
  std::printf("[marble 1080p] %d smooth pixels off by more than one 8-bit level, %d within the float hit point's reach along "
              "the ray; largest |cos θ| among them %.3f\n", off, explained, worst_cos);
  EXPECT_LT(worst_cos, 0.1);  // all within 6° of edge-on
}
