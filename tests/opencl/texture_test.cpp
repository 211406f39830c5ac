// The texturing stage's kernel functions (kernels/texture_sampling.h,
// texture_coords.h, bump.h, solid_noise.h, through kernels/texture_probes.cl)
// and the kernels' pyramid builder (host/opencl/device_textures.cpp) against
// the reference's twins (host/reference/: mip_pyramid, texture_sampler,
// texture_lod, bump, solid_noise; double, no shared code) on thousands of
// random inputs. Each check prints its worst error beside its tolerance.
//
// The kernels take float inputs; each twin is given the same float values
// (converted exactly to double), so what is measured is the kernels' own
// arithmetic, not the rounding of their inputs (docs/accuracy.md states that).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "geometry/uv_mapping.h"
#include "opencl/device_records.h"
#include "opencl/device_textures.h"
#include "reference/bump.h"
#include "reference/mip_pyramid.h"
#include "reference/solid_noise.h"
#include "reference/texture_lod.h"
#include "reference/texture_sampler.h"
#include "scene/camera.h"
#include "support/kernel_harness.h"
#include "support/texture_probe_harness.h"

namespace clshade {
namespace {

using namespace cl_runtime;
using namespace clshade::testing;
using clshade::testing::buffer_of;
using clshade::testing::output_buffer;
using clshade::testing::read_back;
using clshade::testing::run_1d;
using clshade::testing::runtime;

// --- layouts ---------------------------------------------------------------------

TEST(TextureRecords, LayoutsMatchTheKernels) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  cl::Buffer out = output_buffer<cl_uint>(10);
  KernelCall(prog, "probe_texture_layout").buffer(out).run(1);
  const auto got = read_back<cl_uint>(out, 10);
  const std::vector<size_t> want = {sizeof(ClsTexLevel), sizeof(ClsTexture), sizeof(ClsMaterialTextures),
                                    sizeof(ClsSolid), sizeof(ClsObjectSpace), offsetof(ClsTexture, mapping),
                                    offsetof(ClsTexture, bump_scale), offsetof(ClsMaterialTextures, bump),
                                    offsetof(ClsSolid, octaves), offsetof(ClsObjectSpace, box_lo)};
  for (size_t k = 0; k < want.size(); ++k) EXPECT_EQ(got[k], want[k]) << "entry " << k;
}

// --- the pyramid -------------------------------------------------------------

TEST(TexturePyramid, MatchesTheReferencesBuilder) {
  std::mt19937 rng(11);
  Worst worst{"kernels' pyramid vs reference's (sizes 1x1 … 67x45, 5x3, 1xN, Nx1), float texels", 1e-6};
  const std::vector<std::pair<int, int>> sizes = {{1, 1}, {5, 3}, {1, 9}, {9, 1}, {2, 2}, {7, 7},
                                                  {16, 8}, {67, 45}, {64, 64}, {3, 50}, {256, 1}};
  for (auto [w, h] : sizes) {
    const TextureImage im = random_image(rng, w, h);
    const auto mine = build_mip_pyramid(im);
    const ref::MipPyramid theirs = ref::build_mip_pyramid(im);
    ASSERT_EQ(mine.size(), theirs.levels.size()) << w << "x" << h;
    for (size_t k = 0; k < mine.size(); ++k) {
      ASSERT_EQ(mine[k].width, theirs.levels[k].width);
      ASSERT_EQ(mine[k].height, theirs.levels[k].height);
      for (size_t t = 0; t < mine[k].texels.size(); ++t)
        worst.add(max_abs(glm::dvec3(mine[k].texels[t]), theirs.levels[k].texels[t]),
                  std::to_string(w) + "x" + std::to_string(h) + " level " + std::to_string(k));
    }
  }
  EXPECT_TRUE(worst.ok());
}

TEST(TexturePyramid, LevelSizesAndFormatBytes) {
  std::mt19937 rng(3);
  const TextureImage im = random_image(rng, 5, 3);
  const auto p = build_mip_pyramid(im);
  ASSERT_EQ(p.size(), 3u);  // 5x3, 2x1, 1x1
  EXPECT_EQ(p[1].width, 2);
  EXPECT_EQ(p[1].height, 1);
  for (TexelFormat f : {TexelFormat::Float, TexelFormat::Half, TexelFormat::Srgb8}) {
    std::vector<uint8_t> bytes;
    std::vector<ClsTexLevel> levels;
    append_levels(p, f, bytes, levels);
    const size_t per = f == TexelFormat::Float ? 16 : f == TexelFormat::Half ? 8 : 4;
    ASSERT_EQ(levels.size(), 3u);
    EXPECT_EQ(levels[1].offset % 16, 0u);
    EXPECT_GE(bytes.size(), levels[2].offset + per);
    EXPECT_EQ(levels[1].offset, (15 * per + 15) / 16 * 16);
  }
}

// --- sampling -------------------------------------------------------------------

// (u, v) at random, at exact texel centres and edges, negative and huge.
std::vector<glm::vec4> sample_points(std::mt19937& rng, int w, int h, int n) {
  std::uniform_real_distribution<float> u01(0, 1), wide(-3, 4), huge(-1e3f, 1e3f);
  std::uniform_int_distribution<int> pick(0, 3), col(-2 * w, 3 * w), row(-2 * h, 3 * h);
  std::vector<glm::vec4> v;
  for (int k = 0; k < n; ++k) {
    switch (pick(rng)) {
      case 0: v.push_back({u01(rng), u01(rng), 0, 0}); break;
      case 1: v.push_back({wide(rng), wide(rng), 0, 0}); break;
      case 2: v.push_back({huge(rng), huge(rng), 0, 0}); break;
      default: {  // centres and edges: (i + ½)/W or i/W
        const float fi = float(col(rng)) + (k % 2 ? 0.5f : 0.0f), fr = float(row(rng)) + (k % 3 ? 0.5f : 0.0f);
        v.push_back({fi / float(w), fr / float(h), 0, 0});
      }
    }
  }
  return v;
}

class TextureSampling : public ::testing::TestWithParam<TexelFormat> {};

TEST_P(TextureSampling, NearestBilinearTrilinearMatchTheReference) {
  const TexelFormat f = GetParam();
  cl::Program prog = texture_probe_program(f);
  std::mt19937 rng(5);
  const double tol = 2e-6;  // float texel arithmetic on values in [0, 1]
  for (auto [w, h] : std::vector<std::pair<int, int>>{{16, 8}, {5, 3}, {1, 7}, {37, 1}, {64, 64}}) {
    const TextureImage im = random_image(rng, w, h);
    const DeviceImage d = device_image(im, f);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
      for (TextureFilter filter : {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear}) {
        ClsTexture tx = make_texture_record(TextureCoordinates{}, wrap, filter, TextureTarget::Od);
        tx.first_level = 0;
        tx.levels = uint32_t(d.levels.size());
        SampleRun run;
        run.in = sample_points(rng, w, h, 3000);
        std::uniform_real_distribution<float> lambda(-2.0f, float(d.levels.size()) + 2.0f);
        for (auto& p : run.in) p.z = lambda(rng);
        run.in[0].z = std::numeric_limits<float>::infinity();
        run.in[1].z = std::nanf("");
        run.in[2].z = -std::numeric_limits<float>::infinity();
        const auto got = run_samples(prog, d, tx, run);
        static const char* fname[] = {"nearest", "bilinear", "trilinear"};
        Worst worst{std::string(fname[int(filter)]) + " " + wrap_name(wrap) + " " + std::to_string(w) + "x" +
                        std::to_string(h) + " (" + texel_format_name(f) + ") vs reference",
                    tol};
        for (size_t k = 0; k < run.in.size(); ++k) {
          const glm::dvec2 uv(run.in[k].x, run.in[k].y);
          // the kernel forms s = u·W in float: the reference is given that s
          const double s = double(float(run.in[k].x * float(w))), t = double(float(run.in[k].y * float(h)));
          glm::dvec3 want;
          if (filter == TextureFilter::Nearest) want = ref::sample_nearest(d.reference.base(), s, t, wrap);
          else if (filter == TextureFilter::Bilinear) want = ref::sample_bilinear(d.reference.base(), s, t, wrap);
          else {
            // level k at (u·W_k, v·H_k), each formed in float by the kernel
            const double lam = run.in[k].z;
            const int L = d.reference.last();
            auto level = [&](int lv) {
              const auto& l = d.reference.levels[size_t(lv)];
              return ref::sample_bilinear(l, double(float(run.in[k].x * float(l.width))),
                                          double(float(run.in[k].y * float(l.height))), wrap);
            };
            if (std::isnan(lam) || lam >= L) want = level(L);
            else if (!(lam > 0)) want = level(0);
            else {
              const int k0 = int(std::floor(lam));
              const double fr = float(lam) - float(k0);
              want = (1 - fr) * level(k0) + fr * level(k0 + 1);
            }
          }
          worst.add(max_abs(glm::dvec3(got[k]), want),
                    "uv (" + std::to_string(uv.x) + ", " + std::to_string(uv.y) + ") λ " + std::to_string(run.in[k].z));
        }
        EXPECT_TRUE(worst.ok());
      }
    }
  }
}

