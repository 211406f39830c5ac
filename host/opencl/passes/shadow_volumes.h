// kernels/shadow_volumes.cl: SPEC §7's shadow volumes, counted per pixel and
// light, between the raster stream and shade.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "opencl/passes/layers.h"
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"
#include "opencl/shadow_geometry.h"

namespace clshade::cl_runtime {

// A scene's casters and edge table on the device (shadow_geometry.h), and
// its lights that count shadow volumes (auto, zpass, zfail), uploaded once.
struct ShadowVolumeScene {
  struct VolumeLight {
    int index;          // in the scene's lights
    Light light;
    cls_float4 vector;  // shadow_light_vector
    uint32_t bit;       // its bit in the shadow mask (CLS_LIGHT_SHADOW_BIT)
  };
  ShadowTopology topology;
  std::vector<VolumeLight> lights;
  uint64_t raycast_bits = 0;  // the mask bits of ray-cast lights (bit k of the 64): another pass writes them
  cl::Buffer casters, edges, incidence, positions;
  cl::Buffer triangle_caster;  // int per draw triangle: its caster, or -1
  ShadowVolumeScene(cl::Context& context, const Scene& scene, const SceneGeometry& geometry, const Features& features);
};

struct ShadowVolumeOptions {
  bool depth_cull = true;  // skip polygon-tile pairs by the tiles' depth bounds (tests and measurements turn it off)
  bool row_spans = true;   // bin a polygon only into its tile rows' column spans, not its whole box (tests turn it off)
  bool eight_wide = true;  // shadow_count_x8 where the tile is a multiple of 8 and the kernels run 8-wide
  // z-fail in perspective as the z-pass lists plus the number of volumes that
  // hold the eye (the same count, docs/shadows.md), where that number is clear
  // of ties; off: the far caps and every polygon behind the points (tests)
  bool zfail_from_eye = true;
};

// What one light's volumes cost in the last frame.
struct ShadowLightStats {
  int light = 0;           // index in the scene's lights
  uint32_t bit = 0;
  bool zfail = false;      // the method counted (auto decides per frame)
  bool from_eye = false;   // z-fail counted as z-pass plus eye_volumes on every pixel (zfail_from_eye)
  int eye_volumes = 0;     // then: the volumes that hold the eye
  uint32_t polygons = 0;   // near caps, sides left after cancellation, far caps (z-fail)
  uint64_t pairs = 0;      // polygon-tile pairs over tiles that show something, in each row's span of columns
  uint64_t met = 0;        // of those, the pairs where some pixel ray of the tile meets the polygon
  uint64_t kept = 0;       // of those, the pairs depth culling kept
  uint64_t constant = 0;   // of those, the pairs that change every pixel of the tile alike (the rest count per pixel)
};

// The shadow-volume passes, timed under one name each however many lights:
//   shadow_auto (host)    auto lights: whether the eye lies in a volume (z-fail then);
//   shadow_eye (host)     z-fail lights: the volumes that hold the eye (counted over the z-pass lists);
//                         both on the first frame only (the eye and the lights stay where they are);
//   shadow_geometry       shadow_facing, shadow_edges, shadow_edge_planes, shadow_polygons;
//   shadow_tile_depth     each tile's visible depth range, once per frame;
//   shadow_bin            shadow_bin (the pairs and counts), shadow_scatter (the tiles' lists);
//   shadow_bin_offsets    (host) the scan of the tiles' counts between them;
//   shadow_count          shadow_count_x8 (8 pixels of a row per work-item) or shadow_count: the mask bit per pixel.
// Reads vis, positions, triangles, the stream's setup and the frame; writes
// the volume lights' bits of shadow_mask, keeps the ray-cast lights' bits and
// clears the rest (no light's), so the word is defined once every pass ran.
class ShadowVolumesPass : public Pass {
 public:
  static bool enabled(const Features& f) { return f.counts_shadow_volumes(); }
  ShadowVolumesPass(const cl::Program& program, const Features& features, const ShadowVolumeScene& volumes, const DeviceScene& scene,
                    FrameBuffers& buffers, const RasterStream& stream, ShadowVolumeOptions options = {});
  void enqueue(FrameContext& frame) override;
  const std::vector<ShadowLightStats>& stats() const { return stats_; }
  // The last light's polygons of the last frame as shadow_polygons wrote them
  // (densely, in no fixed order; z-pass leaves out drawn caps): tests, the
  // closed-surface invariant.
  std::vector<ClsShadowPolygon> last_polygons(cl::CommandQueue& queue) const;
  // SPEC §8: also each kept transparent layer's bits (layer_shadow_count per
  // light, over the same lists; the tiles' depth ranges span the layers).
  void count_layers(const cl::Program& program, DeviceLayers& layers);
  uint32_t last_polygon_count() const { return last_count_; }

 private:
  const ShadowVolumeScene& volumes_;
  const DeviceScene& scene_;
  FrameBuffers& buffers_;
  const RasterStream& stream_;
  const ShadowVolumeOptions options_;
  const bool orthographic_;
  const uint32_t tile_;
  const bool eight_wide_;
  cl::Kernel facing_, edges_, planes_, polygons_, tile_depth_, bin_, scatter_, count_;
  cl::Buffer facing_buf_, multiplicity_, plane_buf_, polygon_buf_, depth_buf_, run_depth_buf_, tile_count_, tile_constant_,
      tile_offset_, tile_fill_, tile_list_, tile_groups_, stats_buf_, pair_buf_, emitted_buf_,
      live_edges_;
  size_t list_capacity_ = 0, pair_capacity_ = 0;
  uint32_t tiles_ = 0, last_count_ = 0;
  std::vector<ShadowLightStats> stats_;
  std::vector<std::optional<VolumeCount>> eye_at_;  // per volume light: the volumes that hold the eye, once counted
  DeviceLayers* layers_ = nullptr;
  cl::Kernel layer_count_;
};

}  // namespace clshade::cl_runtime
