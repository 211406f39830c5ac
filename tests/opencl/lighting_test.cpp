// Each kernel-side term against its host twin (host/reference, double
// precision) on thousands of random inputs. The terms are written once
// (kernels/shading_terms.h) and instantiated at width 1 and width 8; every
// twin runs both instances (probe kernels probe_*_w1 and probe_*_w8,
// kernels/probe_terms.h) and prints the largest error it found next to the
// tolerance it asserts.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fmt/format.h>
#include <glm/glm.hpp>
#include <random>

#include "base/errors.h"
#include "image/image.h"
#include "support/kernel_harness.h"
#include "kernels/clshade_types.h"
#include "opencl/device_records.h"
#include "reference/illumination.h"

using namespace clshade;
using namespace clshade::testing;
using cl_runtime::f4;

namespace {

glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  glm::dvec3 v;
  do v = {g(rng), g(rng), g(rng)};
  while (glm::length(v) < 1e-3);
  return glm::normalize(v);
}

// Rounds to float precision. Through a volatile: GCC 12 at -O3 was seen to
// drop double(float(x)) here, leaving x unrounded.
double to_float(double x) {
  volatile float f = float(x);
  return f;
}
glm::dvec3 to_float(const glm::dvec3& v) { return {to_float(v.x), to_float(v.y), to_float(v.z)}; }

double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

// Exponents from 0 to 10^4, with the special values.
double random_exponent(std::mt19937& rng) {
  switch (rng() % 6) {
    case 0: return 0.0;
    case 1: return 1.0;
    case 2: return double(1 + rng() % 200);
    case 3: return 1e4;
    default: return std::pow(10.0, uniform(rng, -1, 4));
  }
}

Light random_light(std::mt19937& rng) {
  Light l;
  l.type = LightType(rng() % 3);
  l.position = glm::dvec3(uniform(rng, -6, 6), uniform(rng, -6, 6), uniform(rng, -6, 6));
  l.direction = random_unit(rng);
  if (l.type == LightType::Spot) l.direction = glm::normalize(-l.position + 0.5 * random_unit(rng));  // aim at the samples
  l.intensity = glm::dvec3(uniform(rng, 0, 1.5), uniform(rng, 0, 1.5), uniform(rng, 0, 1.5));
  switch (rng() % 4) {
    case 0: l.attenuation = {1, 0, 0}; break;
    case 1: l.attenuation = {0, 0, 1}; break;  // the chapter's 1/d²
    case 2: l.attenuation = {uniform(rng, 0, 1), uniform(rng, 0, 0.5), uniform(rng, 0, 0.2)}; break;
    default: l.attenuation = {0, uniform(rng, 0.01, 1), 0}; break;
  }
  if (l.attenuation == glm::dvec3(0)) l.attenuation = {1, 0, 0};
  // the kernels see float positions: give both sides the same ones
  l.position = to_float(l.position);
  l.direction = glm::normalize(to_float(l.direction));
  if (l.type == LightType::Spot) {
    l.exponent = rng() % 3 == 0 ? 0.0 : std::pow(10.0, uniform(rng, -1, 3));
    if (rng() % 2) l.cutoff = uniform(rng, 1, 90);
    if (rng() % 2)
      for (int a = 0; a < 3; ++a)
        if (rng() % 2) {
          l.flaps.has[a] = true;
          l.flaps.lo[a] = uniform(rng, -1.5, 0.5);
          l.flaps.hi[a] = l.flaps.lo[a] + uniform(rng, 0, 2);
        }
  }
  return l;
}

Material random_material(std::mt19937& rng) {
  Material m;
  m.ka = uniform(rng, 0, 0.3);
  m.kd = uniform(rng, 0, 1);
  m.ks = rng() % 4 == 0 ? 0.0 : uniform(rng, 0, 1);
  m.n = random_exponent(rng);
  m.Od = glm::dvec3(uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1));
  m.Os = glm::dvec3(uniform(rng, 0.5, 1), uniform(rng, 0.5, 1), uniform(rng, 0.5, 1));
  m.specular = rng() % 2 ? SpecularModel::Blinn : SpecularModel::Phong;
  return m;
}

// How close a sample lies to a step of the equation (cone, flap, N·L = 0):
// float and double may fall on different sides there, so such samples are
// counted but not held to the smooth tolerance. So is L = -V, where Blinn's
// H = (L+V)/|L+V| is undefined.
double distance_to_step(const Scene& s, const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& V) {
  double dmin = 1e9;
  for (const auto& l : s.lights) {
    ref::LightVector lv = ref::light_vector(l, P);
    if (!lv.valid) continue;
    dmin = std::min(dmin, std::abs(glm::dot(N, lv.L)));
    dmin = std::min(dmin, glm::length(lv.L + V));  // Blinn's H is undefined at L = -V
    if (l.type != LightType::Spot) continue;
    const double cg = -glm::dot(lv.L, l.direction);
    if (l.cutoff) dmin = std::min(dmin, std::abs(cg - std::cos(glm::radians(*l.cutoff))));
    for (int a = 0; a < 3; ++a)
      if (l.flaps.has[a]) dmin = std::min({dmin, std::abs(P[a] - l.flaps.lo[a]), std::abs(P[a] - l.flaps.hi[a])});
  }
  return dmin;
}

struct Samples {
  std::vector<cls_float4> P, N, V;
  std::vector<uint32_t> material;
};

// A random scene for the illumination probes: ambient, 1 to 6 random lights,
// 4 random materials (one object each), and per_scene random samples, with a
// light at the shaded point every 17th and L = -V every 23rd.
struct ProbeCase {
  Scene scene;
  Samples s;
  std::vector<glm::dvec3> Pd, Nd, Vd;
};