TEST_P(TextureSampling, AreaFilterMatchesTheReference) {
  const TexelFormat f = GetParam();
  cl::Program prog = texture_probe_program(f);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> centre(-40, 40), size_exp(-2, 1.3), jitter(-0.3, 0.3), angle(0, 6.2831853);
  for (auto [w, h] : std::vector<std::pair<int, int>>{{16, 8}, {5, 3}, {32, 32}}) {
    const DeviceImage d = device_image(random_image(rng, w, h), f);
    const ref::AreaFilter area(d.reference.base());
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
      ClsTexture tx = make_texture_record(TextureCoordinates{}, wrap, TextureFilter::Area, TextureTarget::Od);
      tx.levels = uint32_t(d.levels.size());
      SampleRun run;
      std::vector<std::array<glm::dvec2, 4>> quads;
      for (int k = 0; k < 1500; ++k) {
        // a random convex quadrilateral: a rotated, stretched square with its corners moved
        const glm::dvec2 c(centre(rng), centre(rng));
        const double a = std::pow(10.0, size_exp(rng)), b = std::pow(10.0, size_exp(rng)), th = angle(rng);
        const glm::dvec2 ex(std::cos(th), std::sin(th)), ey(-std::sin(th), std::cos(th));
        std::array<glm::dvec2, 4> q;
        const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
        for (int i = 0; i < 4; ++i) {
          const glm::dvec2 p = c + ex * (a * (sx[i] + jitter(rng))) + ey * (b * (sy[i] + jitter(rng)));
          q[size_t(i)] = glm::dvec2(glm::vec2(p));  // the float corners the kernel gets
          run.quads.push_back(glm::vec2(p));
        }
        quads.push_back(q);
        run.in.push_back(glm::vec4(0));
      }
      const auto got = run_samples(prog, d, tx, run);
      Worst worst{std::string("area ") + wrap_name(wrap) + " " + std::to_string(w) + "x" + std::to_string(h) + " (" +
                      texel_format_name(f) + ") vs reference, footprints 0.01 … 20 texels (float sums)",
                  5e-5};
      for (size_t k = 0; k < quads.size(); ++k) worst.add(max_abs(glm::dvec3(got[k]), area.mean(quads[k], wrap)),
                                                          "quad " + std::to_string(k));
      EXPECT_TRUE(worst.ok());
    }
  }
}

