// What a backend hands back for one frame.
#pragma once
#include <string>
#include <vector>
#include "image.h"

namespace clshade {

struct PassTime {
  std::string name;
  double ms = 0;
};

struct Frame {
  Image linear;                  // unmapped linear RGB (SPEC §2, before the output mapping)
  std::vector<PassTime> passes;  // in execution order
};

}  // namespace clshade