ProbeCase random_probe_case(std::mt19937& rng, int per_scene) {
  ProbeCase c;
  Scene& scene = c.scene;
  scene.ambient = glm::dvec3(uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1));
  const int nl = 1 + int(rng() % 6);
  for (int i = 0; i < nl; ++i) scene.lights.push_back(random_light(rng));
  for (int i = 0; i < 4; ++i) scene.materials.push_back(random_material(rng));
  Object obj;
  for (int i = 0; i < 4; ++i) {
    obj.material = i;
    scene.objects.push_back(obj);
  }
  for (int k = 0; k < per_scene; ++k) {
    glm::dvec3 P(uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5));
    if (k % 17 == 0 && !scene.lights.empty() && scene.lights[0].type != LightType::Directional)
      P = scene.lights[0].position;  // a light at the shaded point contributes nothing
    glm::dvec3 N = random_unit(rng);
    glm::dvec3 V = random_unit(rng);
    if (k % 23 == 0 && !scene.lights.empty() && scene.lights[0].type == LightType::Directional)
      V = scene.lights[0].direction;  // L = -V: Blinn's H is undefined there
    // round to float first so both sides see the same inputs
    P = to_float(P);
    N = to_float(N);
    V = to_float(V);
    c.Pd.push_back(P);
    c.Nd.push_back(N);
    c.Vd.push_back(V);
    c.s.P.push_back(f4(P, 1));
    c.s.N.push_back(f4(N));
    c.s.V.push_back(f4(V));
    c.s.material.push_back(uint32_t(rng() % 4));
  }
  return c;
}

// The probe kernel `name` at width 8 (simd) or 1, and the work-items that
// cover n samples at that width.
std::string probe_name(const char* name, bool simd) { return std::string(name) + (simd ? "_w8" : "_w1"); }
size_t work_items(size_t n, bool simd) { return simd ? (n + 7) / 8 : n; }

// D and S from probe_illuminate_w1 (simd: _w8) of prog.
std::pair<std::vector<cls_float4>, std::vector<cls_float4>> run_illuminate(cl::Program& prog, const ProbeCase& c,
                                                                          bool simd) {
  const size_t count = c.s.P.size();
  std::vector<ClsMaterial> mats;
  for (auto& m : c.scene.materials) mats.push_back(cl_runtime::make_material(m));
  std::vector<ClsLight> lts;
  for (auto& l : c.scene.lights) lts.push_back(cl_runtime::make_light(l));
  ClsFrame frame = cl_runtime::make_frame(c.scene, 16);
  cl::Kernel k(prog, probe_name("probe_illuminate", simd).c_str());
  cl::Buffer bP = buffer_of(c.s.P), bN = buffer_of(c.s.N), bV = buffer_of(c.s.V), bm = buffer_of(c.s.material),
             bmats = buffer_of(mats), blights = buffer_of(lts);
  cl::Buffer bframe(runtime().context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof frame, &frame);
  cl::Buffer bD = output_buffer<cls_float4>(count), bS = output_buffer<cls_float4>(count);
  k.setArg(0, bP); k.setArg(1, bN); k.setArg(2, bV); k.setArg(3, bm); k.setArg(4, bmats); k.setArg(5, blights);
  k.setArg(6, bframe); k.setArg(7, bD); k.setArg(8, bS); k.setArg(9, uint32_t(count));
  run_1d(k, work_items(count, simd));
  return {read_back<cls_float4>(bD, count), read_back<cls_float4>(bS, count)};
}

// I = Od ⊙ D + Os ⊙ S of sample i, in double from the kernel's float sums.
glm::dvec3 colour_of(const ProbeCase& c, const std::vector<cls_float4>& D, const std::vector<cls_float4>& S, size_t i) {
  const Material& m = c.scene.materials[c.s.material[i]];
  return m.Od * glm::dvec3(D[i].x, D[i].y, D[i].z) + m.Os * glm::dvec3(S[i].x, S[i].y, S[i].z);
}

}  // namespace

TEST(KernelLayout, SharedStructsMatchTheHost) {
  Scene scene;
  cl::Program prog = probe_program(scene);
  cl::Kernel k(prog, "probe_layout");
  cl::Buffer out = output_buffer<uint32_t>(16);
  k.setArg(0, out);
  runtime().queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(1), cl::NDRange(1));
  auto v = read_back<uint32_t>(out, 11);
  EXPECT_EQ(v[0], sizeof(ClsLight));
  EXPECT_EQ(v[1], sizeof(ClsMaterial));
  EXPECT_EQ(v[2], sizeof(ClsObject));
  EXPECT_EQ(v[3], sizeof(ClsTriangle));
  EXPECT_EQ(v[4], sizeof(ClsFrame));
  EXPECT_EQ(v[5], sizeof(ClsSetup));
  EXPECT_EQ(v[6], offsetof(ClsLight, exponent));
  EXPECT_EQ(v[7], offsetof(ClsFrame, width));
  EXPECT_EQ(v[8], offsetof(ClsFrame, output_scale));
  EXPECT_EQ(v[9], offsetof(ClsMaterial, specular));
  EXPECT_EQ(v[10], offsetof(ClsSetup, z0));
}

// The whole equation (every light kind, attenuation, cones, flaps, Phong and
// Blinn, n from 0 to 10^4) at random points: specialised and generic kernels,
// illuminate_w1 (one pixel per work-item) and illuminate_w8 (eight).
struct TwinVariant {
  bool specialise, simd;
};
class IlluminationTwin : public ::testing::TestWithParam<TwinVariant> {};

