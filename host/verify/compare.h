// Comparing a backend's image with the reference (`clshade check`): error
// metrics over all pixels and over the pixels away from discontinuities.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include "image/image.h"
#include "scene/scene.h"

namespace clshade {

struct ErrorStats {
  size_t values = 0;           // channel values compared
  double max_abs = 0;          // on mapped values in [0, 1]
  double rmse = 0;
  double psnr = 0;             // dB, peak 1; infinity when equal
  double share_8bit_off = 0;   // share of 8-bit values differing by more than 1
  size_t count_8bit_off = 0;
};

struct Comparison {
  ErrorStats all, smooth;      // smooth: away from discontinuities
};

// mask[p] = 1 where pixel p is at or next to a discontinuity: a neighbour (3×3)
// shows another triangle of another object or background, another polygon of
// a flat-shaded object, a triangle of the same object more than two rings
// from p's in the mesh (no vertex of one is a vertex of the other or shares a
// triangle with one: one surface occludes another, an inner silhouette, or a
// crease, which splits vertices), another region value (spot cone/flap,
// depth-cue step), or other shadow bits (a shadow boundary, SPEC §7: S_L of
// some shadowed light changes), another count of transparent layers or
// another layer key (SPEC §8: a layer begins or ends, a layer's or the
// surface behind's object, shadow or region changes, a screen-door pattern
// edge — ReferenceFrame::layers and layer_key), the atan2 seam of a
// cylindrical or spherical texture mapping (neighbours whose raw u differ by
// more than ½, SPEC §5), or the edge of an area-filtered footprint reaching
// the horizon (ReferenceFrame::seam_u, horizon), or another detail polygon (SPEC §6: a
// detail's edge — ReferenceFrame::detail). A uv seam of a mesh's own
// coordinates splits its vertices, so its two sides are not one surface.
struct DiscontinuityInputs {
  int width = 0, height = 0;
  const std::vector<int32_t>* triangle = nullptr;   // -1 background
  const std::vector<uint32_t>* region = nullptr;
  const std::vector<uint64_t>* shadow = nullptr;    // ReferenceFrame::shadow; null or empty: no shadows
  const std::vector<uint8_t>* layers = nullptr;     // ReferenceFrame::layers; null or empty: no transparency
  const std::vector<uint32_t>* layer_key = nullptr; // ReferenceFrame::layer_key; likewise
  const std::vector<float>* seam_u = nullptr;       // ReferenceFrame::seam_u; null or empty: no textures
  const std::vector<uint8_t>* horizon = nullptr;    // ReferenceFrame::horizon; likewise
  const std::vector<int32_t>* detail = nullptr;     // ReferenceFrame::detail; null or empty: no details (SPEC §6)
  std::vector<uint32_t> triangle_object;            // per triangle
  std::vector<uint32_t> triangle_polygon;           // per triangle
  std::vector<std::array<uint32_t, 3>> triangle_vertices;  // per triangle; optional
  std::vector<bool> object_flat;                    // per object
};
std::vector<uint8_t> discontinuity_mask(const DiscontinuityInputs& in);

// Both images are linear; each is mapped (settings.mapping) and encoded
// (settings.encoding) before comparing.
Comparison compare_images(const Image& test, const Image& reference, const ImageSettings& settings,
                          const std::vector<uint8_t>& discontinuity);

}  // namespace clshade
