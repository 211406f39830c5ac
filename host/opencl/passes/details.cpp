#include "opencl/passes/details.h"

namespace clshade::cl_runtime {

DetailsPass::DetailsPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                         const RasterStream& stream)
    : ScenePass(program, "detail_pixels", scene, buffers), stream_(stream) {}

void DetailsPass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  set_args(kernel_, buffers_.vis, s.positions, s.triangles_buffer, stream_.setup(), s.frame, s.polygon_detail_face,
           s.detail_faces, s.detail_triangles);
  frame.launch("details", kernel_, size_t((s.width + 7) / 8) * s.height);  // 8 pixels of a row per work-item
}

}  // namespace clshade::cl_runtime
