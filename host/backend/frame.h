// What a backend hands back for one frame.
#pragma once
#include <cstdint>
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

struct Frame {
  Image linear;                  // unmapped linear RGB (SPEC §2, before the output mapping)
  int width = 0, height = 0;
  std::vector<uint8_t> rgba8;    // mapped and encoded RGBA8 (alpha 255), when a backend made it
  std::vector<PassTime> passes;  // in execution order
};

}  // namespace clshade
