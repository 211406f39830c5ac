#include "opencl/tile_record.h"

#include <vector>

#include "kernels/clshade_types.h"

namespace clshade::cl_runtime {

TileRecord::TileRecord(cl::Context& context, int width, int height, int tile)
    : tiles_(size_t(CLS_TILES_X(width, tile)) * size_t(CLS_TILES_X(height, tile))) {
  std::vector<uint32_t> zero(tiles_, 0);  // no tile drawn
  drawn_ = cl::Buffer(context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, sizeof(uint32_t) * tiles_, zero.data());
}

uint32_t TileRecord::advance(cl::CommandQueue& queue) {
  if (stamp_ == UINT32_MAX) {
    queue.enqueueFillBuffer(drawn_, uint32_t(0), 0, sizeof(uint32_t) * tiles_);
    stamp_ = 0;
  }
  return ++stamp_;
}

}  // namespace clshade::cl_runtime
