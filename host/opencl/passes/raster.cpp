#include "opencl/passes/raster.h"

#include <stdexcept>

namespace clshade::cl_runtime {

void ClearPass::enqueue(FrameContext& frame) {
  if (!buffers_.vis_clear) {  // the last frame's marked tiles, or everything before the first
    const TileRecord& tiles = buffers_.tiles;
    set_args(kernel_, buffers_.vis, scene_.pixels(), tiles.buffer(), tiles.stamp(), scene_.frame);
    frame.launch("clear", kernel_, scene_.pixels());
  }
  buffers_.vis_clear = false;  // raster draws into it now
}

RasterPass::RasterPass(const cl::Program& program, RasterStream& stream)
    : kernel_(program, "raster_tiles"), stream_(stream) {
  if (!stream.tile_record) throw std::logic_error("raster_tiles needs its target's tile record");
}

void RasterPass::enqueue(FrameContext& frame) {
  RasterStream& s = stream_;
  const uint32_t stamp = s.tile_record->advance(frame.queue);  // every frame: no pairs leaves every tile unmarked
  if (s.pairs == 0) return;
  set_args(kernel_, s.setup_, s.offsets, s.pair_triangle, s.pairs, s.input.clip, s.input.triangles, s.input.frame,
           s.target, s.tile_record->buffer(), stamp);
  frame.launch("raster", kernel_, s.pairs);
}

}  // namespace clshade::cl_runtime
