// Each kernel-side function against its host twin (host/reference, double
// precision) on thousands of random inputs. Every test prints the largest
// error it found next to the tolerance it asserts.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstddef>
#include <fmt/format.h>
#include <glm/glm.hpp>
#include <random>

#include "errors.h"
#include "image.h"
#include "kernel_harness.h"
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
// one pixel per work-item (lighting.cl) and eight (shade_x8.cl).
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
    Scene scene;
    scene.ambient = glm::dvec3(uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1));
    const int nl = 1 + int(rng() % 6);
    for (int i = 0; i < nl; ++i) scene.lights.push_back(random_light(rng));
    for (int i = 0; i < 4; ++i) scene.materials.push_back(random_material(rng));
    Object obj;
    for (int i = 0; i < 4; ++i) {
      obj.material = i;
      scene.objects.push_back(obj);
    }
    cl_runtime::KernelOptions opts;
    opts.specialise = specialise;
    cl::Program prog = probe_program(scene, opts);
    Samples s;
    std::vector<glm::dvec3> Pd, Nd, Vd;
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
      Pd.push_back(P);
      Nd.push_back(N);
      Vd.push_back(V);
      s.P.push_back(f4(P, 1));
      s.N.push_back(f4(N));
      s.V.push_back(f4(V));
      s.material.push_back(uint32_t(rng() % 4));
    }
    std::vector<ClsMaterial> mats;
    for (auto& m : scene.materials) mats.push_back(cl_runtime::make_material(m));
    std::vector<ClsLight> lts;
    for (auto& l : scene.lights) lts.push_back(cl_runtime::make_light(l));
    ClsFrame frame = cl_runtime::make_frame(scene, 16);
    cl::Kernel k(prog, simd ? "probe_illuminate_x8" : "probe_illuminate");
    cl::Buffer bP = buffer_of(s.P), bN = buffer_of(s.N), bV = buffer_of(s.V), bm = buffer_of(s.material),
               bmats = buffer_of(mats), blights = buffer_of(lts);
    cl::Buffer bframe(runtime().context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof frame, &frame);
    cl::Buffer bD = output_buffer<cls_float4>(per_scene), bS = output_buffer<cls_float4>(per_scene);
    k.setArg(0, bP); k.setArg(1, bN); k.setArg(2, bV); k.setArg(3, bm); k.setArg(4, bmats); k.setArg(5, blights);
    k.setArg(6, bframe); k.setArg(7, bD); k.setArg(8, bS); k.setArg(9, uint32_t(per_scene));
    run_1d(k, simd ? per_scene / 8 : per_scene);
    auto D = read_back<cls_float4>(bD, per_scene), S = read_back<cls_float4>(bS, per_scene);
    for (int i = 0; i < per_scene; ++i) {
      const Material& m = scene.materials[s.material[i]];
      const glm::dvec3 ref = ref::illuminate(scene, m, Pd[i], Nd[i], Vd[i]);
      const ref::GouraudTerms gt = ref::gouraud_terms(scene, m, Pd[i], Nd[i], Vd[i]);
      const glm::dvec3 kd(D[i].x, D[i].y, D[i].z), ks(S[i].x, S[i].y, S[i].z);
      const glm::dvec3 kernel = m.Od * kd + m.Os * ks;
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
  for (size_t i = 0; i < n; ++i) {
    x[i] = float(i % 50 == 0 ? 0.0 : i % 51 == 0 ? 1.0 : std::pow(10.0, uniform(rng, -4, 0)));
    e[i] = float(i % 7 == 0 ? 0.0 : i % 11 == 0 ? 1e4 : std::pow(10.0, uniform(rng, -1, 4)));
  }
  cl::Kernel k(prog, simd ? "probe_power_x8" : "probe_power");
  cl::Buffer bx = buffer_of(x), be = buffer_of(e), out = output_buffer<float>(n);
  k.setArg(0, bx); k.setArg(1, be); k.setArg(2, out); k.setArg(3, uint32_t(n));
  run_1d(k, simd ? n / 8 : n);
  auto got = read_back<float>(out, n);
  double worst = 0;
  size_t worst_i = 0;
  for (size_t i = 0; i < n; ++i) {
    const double ref = ref::power(double(x[i]), double(e[i]));
    // relative error where the result is a normal float; absolute below that
    const double err = std::abs(got[i] - ref) / std::max(ref, 1e-30);
    // exp2/log2 loses ~|n·log2 x|·2^-24 relative: the tolerance scales with it
    const double tol = 4e-6 + 3e-7 * std::abs(double(e[i]) * std::log2(std::max(double(x[i]), 1e-30)));
    EXPECT_LE(err, tol) << "x=" << x[i] << " n=" << e[i] << " got " << got[i] << " ref " << ref;
    if (err / tol > worst) {
      worst = err / tol;
      worst_i = i;
    }
  }
  std::printf("[power %s%s] worst error/tolerance %.3f at x=%g n=%g\n", cl_runtime::pow_method_name(opts.pow_method),
              simd ? " x8" : "", worst,
              x[worst_i], e[worst_i]);
}