TEST_P(IlluminationTwin, KernelMatchesReference) {
  const bool specialise = GetParam().specialise, simd = GetParam().simd;
  std::mt19937 rng(specialise ? 1234 : 4321);
  const int scenes = 30, per_scene = 400;  // each scene is a program build: keep them few
  double worst_ratio = 0, worst_abs = 0;
  std::string worst_case;
  size_t compared = 0, near_steps = 0, step_mismatch = 0;
  for (int sc = 0; sc < scenes; ++sc) {
    const ProbeCase c = random_probe_case(rng, per_scene);
    const Scene& scene = c.scene;
    cl_runtime::KernelOptions opts;
    opts.specialise = specialise;
    cl::Program prog = probe_program(scene, opts);
    auto [D, S] = run_illuminate(prog, c, simd);
    const auto &Pd = c.Pd, &Nd = c.Nd, &Vd = c.Vd;
    for (int i = 0; i < per_scene; ++i) {
      const Material& m = scene.materials[c.s.material[i]];
      const glm::dvec3 ref = ref::illuminate(scene, m, Pd[i], Nd[i], Vd[i]);
      const ref::GouraudTerms gt = ref::gouraud_terms(scene, m, Pd[i], Nd[i], Vd[i]);
      const glm::dvec3 kd(D[i].x, D[i].y, D[i].z);
      const glm::dvec3 kernel = colour_of(c, D, S, i);
      // float rounding, amplified by n in x^n: |Δ(x^n)| ≈ n·x^n·|Δx|/x
      const double tol = 2e-5 * (1 + glm::length(ref)) + 2e-7 * m.n * glm::length(gt.Sp) * 4;
      const double err = glm::length(kernel - ref);
      const double err_d = glm::length(kd - gt.D);
      if (distance_to_step(scene, Pd[i], Nd[i], Vd[i]) < 1e-4) {
        ++near_steps;
        if (err > tol) ++step_mismatch;
        continue;
      }
      ++compared;
      EXPECT_LE(err, tol) << "scene " << sc << " sample " << i << " n=" << m.n << " kernel " << kernel.x << ","
                          << kernel.y << "," << kernel.z << " reference " << ref.x << "," << ref.y << "," << ref.z;
      EXPECT_LE(err_d, 2e-5 * (1 + glm::length(gt.D))) << "Gouraud D, scene " << sc << " sample " << i;
      if (err / tol > worst_ratio) {
        worst_ratio = err / tol;
        worst_case = fmt::format("scene {} sample {} (n = {}, {} lights)", sc, i, m.n, scene.lights.size());
      }
      worst_abs = std::max(worst_abs, err);
    }
  }
  std::printf("[illumination %s%s] %zu samples compared, %zu within 1e-4 of a step (%zu differ there); largest error "
              "%.3g, worst error/tolerance %.3f at %s\n",
              specialise ? "specialised" : "generic", simd ? " x8" : "", compared, near_steps, step_mismatch, worst_abs, worst_ratio,
              worst_case.c_str());
  EXPECT_GT(compared, size_t(scenes * per_scene * 8 / 10));
}

INSTANTIATE_TEST_SUITE_P(Variants, IlluminationTwin,
                         ::testing::Values(TwinVariant{true, false}, TwinVariant{false, false}, TwinVariant{true, true},
                                           TwinVariant{false, true}),
                         [](const auto& info) {
                           return std::string(info.param.specialise ? "Specialised" : "Generic") +
                                  (info.param.simd ? "X8" : "");
                         });

// Exact light skipping (KernelOptions::light_cull): the cheap tests first and
// a light that reaches no sample (no lane of 8) skipped must give the same D
// and S bit for bit as the old order, on random lights of every kind and
// feature (cones, flaps, spot exponent 0, lights at the shaded point, n = 0
// and 10^4), with and without the light threshold. Specialised scenes are a
// program build each, so fewer of them; the generic program serves all.
struct CullVariant {
  bool specialise, simd;
  float threshold;
};
class LightCullTwin : public ::testing::TestWithParam<CullVariant> {};

TEST_P(LightCullTwin, SameBitsAsWithout) {
  const CullVariant v = GetParam();
  std::mt19937 rng(v.specialise ? 2468 : 8642);
  const int scenes = v.specialise ? 8 : 30, per_scene = 400;
  size_t compared = 0, differ = 0, lit = 0;
  for (int sc = 0; sc < scenes; ++sc) {
    const ProbeCase c = random_probe_case(rng, per_scene);
    cl_runtime::KernelOptions on, off;
    on.specialise = off.specialise = v.specialise;
    on.light_threshold = off.light_threshold = v.threshold;
    off.light_cull = false;
    cl::Program p_on = probe_program(c.scene, on), p_off = probe_program(c.scene, off);
    auto [D1, S1] = run_illuminate(p_on, c, v.simd);
    auto [D0, S0] = run_illuminate(p_off, c, v.simd);
    for (int i = 0; i < per_scene; ++i) {
      ++compared;
      const float a[6] = {D1[i].x, D1[i].y, D1[i].z, S1[i].x, S1[i].y, S1[i].z};
      const float b[6] = {D0[i].x, D0[i].y, D0[i].z, S0[i].x, S0[i].y, S0[i].z};
      const bool same = std::memcmp(a, b, sizeof a) == 0;
      differ += !same;
      lit += S0[i].x + S0[i].y + S0[i].z > 0;
      EXPECT_TRUE(same) << "scene " << sc << " sample " << i << ": D " << a[0] << "," << a[1] << "," << a[2]
                        << " vs " << b[0] << "," << b[1] << "," << b[2] << "; S " << a[3] << "," << a[4] << ","
                        << a[5] << " vs " << b[3] << "," << b[4] << "," << b[5];
    }
  }
  std::printf("[light cull %s%s, threshold %g] %zu samples, %zu with some specular light, %zu differ in any bit\n",
              v.specialise ? "specialised" : "generic", v.simd ? " x8" : "", v.threshold, compared, lit, differ);
  EXPECT_GT(lit, compared / 10);  // the samples do get light
}

