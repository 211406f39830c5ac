#include "image/texture_image.h"

#include <cmath>
#include <fmt/format.h>

#include "base/errors.h"
#include "image/texture_file.h"

namespace clshade {
namespace {

// The exact piecewise sRGB curve (IEC 61966-2-1), in double.
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

ColorSpace default_colorspace(const TextureHeader& h) {
  return texture_defaults_to_srgb(h) ? ColorSpace::SRGB : ColorSpace::Linear;
}

// One stored channel value → linear, rounded once to float. Integer codes
// are recovered from OpenImageIO's value / max and decoded in double, so an
// 8-bit code c gives exactly float(curve(c / 255)).
class ChannelDecoder {
 public:
  ChannelDecoder(const TextureHeader& h, ColorSpace cs) : max_(h.integer_max), srgb_(cs == ColorSpace::SRGB) {
    if (max_ == 255)
      for (int c = 0; c < 256; ++c) table_[c] = float(srgb_ ? srgb_to_linear(c / 255.0) : c / 255.0);
  }
  float operator()(float stored) const {
    if (max_ == 0) return srgb_ ? float(srgb_to_linear(stored)) : stored;
    const double code = std::nearbyint(double(stored) * max_);
    if (max_ == 255) return table_[int(code)];
    return float(srgb_ ? srgb_to_linear(code / max_) : code / max_);
  }

 private:
  uint32_t max_;
  bool srgb_;
  float table_[256] = {};
};

}  // namespace

TextureImage read_texture_image(const std::string& path, std::optional<ColorSpace> colorspace) {
  TextureHeader header;
  // RGB, or fewer: alpha and any further channel are never read.
  const std::vector<float> top_down = read_texture_channels(path, 3, header);
  const int n = std::min(header.channels, 3);
  // One channel (grey) or two (grey and alpha) give grey RGB.
  const bool grey = n < 3;
  TextureImage image;
  image.path = path;
  image.width = header.width;
  image.height = header.height;
  image.colorspace = colorspace.value_or(default_colorspace(header));
  image.file_bits = header.bits;
  const ChannelDecoder decode(header, image.colorspace);
  const size_t w = size_t(header.width), h = size_t(header.height);
  image.texels.resize(w * h);
  for (size_t row = 0; row < h; ++row) {  // file rows run top down; ours bottom up
    const float* src = &top_down[row * w * size_t(n)];
    glm::vec3* dst = &image.texels[(h - 1 - row) * w];
    for (size_t i = 0; i < w; ++i, src += n) {
      for (int c = 0; c < n; ++c)
        if (!std::isfinite(src[c]))
          throw InputError(path, fmt::format("texel ({}, {}) from the top left, channel {}", i, row, c),
                           "the value is not finite");
      dst[i] = grey ? glm::vec3(decode(src[0])) : glm::vec3(decode(src[0]), decode(src[1]), decode(src[2]));
    }
  }
  return image;
}

}  // namespace clshade