// Self-intersecting footprints (a computed mapping bending a thin one):
// the kernel's two triangles against the reference's (each counted
// positively), on the same float corners.
TEST_P(TextureSampling, AreaFilterSelfIntersectingMatchesTheReference) {
  const TexelFormat f = GetParam();
  cl::Program prog = texture_probe_program(f);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> centre(-40, 40), size_exp(-1, 1.3), thin(0.003, 1), jitter(-0.3, 0.3),
      angle(0, 6.2831853);
  for (auto [w, h] : std::vector<std::pair<int, int>>{{16, 8}, {32, 32}}) {
    const DeviceImage d = device_image(random_image(rng, w, h), f);
    const ref::AreaFilter area(d.reference.base());
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
      ClsTexture tx = make_texture_record(TextureCoordinates{}, wrap, TextureFilter::Area, TextureTarget::Od);
      tx.levels = uint32_t(d.levels.size());
      SampleRun run;
      std::vector<std::array<glm::dvec2, 4>> quads;
      std::vector<double> aspect;
      while (quads.size() < 1500) {
        // a rotated, stretched square (down to 0.3 % as wide as long) with corners 1 and 2 swapped
        const glm::dvec2 c(centre(rng), centre(rng));
        const double a = std::pow(10.0, size_exp(rng)), b = a * thin(rng), th = angle(rng);
        const glm::dvec2 ex(std::cos(th), std::sin(th)), ey(-std::sin(th), std::cos(th));
        std::array<glm::dvec2, 4> q;
        const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
        for (int i = 0; i < 4; ++i)
          q[size_t(i)] = glm::dvec2(glm::vec2(c + ex * (a * (sx[i] + jitter(rng))) + ey * (b * (sy[i] + jitter(rng)))));
        std::swap(q[1], q[2]);
        if (ref::footprint_parts(q).size() != 2) continue;
        for (const glm::dvec2& p : q) run.quads.push_back(glm::vec2(p));
        quads.push_back(q);
        aspect.push_back(a / b);
        run.in.push_back(glm::vec4(0));
      }
      const auto got = run_samples(prog, d, tx, run);
      // The crossing is where two nearly parallel edges meet: the corners'
      // float rounding moves it by about ε·length·(length/width), so the
      // tolerance grows with the aspect: 5e-5 up to 10:1, 2e-4 up to 333:1.
      const std::string what = std::string("area ") + wrap_name(wrap) + " " + std::to_string(w) + "x" +
                               std::to_string(h) + " (" + texel_format_name(f) + ") vs reference, self-intersecting ";
      Worst stout{what + "footprints up to 10:1", 5e-5}, thin_worst{what + "footprints 10:1 … 333:1", 2e-4};
      for (size_t k = 0; k < quads.size(); ++k)
        (aspect[k] <= 10 ? stout : thin_worst)
            .add(max_abs(glm::dvec3(got[k]), area.mean(quads[k], wrap)), "quad " + std::to_string(k));
      EXPECT_TRUE(stout.ok());
      EXPECT_TRUE(thin_worst.ok());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, TextureSampling,
                         ::testing::Values(TexelFormat::Float, TexelFormat::Half, TexelFormat::Srgb8),
                         [](const auto& info) { return std::string(texel_format_name(info.param)); });

// The formats' own error: what half and srgb8 store against the float texel.
TEST(TextureFormats, StorageErrorIsWithinItsBound) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0, 1);
  Worst half{"half texel vs float, values in [0, 1] (2^-12, half an ulp below 1)", 0x1p-12};
  Worst srgb{"srgb8 texel vs float, values in [0, 1] (half the code step at 1)", 4.5e-3};
  for (int k = 0; k < 100000; ++k) {
    const float v = u(rng);
    half.add(std::abs(double(half_round_trip(v)) - v), std::to_string(v));
    srgb.add(std::abs(srgb_decode_exact(srgb8_code(v) / 255.0) - v), std::to_string(v));
  }
  EXPECT_TRUE(half.ok());
  EXPECT_TRUE(srgb.ok());
  EXPECT_EQ(srgb8_code(0.0f), 0);
  EXPECT_EQ(srgb8_code(1.0f), 255);
  EXPECT_EQ(srgb8_code(2.0f), 255);  // clamped
}

// --- coordinates and λ ------------------------------------------------------------

