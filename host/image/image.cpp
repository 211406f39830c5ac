// SPEC §2's output mapping — the chapter's "pixel by pixel or the whole
// image" control of intensities above the maximum — and the 8-bit encoding.
#include "image/image.h"

#include <algorithm>
#include <cmath>

namespace clshade {

namespace {

// Into [0, 1]; NaN (never expected) becomes 0 rather than reaching a file.
float clamp01(float v) { return v > 0 ? (v < 1 ? v : 1.f) : 0.f; }

// Negative light does not exist: the scaling modes see negatives as 0.
float non_negative(float v) { return v > 0 ? v : 0.f; }

// Divides by `peak` when it exceeds 1, then clamps (the result is in [0, 1]
// already; the clamp only removes rounding and negatives).
void scale_down(float* first, size_t count, float peak) {
  const bool scale = peak > 1;
  for (size_t k = 0; k < count; ++k)
    first[k] = clamp01(scale ? non_negative(first[k]) / peak : first[k]);
}

}  // namespace

float scale_image_peak(const float* values, size_t count) {
  float peak = 0;
  for (size_t k = 0; k < count; ++k) peak = std::max(peak, non_negative(values[k]));
  return peak;
}

Image apply_mapping(const Image& linear, Mapping mapping) {
  const bool scale = mapping == Mapping::ScaleImage;
  return apply_mapping(linear, mapping, scale ? scale_image_peak(linear.rgb.data(), linear.rgb.size()) : 0.f);
}

Image apply_mapping(const Image& linear, Mapping mapping, float image_peak) {
  Image mapped = linear;
  float* data = mapped.rgb.data();
  const size_t pixels = size_t(mapped.width) * mapped.height;
  switch (mapping) {
    case Mapping::Clamp:
      for (float& v : mapped.rgb) v = clamp01(v);
      break;
    case Mapping::ScalePixel:  // keeps each pixel's hue
      for (size_t p = 0; p < pixels; ++p) scale_down(data + 3 * p, 3, scale_image_peak(data + 3 * p, 3));
      break;
    case Mapping::ScaleImage:  // keeps every ratio; the background counts
      scale_down(data, mapped.rgb.size(), image_peak);
      break;
  }
  return mapped;
}

double srgb_encode(double linear) {
  // IEC 61966-2-1: a linear toe, then a 1/2.4 power.
  if (linear <= 0.0031308) return 12.92 * linear;
  return 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

std::vector<uint8_t> encode_8bit(const Image& mapped, Encoding encoding) {
  std::vector<uint8_t> bytes(mapped.rgb.size());
  for (size_t k = 0; k < bytes.size(); ++k) {
    double v = clamp01(mapped.rgb[k]);
    if (encoding == Encoding::SRGB) v = srgb_encode(v);
    bytes[k] = uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
  }
  return bytes;
}

std::vector<uint8_t> rgb_from_rgba(const std::vector<uint8_t>& rgba) { return rgb_from_rgba(rgba.data(), rgba.size()); }

std::vector<uint8_t> rgb_from_rgba(const uint8_t* rgba, size_t bytes) {
  std::vector<uint8_t> rgb(bytes / 4 * 3);
  for (size_t p = 0, n = bytes / 4; p < n; ++p)
    for (int c = 0; c < 3; ++c) rgb[3 * p + c] = rgba[4 * p + c];
  return rgb;
}

}  // namespace clshade