INSTANTIATE_TEST_SUITE_P(Variants, LightCullTwin,
                         ::testing::Values(CullVariant{true, false, 0}, CullVariant{true, true, 0},
                                           CullVariant{false, false, 0}, CullVariant{false, true, 0},
                                           CullVariant{false, false, 1e-2f}, CullVariant{false, true, 1e-2f}),
                         [](const auto& info) {
                           return std::string(info.param.specialise ? "Specialised" : "Generic") +
                                  (info.param.simd ? "X8" : "") + (info.param.threshold > 0 ? "Threshold" : "");
                         });

// The approximate skip (KernelOptions::light_threshold = E): each skipped
// light adds less than E to any channel of I = Od ⊙ D + Os ⊙ S, so with L
// lights I differs from the exact one by at most L·E per channel (plus float
// rounding of the sums that go on without the skipped terms). Sharper, away
// from steps of the equation: only lights whose own contribution (the
// reference's, one light at a time) is below E may be missing, so the
// difference is at most the sum of those contributions.
class LightThresholdTwin : public ::testing::TestWithParam<std::tuple<float, bool>> {};

TEST_P(LightThresholdTwin, ErrorBelowLightsTimesThreshold) {
  const float E = std::get<0>(GetParam());
  const bool simd = std::get<1>(GetParam());
  std::mt19937 rng(1357);
  const int scenes = 30, per_scene = 400;
  double worst_ratio = 0, worst_abs = 0;
  size_t changed = 0, compared = 0;
  for (int sc = 0; sc < scenes; ++sc) {
    const ProbeCase c = random_probe_case(rng, per_scene);
    cl_runtime::KernelOptions exact, approx;
    exact.specialise = approx.specialise = false;  // one program for all scenes
    approx.light_threshold = E;
    cl::Program p0 = probe_program(c.scene, exact), pE = probe_program(c.scene, approx);
    auto [D0, S0] = run_illuminate(p0, c, simd);
    auto [DE, SE] = run_illuminate(pE, c, simd);
    const double bound = double(c.scene.lights.size()) * E;
    std::vector<Scene> single(c.scene.lights.size(), c.scene);  // each light alone, no ambient
    for (size_t l = 0; l < single.size(); ++l) {
      single[l].lights = {c.scene.lights[l]};
      single[l].ambient = glm::dvec3(0);
    }
    for (int i = 0; i < per_scene; ++i) {
      const glm::dvec3 I0 = colour_of(c, D0, S0, i), IE = colour_of(c, DE, SE, i);
      const double rounding = 1e-6 * (1 + std::max({I0.x, I0.y, I0.z}));
      const Material& m = c.scene.materials[c.s.material[i]];
      glm::dvec3 below(0);  // the sum of the contributions below E (with the twin tolerance's slack)
      for (const Scene& one : single) {
        const glm::dvec3 ci = ref::illuminate(one, m, c.Pd[i], c.Nd[i], c.Vd[i]);
        if (std::max({ci.x, ci.y, ci.z}) < E + 2e-5 * (1 + m.n * 1e-2)) below += ci;
      }
      const bool near_step = distance_to_step(c.scene, c.Pd[i], c.Nd[i], c.Vd[i]) < 1e-4;
      for (int ch = 0; ch < 3; ++ch) {
        const double diff = std::abs(IE[ch] - I0[ch]);
        EXPECT_LE(diff, bound + rounding) << "scene " << sc << " sample " << i << " channel " << ch << ", "
                                          << c.scene.lights.size() << " lights";
        if (!near_step)
          EXPECT_LE(diff, below[ch] + 2e-5 * (1 + I0[ch]))
              << "scene " << sc << " sample " << i << " channel " << ch << ": a light contributing E or more "
              << "was skipped";
        worst_ratio = std::max(worst_ratio, diff / bound);
        worst_abs = std::max(worst_abs, diff);
      }
      ++compared;
      changed += IE != I0;
    }
  }
  std::printf("[light threshold %g%s] %zu samples, %zu changed; largest difference %.3g, worst difference / "
              "(lights·E) %.3f (tolerance 1)\n",
              E, simd ? " x8" : "", compared, changed, worst_abs, worst_ratio);
  EXPECT_GT(changed, size_t(0)) << "the threshold skipped nothing: the test would not see a wrong bound";
}

INSTANTIATE_TEST_SUITE_P(Thresholds, LightThresholdTwin,
                         ::testing::Combine(::testing::Values(1e-3f, 1e-2f), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) < 5e-3f ? "E1e_3" : "E1e_2") +
                                  (std::get<1>(info.param) ? "_x8" : "");
                         });

// Double accumulation needs cl_khr_fp64 (a whole word of the device's list).
TEST(DoubleAccumulation, RefusedWithoutFp64) {
  cl_runtime::KernelOptions o;
  EXPECT_NO_THROW(cl_runtime::require_double_accumulation(o, "cl_khr_icd", "dev"));  // float: nothing needed
  o.double_accumulation = true;
  EXPECT_NO_THROW(cl_runtime::require_double_accumulation(o, "cl_khr_byte_addressable_store cl_khr_fp64 cl_khr_icd", "dev"));
  EXPECT_NO_THROW(cl_runtime::require_double_accumulation(o, "cl_khr_fp64", "dev"));
  for (const char* list : {"", "cl_khr_fp16 cl_khr_icd", "cl_khr_fp64x cl_khr_icd", "xcl_khr_fp64"}) {
    try {
      cl_runtime::require_double_accumulation(o, list, "TestDevice");
      ADD_FAILURE() << "accepted without cl_khr_fp64: \"" << list << "\"";
    } catch (const RenderError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("cl_khr_fp64"), std::string::npos) << msg;
      EXPECT_NE(msg.find("TestDevice"), std::string::npos) << msg;
      EXPECT_NE(msg.find("--accumulate float"), std::string::npos) << msg;
    }
  }
}

