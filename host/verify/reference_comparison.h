// An image against the reference frame of the same scene: the metrics of
// `clshade check` over all pixels and away from the reference's
// discontinuities. Shared by check, bench and the llvmpipe peer.
#pragma once
#include <cstdint>
#include <vector>

#include "verify/compare.h"
#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "scene/scene.h"
#include "base/strict_json.h"

namespace clshade {

struct ReferenceComparison {
  Comparison comparison;
  int worst_smooth_8bit = 0;       // largest 8-bit difference away from discontinuities
  std::vector<uint8_t> mask;       // 1 = at a discontinuity
};

// `linear`: unmapped linear RGB, as a backend hands it back.
ReferenceComparison compare_with_reference(const Scene& scene, const SceneGeometry& geometry,
                                           const ReferenceFrame& reference, const Image& linear);

// ErrorStats as JSON (PSNR null where the images are equal) and back: the
// form of the peer's report and of the bench's results.
ojson error_stats_json(const ErrorStats& s);
ErrorStats error_stats_from_json(const ojson& j);

}  // namespace clshade
