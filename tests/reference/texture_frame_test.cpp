// Whole reference frames with textures, bump maps and solid textures (SPEC
// §5, §6), built in code: values at chosen pixels against closed forms (the
// visible point, its uv and λ worked out from the camera by hand), every
// shading model, the kt target's layers, and the discontinuity mask at the
// atan2 seam and the horizon.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "geometry/scene_geometry.h"
#include "reference/mip_pyramid.h"
#include "reference/renderer.h"
#include "reference/solid_noise.h"
#include "reference/surface_detail.h"
#include "reference/texture_sampler.h"
#include "scene/camera.h"
#include "support/triangle_objects.h"
#include "base/errors.h"
#include "verify/compare.h"
#include "verify/reference_comparison.h"

using namespace clshade;
using glm::dvec2;
using glm::dvec3;

namespace {

const int kSize = 64;
const double kTan = std::tan(glm::radians(20.0));  // fovy 40

// Camera at (0, 0, 5) looking at the origin, one directional light along −z
// of intensity 1, kd = 1 and nothing else: a surface facing +z shows Od.
Scene base_scene() {
  Scene s;
  s.image.width = s.image.height = kSize;
  s.camera.eye = dvec3(0, 0, 5);
  s.camera.target = dvec3(0);
  s.camera.fovy = 40;
  s.camera.near = 0.1;
  s.camera.far = 100;
  Light l;
  l.type = LightType::Directional;
  l.direction = dvec3(0, 0, -1);
  s.lights.push_back(l);
  Material m;
  m.name = "m";
  s.materials.push_back(m);
  return s;
}

// The square [−h, h]² at z (two triangles facing +z) with uv = (x/2h + ½, y/2h + ½).
uint32_t add_square(Scene& s, SceneGeometry& g, double h, double z, Object o = {}) {
  const uint32_t first = uint32_t(g.vertices.size());
  const uint32_t obj = clshade::testing::append_triangle_object(
      s, g, {dvec3(-h, -h, z), dvec3(h, -h, z), dvec3(h, h, z), dvec3(-h, h, z)}, {{0, 1, 2}, {0, 2, 3}}, o);
  for (uint32_t v = first; v < g.vertices.size(); ++v) {
    const dvec3 p = g.vertices[v].position;
    g.vertices[v].uv = dvec2(p.x / (2 * h) + 0.5, p.y / (2 * h) + 0.5);
  }
  g.objects[obj].box_lo = dvec3(-h, -h, z);
  g.objects[obj].box_hi = dvec3(h, h, z);
  return obj;
}

// The image for texture slot `texture` of material `material`.
void attach_image(SceneGeometry& g, const Scene& s, size_t material, const TextureImage& image, bool bump = false) {
  g.images.push_back(std::make_shared<TextureImage>(image));
  g.material_images.resize(s.materials.size());
  if (bump) g.material_images[material].bump = int(g.images.size()) - 1;
  else g.material_images[material].textures.push_back(int(g.images.size()) - 1);
}

TextureImage image_of(int w, int h, const std::function<glm::vec3(int, int)>& f) {
  TextureImage t;
  t.path = "test";
  t.width = w;
  t.height = h;
  for (int r = 0; r < h; ++r)
    for (int i = 0; i < w; ++i) t.texels.push_back(f(i, r));
  return t;
}

ref::MipLevel level_of(const TextureImage& t) {
  ref::MipLevel l;
  l.width = t.width;
  l.height = t.height;
  l.texels.assign(t.texels.begin(), t.texels.end());
  return l;
}

// The visible point on the plane z = z0 at pixel (i, j), by hand.
dvec3 point_on_plane(int i, int j, double z0) {
  const double x = 2 * (i + 0.5) / kSize - 1, y = 1 - 2 * (j + 0.5) / kSize;
  const double depth = 5 - z0;
  return {x * kTan * depth, y * kTan * depth, z0};
}

dvec3 pixel(const ReferenceFrame& f, int i, int j) {
  const float* p = f.frame.linear.at(i, j);
  return {p[0], p[1], p[2]};
}

Texture texture(TextureFilter filter, Wrap wrap = Wrap::Repeat, TextureTarget target = TextureTarget::Od) {
  Texture t;
  t.file = "test";
  t.filter = filter;
  t.wrap = wrap;
  t.target = target;
  return t;
}

TEST(TextureFrame, NearestShowsTheTexelUnderEachPixel) {
  Scene s = base_scene();
  SceneGeometry g;
  s.materials[0].textures.push_back(texture(TextureFilter::Nearest));
  add_square(s, g, 1, 0);
  const TextureImage img = image_of(8, 8, [](int i, int r) { return glm::vec3(i / 8.f, r / 8.f, 0.5f); });
  attach_image(g, s, 0, img);
  const ReferenceFrame f = render_reference(s, g);
  int checked = 0;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      const dvec3 P = point_on_plane(i, j, 0);
      if (std::abs(P.x) >= 1 || std::abs(P.y) >= 1) continue;
      const double s8 = (P.x / 2 + 0.5) * 8, t8 = (P.y / 2 + 0.5) * 8;
      if (std::abs(s8 - std::round(s8)) < 1e-9 || std::abs(t8 - std::round(t8)) < 1e-9) continue;
      const int ti = int(std::floor(s8)), tr = int(std::floor(t8));
      ASSERT_EQ(pixel(f, i, j), dvec3(img.at(ti, tr))) << i << "," << j;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  EXPECT_FALSE(f.seam_u.empty());  // textured: the mask's inputs exist
  EXPECT_TRUE(std::isnan(f.seam_u[size_t(kSize / 2) * kSize + kSize / 2]));
}

TEST(TextureFrame, TrilinearUsesTheClosedFormLambdaAndAreaTheClosedFormSquare) {
  // A square at z = 0 seen from distance 5: one pixel is 2·5·tan20°/64 world
  // units wide, so ρ = 256·that/(2h) in level-0 texels, the same everywhere.
  const double h = 1;
  const double world_per_pixel = 2 * 5 * kTan / kSize;
  const double rho = 256 * world_per_pixel / (2 * h);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0, 1);
  const TextureImage img = image_of(256, 256, [&](int, int) { return glm::vec3(U(rng), U(rng), U(rng)); });
  const ref::MipPyramid pyr = ref::build_mip_pyramid(level_of(img));
  const ref::AreaFilter area(pyr.base());
  for (TextureFilter filter : {TextureFilter::Trilinear, TextureFilter::Area, TextureFilter::Bilinear}) {
    Scene s = base_scene();
    SceneGeometry g;
    s.materials[0].textures.push_back(texture(filter));
    add_square(s, g, h, 0);
    attach_image(g, s, 0, img);
    const ReferenceFrame f = render_reference(s, g);
    double worst = 0;
    int checked = 0;
    for (int j = 0; j < kSize; j += 3)
      for (int i = 0; i < kSize; i += 3) {
        const dvec3 P = point_on_plane(i, j, 0);
        if (std::abs(P.x) > 0.95 || std::abs(P.y) > 0.95) continue;
        ++checked;
        const dvec2 uv(P.x / 2 + 0.5, P.y / 2 + 0.5);
        dvec3 expect;
        if (filter == TextureFilter::Trilinear) {
          expect = ref::sample_trilinear(pyr, uv, std::log2(rho), Wrap::Repeat);
        } else if (filter == TextureFilter::Bilinear) {
          expect = ref::sample_bilinear(pyr.base(), uv.x * 256, uv.y * 256, Wrap::Repeat);
        } else {
          const double half = 0.5 * rho;  // the footprint: an axis-aligned square of side ρ
          const dvec2 c = uv * 256.0;
          expect = area.mean({c + dvec2(-half, half), c + dvec2(half, half), c + dvec2(half, -half), c + dvec2(-half, -half)},
                             Wrap::Repeat);
        }
        const dvec3 got = pixel(f, i, j);
        worst = std::max(worst, std::abs(got.x - expect.x) + std::abs(got.y - expect.y) + std::abs(got.z - expect.z));
      }
    EXPECT_GT(checked, 100);
    EXPECT_LT(worst, 1e-6) << int(filter);  // the frame stores floats
  }
}

