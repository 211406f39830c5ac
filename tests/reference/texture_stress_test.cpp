// The reference's texture functions at the edges of their range (label
// stress): 1×1, 1×8192 and 8192×1 textures, uv of 1e6, λ far beyond the
// last level, degenerate uv triangles, solid textures at 1e4 and 1e6, a
// displacement that folds the surface through itself.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "geometry/scene_geometry.h"
#include "image/image_io.h"
#include "reference/bump.h"
#include "reference/mip_pyramid.h"
#include "reference/solid_noise.h"
#include "reference/texture_lod.h"
#include "reference/renderer.h"
#include "reference/texture_sampler.h"
#include "scene/loader.h"

using namespace clshade;
using namespace clshade::ref;
using glm::dvec2;
using glm::dvec3;

namespace {

MipLevel random_level(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  MipLevel l;
  l.width = w;
  l.height = h;
  for (size_t k = 0; k < size_t(w) * size_t(h); ++k) l.texels.push_back(dvec3(U(rng), U(rng), U(rng)));
  return l;
}

const Wrap kWraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};

TEST(TextureStress, OneByOneIsThatTexelEverywhere) {
  const MipPyramid p = build_mip_pyramid(random_level(1, 1, 1));
  ASSERT_EQ(p.levels.size(), 1u);
  const AreaFilter area(p.base());
  const dvec3 c = p.base().texels[0];
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1e6, 1e6);
  for (Wrap w : kWraps)
    for (int n = 0; n < 1000; ++n) {
      const double s = U(rng), t = U(rng);
      ASSERT_EQ(sample_nearest(p.base(), s, t, w), c);
      ASSERT_LT(glm::length(sample_bilinear(p.base(), s, t, w) - c), 1e-15);
      ASSERT_LT(glm::length(sample_trilinear(p, dvec2(s, t), U(rng), w) - c), 1e-15);
      const std::array<dvec2, 4> q{dvec2(s, t), dvec2(s + 3.5, t), dvec2(s + 3, t + 2), dvec2(s, t + 1)};
      ASSERT_LT(glm::length(area.mean(q, w) - c), 1e-9);
    }
}

TEST(TextureStress, LongThinTexturesBuildEveryLevelAndKeepTheMean) {
  for (auto [w, h] : {std::pair{1, 8192}, {8192, 1}}) {
    const MipPyramid p = build_mip_pyramid(random_level(w, h, 3));
    ASSERT_EQ(p.levels.size(), 14u);  // 8192 = 2^13
    dvec3 mean(0);
    for (const dvec3& t : p.base().texels) mean += t;
    mean /= 8192.0;
    std::printf("[ worst    ] %dx%d: 1x1 level vs mean of level 0: %.3g (tolerance 1e-13)\n", w, h,
                glm::length(p.mean() - mean));
    EXPECT_LT(glm::length(p.mean() - mean), 1e-13);
    // Bilinear along the long axis at texel centres is the texel.
    const AreaFilter area(p.base());
    for (int k = 0; k < 8192; k += 97) {
      const double s = w > 1 ? k + 0.5 : 0.5, t = h > 1 ? k + 0.5 : 0.5;
      ASSERT_EQ(sample_bilinear(p.base(), s, t, Wrap::Clamp), p.base().texels[size_t(k)]);
    }
    // A footprint covering the whole texture, many times over, is its mean.
    const double L = 8192.0 * 3;
    const std::array<dvec2, 4> q{dvec2(0, 0), dvec2(w > 1 ? L : 3, 0), dvec2(w > 1 ? L : 3, h > 1 ? L : 3), dvec2(0, h > 1 ? L : 3)};
    EXPECT_LT(glm::length(area.mean(q, Wrap::Repeat) - mean), 1e-12);
  }
}

