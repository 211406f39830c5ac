#include "opencl/passes/tile_offsets.h"

#include <algorithm>

#include "base/errors.h"

namespace clshade::cl_runtime {

void TileOffsetsPass::enqueue(FrameContext& frame) {
  RasterStream& s = stream_;
  cl::CommandQueue& q = frame.queue;
  q.finish();
  const auto t0 = Clock::now();
  const uint32_t nt = s.input.count;
  const size_t n = std::max<uint32_t>(1, nt);
  auto* counts = static_cast<uint32_t*>(q.enqueueMapBuffer(s.tile_count, CL_TRUE, CL_MAP_READ, 0, 4 * n));
  auto* offs =
      static_cast<uint32_t*>(q.enqueueMapBuffer(s.offsets, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, 4 * (n + 1)));
  uint64_t sum = 0;
  for (uint32_t t = 0; t < nt; ++t) {
    offs[t] = uint32_t(sum);
    sum += counts[t];
  }
  if (sum >= 0xFFFFFFFFull) throw RenderError("too many triangle-tile pairs in one frame");
  offs[nt] = uint32_t(sum);
  s.pairs = uint32_t(sum);
  if (s.pairs > s.pair_capacity) {
    s.pair_capacity = size_t(s.pairs) + s.pairs / 4;  // room for a moving camera
    s.pair_triangle = cl::Buffer(s.context, CL_MEM_READ_ONLY | CL_MEM_ALLOC_HOST_PTR, 4 * s.pair_capacity);
  }
  if (s.pairs > 0) {
    auto* owner = static_cast<uint32_t*>(
        q.enqueueMapBuffer(s.pair_triangle, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, 4 * size_t(s.pairs)));
    for (uint32_t t = 0; t < nt; ++t) std::fill_n(owner + offs[t], counts[t], t);
    q.enqueueUnmapMemObject(s.pair_triangle, owner);
  }
  q.enqueueUnmapMemObject(s.tile_count, counts);
  q.enqueueUnmapMemObject(s.offsets, offs);
  frame.times.host(s.tile_offsets_name, ms_since(t0));
}

}  // namespace clshade::cl_runtime