TEST(TextureCoords, DerivativesAndLambdaMatchTheReference) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1), dist(2, 40);
  std::uniform_int_distribution<int> px(0, 319), py(0, 239);
  Scene scene;
  scene.image.width = 320;
  scene.image.height = 240;
  scene.camera.eye = glm::dvec3(0, 0, 0);
  scene.camera.target = glm::dvec3(0, 0, -1);
  scene.camera.fovy = 50;
  scene.camera.near = 0.1;
  scene.camera.far = 100;
  const CameraMatrices cm = camera_matrices(scene.camera, 320, 240);
  const ClsFrame frame = make_frame(scene, 16);
  const int W = 256, H = 128;
  std::vector<ClsTexLevel> levels{ClsTexLevel{W, H, 0, 0}};
  for (UvMapping mapping : {UvMapping::Uv, UvMapping::Planar, UvMapping::Spherical, UvMapping::Cylindrical}) {
    Object object;
    object.transform.translate = glm::dvec3(0.3, -0.2, -8);
    object.transform.rotate_axis = glm::dvec3(1, 2, 3);
    object.transform.rotate_degrees = 35;
    object.transform.scale = glm::dvec3(2, 1.5, 1);
    ObjectRange range;
    range.box_lo = glm::dvec3(-1, -1, -0.5);
    range.box_hi = glm::dvec3(1, 1.2, 0.5);
    const ClsObjectSpace os = make_object_space(object, range);
    TextureCoordinates coords;
    coords.mapping = mapping;
    coords.axis = mapping == UvMapping::Planar ? PlanarAxis::Z : PlanarAxis::Auto;
    coords.scale_uv = glm::dvec2(2, 3);
    coords.offset = glm::dvec2(0.25, -0.5);
    ClsTexture tx = make_texture_record(coords, Wrap::Repeat, TextureFilter::Trilinear, TextureTarget::Od);
    tx.levels = 1;
    const glm::dmat4 M = object.transform.matrix(), inv = glm::inverse(M);
    const MappingBox box{range.box_lo, range.box_hi};
    std::vector<glm::vec4> tri;
    std::vector<glm::vec2> tri_uv;
    std::vector<glm::ivec2> pix;
    std::vector<std::array<glm::dvec3, 3>> tris;
    std::vector<std::array<glm::dvec2, 3>> uvs;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      // a triangle around the point a random pixel's ray meets at a random distance
      const glm::ivec2 p(px(rng), py(rng));
      const Ray ray = camera_ray(cm, pixel_ndc(p.x, p.y, 320, 240));
      const glm::dvec3 X = ray.origin + glm::normalize(ray.direction) * dist(rng);
      std::array<glm::dvec3, 3> P;
      std::array<glm::dvec2, 3> uv;
      for (int c = 0; c < 3; ++c) {
        P[size_t(c)] = glm::dvec3(glm::vec3(X + glm::dvec3(u(rng), u(rng), u(rng))));  // float vertices
        uv[size_t(c)] = glm::dvec2(glm::vec2(float(u(rng)), float(u(rng))));
        tri.push_back(glm::vec4(glm::vec3(P[size_t(c)]), 0));
        tri_uv.push_back(glm::vec2(uv[size_t(c)]));
      }
      tris.push_back(P);
      uvs.push_back(uv);
      pix.push_back(p);
    }
    cl::Buffer out = output_buffer<glm::vec4>(2 * n);
    KernelCall(prog, "probe_texture_coord")
        .in(std::vector<ClsFrame>{frame}).in(std::vector<ClsTexture>{tx}).in(std::vector<ClsObjectSpace>{os})
        .in(levels).in(tri).in(tri_uv).in(pix).buffer(out).count(n).run(n);
    const auto got = read_back<glm::vec4>(out, 2 * n);
    static const char* mname[] = {"uv", "planar", "cylindrical", "spherical"};
    // (u, v): the float ray/plane point at distances up to 40 is off by
    // ~40·2^-24 along the ray, its barycentrics by that over the triangle's
    // height, times |Δuv| ≤ 2 and scale_uv ≤ 3 (random, some thin)
    Worst wuv{std::string(mname[int(mapping)]) + ": (u, v) vs reference", 1e-3};
    Worst wd{std::string(mname[int(mapping)]) + ": ∂(u, v)/∂(x, y) vs reference, relative to |∂|", 3e-4};
    Worst wl{std::string(mname[int(mapping)]) + ": λ vs reference (W×H = 256×128)", 3e-4};
    const UvMapper mapper(coords, box);
    int grazing = 0;
    for (int k = 0; k < n; ++k) {
      const auto& P = tris[size_t(k)];
      const glm::dvec2 centre(pix[size_t(k)].x + 0.5, pix[size_t(k)].y + 0.5);
      const auto ab = ref::plane_weights_at(cm, P, centre, 320, 240);
      if (!ab) continue;
      const ref::WeightDerivatives wd_ab = ref::plane_weight_derivatives(cm.view_projection, P, *ab, 320, 240);
      if (!wd_ab.finite) continue;
      // grazing planes are ill-conditioned in float (the point along the ray
      // moves by ε/cos): those the renderer meets are measured whole-frame
      const glm::dvec3 nrm = glm::normalize(glm::cross(P[1] - P[0], P[2] - P[0]));
      const Ray ray = camera_ray(cm, pixel_ndc(pix[size_t(k)].x, pix[size_t(k)].y, 320, 240));
      if (std::abs(glm::dot(nrm, glm::normalize(ray.direction))) < 0.2) {
        ++grazing;
        continue;
      }
      const glm::dvec3 X = P[0] + ab->x * (P[1] - P[0]) + ab->y * (P[2] - P[0]);
      const glm::dvec3 dXdx = wd_ab.d_dx.x * (P[1] - P[0]) + wd_ab.d_dx.y * (P[2] - P[0]);
      const glm::dvec3 dXdy = wd_ab.d_dy.x * (P[1] - P[0]) + wd_ab.d_dy.y * (P[2] - P[0]);
      glm::dvec2 uv, du_dx, du_dy;  // (u, v) and its derivatives, after scale_uv
      if (mapping == UvMapping::Uv) {
        const auto& t = uvs[size_t(k)];
        uv = t[0] + ab->x * (t[1] - t[0]) + ab->y * (t[2] - t[0]);
        uv = uv * coords.scale_uv + coords.offset;
        du_dx = (wd_ab.d_dx.x * (t[1] - t[0]) + wd_ab.d_dx.y * (t[2] - t[0])) * coords.scale_uv;
        du_dy = (wd_ab.d_dy.x * (t[1] - t[0]) + wd_ab.d_dy.y * (t[2] - t[0])) * coords.scale_uv;
      } else {
        const glm::dvec3 p = glm::dvec3(inv * glm::dvec4(X, 1));
        const glm::dmat3 inv3(inv);
        const ref::MappingJacobian J = ref::mapping_jacobian(mapping, resolve_planar_axis(coords.axis, box), box, p);
        if (J.infinite) continue;
        uv = mapper.at(p, glm::dvec2(0));
        const glm::dvec3 dpx = inv3 * dXdx, dpy = inv3 * dXdy;
        du_dx = glm::dvec2(glm::dot(J.du, dpx), glm::dot(J.dv, dpx)) * coords.scale_uv;
        du_dy = glm::dvec2(glm::dot(J.du, dpy), glm::dot(J.dv, dpy)) * coords.scale_uv;
        if (mapping != UvMapping::Planar) {  // u across the atan2 seam from the float point: a whole turn
          const double turn = coords.scale_uv.x, du = got[size_t(2 * k)].x - uv.x;
          uv.x += turn * std::round(du / turn);
        }
      }
      const glm::dvec2 st_dx(du_dx.x * W, du_dx.y * H), st_dy(du_dy.x * W, du_dy.y * H);
      const double want_lambda = ref::lod_lambda(st_dx, st_dy);
      const glm::vec4 a = got[size_t(2 * k)], b = got[size_t(2 * k + 1)];
      const std::string at = "pixel (" + std::to_string(pix[size_t(k)].x) + ", " + std::to_string(pix[size_t(k)].y) + ")";
      wuv.add(std::max(std::abs(a.x - uv.x), std::abs(a.y - uv.y)), at);
      const double scale = std::max({glm::length(du_dx), glm::length(du_dy), 1e-30});
      wd.add(std::max({std::abs(b.x - du_dx.x), std::abs(b.y - du_dy.x), std::abs(b.z - du_dx.y),
                       std::abs(b.w - du_dy.y)}) / scale, at);
      wl.add(std::abs(a.z - want_lambda), at);
    }
    std::printf("%s: %d of %d triangles grazing (|cos| < 0.2), left out\n", mname[int(mapping)], grazing, n);
    EXPECT_LT(grazing, n / 4);
    EXPECT_TRUE(wuv.ok());
    EXPECT_TRUE(wd.ok());
    EXPECT_TRUE(wl.ok());
  }
}

