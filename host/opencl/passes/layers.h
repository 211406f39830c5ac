// kernels/layers.cl: transparent layers (SPEC §8), the k-buffer between
// the opaque raster stream and shade, compositing after shade.
#pragma once
#include <CL/opencl.hpp>
#include <cstdint>
#include <memory>
#include <vector>

#include "opencl/device_textures.h"
#include "opencl/passes/pass.h"
#include "opencl/passes/shadow_raycast.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// The layer stream and its buffers, built by the renderer when
// Features::has_layers(): the layer stream's objects (only layer-making
// ones drawn), the per-material kt, Ot and mode, and the k-buffer —
// image.max_layers 64-bit keys per pixel (check_layer_memory bounds it),
// a count per pixel, the list of layered pixels and the frame's counters.
struct DeviceLayers {
  uint32_t capacity = 0;  // image.max_layers
  cl::Buffer objects, materials;
  cl::Buffer slots, counts, pixels, pixel_count, stats;
  // The layer stream's pairs binned by screen tile for layer_capture: a
  // count (then write cursor) per tile, each tile's first entry (tiles + 1),
  // the pairs' indices tile by tile (grown with the stream's pairs).
  uint32_t tiles = 0;
  cl::Buffer tile_fill, tile_start, tile_pairs;
  size_t tile_pair_capacity = 0;
  // The list's rows: each image row's layered pixels, then their scan.
  uint32_t rows = 0;
  cl::Buffer row_n, row_start;
  // uint per slot with shadowed lights (one element without): each kept
  // layer's shadow word, bit k as in FrameBuffers::shadow_mask; written by
  // the shadow passes (layer_shadow_count, layer_shadow_raycast), read by
  // layer_composite. With more than 32 shadowed lights bits 32-63 are a
  // second plane after the first (shadow_planes.h), which shadow_hi views.
  cl::Buffer shadow, shadow_hi;
  const cl::Buffer& shadow_plane(uint32_t bit) const { return bit < 32 ? shadow : shadow_hi; }
  RasterStream stream;  // the scene's triangles, the layer-making ones drawn, into the k-buffer
  // Filled by the passes: how many pixels capture listed (read back before
  // composite), and the counters of the last frame.
  uint32_t listed = 0;
  cl::Event listed_read;
  std::vector<uint32_t> counters;

  // clip: the frame's clip-space vertices (FrameBuffers::clip).
  DeviceLayers(cl::Context& context, const Scene& scene, const DeviceScene& device_scene, const cl::Buffer& clip);
  // How many pixels capture listed (waits for their read).
  uint32_t listed_pixels() { listed_read.wait(); return listed; }
  // The render report's `layers` (SPEC §8) of the last frame.
  LayerStats stats_of_last_frame(size_t image_pixels) const;
};

// "layer_setup", "layer_tile_offsets", "layer_bin_{count,scan,scatter}",
// "layer_capture", "layer_list_{count,scan,write}": the layer stream's
// setup and tile scan, its pairs binned by tile, then layer_capture, one
// tile's pairs per work-item into the k-buffer, in front of the opaque keys
// of vis, and the list of layered pixels in scan-line order with the
// frame's counters. Runs after the opaque raster, before shade (which
// clears vis), and starts reading how many pixels it listed.
class LayerCapturePass : public Pass {
 public:
  LayerCapturePass(const cl::Program& program, DeviceLayers& layers, FrameBuffers& buffers);
  void enqueue(FrameContext& frame) override;

 private:
  std::vector<std::unique_ptr<Pass>> stream_passes_;  // setup, tile_offsets
  cl::Kernel bin_count_, bin_scan_, bin_scatter_, kernel_, list_count_, list_scan_, list_write_;
  DeviceLayers& layers_;
  FrameBuffers& buffers_;
};

// "layer_composite": over the listed pixels, after shade wrote the opaque
// colours into hdr, each layer shaded and composited from the back —
// layer_composite_x8 (8 listed pixels per work-item, shade_x8.cl's
// shade_lanes_x8) or, with --no-simd, layer_composite (one pixel per
// work-item, shade.cl's shade_visible); then the frame's counters are read.
class LayerCompositePass : public ScenePass {
 public:
  LayerCompositePass(const cl::Program& program, const Features& f, const DeviceScene& scene, FrameBuffers& buffers,
                     DeviceLayers& layers, const DeviceTextures& textures);
  void enqueue(FrameContext& frame) override;

 private:
  DeviceLayers& layers_;
  uint32_t lanes_;  // listed pixels per work-item
  bool textured_;  // HAS_TEXTURING: shade's inputs end with the texture buffers
  const DeviceTextures& textures_;
};

// "layer_shadow_raycast": the ray-cast lights' bits of every kept layer
// (SPEC §7 at the layer's own point, the BVH of DeviceShadowRays); after
// the shadow passes of the opaque points, before layer_composite.
class LayerShadowRaycastPass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.has_layers() && f.casts_shadow_rays(); }
  LayerShadowRaycastPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                         DeviceLayers& layers, const DeviceShadowRays& rays);
  void enqueue(FrameContext& frame) override;

 private:
  DeviceLayers& layers_;
  const DeviceShadowRays& rays_;
};

}  // namespace clshade::cl_runtime
