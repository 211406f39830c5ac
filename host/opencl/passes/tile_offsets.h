// The host step of a raster stream, between setup and raster (no kernel).
#pragma once
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// "tile_offsets": tile_count → offsets (exclusive scan: where each
// triangle's tile pairs start) and pair_triangle (each pair's triangle), so
// that a raster work-item reads its triangle instead of searching the
// offsets (a binary search per pair was a third of raster's time). Waits
// for setup first, which keeps that wait out of its time.
class TileOffsetsPass : public Pass {
 public:
  explicit TileOffsetsPass(RasterStream& stream) : stream_(stream) {}
  void enqueue(FrameContext& frame) override;

 private:
  RasterStream& stream_;
};

}  // namespace clshade::cl_runtime