INSTANTIATE_TEST_SUITE_P(Methods, PowerTwin,
                         ::testing::Combine(::testing::Values(cl_runtime::PowMethod::Builtin, cl_runtime::PowMethod::Powr,
                                                              cl_runtime::PowMethod::Exp2Log2,
                                                              cl_runtime::PowMethod::Native, cl_runtime::PowMethod::Poly),
                                            ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(cl_runtime::pow_method_name(std::get<0>(info.param))) +
                                  (std::get<1>(info.param) ? "_x8" : "");
                         });

// Depth cueing, including df = db (a step) and points exactly on the planes.
TEST(DepthCueTwin, MatchesReference) {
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
    cl::Kernel k(prog, "probe_depth_cue");
    cl::Buffer bI = buffer_of(I), bd = buffer_of(dist), out = output_buffer<cls_float4>(n);
    k.setArg(0, bI); k.setArg(1, bd); k.setArg(2, bframe); k.setArg(3, out); k.setArg(4, uint32_t(n));
    run_1d(k, n);
    auto got = read_back<cls_float4>(out, n);
    for (size_t i = 0; i < n; ++i) {
      const glm::dvec3 ref = ref::apply_depth_cue(dc, glm::dvec3(I[i].x, I[i].y, I[i].z), double(dist[i]));
      const double err = glm::length(glm::dvec3(got[i].x, got[i].y, got[i].z) - ref);
      EXPECT_LE(err, 1e-5) << "df=" << dc.front << " db=" << dc.back << " dist=" << dist[i];
      worst = std::max(worst, err);
    }
  }
  std::printf("[depth cue] largest error %.3g (tolerance 1e-5)\n", worst);
}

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
  cl::Kernel k(prog, simd ? "probe_map_encode_x8" : "probe_map_encode");
  cl::Buffer bI = buffer_of(I), out = output_buffer<cl_uchar4>(w * h);
  k.setArg(0, bI); k.setArg(1, bframe); k.setArg(2, out); k.setArg(3, uint32_t(w * h));
  run_1d(k, simd ? w * h / 8 : w * h);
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

// The shade kernel's ray/plane barycentrics against a double computation.
TEST(BarycentricTwin, RayPlaneIntersection) {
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
  cl::Kernel k(prog, "probe_barycentrics");
  cl::Buffer bd = buffer_of(data), out = output_buffer<cls_float4>(m);
  k.setArg(0, bd); k.setArg(1, out); k.setArg(2, uint32_t(m));
  run_1d(k, m);
  auto got = read_back<cls_float4>(out, m);
  double worst = 0;
  for (size_t i = 0; i < m; ++i) {
    const double err = glm::length(glm::dvec3(got[i].x, got[i].y, got[i].z) - expect[i]);
    EXPECT_LE(err, 1e-4) << "case " << i;
    worst = std::max(worst, err);
  }
  std::printf("[barycentrics] %zu rays, largest error %.3g (tolerance 1e-4)\n", m, worst);
}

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