// --- bump --------------------------------------------------------------------------

// The area filter's corner hits (texture_coords.h's plane_corner_change)
// against the two rays' hits in long double on the same float inputs, at
// grazing planes (|cos| down to 1e-4) and distances up to 1000, where the
// footprint is thousands of times longer than wide. The error is stated
// relative to |the change| in units of ε·κ, κ = |n||d + offset|/|n·(d +
// offset)| + |n||w|/|n·w| (the two float dot products' own conditioning);
// the plain difference of the two hits in float (what the kernels formed
// before) is printed beside it, in the same units.
TEST(TextureCoords, PixelCornersMatchTheReference) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1), lcos(-4, 0), ldist(0, 3);
  using LD = long double;
  auto unit = [&] { return glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(1e-9)); };
  std::vector<glm::vec4> in;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 d = unit();
    // a plane normal at angle acos(c) from the ray, c = 1e-4 … 1
    const glm::dvec3 side = glm::normalize(glm::cross(d, unit()));
    const double c = std::pow(10.0, lcos(rng)) * (u(rng) < 0 ? -1 : 1);
    const glm::dvec3 nrm = c * d + std::sqrt(1 - c * c) * side;
    const glm::dvec3 w = d * std::pow(10.0, ldist(rng)) + 0.1 * unit();  // P0 − o
    const glm::dvec3 offset = 1e-3 * glm::dvec3(u(rng), u(rng), u(rng));  // half a pixel's ray_dx, ray_dy
    for (const glm::dvec3& v : {nrm, d, offset, w}) in.push_back(glm::vec4(glm::vec3(v), 0));
  }
  cl::Buffer out = output_buffer<glm::vec4>(n);
  KernelCall(prog, "probe_plane_corner").in(in).buffer(out).count(n).run(n);
  const auto got = read_back<glm::vec4>(out, n);
  Worst wc{"plane_corner_change vs long double, relative to |change|, in ε·κ", 16};
  Worst wt{"plane_corner_change's tc vs long double, relative, in ε·κ", 8};
  const double eps = std::ldexp(1.0, -24);
  double old_worst = 0;
  int behind = 0;
  for (int k = 0; k < n; ++k) {
    auto ld3 = [&](int i) {
      const glm::vec4 v = in[size_t(4 * k + i)];
      return std::array<LD, 3>{LD(v.x), LD(v.y), LD(v.z)};
    };
    const auto nr = ld3(0), d = ld3(1), off = ld3(2), w = ld3(3);
    auto dot = [](const std::array<LD, 3>& a, const std::array<LD, 3>& b) {
      return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    };
    const std::array<LD, 3> dc{d[0] + off[0], d[1] + off[1], d[2] + off[2]};
    const LD t = dot(nr, w) / dot(nr, d), tc = dot(nr, w) / dot(nr, dc);
    if (!(tc > 0 && t > 0)) {  // a ray behind: the horizon, the mean
      ++behind;
      continue;
    }
    const double cos_c = double(std::abs(dot(nr, dc)) / std::sqrt(dot(nr, nr) * dot(dc, dc)));
    const double unit_err = eps * (1 / cos_c + double(std::sqrt(dot(nr, nr) * dot(w, w)) / std::abs(dot(nr, w))));
    LD want[3], len = 0, err = 0;
    for (int i = 0; i < 3; ++i) want[i] = tc * dc[size_t(i)] - t * d[size_t(i)], len = std::max(len, std::abs(want[i]));
    const float* g = &got[size_t(k)].x;
    for (int i = 0; i < 3; ++i) err = std::max(err, std::abs(LD(g[i]) - want[i]));
    // the old way, in float
    const glm::vec3 fn(in[size_t(4 * k)]), fd(in[size_t(4 * k + 1)]);
    const glm::vec3 fo(in[size_t(4 * k + 2)]), fw(in[size_t(4 * k + 3)]);
    const float ft = glm::dot(fn, fw) / glm::dot(fn, fd), ftc = glm::dot(fn, fw) / glm::dot(fn, fd + fo);
    const glm::vec3 o = ftc * (fd + fo) - ft * fd;
    LD old_err = 0;
    for (int i = 0; i < 3; ++i) old_err = std::max(old_err, std::abs(LD(o[i]) - want[i]));
    char at[64];
    std::snprintf(at, sizeof at, "case %d, |change| %.3g", k, double(len));
    wc.add(double(err / len) / unit_err, at);
    wt.add(double(std::abs(LD(got[size_t(k)].w) - tc) / tc) / unit_err, at);
    old_worst = std::max(old_worst, double(old_err / len) / unit_err);
  }
  std::printf("[info] %d of %d corners behind the eye, left out; the difference of the hits (before): %.3g ε·κ\n",
              behind, n, old_worst);
  EXPECT_LT(behind, n / 4);  // about a fifth: grazing corners past the horizon
  EXPECT_TRUE(wc.ok());
  EXPECT_TRUE(wt.ok());
}

