// Stress for the texturing kernels (label stress): extreme texture shapes,
// coordinates and levels, and solid textures far from the origin, each
// against the reference (host/reference/) with its stated bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "reference/solid_noise.h"
#include "reference/texture_sampler.h"
#include "support/texture_probe_harness.h"

namespace clshade {
namespace {

using namespace cl_runtime;
using namespace clshade::testing;

// 1×1, 1×8192 and 8192×1 textures: every filter and wrap at coordinates up
// to ±1e6, λ far beyond the last level. The kernels form s = u·W in float,
// which at |u|·W beyond 2^24 is a multiple of a whole texel or more: the
// twin is given that s (the float coordinate's own error, |u|·W·2^-24
// texels, is the input's, not the filter's).
TEST(TextureKernelStress, ExtremeShapesCoordinatesAndLevels) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(77);
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {1, 8192}, {8192, 1}}) {
    const DeviceImage d = device_image(random_image(rng, w, h), TexelFormat::Float);
    ASSERT_EQ(d.levels.size(), w == 1 && h == 1 ? 1u : 14u);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror})
      for (TextureFilter filter : {TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear}) {
        ClsTexture tx = make_texture_record(TextureCoordinates{}, wrap, filter, TextureTarget::Od);
        tx.levels = uint32_t(d.levels.size());
        SampleRun run;
        std::uniform_real_distribution<float> big(-1e6f, 1e6f), lam(-50, 1e6f);
        for (int k = 0; k < 2000; ++k) run.in.push_back(glm::vec4(big(rng), big(rng), k % 2 ? lam(rng) : 1e30f, 0));
        const auto got = run_samples(prog, d, tx, run);
        Worst worst{std::string("stress ") + (filter == TextureFilter::Nearest ? "nearest" : filter == TextureFilter::Bilinear ? "bilinear" : "trilinear") +
                        " " + wrap_name(wrap) + " " + std::to_string(w) + "x" + std::to_string(h) +
                        ", uv up to 1e6, λ up to 1e30",
                    2e-6};
        for (size_t k = 0; k < run.in.size(); ++k) {
          auto level_sample = [&](int lv) {
            const auto& l = d.reference.levels[size_t(lv)];
            const double s = double(float(run.in[k].x * float(l.width))), t = double(float(run.in[k].y * float(l.height)));
            return filter == TextureFilter::Nearest ? ref::sample_nearest(l, s, t, wrap) : ref::sample_bilinear(l, s, t, wrap);
          };
          glm::dvec3 want = level_sample(0);
          if (filter == TextureFilter::Trilinear) {
            const double lambda = run.in[k].z;
            const int L = d.reference.last();
            if (lambda >= L) want = level_sample(L);
            else if (lambda > 0) {
              const int k0 = int(std::floor(lambda));
              const double f = float(lambda) - float(k0);
              want = (1 - f) * level_sample(k0) + f * level_sample(k0 + 1);
            }
          }
          EXPECT_TRUE(std::isfinite(got[k].x) && std::isfinite(got[k].y) && std::isfinite(got[k].z));
          worst.add(max_abs(glm::dvec3(got[k]), want), std::to_string(k));
        }
        EXPECT_TRUE(worst.ok());
      }
    // λ beyond the last level is the last level, the mean of level 0
    if (d.levels.size() > 1) {
      glm::dvec3 mean(0);
      for (const auto& t : d.reference.base().texels) mean += t;
      mean /= double(d.reference.base().texels.size());
      EXPECT_NEAR(d.reference.mean().x, mean.x, 1e-12);
    }
  }
}

// Stress: far from the origin the lattice cell and the fractions are still
// exact for a float p, so noise at the same float p keeps its accuracy; the
// patterns' sin(f·p.x + …) does not: the float sum is rounded to ulp(f·p.x)/2
// (0.031 at 1e6), which moves marble's t by up to half that.
TEST(SolidKernelStress, FarFromTheOrigin) {
  cl::Program prog = texture_probe_program(TexelFormat::Float);
  std::mt19937 rng(43);
  for (double base : {1e4, 1e6}) {
    std::uniform_real_distribution<double> u(base, base + 10);
    std::vector<glm::vec4> in;
    for (int k = 0; k < 3000; ++k) in.push_back(glm::vec4(float(u(rng)), float(u(rng)), float(u(rng)), 6));
    SolidTexture s;
    s.pattern = SolidPattern::Marble;
    s.turbulence = 1;
    const auto got = run_solid(prog, s, in);
    const double ulp = std::ldexp(1.0, std::ilogb(base) - 23);
    Worst wn{"noise at " + std::to_string(int(base)) + " (same float p) vs reference", 5e-6};
    Worst wm{"marble t at " + std::to_string(int(base)) + " vs reference (bound: ulp(p)/4 + 1e-5)", ulp / 4 + 1e-5};
    for (size_t k = 0; k < in.size(); ++k) {
      const glm::dvec3 p(in[k]);
      wn.add(std::abs(got[k].x - ref::perlin_noise(p)), std::to_string(k));
      wm.add(std::abs(got[k].z - ref::solid_blend(s, p)), std::to_string(k));
    }
    EXPECT_TRUE(wn.ok());
    EXPECT_TRUE(wm.ok());
  }
}

}  // namespace
}  // namespace clshade
