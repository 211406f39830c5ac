// What a backend hands back for one frame.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include "image/image.h"

namespace clshade {

// What a frame hands back: the linear image, or the mapped and encoded one.
enum class FrameOutput {
  Linear,  // Frame::linear: unmapped linear RGB floats
  Rgba8    // Frame::rgba8: mapped and encoded by the backend
};

struct PassTime {
  std::string name;
  double ms = 0;
};

// Transparent layers (SPEC §8), for the render report: layers are the
// fragments of interpolated or filtered surfaces in front of a pixel's
// nearest opaque surface; beyond max_layers the nearest are kept.
struct LayerStats {
  int max_layers = 0;
  size_t layered_pixels = 0;      // pixels with at least one layer
  size_t layers = 0;              // layers composited, all pixels
  size_t overflow_pixels = 0;     // pixels with more than max_layers
  size_t overflow_fragments = 0;  // fragments beyond max_layers, dropped
  std::vector<size_t> histogram;  // [k]: pixels with k layers composited, k = 0 … max_layers
};

struct Frame {
  Image linear;                  // unmapped linear RGB (SPEC §2, before the output mapping)
  int width = 0, height = 0;
  std::vector<uint8_t> rgba8;    // mapped and encoded RGBA8 (alpha 255), when a backend made it
  std::vector<PassTime> passes;  // in execution order
  std::optional<LayerStats> layers;  // scenes with transparent layers, where the backend counts them
};

}  // namespace clshade
