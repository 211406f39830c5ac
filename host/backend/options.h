// What a caller chooses about a backend's frames: the OpenCL kernels'
// options (the host reference has none and ignores them). One struct for
// `render`, `check`, `bench`, `batch` and the mesh tool.
#pragma once
#include <string>

namespace clshade {

// Squaring: x^n by binary exponentiation for integer n < 2^16, else Poly.
enum class PowMethod { Builtin = 0, Powr = 1, Exp2Log2 = 2, Native = 3, Poly = 4, Squaring = 5 };

// The device format of colour texture texels (SPEC §5; docs/decisions.md
// says which is the default and why). Height maps are always float.
enum class TexelFormat { Float = 0, Half = 1, Srgb8 = 2 };

struct KernelOptions {
  bool specialise = true;
  PowMethod pow_method = PowMethod::Poly;  // fastest on PoCL; error in tests/opencl/lighting_test.cpp
  bool fast_relaxed_math = false;  // -cl-fast-relaxed-math
  int tile = 16;                   // raster tile side in pixels
  bool coverage_count = false;     // tests only: the visibility buffer counts coverage instead
  bool keep_visibility = false;    // tests only: shade leaves the visibility buffer for visibility()
  bool simd = true;                // shade 8 pixels per work-item (kernels/shade_x8.cl)
  // Exact light skipping (docs/performance.md, "Skipping work"): the cheap tests that can
  // make a light's contribution zero (d = 0, N·L ≤ 0, spot cone, flaps, behind
  // a spot with p > 0) come first, and a light no pixel (no lane of 8) reaches
  // skips the spot power, the specular power and the sums. Same image bit for
  // bit; false keeps the old order, to measure what the skip saves.
  bool light_cull = true;
  // Approximate: a light is skipped at a point where an upper bound of its
  // contribution to any channel, fatt·spot·max(Ip)·(kd·max(Od) + ks·max(Os)),
  // is below this (in [0, 1)); the error is below it per light and channel,
  // before mapping. 0: exact (compiled out).
  float light_threshold = 0;
  // shade_x8 skips 8 lanes at once where all show background (a measurement
  // option: false shades them and discards the result; same image).
  bool skip_background = true;
  // D and S summed over ambient and lights in double (double8 in shade_x8);
  // needs cl_khr_fp64 (require_double_accumulation refuses otherwise).
  bool double_accumulation = false;
  // Colour textures' texels on the device (--texels float|half|srgb8).
  TexelFormat texels = TexelFormat::Half;
};

inline const char* texel_format_name(TexelFormat f) {
  switch (f) {
    case TexelFormat::Float: return "float";
    case TexelFormat::Srgb8: return "srgb8";
    default: return "half";
  }
}

inline bool parse_texel_format(const std::string& name, TexelFormat* out) {
  for (TexelFormat f : {TexelFormat::Float, TexelFormat::Half, TexelFormat::Srgb8})
    if (name == texel_format_name(f)) {
      *out = f;
      return true;
    }
  return false;
}

inline const char* pow_method_name(PowMethod m) {
  switch (m) {
    case PowMethod::Builtin: return "pow";
    case PowMethod::Powr: return "powr";
    case PowMethod::Native: return "native_powr";
    case PowMethod::Poly: return "poly";
    case PowMethod::Squaring: return "squaring";
    default: return "exp2_log2";
  }
}

inline bool parse_pow_method(const std::string& name, PowMethod* out) {
  for (PowMethod m : {PowMethod::Builtin, PowMethod::Powr, PowMethod::Exp2Log2, PowMethod::Native, PowMethod::Poly,
                      PowMethod::Squaring})
    if (name == pow_method_name(m)) {
      *out = m;
      return true;
    }
  return false;
}

}  // namespace clshade
