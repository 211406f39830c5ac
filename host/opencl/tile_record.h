// Raster's tile record (kernels/raster.cl, raster_tiles): one uint per
// screen tile, set to the frame's stamp wherever some triangle-tile pair
// falls. Shade writes the other tiles' background without reading their
// keys, and the clear (when the keys are kept) resets only the tiles the last
// frame marked. Stamps, not flags, so nothing has to reset the record.
#pragma once
#include <CL/opencl.hpp>
#include <cstdint>

namespace clshade::cl_runtime {

class TileRecord {
 public:
  TileRecord(cl::Context& context, int width, int height, int tile);
  // The last frame's stamp: the one raster marked with, 0 before any frame.
  uint32_t stamp() const { return stamp_; }
  // A new frame's stamp, for raster to mark with; on the (4-billion-frame)
  // wrap the record is zeroed first, so no tile keeps a stale stamp.
  uint32_t advance(cl::CommandQueue& queue);
  const cl::Buffer& buffer() const { return drawn_; }
  size_t tiles() const { return tiles_; }

 private:
  size_t tiles_;
  cl::Buffer drawn_;
  uint32_t stamp_ = 0;
};

}  // namespace clshade::cl_runtime
