// The texture scenes (scenes/texturing/, SPEC §5–§6) rendered by the
// reference: each shows what its description says, checked on chosen pixels
// and counts — the MIP map's purpose, the perspective distortion of screen
// interpolation, bump mapping's unchanged silhouette beside displacement,
// and the solid textures' Od at the object-space point (closed form).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "reference/solid_noise.h"
#include "scene/camera.h"
#include "scene/loader.h"
#include "scene/scene.h"

using namespace clshade;
using glm::dvec3;

namespace {

Scene load(const std::string& name) { return load_scene_file(CLSHADE_SOURCE_DIR "/scenes/texturing/" + name); }

dvec3 pixel(const ReferenceFrame& f, size_t p) {
  const float* c = f.frame.linear.rgb.data() + 3 * p;
  return {c[0], c[1], c[2]};
}

double diff(const dvec3& a, const dvec3& b) { return std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z); }

void expect_finite(const ReferenceFrame& f) {
  for (float v : f.frame.linear.rgb) ASSERT_TRUE(std::isfinite(v));
}

TEST(TextureScenes, MinificationTrilinearIsCloseToAreaAndNearestIsNot) {
  // The scene as shipped renders, then each filter on all four spheres:
  // its mean distance from the area filter, the ground truth, per pixel.
  const Scene scene = load("minification.json");
  const SceneGeometry g = build_scene_geometry(scene);
  expect_finite(render_reference(scene, g));
  auto with_material = [&](const std::string& name) {
    Scene s = scene;
    int material = -1;
    for (size_t k = 0; k < s.materials.size(); ++k)
      if (s.materials[k].name == name) material = int(k);
    EXPECT_GE(material, 0) << name;
    for (Object& o : s.objects) o.material = material;
    return render_reference(s, build_scene_geometry(s));
  };
  const char* filters[3] = {"nearest", "bilinear", "trilinear"};
  const ReferenceFrame area = with_material("area");
  double error[3] = {0, 0, 0};
  size_t count = 0;
  for (int k = 0; k < 3; ++k) {
    const ReferenceFrame f = with_material(filters[k]);
    ASSERT_EQ(f.triangle, area.triangle);
    for (size_t p = 0; p < f.triangle.size(); ++p)
      if (f.triangle[p] >= 0) {
        error[k] += diff(pixel(f, p), pixel(area, p));
        count += k == 0;
      }
  }
  ASSERT_GT(count, 5000u);
  for (double& e : error) e /= double(count);
  std::printf("[ measured ] mean |filter - area| per pixel (RGB sum): nearest %.4f, bilinear %.4f, trilinear %.4f\n",
              error[0], error[1], error[2]);
  EXPECT_LT(error[2], 0.5 * error[0]);  // the MIP map removes most of the aliasing
  EXPECT_LT(error[2], 0.5 * error[1]);
}

TEST(TextureScenes, ScreenInterpolationDistortsThePerspectivePlaneDoesNot) {
  const Scene scene = load("perspective.json");
  const SceneGeometry g = build_scene_geometry(scene);
  const ReferenceFrame f = render_reference(scene, g);
  expect_finite(f);
  // The planes are mirror images about x = 0 (same texture, same camera
  // axis): the perspective one reads the same as the screen one only where
  // uv happen to agree; count the rows where the halves differ.
  const int W = scene.image.width, H = scene.image.height;
  size_t differ = 0, both = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W / 2; ++i) {
      const size_t l = size_t(j) * W + i, r = size_t(j) * W + (i + W / 2);
      if (f.triangle[l] < 0 || f.triangle[r] < 0) continue;
      ++both;
      differ += diff(pixel(f, l), pixel(f, r)) > 0.05;
    }
  ASSERT_GT(both, 3000u);
  EXPECT_GT(double(differ) / double(both), 0.3);
}

TEST(TextureScenes, BumpKeepsTheSilhouetteDisplacementChangesIt) {
  Scene scene = load("bump.json");
  const SceneGeometry g = build_scene_geometry(scene);
  const ReferenceFrame f = render_reference(scene, g);
  expect_finite(f);
  // The same scene with the bump map removed: the same pixels covered, other colours.
  Scene plain = scene;
  plain.materials[0].bump.reset();
  const ReferenceFrame p = render_reference(plain, build_scene_geometry(plain));
  EXPECT_EQ(f.triangle, p.triangle);
  const size_t pixels = f.triangle.size();
  size_t changed = 0, covered[2] = {0, 0};
  for (size_t k = 0; k < pixels; ++k) {
    if (f.triangle[k] < 0) continue;
    ++covered[g.triangles[size_t(f.triangle[k])].object];
    if (g.triangles[size_t(f.triangle[k])].object == 0) changed += diff(pixel(f, k), pixel(p, k)) > 0.02;
  }
  EXPECT_GT(changed, covered[0] / 4);  // the bumps show in the shading
  EXPECT_GT(covered[1], covered[0] + covered[0] / 20);  // the displaced bumps stick out
}

// Od at the visible point: ambient only (ka = 1, Ia = 1, no lights), so a
// pixel is Od exactly: the pattern at inverse(M)·P, P where the pixel's ray
// meets its triangle.
TEST(TextureScenes, SolidTexturesAreTheirFormulaAtEveryPixel) {
  Scene scene = load("solid.json");
  scene.lights.clear();
  scene.ambient = dvec3(1);
  for (Material& m : scene.materials) {
    m.ka = 1;
    m.kd = 0;
    m.ks = 0;
  }
  const SceneGeometry g = build_scene_geometry(scene);
  const ReferenceFrame f = render_reference(scene, g);
  const int W = scene.image.width, H = scene.image.height;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  double worst = 0;
  size_t checked[2] = {0, 0};
  for (int j = 0; j < H; j += 2)
    for (int i = 0; i < W; i += 2) {
      const int32_t t = f.triangle[size_t(j) * W + i];
      if (t < 0) continue;
      const DrawTriangle& tri = g.triangles[size_t(t)];
      const dvec3 A = g.vertices[tri.v[0]].position, B = g.vertices[tri.v[1]].position, C = g.vertices[tri.v[2]].position;
      const Ray ray = camera_ray(m, pixel_ndc(i, j, W, H));
      const dvec3 n = glm::cross(B - A, C - A);
      const dvec3 P = ray.origin + ray.direction * (glm::dot(n, A - ray.origin) / glm::dot(n, ray.direction));
      const Object& o = scene.objects[tri.object];
      const dvec3 p = dvec3(glm::inverse(o.transform.matrix()) * glm::dvec4(P, 1));
      const dvec3 expect = ref::solid_color(*scene.materials[size_t(o.material)].solid, p);
      worst = std::max(worst, diff(pixel(f, size_t(j) * W + i), expect));
      ++checked[tri.object];
    }
  std::printf("[ worst    ] solid Od vs formula at the ray's point: %.3g (tolerance 1e-5)\n", worst);
  EXPECT_GT(checked[0], 500u);
  EXPECT_GT(checked[1], 500u);
  EXPECT_LT(worst, 1e-5);  // floats in the frame; the wood's ring edges move with P's rounding
}

}  // namespace
