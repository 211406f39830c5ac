// Linear RGB float images, the output mapping of SPEC §2 (clamp, scale per
// pixel, scale per image) and the 8-bit encoding (linear or sRGB).
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace clshade {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row 0 is the top row; 3 floats per pixel
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(size_t(w) * h * 3, 0.f) {}
  float* at(int i, int j) { return &rgb[(size_t(j) * width + i) * 3]; }
  const float* at(int i, int j) const { return &rgb[(size_t(j) * width + i) * 3]; }
};

// The mapped image: each channel in [0, 1] (SPEC §2 output mapping).
Image apply_mapping(const Image& linear, Mapping mapping);
// The same with scale_image's divisor given: for an image mapped in parts
// (the mesh tool's chunks of vertices), the peak of the whole.
Image apply_mapping(const Image& linear, Mapping mapping, float scale_image_peak);
// scale_image's divisor: the largest non-negative value of `count` floats.
float scale_image_peak(const float* values, size_t count);
// 8-bit values round(255·v) of a mapped image, after the encoding curve.
std::vector<uint8_t> encode_8bit(const Image& mapped, Encoding encoding);
double srgb_encode(double linear);
// RGBA8 (a backend's frame) → RGB8 (what the image writers take): alpha dropped.
std::vector<uint8_t> rgb_from_rgba(const std::vector<uint8_t>& rgba);
std::vector<uint8_t> rgb_from_rgba(const uint8_t* rgba, size_t bytes);

}  // namespace clshade
