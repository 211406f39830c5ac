// The host reference backend: the chapter's scan-line rasterizer and the
// double-precision illumination equation. A backend of the tool (`--backend
// host`), and the yardstick for the kernels.
#pragma once
#include <cstdint>
#include <vector>
#include "backend/frame.h"
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade {

struct ReferenceFrame {
  Frame frame;                     // frame.linear: unmapped linear RGB
  std::vector<int32_t> triangle;   // visible triangle per pixel (global index), -1 = background
  // Per pixel, where the visible point lies relative to steps of the lighting:
  // bit k (k < 31) is set when spot light k's cone and flaps admit the point
  // at which the equation was evaluated there; bit 31 is set when the point is
  // beyond the depth-cue front plane. Neighbours that differ mark a discontinuity.
  std::vector<uint32_t> region;
};

ReferenceFrame render_reference(const Scene& scene, const SceneGeometry& geometry);

}  // namespace clshade
