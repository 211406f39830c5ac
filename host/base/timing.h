// Wall-clock milliseconds on the steady clock: the one timer every tool's
// report uses (device passes are timed by OpenCL profiling events instead).
#pragma once
#include <chrono>

namespace clshade {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace clshade
