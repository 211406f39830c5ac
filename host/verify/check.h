// `clshade check`: one scene rendered by the kernels and by the reference,
// compared over all pixels and away from discontinuities.
#pragma once
#include <string>

#include "verify/compare.h"
#include "backend/frame.h"
#include "geometry/scene_geometry.h"
#include "backend/backend.h"
#include "verify/reference_comparison.h"
#include "scene/scene.h"

namespace clshade {

struct CheckResult {
  Comparison comparison;
  int worst_smooth_8bit = 0;       // largest 8-bit difference away from discontinuities
  std::string variant;
  Frame kernel;                    // linear
  ReferenceFrame reference;
  std::vector<uint8_t> mask;       // 1 = at a discontinuity
  double kernel_ms = 0, reference_ms = 0;
  // The acceptance rule of `clshade check` (and of the issue): away from
  // discontinuities no 8-bit value differs by more than `tolerance`, and
  // fewer than `max_share` of all values differ by more than 1.
  bool passes(int tolerance, double max_share) const {
    return worst_smooth_8bit <= tolerance && comparison.all.share_8bit_off < max_share;
  }
};

// The backend's linear frame (prepared first: kernel_ms is the frame alone)
// against the reference.
CheckResult check_scene(Backend& backend, const Scene& scene, const SceneGeometry& geometry,
                        const KernelOptions& options = {});

}  // namespace clshade