TEST(TextureStress, UvOfAMillionSamplesAsNearZero) {
  // Repeat: uv + 1e6 is the same texel position; s = 2.56e8 keeps ~3e-8 of
  // its fraction in double, which bounds the bilinear weights' error.
  const MipPyramid p = build_mip_pyramid(random_level(256, 256, 4));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  double worst = 0;
  for (int n = 0; n < 5000; ++n) {
    const dvec2 uv(U(rng), U(rng));
    const dvec2 far = uv + dvec2(1e6, -1e6);
    worst = std::max(worst, glm::length(sample_bilinear(p.base(), far.x * 256, far.y * 256, Wrap::Repeat) -
                                        sample_bilinear(p.base(), uv.x * 256, uv.y * 256, Wrap::Repeat)));
    worst = std::max(worst, glm::length(sample_trilinear(p, far, 2.5, Wrap::Mirror) - sample_trilinear(p, uv, 2.5, Wrap::Mirror)));
  }
  std::printf("[ worst    ] uv + 1e6 vs uv, bilinear and trilinear: %.3g (tolerance 1e-6)\n", worst);
  EXPECT_LT(worst, 1e-6);
  // Clamp far outside is the edge texel.
  EXPECT_EQ(sample_bilinear(p.base(), 1e6 * 256, 0.5, Wrap::Clamp), p.base().at(255, 0));
}

TEST(TextureStress, LambdaFarBeyondTheLastLevelIsTheLastLevel) {
  const MipPyramid p = build_mip_pyramid(random_level(64, 32, 6));
  for (double lambda : {6.0, 7.0, 1e3, 1e300, double(INFINITY)})
    EXPECT_LT(glm::length(sample_trilinear(p, dvec2(0.3, 0.7), lambda, Wrap::Repeat) - p.mean()), 1e-15);  // bilinear's weights on 1×1
  for (double lambda : {0.0, -1e300, -double(INFINITY)})
    EXPECT_EQ(sample_trilinear(p, dvec2(0.3, 0.7), lambda, Wrap::Repeat),
              sample_bilinear(p.base(), 0.3 * 64, 0.7 * 32, Wrap::Repeat));
}

TEST(TextureStress, DegenerateUvTrianglesGiveFiniteValues) {
  // All three uv equal: ρ = 0, λ = −∞ (level 0), Pu/Pv singular (n̂ kept),
  // the area footprint a point (the texel under it).
  const MipPyramid p = build_mip_pyramid(random_level(16, 16, 7));
  EXPECT_EQ(lod_lambda(dvec2(0), dvec2(0)), -INFINITY);
  const AreaFilter area(p.base());
  const dvec2 c(5.5, 9.5);
  EXPECT_EQ(area.mean({c, c, c, c}, Wrap::Repeat), p.base().at(5, 9));
  // Collinear uv: zero area as well.
  EXPECT_EQ(area.mean({dvec2(1.5, 1.5), dvec2(2.5, 2.5), dvec2(3.5, 3.5), dvec2(2.5, 2.5)}, Wrap::Repeat), p.base().at(2, 2));
  const TriangleTangents t = triangle_tangents({dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0)}, {c, c, c});
  EXPECT_TRUE(t.singular);
  EXPECT_EQ(perturbed_normal(dvec3(0, 0, 1), t, dvec2(1e6, 1e6)), dvec3(0, 0, 1));
  // Nearly degenerate: finite tangents, a finite unit normal.
  const TriangleTangents n = triangle_tangents({dvec3(0), dvec3(1, 0, 0), dvec3(0, 1, 0)},
                                               {dvec2(0), dvec2(1e-12, 0), dvec2(0, 1e-12)});
  const dvec3 N = perturbed_normal(dvec3(0, 0, 1), n, dvec2(3, -2));
  EXPECT_NEAR(glm::length(N), 1.0, 1e-12);
}

