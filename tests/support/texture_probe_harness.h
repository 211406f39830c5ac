// Shared by the texturing kernels' tests (tests/opencl/texture_test.cpp,
// tests/stress/texture_kernel_stress_test.cpp): the probe program of
// kernels/texture_probes.cl, device images in each texel format beside the
// reference's pyramid of the same image, and the worst-error printer.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "opencl/device_records.h"
#include "opencl/device_textures.h"
#include "reference/mip_pyramid.h"
#include "support/kernel_harness.h"

namespace clshade::testing {

using namespace cl_runtime;

struct Worst {
  std::string what;
  double tolerance;
  double value = 0;
  std::string where;
  void add(double e, const std::string& at) {
    if (!(e <= value)) {  // NaN counts as the worst
      value = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
      where = at;
    }
  }
  ~Worst() {
    std::printf("[worst] %-70s %.3g (tolerance %.3g)%s%s\n", what.c_str(), value, tolerance, where.empty() ? "" : " at ",
                where.c_str());
  }
  bool ok() const { return value <= tolerance; }
};

inline double max_abs(const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 d = glm::abs(a - b);
  return std::max({d.x, d.y, d.z});
}

// A kernel and its arguments, whose buffers it keeps alive until it has run
// (clSetKernelArg does not retain them).
struct KernelCall {
  cl::Kernel kernel;
  std::vector<cl::Buffer> keep;
  cl_uint next = 0;
  KernelCall(cl::Program& p, const char* name) : kernel(p, name) {}
  template <class T>
  KernelCall& in(const std::vector<T>& v) { return buffer(buffer_of(v)); }
  KernelCall& buffer(const cl::Buffer& b) {
    keep.push_back(b);
    kernel.setArg(next++, keep.back());
    return *this;
  }
  KernelCall& count(size_t n) {
    kernel.setArg(next++, cl_uint(n));
    return *this;
  }
  void run(size_t n) { run_1d(kernel, n); }
};

// A program with every texturing feature (generic: all filters, wraps and
// mappings) and the probes, for texel format f.
inline cl::Program texture_probe_program(TexelFormat f) {
  Scene scene;
  Material m;
  m.textures.push_back(Texture{});
  m.bump = BumpMap{};
  m.solid = SolidTexture{};
  scene.materials.push_back(m);
  scene.objects.push_back(Object{});
  KernelOptions o;
  o.specialise = false;
  o.texels = f;
  auto files = render_program_files();
  files.push_back("texture_probes.cl");
  const std::string src = assemble_program(program_defines(scene_features(scene), o, false), files);
  return get_program(runtime(), src, build_options(o));
}

inline TextureImage random_image(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<float> u(0, 1);
  TextureImage im;
  im.width = w;
  im.height = h;
  im.texels.resize(size_t(w) * h);
  for (auto& t : im.texels) t = glm::vec3(u(rng), u(rng), u(rng));
  return im;
}

// The image's pyramid as the kernels read it (format f), and the reference's
// pyramid of the same image with every level stored as format f stores it.
struct DeviceImage {
  std::vector<uint8_t> bytes;
  std::vector<ClsTexLevel> levels;
  ref::MipPyramid reference;
};

inline double as_stored(double v, TexelFormat f) {
  const float x = float(v);
  if (f == TexelFormat::Half) return half_round_trip(x);
  if (f == TexelFormat::Srgb8) return float(srgb_decode_exact(srgb8_code(x) / 255.0));
  return x;
}

inline DeviceImage device_image(const TextureImage& im, TexelFormat f) {
  DeviceImage d;
  const std::vector<float> table = srgb8_decode_table();
  d.bytes.resize(1024);
  std::memcpy(d.bytes.data(), table.data(), 1024);
  append_levels(build_mip_pyramid(im), f, d.bytes, d.levels);
  d.reference = ref::build_mip_pyramid(im);
  for (auto& level : d.reference.levels)
    for (auto& t : level.texels) t = glm::dvec3(as_stored(t.x, f), as_stored(t.y, f), as_stored(t.z, f));
  return d;
}

struct SampleRun {
  std::vector<glm::vec4> in;
  std::vector<glm::vec2> quads;
};

inline std::vector<glm::vec4> run_samples(cl::Program& prog, const DeviceImage& d, ClsTexture tx, const SampleRun& r) {
  const size_t n = r.in.size();
  cl::Buffer out = output_buffer<glm::vec4>(n);
  const std::vector<glm::vec2> quads = r.quads.empty() ? std::vector<glm::vec2>(4) : r.quads;
  KernelCall(prog, "probe_texture_sample")
      .in(std::vector<ClsTexture>{tx}).in(d.levels).in(d.bytes).in(r.in).in(quads).buffer(out).count(n).run(n);
  return read_back<glm::vec4>(out, n);
}

inline const char* wrap_name(Wrap w) { return w == Wrap::Repeat ? "repeat" : w == Wrap::Clamp ? "clamp" : "mirror"; }


inline std::vector<glm::vec4> run_solid(cl::Program& prog, const SolidTexture& s, const std::vector<glm::vec4>& in) {
  cl::Buffer out = output_buffer<glm::vec4>(in.size());
  KernelCall(prog, "probe_solid").in(std::vector<ClsSolid>{make_solid(s)}).in(in).buffer(out).count(in.size()).run(in.size());
  return read_back<glm::vec4>(out, in.size());
}

}  // namespace clshade::testing
