// The host reference backend: the chapter's scan-line rasterizer, the
// double-precision illumination equation, the chapter's scan-line shadows and
// SPEC §8's sorted transparent layers. A backend of the tool (`--backend
// host`), and the yardstick for the kernels.
#pragma once
#include <cstdint>
#include <string>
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
  // Per pixel, SPEC §7: bit k is set where the visible point is in shadow
  // (S_L = 0) for the k-th light with "shadows" in scene order (at most 64,
  // kMaxShadowedLights), whether or not that light reaches the point at all.
  // Empty when the scene has no shadowed light. Neighbours that differ mark a
  // discontinuity, like `region`.
  std::vector<uint64_t> shadow;
  // How S_L was decided: "scanline" (the chapter's scan-line shadows, up to
  // ref::kScanlineShadowLimit casting triangles), "raycast" (the exact ray
  // test above that), "" without shadowed lights. Its time is the pass
  // "shadows".
  std::string shadow_method;
  // Transparency (SPEC §8); both empty when no object's material is
  // transparent. Per pixel: `layers`, the transparent layers composited
  // (0 … max_layers; where it is not 0, `triangle`, `region` and `shadow`
  // describe the nearest layer), and `layer_key`, a hash of everything the
  // pixel's composite is made of — each layer's object (and polygon where
  // flat shaded), shadow and region bits, the same of the opaque surface
  // behind, and whether a screen-door pattern left a hole in front of that
  // surface. Neighbours that differ in either mark a discontinuity (a layer
  // begins or ends, a layer's shadow or spot edge, a screen-door pattern edge).
  // The counts are in frame.layers.
  std::vector<uint8_t> layers;
  std::vector<uint32_t> layer_key;
  // Textures (SPEC §5); both empty when no material has textures, a bump
  // map or a solid texture. Per pixel of the opaque surface: `seam_u`, the
  // raw atan2 u in [0, 1] of its material's first cylindrical or spherical
  // mapping (NaN where none), so that neighbours more than ½ apart mark the
  // atan2 seam; `horizon`, 1 where an area-filtered footprint reaches the
  // horizon (the texture's mean there).
  std::vector<float> seam_u;
  std::vector<uint8_t> horizon;
  // Detail polygons (SPEC §6): per pixel, the detail shown (an index into
  // the visible object's details), -1 where none; empty when no object has
  // details. Neighbours that differ mark a discontinuity (a detail's edge).
  std::vector<int32_t> detail;
};

namespace ref {
class ShadowCasters;
}

// `casters`: the scene's casting triangles (reference/shadow_rays.h), built
// once per scene and reused across frames; null builds them for this frame
// when a light has shadows (timed as the pass "shadow_bvh").
// `force_ray_test`: decide S_L with the exact ray test at any size (tests and
// measurements compare the two methods with it); otherwise SPEC §7's choice.
ReferenceFrame render_reference(const Scene& scene, const SceneGeometry& geometry,
                                const ref::ShadowCasters* casters = nullptr, bool force_ray_test = false);

}  // namespace clshade