TEST(BumpKernel, PerturbedNormalMatchesTheReference) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  const int W = 32, H = 16;
  ref::MipLevel height{W, H, {}};
  std::vector<uint8_t> bytes(1024);
  std::vector<ClsTexLevel> levels{ClsTexLevel{W, H, 1024, 0}};
  for (int k = 0; k < W * H; ++k) {
    const float h = float(u01(rng));
    height.texels.push_back(glm::dvec3(h));
    const size_t at = bytes.size();
    bytes.resize(at + 4);
    std::memcpy(bytes.data() + at, &h, 4);
  }
  for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
    BumpMap bm;
    bm.scale = 0.05;
    ClsTexture tx = make_texture_record(bm.coordinates, wrap, TextureFilter::Bilinear, TextureTarget::Od);
    tx.bump_scale = float(bm.scale);
    tx.levels = 1;
    const int n = 3000;
    std::vector<glm::vec4> in;
    std::vector<glm::dvec3> ns;
    std::vector<ref::TriangleTangents> tangents;
    std::vector<glm::dvec2> uvs;
    for (int k = 0; k < n; ++k) {
      const glm::dvec3 nh = glm::dvec3(glm::vec3(glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)))));
      ref::TriangleTangents t;
      t.Pu = glm::dvec3(glm::vec3(u(rng), u(rng), u(rng)));
      t.Pv = glm::dvec3(glm::vec3(u(rng), u(rng), u(rng)));
      t.singular = k % 50 == 0;
      const glm::dvec2 uv(float(3 * u(rng)), float(3 * u(rng)));
      in.push_back(glm::vec4(glm::vec3(nh), float(uv.x)));
      in.push_back(glm::vec4(glm::vec3(t.Pu), float(uv.y)));
      in.push_back(glm::vec4(glm::vec3(t.Pv), t.singular ? 0.0f : 1.0f));
      ns.push_back(nh);
      tangents.push_back(t);
      uvs.push_back(uv);
    }
    cl::Buffer out = output_buffer<glm::vec4>(n);
    KernelCall(prog, "probe_bump_normal")
        .in(std::vector<ClsTexture>{tx}).in(levels).in(bytes).in(in).buffer(out).count(n).run(n);
    const auto got = read_back<glm::vec4>(out, n);
    Worst worst{std::string("bump N' (") + wrap_name(wrap) + ", 32x16, scale 0.05) vs reference", 2e-4};
    for (int k = 0; k < n; ++k) {
      const glm::dvec2 g = ref::bump_gradient(height, uvs[size_t(k)], bm.scale, wrap);
      const glm::dvec3 want = ref::perturbed_normal(ns[size_t(k)], tangents[size_t(k)], g);
      worst.add(max_abs(glm::dvec3(got[size_t(k)]), want), std::to_string(k));
    }
    EXPECT_TRUE(worst.ok());
  }
}

// --- solid textures ------------------------------------------------------------------

