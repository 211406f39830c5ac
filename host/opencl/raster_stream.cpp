#include "opencl/raster_stream.h"

#include <algorithm>

#include "kernels/clshade_types.h"
#include "opencl/passes/raster.h"
#include "opencl/passes/setup.h"
#include "opencl/passes/tile_offsets.h"

namespace clshade::cl_runtime {

RasterStream::RasterStream(cl::Context& ctx, const RasterInput& in, cl::Buffer& vis)
    : context(ctx), input(in), target(vis) {
  const size_t n = std::max<uint32_t>(1, in.count);
  setup_ = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(ClsSetup) * n);
  // Host-allocated: tile_offsets maps them.
  tile_count = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(uint32_t) * n);
  offsets = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(uint32_t) * (n + 1));
}

void RasterStream::append_passes(const cl::Program& program, std::vector<std::unique_ptr<Pass>>& frame) {
  frame.push_back(std::make_unique<SetupPass>(program, *this));
  frame.push_back(std::make_unique<TileOffsetsPass>(*this));
  frame.push_back(std::make_unique<RasterPass>(program, *this));
}

}  // namespace clshade::cl_runtime