// The options that change the kernel each name themselves in the variant
// string (reports and program caches tell them apart), and each changes the
// program's source.
TEST(KernelOptionsNames, EachOptionInVariantAndSource) {
  Scene scene;
  scene.materials.push_back(Material{});
  scene.objects.push_back(Object{});
  const auto f = cl_runtime::scene_features(scene);
  const cl_runtime::KernelOptions base;
  std::vector<std::pair<cl_runtime::KernelOptions, std::string>> cases;
  cl_runtime::KernelOptions o = base;
  o.light_cull = false;
  cases.push_back({o, ":nocull"});
  o = base;
  o.light_threshold = 1e-3f;
  cases.push_back({o, ":threshold=0.001"});
  o = base;
  o.skip_background = false;
  cases.push_back({o, ":noskipbg"});
  o = base;
  o.double_accumulation = true;
  cases.push_back({o, ":accum=double"});
  o = base;
  o.pow_method = cl_runtime::PowMethod::Squaring;
  cases.push_back({o, ":pow=squaring"});
  const std::string v0 = cl_runtime::variant_name(f, base), d0 = cl_runtime::program_defines(f, base, true);
  for (const auto& [opts, token] : cases) {
    const std::string v = cl_runtime::variant_name(f, opts);
    EXPECT_NE(v.find(token), std::string::npos) << v;
    EXPECT_EQ(v0.find(token), std::string::npos) << v0;
    EXPECT_NE(cl_runtime::program_defines(f, opts, true), d0) << token;
  }
  cl_runtime::PowMethod m{};
  EXPECT_TRUE(cl_runtime::parse_pow_method("squaring", &m));
  EXPECT_EQ(m, cl_runtime::PowMethod::Squaring);
  for (float bad : {-1e-3f, 1.0f, 2.0f, NAN}) {
    o = base;
    o.light_threshold = bad;
    EXPECT_THROW(cl_runtime::program_defines(f, o, true), RenderError) << bad;
  }
}

// x^n for each way of computing it: relative error against double pow.
class PowerTwin : public ::testing::TestWithParam<std::tuple<cl_runtime::PowMethod, bool>> {};

TEST_P(PowerTwin, MatchesDoublePrecision) {
  cl_runtime::KernelOptions opts;
  opts.pow_method = std::get<0>(GetParam());
  const bool simd = std::get<1>(GetParam());
  cl::Program prog = probe_program(Scene{}, opts);
  std::mt19937 rng(99);
  const size_t n = 20000;
  std::vector<float> x(n), e(n);
  // squaring takes integer n < 2^16 by repeated squaring: there, 2/3 of the
  // exponents are integers (and x near 1 is common, where its error is largest)
  const bool squaring = opts.pow_method == cl_runtime::PowMethod::Squaring;
  for (size_t i = 0; i < n; ++i) {
    x[i] = float(i % 50 == 0 ? 0.0 : i % 51 == 0 ? 1.0 : std::pow(10.0, uniform(rng, -4, 0)));
    e[i] = float(i % 7 == 0 ? 0.0 : i % 11 == 0 ? 1e4 : std::pow(10.0, uniform(rng, -1, 4)));
    if (squaring && i % 3 != 0) {
      e[i] = std::round(e[i]);
      if (i % 5 == 0) x[i] = float(1 - std::pow(10.0, uniform(rng, -7, -2)));
    }
    if (squaring && i % 97 == 0) e[i] = 65535;  // the largest squared exponent
  }
  cl::Kernel k(prog, probe_name("probe_power", simd).c_str());
  cl::Buffer bx = buffer_of(x), be = buffer_of(e), out = output_buffer<float>(n);
  k.setArg(0, bx); k.setArg(1, be); k.setArg(2, out); k.setArg(3, uint32_t(n));
  run_1d(k, work_items(n, simd));
  auto got = read_back<float>(out, n);
  double worst = 0, worst_rel = 0, worst_sq_units = 0;
  size_t worst_i = 0;
  for (size_t i = 0; i < n; ++i) {
    const double ref = ref::power(double(x[i]), double(e[i]));
    // relative error where the result is a normal float; absolute below that
    const double err = std::abs(got[i] - ref) / std::max(ref, 1e-30);
    // exp2/log2 loses ~|n·log2 x|·2^-24 relative: the tolerance scales with it
    double tol = 4e-6 + 3e-7 * std::abs(double(e[i]) * std::log2(std::max(double(x[i]), 1e-30)));
    // repeated squaring: each squaring doubles the relative error of what it
    // squares, about n·2^-24 in all (tolerance twice that)
    const bool squared = squaring && e[i] < 65536 && e[i] == std::round(e[i]);
    if (squared) tol = 4e-6 + 1.2e-7 * double(e[i]);
    EXPECT_LE(err, tol) << "x=" << x[i] << " n=" << e[i] << " got " << got[i] << " ref " << ref;
    if (err / tol > worst) {
      worst = err / tol;
      worst_i = i;
    }
    worst_rel = std::max(worst_rel, err);
    if (squared && e[i] > 0) worst_sq_units = std::max(worst_sq_units, err / (double(e[i]) * 0x1p-24));
  }
  std::printf("[power %s%s] worst error/tolerance %.3f at x=%g n=%g; largest relative error %.3g", cl_runtime::pow_method_name(opts.pow_method),
              simd ? " x8" : "", worst,
              x[worst_i], e[worst_i], worst_rel);
  if (squaring) std::printf(", squared exponents at most %.3f·n·2^-24", worst_sq_units);
  std::printf("\n");
}