TEST(TextureFrame, AreaFootprintAtTheHorizonTakesTheMean) {
  // A ground plane y = −1 seen from the eye looking along −z: rows just below
  // the horizon have corners whose rays never meet it.
  Scene s = base_scene();
  s.camera.eye = dvec3(0, 0, 0);
  s.camera.target = dvec3(0, 0, -1);
  s.camera.far = 1e6;
  s.lights[0].direction = dvec3(0, -1, 0);
  SceneGeometry g;
  s.materials[0].textures.push_back(texture(TextureFilter::Area));
  const double R = 1e5;
  const uint32_t obj = clshade::testing::append_triangle_object(
      s, g, {dvec3(-R, -1, R), dvec3(R, -1, R), dvec3(R, -1, -R), dvec3(-R, -1, -R)}, {{0, 1, 2}, {0, 2, 3}}, Object{});
  for (uint32_t v = 0; v < 4; ++v) g.vertices[v].uv = dvec2(g.vertices[v].position.x, -g.vertices[v].position.z);
  g.objects[obj].box_lo = dvec3(-R, -1, -R);
  g.objects[obj].box_hi = dvec3(R, -1, R);
  const TextureImage img = image_of(4, 4, [](int i, int r) { return glm::vec3(float((i + r) % 2), 0.25f, 0.f); });
  attach_image(g, s, 0, img);
  const ReferenceFrame f = render_reference(s, g);
  // Row H/2 (just below the horizon at y_ndc = 0): its top corners lie on
  // the horizon line, whose rays are parallel to the plane.
  const int j = kSize / 2;
  const size_t p = size_t(j) * kSize + kSize / 2;
  ASSERT_GE(f.triangle[p], 0);
  EXPECT_EQ(f.horizon[p], 1);
  EXPECT_NEAR(pixel(f, kSize / 2, j).x, 0.5, 1e-7);  // the checkerboard's mean
  EXPECT_EQ(f.horizon[size_t(kSize - 1) * kSize + kSize / 2], 0);
}