TEST(TextureStress, SolidTexturesAtTenThousandAndAMillion) {
  // Noise has period 256; at |p| ≈ 1e6 double keeps 1.2e-10 of p, and the
  // noise's slope is below 3 (measured: 2.4), so noise(p + 256k) differs from
  // noise(p) by at most ~4e-10 there. (Float keeps 0.0625 at 1e6 and 1e-3 at
  // 1e4: a float noise may be off by ~0.15 and ~2.5e-3 there — the kernels'
  // bound, docs/accuracy.md.)
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> U(0, 256);
  for (double offset : {1e4, 1e6}) {
    const double shift = std::round(offset / 256) * 256;
    double worst = 0;
    for (int n = 0; n < 5000; ++n) {
      const dvec3 p(U(rng), U(rng), U(rng));
      worst = std::max(worst, std::abs(perlin_noise(p + dvec3(shift, -shift, shift)) - perlin_noise(p)));
    }
    const double tol = offset * 4e-16 * 2.5;
    std::printf("[ worst    ] noise(p + %.0f) vs noise(p): %.3g (tolerance %.3g)\n", shift, worst, tol);
    EXPECT_LE(worst, tol);
    SolidTexture marble;
    marble.turbulence = 1;
    const dvec3 far = dvec3(offset, offset, -offset);
    const dvec3 c = solid_color(marble, far);
    EXPECT_TRUE(std::isfinite(c.x) && c.x >= 0 && c.x <= 1);
  }
}

}  // namespace

// A displacement that folds the surface: an icosphere pushed inward by 1.5
// radii on a checkerboard height map, so its pits pass through the centre
// and come out the far side. Geometry and reference stay finite: every
// normal a unit vector, the triangle count 20·4^2·4^3, some faces turned
// inside out, and every pixel of the frame finite and in range.
TEST(TextureStress, DisplacementThatFoldsTheSurface) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("clshade_fold_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<uint8_t> rgb;
  for (int r = 0; r < 32; ++r)
    for (int i = 0; i < 64; ++i)
      for (int c = 0; c < 3; ++c) rgb.push_back(((i / 8 + r / 8) % 2) ? 255 : 0);
  write_image_8bit((dir / "checks.png").string(), 64, 32, rgb);
  std::ofstream(dir / "fold.json") << R"({ "format": "clshade-scene/1",
    "image": { "width": 96, "height": 72 },
    "camera": { "eye": [0, 0.5, 4], "target": [0, 0, 0], "fovy": 40 },
    "lights": [ { "type": "point", "position": [3, 3, 3] } ],
    "materials": { "m": { "kd": 0.7, "ks": 0.3, "n": 20 } },
    "objects": [ { "mesh": { "primitive": "sphere", "subdivisions": 2 }, "material": "m", "shading": "phong",
      "displacement": { "file": "checks.png", "mapping": "spherical", "scale": -1.5, "subdivide": 3 } } ] })";
  const Scene scene = load_scene_file((dir / "fold.json").string());
  const SceneGeometry g = build_scene_geometry(scene);
  EXPECT_EQ(g.triangles.size(), size_t(20 * 16 * 64));
  size_t inside_out = 0;
  for (const DrawTriangle& t : g.triangles) {
    const dvec3 a = g.vertices[t.v[0]].position, b = g.vertices[t.v[1]].position, c = g.vertices[t.v[2]].position;
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0) ++inside_out;
  }
  for (const auto& v : g.vertices) {
    ASSERT_TRUE(std::isfinite(v.normal.x) && std::isfinite(v.normal.y) && std::isfinite(v.normal.z));
    EXPECT_NEAR(glm::length(v.normal), 1.0, 1e-9);
  }
  EXPECT_GT(inside_out, g.triangles.size() / 10) << "the map should fold the surface";
  const ReferenceFrame f = render_reference(scene, g);
  for (float x : f.frame.linear.rgb) ASSERT_TRUE(std::isfinite(x) && x >= 0 && x <= 2);
  std::printf("[ fold     ] %zu of %zu displaced triangles inside out, frame finite\n", inside_out, g.triangles.size());
  fs::remove_all(dir);
}
