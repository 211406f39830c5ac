#include "opencl/passes/setup.h"

namespace clshade::cl_runtime {

SetupPass::SetupPass(const cl::Program& program, RasterStream& stream)
    : kernel_(program, "setup_triangles"), stream_(stream) {}

void SetupPass::enqueue(FrameContext& frame) {
  const RasterInput& in = stream_.input;
  set_args(kernel_, in.clip, in.positions, in.triangles, in.objects, in.frame, stream_.setup_, stream_.tile_count,
           in.count);
  frame.launch(stream_.setup_name, kernel_, in.count);
}

}  // namespace clshade::cl_runtime