TEST(SolidKernel, NoiseTurbulenceAndPatternsMatchTheReference) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u(-300, 300);
  std::uniform_int_distribution<int> lattice(-1000, 1000);
  std::vector<glm::vec4> in;
  for (int k = 0; k < 5000; ++k) in.push_back(glm::vec4(u(rng), u(rng), u(rng), 6));
  for (int k = 0; k < 500; ++k) in.push_back(glm::vec4(lattice(rng), lattice(rng), lattice(rng), 6));
  in.push_back(glm::vec4(3.14f, 42.0f, 7.0f, 6));
  for (SolidPattern pattern : {SolidPattern::Marble, SolidPattern::Wood, SolidPattern::Noise, SolidPattern::Turbulence}) {
    SolidTexture s;
    s.pattern = pattern;
    s.frequency = 0.7;
    s.turbulence = 2.5;
    s.octaves = 6;
    const auto got = run_solid(prog, s, in);
    static const char* pname[] = {"marble", "wood", "noise", "turbulence"};
    Worst wn{"noise at random points in ±300 (float p) vs reference", 5e-6};
    Worst wt{"turbulence, 6 octaves, same points, vs reference", 2e-5};
    // f·p rounds in float (ulp(700)/2 = 3e-5 per coordinate at the lattice
    // points' |p| ≤ 1000) and noise changes by at most ~3 per unit along
    // each axis, times the turbulence weight a = 2.5: a few 1e-4
    Worst wp{std::string(pname[int(pattern)]) + " t vs reference, same points (f·p rounded)", 5e-4};
    Worst wl{"noise at lattice points (exactly 0)", 0};
    for (size_t k = 0; k < in.size(); ++k) {
      const glm::dvec3 p(in[k]);
      const std::string at = "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
      wn.add(std::abs(got[k].x - ref::perlin_noise(p)), at);
      wt.add(std::abs(got[k].y - ref::turbulence(p, 6)), at);
      double want_t = ref::solid_blend(s, p), e = std::abs(got[k].z - want_t);
      if (pattern == SolidPattern::Wood) e = std::min(e, 1 - e);  // t = r − ⌊r⌋ near a ring's edge
      wp.add(e, at);
      if (k >= 5000 && k < 5500) wl.add(std::abs(got[k].x), at);
    }
    EXPECT_TRUE(wn.ok() && wt.ok() && wp.ok() && wl.ok());
    // Perlin's reference value at (3.14, 42, 7): the float point 3.14f is 1e-7 off.
    EXPECT_NEAR(got.back().x, 0.13691995878400012, 2e-6);
  }
}

// solid_lanes.h at width 8 (texture_stage_x8.h's solid texture) against
// width 1 and against the reference: the same float expressions lane by
// lane, so every value must agree bit for bit (marble's sin too: PoCL's
// float8 sin gives float's bits here). Points: random in ±300, the lattice,
// the bench marble's scale (armadillo coordinates ±100 at f = 8, a = 6) and
// 1e4.
TEST(SolidKernel, SolidLanesAreBitIdenticalToWidthOne) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(43);
  std::uniform_real_distribution<float> u(-300, 300), arm(-100, 100), far(9990, 10010);
  std::uniform_int_distribution<int> lattice(-1000, 1000);
  struct Params {
    double f, a;
    int octaves;
  };
  for (Params prm : {Params{0.7, 2.5, 6}, Params{8, 6, 6}, Params{1.3, 0.5, 1}}) {
    std::vector<glm::vec4> in;
    const float oct = float(prm.octaves);
    for (int k = 0; k < 4000; ++k) in.push_back(glm::vec4(u(rng), u(rng), u(rng), oct));
    for (int k = 0; k < 1600; ++k) in.push_back(glm::vec4(arm(rng), arm(rng), arm(rng), oct));
    for (int k = 0; k < 800; ++k) in.push_back(glm::vec4(lattice(rng), lattice(rng), lattice(rng), oct));
    for (int k = 0; k < 800; ++k) in.push_back(glm::vec4(far(rng), far(rng), far(rng), oct));
    for (SolidPattern pattern :
         {SolidPattern::Marble, SolidPattern::Wood, SolidPattern::Noise, SolidPattern::Turbulence}) {
      SolidTexture st;
      st.pattern = pattern;
      st.frequency = prm.f;
      st.turbulence = prm.a;
      st.octaves = prm.octaves;
      st.colors[0] = glm::dvec3(0.9, 0.85, 0.8);
      st.colors[1] = glm::dvec3(0.2, 0.25, 0.4);
      const ClsSolid solid = make_solid(st);
      const size_t n = in.size();
      cl::Buffer out = output_buffer<glm::vec4>(n), out2 = output_buffer<glm::vec4>(n);
      KernelCall(prog, "probe_solid_lanes")
          .in(std::vector<ClsSolid>{solid}).in(in).buffer(out).buffer(out2).count(n).run(n / 8);
      const auto w8 = read_back<glm::vec4>(out, n), w1 = read_back<glm::vec4>(out2, n);
      static const char* pname[] = {"marble", "wood", "noise", "turbulence"};
      char tag[96];
      std::snprintf(tag, sizeof tag, "%s f=%g a=%g octaves=%d", pname[int(pattern)], prm.f, prm.a, prm.octaves);
      Worst wn{std::string(tag) + ": noise, width 8 vs width 1", 0};
      Worst wt{std::string(tag) + ": turbulence, width 8 vs width 1", 0};
      Worst wp{std::string(tag) + ": t, width 8 vs width 1", 0};
      Worst wc{std::string(tag) + ": Od, width 8 vs width 1", 0};
      Worst wr{std::string(tag) + ": noise, width 8 vs reference (|p| ≤ 300 and ±100)", 5e-6};
      size_t differ = 0;
      for (size_t k = 0; k < n; ++k) {
        const std::string at =
            "(" + std::to_string(in[k].x) + ", " + std::to_string(in[k].y) + ", " + std::to_string(in[k].z) + ")";
        wn.add(std::abs(double(w8[k].x) - w1[k].x), at);
        wt.add(std::abs(double(w8[k].y) - w1[k].y), at);
        double e = std::abs(double(w8[k].z) - w1[k].z);
        if (pattern == SolidPattern::Wood) e = std::min(e, 1 - e);
        wp.add(e, at);
        wc.add(std::abs(double(w8[k].w) - w1[k].w), at);
        differ += w8[k] != w1[k];
        if (k < 5600) wr.add(std::abs(w8[k].x - ref::perlin_noise(glm::dvec3(in[k]))), at);
      }
      std::printf("[info] %s: %zu of %zu lanes not bit-identical to width 1\n", tag, differ, n);
      EXPECT_TRUE(wn.ok() && wt.ok() && wp.ok() && wc.ok() && wr.ok());
      EXPECT_EQ(differ, 0u);
    }
  }
}


