// What a backend hands back for one frame.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include "backend/pixel_bytes.h"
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

// Transparent layers (SPEC §8), for the render report: layers are the
// fragments of interpolated or filtered surfaces in front of a pixel's
// nearest opaque surface; beyond max_layers the nearest are kept.
struct LayerStats {
  int max_layers = 0;
  size_t layered_pixels = 0;      // pixels with at least one layer
  size_t layers = 0;              // layers composited, all pixels
  size_t overflow_pixels = 0;     // pixels with more than max_layers
  size_t overflow_fragments = 0;  // fragments beyond max_layers, dropped
  std::vector<size_t> histogram;  // [k]: pixels with k layers composited, k = 0 … max_layers
};

// One shadowed light's shadows in a frame (SPEC §7), for the render report.
struct ShadowStats {
  int light = 0;           // index into the scene's lights
  std::string method;      // what found S_L: "zpass" or "zfail" (auto decides per frame), "raycast";
                           // the reference's "scanline" or "ray test"
  uint32_t polygons = 0;   // shadow volumes: near caps, sides after cancellation, far caps (z-fail)
  uint64_t pairs = 0;      // polygon-tile pairs over tiles that show something
  uint64_t met = 0;        // of those, the pairs some pixel ray of the tile meets
  uint64_t kept = 0;       // of those, the pairs depth-bounds culling kept
  uint64_t constant = 0;   // of those, the pairs counted once for their whole tile
  double bvh_build_ms = 0; // ray casting: the BVH's build (once per scene)
};

// One texture image on a backend (SPEC §5, §6), for the render report.
struct TextureReport {
  std::string file;
  int width = 0, height = 0;  // level 0
  int levels = 0;             // MIP levels uploaded (1 for a height map)
  std::string format;         // texel format: "float", "half", "srgb8"; height maps "float1"
  size_t bytes = 0;           // device bytes of its levels
};

// What a backend's shared device textures did over the renderers it loaded
// (opencl/texel_store.h): texel stores built and uploaded, and reused.
struct TextureSharing {
  size_t builds = 0, reuses = 0;
  size_t bytes_built = 0, bytes_reused = 0;  // device bytes uploaded; not uploaded again
};

struct Frame {
  Image linear;                  // unmapped linear RGB (SPEC §2, before the output mapping)
  int width = 0, height = 0;
  PixelBytes rgba8;              // mapped and encoded RGBA8 (alpha 255), when a backend made it (maybe lent)
  std::vector<PassTime> passes;  // in execution order
  std::optional<LayerStats> layers;  // scenes with transparent layers, where the backend counts them
  std::vector<ShadowStats> shadows;  // per shadowed light, in the scene's order of lights
  std::vector<TextureReport> textures;  // the images the backend uploaded (empty without textures)
};

}  // namespace clshade