INSTANTIATE_TEST_SUITE_P(Methods, PowerTwin,
                         ::testing::Combine(::testing::Values(cl_runtime::PowMethod::Builtin, cl_runtime::PowMethod::Powr,
                                                              cl_runtime::PowMethod::Exp2Log2,
                                                              cl_runtime::PowMethod::Native, cl_runtime::PowMethod::Poly,
                                                              cl_runtime::PowMethod::Squaring),
                                            ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(cl_runtime::pow_method_name(std::get<0>(info.param))) +
                                  (std::get<1>(info.param) ? "_x8" : "");
                         });

// Depth cueing, including df = db (a step) and points exactly on the planes;
// n = 500 is no multiple of 8, so the last work-item at width 8 is partial.
class DepthCueTwin : public ::testing::TestWithParam<bool> {};

TEST_P(DepthCueTwin, MatchesReference) {
  const bool simd = GetParam();
  std::mt19937 rng(7);
  double worst = 0;
  for (int c = 0; c < 40; ++c) {
    Scene scene;
    DepthCue dc;
    dc.front = uniform(rng, 0.5, 10);
    dc.back = c % 4 == 0 ? dc.front : dc.front + uniform(rng, 0.1, 20);
    dc.s_front = uniform(rng, 0, 1);
    dc.s_back = uniform(rng, 0, 1);
    dc.color = glm::dvec3(uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1));
    dc.front = to_float(dc.front);
    dc.back = to_float(dc.back);
    scene.depth_cue = dc;
    cl::Program prog = probe_program(scene);
    const size_t n = 500;
    std::vector<cls_float4> I(n);
    std::vector<float> dist(n);
    for (size_t i = 0; i < n; ++i) {
      I[i] = cls_float4{float(uniform(rng, 0, 2)), float(uniform(rng, 0, 2)), float(uniform(rng, 0, 2)), 0};
      dist[i] = i % 10 == 0 ? float(dc.front) : i % 10 == 1 ? float(dc.back) : float(uniform(rng, 0, 40));
    }
    ClsFrame frame = cl_runtime::make_frame(scene, 16);
    cl::Buffer bframe(runtime().context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof frame, &frame);
    cl::Kernel k(prog, probe_name("probe_depth_cue", simd).c_str());
    cl::Buffer bI = buffer_of(I), bd = buffer_of(dist), out = output_buffer<cls_float4>(n);
    k.setArg(0, bI); k.setArg(1, bd); k.setArg(2, bframe); k.setArg(3, out); k.setArg(4, uint32_t(n));
    run_1d(k, work_items(n, simd));
    auto got = read_back<cls_float4>(out, n);
    for (size_t i = 0; i < n; ++i) {
      const glm::dvec3 ref = ref::apply_depth_cue(dc, glm::dvec3(I[i].x, I[i].y, I[i].z), double(dist[i]));
      const double err = glm::length(glm::dvec3(got[i].x, got[i].y, got[i].z) - ref);
      EXPECT_LE(err, 1e-5) << "df=" << dc.front << " db=" << dc.back << " dist=" << dist[i];
      worst = std::max(worst, err);
    }
  }
  std::printf("[depth cue%s] largest error %.3g (tolerance 1e-5)\n", simd ? " x8" : "", worst);
}

INSTANTIATE_TEST_SUITE_P(Widths, DepthCueTwin, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "W8" : "W1"); });

// Output mapping and 8-bit encoding: the kernel's against host/image.cpp.
class MapEncodeTwin : public ::testing::TestWithParam<std::tuple<Mapping, Encoding, bool>> {};

TEST_P(MapEncodeTwin, MatchesHost) {
  auto [mapping, encoding, simd] = GetParam();
  Scene scene;
  scene.image.mapping = mapping;
  scene.image.encoding = encoding;
  cl::Program prog = probe_program(scene);
  std::mt19937 rng(5);
  const int w = 100, h = 100;
  Image img(w, h);
  std::vector<cls_float4> I(w * h);
  for (int p = 0; p < w * h; ++p) {
    for (int c = 0; c < 3; ++c) img.rgb[3 * p + c] = float(p % 13 == 0 ? c * 0.5 : uniform(rng, 0, p % 3 ? 1.0 : 3.0));
    I[p] = cls_float4{img.rgb[3 * p], img.rgb[3 * p + 1], img.rgb[3 * p + 2], 0};
  }
  ClsFrame frame = cl_runtime::make_frame(scene, 16);
  if (mapping == Mapping::ScaleImage) {
    float peak = 0;
    for (float v : img.rgb) peak = std::max(peak, v);
    frame.output_scale = peak > 1 ? 1 / peak : 1;
  }
  cl::Buffer bframe(runtime().context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof frame, &frame);
  cl::Kernel k(prog, probe_name("probe_map_encode", simd).c_str());
  cl::Buffer bI = buffer_of(I), out = output_buffer<cl_uchar4>(w * h);
  k.setArg(0, bI); k.setArg(1, bframe); k.setArg(2, out); k.setArg(3, uint32_t(w * h));
  run_1d(k, work_items(w * h, simd));
  auto got = read_back<cl_uchar4>(out, w * h);
  auto ref = encode_8bit(apply_mapping(img, mapping), encoding);
  int worst = 0;
  size_t differ = 0;
  for (int p = 0; p < w * h; ++p)
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(got[p].s[c]) - int(ref[3 * p + c]));
      worst = std::max(worst, d);
      differ += d != 0;
    }
  std::printf("[map/encode %d/%d%s] largest 8-bit difference %d, %zu of %d values differ (tolerance: 1, under 1%%)\n",
              int(mapping), int(encoding), simd ? " x8" : "", worst, differ, 3 * w * h);
  EXPECT_LE(worst, 1);
  EXPECT_LT(differ, size_t(3 * w * h / 100));
}