TEST(TextureFrame, GouraudAndFlatModulateDAndSpWithThePixelsOd) {
  for (Shading shading : {Shading::Gouraud, Shading::Flat}) {
    Scene s = base_scene();
    s.ambient = dvec3(0.5);
    s.materials[0].ka = 0.2;
    SceneGeometry g;
    s.materials[0].textures.push_back(texture(TextureFilter::Nearest));
    Object o;
    o.shading = shading;
    add_square(s, g, 1, 0, o);
    const TextureImage img = image_of(4, 4, [](int i, int r) { return glm::vec3(i / 4.f, r / 4.f, 1.f); });
    attach_image(g, s, 0, img);
    const ReferenceFrame f = render_reference(s, g);
    // D = Ia·ka + kd·1 = 1.1 at every vertex and the centroid; Sp = 0.
    for (auto [i, j] : {std::pair{20, 20}, {40, 25}, {33, 45}}) {
      const dvec3 P = point_on_plane(i, j, 0);
      const int ti = int(std::floor((P.x / 2 + 0.5) * 4)), tr = int(std::floor((P.y / 2 + 0.5) * 4));
      const dvec3 expect = dvec3(img.at(ti, tr)) * 1.1;
      EXPECT_LT(glm::length(pixel(f, i, j) - expect), 1e-6) << int(shading) << " " << i << "," << j;
    }
  }
}

TEST(TextureFrame, SolidMarbleIsTheFormulaAtTheObjectSpacePoint) {
  for (Shading shading : {Shading::Phong, Shading::Gouraud, Shading::Flat}) {
    Scene s = base_scene();
    SolidTexture marble;
    marble.pattern = SolidPattern::Marble;
    marble.colors[0] = dvec3(0.1, 0.1, 0.3);
    marble.colors[1] = dvec3(0.9, 0.8, 0.7);
    marble.frequency = 3;
    marble.turbulence = 2;
    s.materials[0].solid = marble;
    SceneGeometry g;
    Object o;
    o.shading = shading;
    o.transform.translate = dvec3(0.5, 0, 0);
    o.transform.scale = dvec3(2);
    // Built in world space: the object-space point is (P − t)/2.
    add_square(s, g, 1, 0, o);
    const ReferenceFrame f = render_reference(s, g);
    for (auto [i, j] : {std::pair{20, 20}, {40, 25}, {33, 45}}) {
      const dvec3 P = point_on_plane(i, j, 0);
      const dvec3 expect = ref::solid_color(marble, (P - dvec3(0.5, 0, 0)) / 2.0);
      EXPECT_LT(glm::length(pixel(f, i, j) - expect), 1e-6) << int(shading);
    }
  }
}

