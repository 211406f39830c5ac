// The reference's trilinear filter (SPEC §5, host/reference/texture_sampler.h)
// against OpenImageIO's TextureSystem, an independent implementation, on the
// same level 0 (a square power-of-two texture, MIP-mapped by OpenImageIO's
// maketx with its box filter: SPEC's 2×2 means, to float rounding). Their level-of-detail rules agree where λ is an integer (ρ a power
// of two: both take level λ alone, bilinear); between levels OpenImageIO
// blends linearly in the footprint's width (weight 2^f − 1 at λ = k + f)
// where SPEC blends in log2 (weight f), which the second test pins down.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include "reference/mip_pyramid.h"
#include "reference/texture_sampler.h"

using namespace clshade;
using namespace clshade::ref;
namespace fs = std::filesystem;

namespace {

double max_abs(const glm::dvec3& a, const glm::dvec3& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

// A random 64×64 texture's pyramid, written top row first (OpenImageIO's t
// runs down the image; SPEC's v up from the bottom row).
struct OiioTexture {
  MipPyramid pyramid;
  std::string path;
  OIIO::TextureSystem* ts = nullptr;

  explicit OiioTexture(int size) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> U(0, 1);
    MipLevel l0;
    l0.width = l0.height = size;
    for (int k = 0; k < size * size; ++k) l0.texels.push_back(glm::dvec3(U(rng), U(rng), U(rng)));
    pyramid = build_mip_pyramid(l0);
    path = (fs::temp_directory_path() / ("clshade_oiio_" + std::to_string(::getpid()) + ".tx")).string();
    // OpenImageIO's maketx from level 0, with its box filter: for a
    // power-of-two size each texel of a level is the mean of 2×2 parents,
    // SPEC §5's rule (its float sums against the reference's double: 1e-7).
    OIIO::ImageBuf src(OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::FLOAT));
    for (int r = 0; r < size; ++r)
      for (int i = 0; i < size; ++i) {
        const glm::dvec3& t = l0.at(i, r);
        const float rgb[3] = {float(t.x), float(t.y), float(t.z)};
        src.setpixel(i, size - 1 - r, rgb);  // top row first
      }
    OIIO::ImageSpec config;
    config.attribute("maketx:filtername", "box");
    config.attribute("maketx:fileformatname", "tiff");
    EXPECT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, src, path, config))
        << OIIO::geterror();
    for (MipLevel& l : pyramid.levels)  // the reference reads the same float level 0
      for (glm::dvec3& t : l.texels) t = glm::dvec3(glm::vec3(t));
    ts = OIIO::TextureSystem::create(false);
    ts->attribute("automip", 0);
  }
  ~OiioTexture() {
    OIIO::TextureSystem::destroy(ts);
    fs::remove(path);
  }

  // OpenImageIO's trilinear lookup at (u, v) with an isotropic footprint of
  // ρ level-0 texels.
  glm::dvec3 lookup(double u, double v, double rho, Wrap wrap) const {
    OIIO::TextureOpt opt;
    const auto w = wrap == Wrap::Repeat  ? OIIO::TextureOpt::WrapPeriodic
                   : wrap == Wrap::Clamp ? OIIO::TextureOpt::WrapClamp
                                         : OIIO::TextureOpt::WrapMirror;
    opt.swrap = opt.twrap = w;
    opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    const float d = float(rho / pyramid.base().width);
    float rgb[3] = {0, 0, 0};
    EXPECT_TRUE(ts->texture(OIIO::ustring(path), opt, float(u), float(1 - v), d, 0.0f, 0.0f, d, 3, rgb))
        << ts->geterror();
    return glm::dvec3(rgb[0], rgb[1], rgb[2]);
  }
};

const Wrap kWraps[] = {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror};
const char* wrap_name(Wrap w) { return w == Wrap::Repeat ? "repeat" : w == Wrap::Clamp ? "clamp" : "mirror"; }

}  // namespace

// Integer λ = 0 … L: both are bilinear on level λ alone.
TEST(TrilinearAgainstOiio, IntegerLambdaAgrees) {
  const OiioTexture tex(64);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uv(-1.5, 2.5);
  // OpenImageIO forms s = u·W in float: at |u| ≤ 2.5 on 64 texels its
  // rounding is 2^-24·160 ≈ 1e-5 texels, times a texel step of at most 1.
  const double tolerance = 1e-5;
  for (Wrap wrap : kWraps) {
    double worst = 0;
    for (int n = 0; n < 3000; ++n) {
      const int lambda = n % int(tex.pyramid.levels.size());
      const double u = float(uv(rng)), v = float(uv(rng));
      worst = std::max(worst, max_abs(tex.lookup(u, v, std::ldexp(1.0, lambda), wrap),
                                      sample_trilinear(tex.pyramid, {u, v}, lambda, wrap)));
    }
    std::printf("[ worst    ] trilinear vs OpenImageIO's TextureSystem, 64x64, integer λ 0 … 6, %s: %.3g (tolerance %.3g)\n",
                wrap_name(wrap), worst, tolerance);
    EXPECT_LE(worst, tolerance) << wrap_name(wrap);
  }
}

// Between levels: OpenImageIO's value is the blend of the same two levels
// with weight 2^f − 1 (linear in width); SPEC's is weight f. The two differ
// by (f − 2^f + 1)·(level k+1 − level k): up to 0.086 of the levels' difference.
TEST(TrilinearAgainstOiio, FractionalLambdaBlendsLinearlyInWidth) {
  const OiioTexture tex(64);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uv(0, 1), frac(0.05, 0.95);
  std::uniform_int_distribution<int> level(0, int(tex.pyramid.levels.size()) - 2);
  double worst_width = 0, largest_gap = 0;
  for (int n = 0; n < 3000; ++n) {
    const double u = float(uv(rng)), v = float(uv(rng)), f = frac(rng);
    const int k = level(rng);
    const glm::dvec3 a = sample_level_uv(tex.pyramid, k, {u, v}, Wrap::Repeat),
                     b = sample_level_uv(tex.pyramid, k + 1, {u, v}, Wrap::Repeat);
    const double w = std::exp2(f) - 1;
    const glm::dvec3 oiio = tex.lookup(u, v, std::ldexp(std::exp2(f), k), Wrap::Repeat);
    worst_width = std::max(worst_width, max_abs(oiio, (1 - w) * a + w * b));
    largest_gap = std::max(largest_gap, max_abs(sample_trilinear(tex.pyramid, {u, v}, k + f, Wrap::Repeat), oiio));
  }
  std::printf("[ worst    ] OpenImageIO at fractional λ vs the blend linear in width: %.3g (tolerance 1e-5); "
              "SPEC's log2 blend differs from it by up to %.3g\n", worst_width, largest_gap);
  EXPECT_LE(worst_width, 1e-5);
  EXPECT_GT(largest_gap, 1e-3);  // the rules do differ there
}