INSTANTIATE_TEST_SUITE_P(Modes, MapEncodeTwin,
                         ::testing::Combine(::testing::Values(Mapping::Clamp, Mapping::ScalePixel, Mapping::ScaleImage),
                                            ::testing::Values(Encoding::Linear, Encoding::SRGB), ::testing::Bool()));

// The shade kernels' ray/plane barycentrics against a double computation
// (the rays are filtered, so their count is no multiple of 8 in general).
class BarycentricTwin : public ::testing::TestWithParam<bool> {};

TEST_P(BarycentricTwin, RayPlaneIntersection) {
  const bool simd = GetParam();
  cl::Program prog = probe_program(Scene{});
  std::mt19937 rng(11);
  const size_t n = 5000;
  std::vector<cls_float4> data;
  std::vector<glm::dvec3> expect;
  for (size_t i = 0; i < n; ++i) {
    glm::dvec3 P0(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -8, -2));
    glm::dvec3 P1 = P0 + random_unit(rng) * uniform(rng, 0.05, 2), P2 = P0 + random_unit(rng) * uniform(rng, 0.05, 2);
    P0 = to_float(P0); P1 = to_float(P1); P2 = to_float(P2);
    double a = uniform(rng, 0, 1), b = uniform(rng, 0, 1 - a);
    glm::dvec3 target = (1 - a - b) * P0 + a * P1 + b * P2;
    glm::dvec3 o(0, 0, 0), d = target - o;
    d = to_float(d);
    // the expected barycentrics of where the float ray meets the plane, in double
    glm::dvec3 nrm = glm::cross(P1 - P0, P2 - P0);
    const double cosang = std::abs(glm::dot(glm::normalize(nrm), glm::normalize(d)));
    if (cosang < 0.05) continue;  // grazing: ill-conditioned, covered by image tests
    double t = glm::dot(P0 - o, nrm) / glm::dot(d, nrm);
    glm::dvec3 X = o + t * d;
    double area = glm::dot(nrm, nrm);
    double b1 = glm::dot(glm::cross(X - P0, P2 - P0), nrm) / area;
    double b2 = glm::dot(glm::cross(P1 - P0, X - P0), nrm) / area;
    expect.emplace_back(1 - b1 - b2, b1, b2);
    for (auto& v : {P0, P1, P2, o, d}) data.push_back(f4(v));
  }
  const size_t m = expect.size();
  cl::Kernel k(prog, probe_name("probe_barycentrics", simd).c_str());
  cl::Buffer bd = buffer_of(data), out = output_buffer<cls_float4>(m);
  k.setArg(0, bd); k.setArg(1, out); k.setArg(2, uint32_t(m));
  run_1d(k, work_items(m, simd));
  auto got = read_back<cls_float4>(out, m);
  double worst = 0;
  for (size_t i = 0; i < m; ++i) {
    const double err = glm::length(glm::dvec3(got[i].x, got[i].y, got[i].z) - expect[i]);
    EXPECT_LE(err, 1e-4) << "case " << i;
    worst = std::max(worst, err);
  }
  std::printf("[barycentrics%s] %zu rays, largest error %.3g (tolerance 1e-4)\n", simd ? " x8" : "", m, worst);
}


// Phong's normal (shading_normal with normal_degenerate deciding whether the
// face normal is read, as shade_x8.cl does) against a double computation:
// random vertex normals and barycentrics, front and back faces, and every
// 13th case an interpolated normal that is exactly zero (N1 = -N0 halfway),
// where SPEC §4's face normal must come out unchanged. At width 8 such lanes
// share groups with ordinary ones.
class ShadingNormalTwin : public ::testing::TestWithParam<bool> {};

TEST_P(ShadingNormalTwin, InterpolatedOrFaceNormal) {
  const bool simd = GetParam();
  cl::Program prog = probe_program(Scene{});
  std::mt19937 rng(23);
  const size_t n = 4001;  // no multiple of 8: the last group is partial
  std::vector<cls_float4> data;
  std::vector<glm::dvec3> expect;
  std::vector<bool> degenerate;
  for (size_t i = 0; i < n; ++i) {
    glm::dvec3 N0 = to_float(random_unit(rng)), N1 = to_float(random_unit(rng)), N2 = to_float(random_unit(rng));
    glm::dvec3 face = to_float(random_unit(rng));
    double a = uniform(rng, 0, 1), b = uniform(rng, 0, 1 - a);
    glm::dvec3 w = to_float(glm::dvec3(1 - a - b, a, b));
    const bool zero = i % 13 == 5;
    if (zero) {
      N1 = -N0;
      w = glm::dvec3(0.5, 0.5, 0);
    }
    const bool back = i % 3 == 0;
    const glm::dvec3 sum = w.x * N0 + w.y * N1 + w.z * N2;
    glm::dvec3 N = glm::dot(sum, sum) > 0 ? glm::normalize(sum) : face;
    expect.push_back(back ? -N : N);
    degenerate.push_back(zero);
    for (auto& v : {N0, N1, N2, w, face}) data.push_back(f4(v));
    data.push_back(f4(glm::dvec3(back ? 1 : 0, 0, 0)));
  }
  cl::Kernel k(prog, probe_name("probe_shading_normal", simd).c_str());
  cl::Buffer bd = buffer_of(data), out = output_buffer<cls_float4>(n);
  k.setArg(0, bd); k.setArg(1, out); k.setArg(2, uint32_t(n));
  run_1d(k, work_items(n, simd));
  auto got = read_back<cls_float4>(out, n);
  double worst = 0;
  size_t faces = 0;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 g(got[i].x, got[i].y, got[i].z);
    const double err = glm::length(g - expect[i]);
    if (degenerate[i]) {
      ++faces;
      EXPECT_EQ(err, 0.0) << "case " << i << ": the face normal, unchanged";
    } else {
      EXPECT_LE(err, 1e-6) << "case " << i;
    }
    worst = std::max(worst, err);
  }
  EXPECT_GT(faces, n / 20);
  std::printf("[shading normal%s] %zu normals, %zu face fallbacks, largest error %.3g (tolerance 1e-6; fallbacks exact)\n",
              simd ? " x8" : "", n, faces, worst);
}