// The solid textures' point (kernels/solid_point.h) against the exact one:
// the double pixel ray (camera_ray, as the reference's scan-line weights
// give it) on the plane of the same float corners, through inverse(M) in
// double. Cases like the bench's marble armadillo (eye 3.7 away, the
// object scaled by 0.0148, so p is up to ±100): planes at |cos θ| 1e-3 … 1
// to the ray, triangles 0.005 … 0.03 across. Error per coordinate in ulps
// of the point's largest coordinate: only p's final rounding should be left
// (½, and double's own error: tolerance 0.6), where the float point it
// replaced is ~½ε·|P − eye|/|cos θ| off (about 10/|cos θ| ulps here).
TEST(SolidKernel, SolidPointIsTheExactHitPoint) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> u(-1, 1), lcos(-3, 0), dist(2.5, 5), radius(0.005, 0.03), turn(0, 6.2831853);
  std::uniform_int_distribution<int> px(0, 1919), py(0, 1079);
  Scene scene;
  scene.image.width = 1920;
  scene.image.height = 1080;
  scene.camera.eye = glm::dvec3(0, 0.3, 3.7);
  scene.camera.target = glm::dvec3(0, 0.05, 0);
  scene.camera.fovy = 40;
  scene.camera.near = 0.1;
  scene.camera.far = 100;
  const CameraMatrices cm = camera_matrices(scene.camera, 1920, 1080);
  const ClsFrame frame = make_frame(scene, 16);
  Object object;
  object.transform.translate = glm::dvec3(0, -0.318, 0);
  object.transform.rotate_axis = glm::dvec3(0, 1, 0);
  object.transform.rotate_degrees = 180;
  object.transform.scale = glm::dvec3(0.0148);
  ObjectRange range;
  range.box_lo = glm::dvec3(-100);
  range.box_hi = glm::dvec3(100);
  const ClsObjectSpace os = make_object_space(object, range);
  const glm::dmat4 inv = glm::inverse(object.transform.matrix());
  auto unit = [&] { return glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(1e-9)); };
  const int n = 4000;
  std::vector<glm::vec4> tri;
  std::vector<glm::ivec2> pix;
  std::vector<glm::dvec3> exact;
  std::vector<double> cosines;
  for (int k = 0; k < n; ++k) {
    const glm::ivec2 p(px(rng), py(rng));
    const Ray ray = camera_ray(cm, pixel_ndc(p.x, p.y, 1920, 1080));
    const glm::dvec3 dir = glm::normalize(ray.direction), X = ray.origin + dir * dist(rng);
    const glm::dvec3 side = glm::normalize(glm::cross(dir, unit()));
    const double c = std::pow(10.0, lcos(rng)) * (u(rng) < 0 ? -1 : 1);
    const glm::dvec3 nrm = c * dir + std::sqrt(1 - c * c) * side;
    const glm::dvec3 t1 = glm::normalize(glm::cross(nrm, unit())), t2 = glm::cross(nrm, t1);
    const double r = radius(rng), phi = turn(rng);
    std::array<glm::dvec3, 3> P;
    for (int v = 0; v < 3; ++v) {
      const double a = phi + 2.0943951 * v;
      P[size_t(v)] = glm::dvec3(glm::vec3(X + r * (std::cos(a) * t1 + std::sin(a) * t2)));  // float corners
      tri.push_back(glm::vec4(glm::vec3(P[size_t(v)]), 0));
    }
    const glm::dvec3 m = glm::cross(P[1] - P[0], P[2] - P[0]);
    const double t = glm::dot(m, P[0] - ray.origin) / glm::dot(m, ray.direction);
    exact.push_back(glm::dvec3(inv * glm::dvec4(ray.origin + t * ray.direction, 1)));
    cosines.push_back(std::abs(glm::dot(glm::normalize(m), dir)));
    pix.push_back(p);
  }
  cl::Buffer out = output_buffer<glm::vec4>(3 * n);
  KernelCall(prog, "probe_solid_point")
      .in(std::vector<ClsFrame>{frame}).in(std::vector<ClsObjectSpace>{os}).in(tri).in(pix).buffer(out).count(n).run(n);
  const auto got = read_back<glm::vec4>(out, 3 * n);
  Worst w1{"solid point, width 1 vs the exact hit, ulps of max |p|", 0.6};
  Worst w8{"solid point, width 8 vs the exact hit, ulps of max |p|", 0.6};
  double old_worst = 0, old_grazing = 0;
  size_t differ = 0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 e = exact[size_t(k)];
    const double big = std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)});
    const double ulp = std::ldexp(1.0, std::ilogb(big) - 23);
    char at[96];
    std::snprintf(at, sizeof at, "case %d, |cos θ| %.3g", k, cosines[size_t(k)]);
    const double e1 = max_abs(glm::dvec3(glm::vec3(got[size_t(3 * k)])), e) / ulp;
    const double e8 = max_abs(glm::dvec3(glm::vec3(got[size_t(3 * k + 1)])), e) / ulp;
    w1.add(e1, at);
    w8.add(e8, at);
    const double old = max_abs(glm::dvec3(glm::vec3(got[size_t(3 * k + 2)])), e) / ulp;
    old_worst = std::max(old_worst, old);
    if (cosines[size_t(k)] < 0.01) old_grazing = std::max(old_grazing, old);
    differ += got[size_t(3 * k)] != got[size_t(3 * k + 1)];
  }
  std::printf("[info] the float point to_object · P it replaced: %.3g ulps worst, %.3g within |cos θ| < 0.01; "
              "%zu of %d points differ between the widths\n", old_worst, old_grazing, differ, n);
  EXPECT_TRUE(w1.ok());
  EXPECT_TRUE(w8.ok());
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace clshade