TEST(TextureFrame, BumpOnARampTiltsThePhongNormalByTheClosedForm) {
  // Height (i + ½)/32 along u, clamp: B = scale·u inside; uv = x/2 + ½, so
  // the surface imitated is z = scale·(x/2 + ½), normal (−scale/2, 0, 1),
  // and the light along −z gives I = 1/√(1 + scale²/4).
  Scene s = base_scene();
  BumpMap bump;
  bump.file = "h";
  bump.scale = 0.5;
  bump.wrap = Wrap::Clamp;
  s.materials[0].bump = bump;
  SceneGeometry g;
  add_square(s, g, 1, 0);
  attach_image(g, s, 0, image_of(32, 32, [](int i, int) { return glm::vec3((i + 0.5f) / 32); }), true);
  const ReferenceFrame f = render_reference(s, g);
  for (auto [i, j] : {std::pair{20, 20}, {40, 25}, {33, 45}})
    EXPECT_NEAR(pixel(f, i, j).x, 1 / std::sqrt(1 + 0.0625), 1e-6);
}

TEST(TextureFrame, KtTextureMakesLayersWithThePixelsKt) {
  // A white square with kt = u (a ramp texture) before a red one.
  Scene s = base_scene();
  Material red;
  red.name = "red";
  red.Od = dvec3(1, 0, 0);
  s.materials.push_back(red);
  s.materials[0].textures.push_back(texture(TextureFilter::Nearest, Wrap::Clamp, TextureTarget::kt));
  SceneGeometry g;
  Object front, back;
  back.material = 1;
  add_square(s, g, 1, -1, back);
  add_square(s, g, 0.8, 0, front);
  g.material_images.resize(2);
  attach_image(g, s, 0, image_of(16, 1, [](int i, int) { return glm::vec3((i + 0.5f) / 16); }));
  apply_material_defaults(s);
  ASSERT_TRUE(has_layers(s));
  const ReferenceFrame f = render_reference(s, g);
  for (auto [i, j] : {std::pair{25, 30}, {32, 32}, {40, 35}}) {
    const dvec3 P = point_on_plane(i, j, 0);
    const double u = P.x / 1.6 + 0.5;
    const double kt = (std::floor(u * 16) + 0.5) / 16;
    EXPECT_EQ(f.layers[size_t(j) * kSize + i], 1);
    EXPECT_LT(glm::length(pixel(f, i, j) - ((1 - kt) * dvec3(1) + kt * dvec3(1, 0, 0))), 1e-6);
  }
}

TEST(TextureFrame, CylindricalSeamIsMaskedAndNothingElseOnTheSphere) {
  // An icosphere (no mesh uv: nothing split) seen from −z, cylindrical
  // mapping: the atan2 seam (d.x = 0, d.z < 0) runs down the image's middle.
  Scene s = base_scene();
  s.camera.eye = dvec3(0, 0, -5);
  s.lights[0].direction = dvec3(0, 0, 1);
  s.image.width = s.image.height = 96;
  Texture t = texture(TextureFilter::Bilinear);
  t.coordinates.mapping = UvMapping::Cylindrical;
  s.materials[0].textures.push_back(t);
  Object o;
  Primitive sphere;
  sphere.kind = "sphere";
  sphere.subdivisions = 4;
  o.mesh = sphere;
  s.objects.push_back(o);
  SceneGeometry g = build_scene_geometry(s);
  g.objects[0].box_lo = dvec3(-1);
  g.objects[0].box_hi = dvec3(1);
  g.images.clear();
  g.material_images.clear();
  attach_image(g, s, 0, image_of(64, 32, [](int i, int) { return glm::vec3(i / 64.f); }));
  const ReferenceFrame f = render_reference(s, g);
  const ReferenceComparison c = compare_with_reference(s, g, f, f.frame.linear);
  const int W = 96, mid = W / 2, row = W / 2;
  // Seen from −z, +x is on the image's left; the seam is at x = 0.
  EXPECT_TRUE(c.mask[size_t(row) * W + mid] || c.mask[size_t(row) * W + mid - 1]);
  size_t masked_inside = 0, inside = 0;
  for (int j = 30; j < 66; ++j)
    for (int i = 30; i < 66; ++i) {
      if (std::abs(i - mid) <= 2) continue;
      ++inside;
      masked_inside += c.mask[size_t(j) * W + i];
    }
  EXPECT_EQ(masked_inside, 0u) << "of " << inside;
  // The seam flag itself is tight: only the columns beside it.
  size_t seam_columns = 0;
  for (int i = 30; i < 66; ++i) seam_columns += c.mask[size_t(row) * W + i];
  EXPECT_LE(seam_columns, 2u);
}

TEST(TextureFrame, MissingImagesAreARenderError) {
  Scene s = base_scene();
  SceneGeometry g;
  s.materials[0].textures.push_back(texture(TextureFilter::Nearest));
  add_square(s, g, 1, 0);
  EXPECT_THROW(render_reference(s, g), RenderError);
}

}  // namespace