INSTANTIATE_TEST_SUITE_P(Widths, ShadingNormalTwin, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "W8" : "W1"); });

// Slivers (height/longest edge 1e-7 … 1e-4): float cannot resolve their
// plane, so the kernels take the point on the longest edge nearest the ray
// (kernels/shading_terms.h). The point the barycentrics give must lie within
// 2h/sin θ (h the sliver's height, θ the angle between the ray and that edge)
// plus float's resolution of where the ray meets it, and the barycentrics
// inside [0, 1]; the plane formula alone put it up to the triangle's size
// away (tests/stress/stress_test.cpp, Slivers).
TEST_P(BarycentricTwin, SliversStayOnTheTriangle) {
  const bool simd = GetParam();
  cl::Program prog = probe_program(Scene{});
  std::mt19937 rng(12);
  const size_t n = 2000;
  std::vector<cls_float4> data;
  std::vector<glm::dvec3> target, corner[3];
  std::vector<double> height, sine;
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 A(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -8, -4));
    const glm::dvec3 axis = random_unit(rng), across = glm::normalize(glm::cross(axis, random_unit(rng)));
    const double L = uniform(rng, 0.1, 3), h = L * std::pow(10.0, uniform(rng, -7, -4));
    glm::dvec3 P[3] = {A, A + L * axis, A + uniform(rng, 0.1, 0.9) * L * axis + h * across};
    std::shuffle(P, P + 3, rng);
    for (auto& v : P) v = to_float(v);
    double a = uniform(rng, 0, 1), b = uniform(rng, 0, 1 - a);
    const glm::dvec3 X = (1 - a - b) * P[0] + a * P[1] + b * P[2];
    const glm::dvec3 o(0, 0, 0), d = to_float(X - o);
    for (int k = 0; k < 3; ++k) corner[k].push_back(P[k]);
    target.push_back(X);
    const glm::dvec3 edges[3] = {P[1] - P[0], P[2] - P[0], P[2] - P[1]};
    const glm::dvec3 longest = *std::max_element(edges, edges + 3, [](const glm::dvec3& x, const glm::dvec3& y) {
      return glm::length(x) < glm::length(y);
    });
    height.push_back(glm::length(glm::cross(edges[0], edges[1])) / glm::length(longest));
    sine.push_back(glm::length(glm::cross(glm::normalize(longest), glm::normalize(d))));
    for (auto& v : {P[0], P[1], P[2], o, d}) data.push_back(f4(v));
  }
  cl::Kernel k(prog, probe_name("probe_barycentrics", simd).c_str());
  cl::Buffer bd = buffer_of(data), out = output_buffer<cls_float4>(n);
  k.setArg(0, bd); k.setArg(1, out); k.setArg(2, uint32_t(n));
  run_1d(k, work_items(n, simd));
  auto got = read_back<cls_float4>(out, n);
  double worst = 0;  // position error over its tolerance
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 w(got[i].x, got[i].y, got[i].z);
    const glm::dvec3 X = w.x * corner[0][i] + w.y * corner[1][i] + w.z * corner[2][i];
    const double tolerance = 2 * height[i] / sine[i] + 1e-6 * glm::length(target[i]);
    worst = std::max(worst, glm::length(X - target[i]) / tolerance);
    EXPECT_LE(glm::length(X - target[i]), tolerance) << "case " << i;
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(w[c] >= 0 && w[c] <= 1) << "case " << i << " weight " << w[c];
  }
  std::printf("[sliver barycentrics%s] %zu rays, largest position error %.3g of its tolerance (2h/sin θ + 1e-6|P|)\n",
              simd ? " x8" : "", n, worst);
}
INSTANTIATE_TEST_SUITE_P(Widths, BarycentricTwin, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "W8" : "W1"); });

// A program that does not compile: the error names the call and carries the
// build log, with the file and line the #line markers give.
TEST(ProgramCache, BuildFailureShowsTheLog) {
  const std::string src = "#line 1 \"broken.cl\"\nkernel void k(global float* x) { x[0] = undefined_name; }\n";
  try {
    cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2");
    FAIL() << "the broken program built";
  } catch (const RenderError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << msg;
    EXPECT_NE(msg.find("broken.cl:1:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("undefined_name"), std::string::npos) << msg;
  }
}

TEST(ProgramCache, SecondRequestComesFromMemory) {
  const std::string src = "kernel void k(global float* x) { x[0] = 1.0f; }\n";
  cl_runtime::BuildInfo a, b;
  cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2", &a);
  cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2", &b);
  EXPECT_TRUE(b.from_memory);
  EXPECT_EQ(a.key, b.key);
  cl_runtime::get_program(runtime(), src, "-cl-std=CL1.2 -cl-fast-relaxed-math", &b);
  EXPECT_FALSE(b.from_memory);  // other options, another program
  EXPECT_NE(a.key, b.key);
}
