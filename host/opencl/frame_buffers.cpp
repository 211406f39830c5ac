#include "opencl/frame_buffers.h"

#include <algorithm>

#include "opencl/passes/output.h"
#include "opencl/shadow_planes.h"

namespace clshade::cl_runtime {

FrameBuffers::FrameBuffers(cl::Context& ctx, const DeviceScene& s, const Features& f)
    : tiles(ctx, s.width, s.height, f.options.tile) {
  const size_t nv = std::max<uint32_t>(1, s.vertices), np = std::max<uint32_t>(1, s.polygons);
  clip = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cls_float4) * nv);
  vertex_lit = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cls_float4) * f.vertex_lit_stride() * (f.lights_vertices() ? nv : 1));
  poly_colour =
      cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cls_float4) * f.poly_colour_stride() * (f.lights_polygons() ? np : 1));
  vis = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_ulong) * s.pixels());
  const int words = f.shadow_words();
  shadow_mask = cl::Buffer(ctx, CL_MEM_READ_WRITE,
                           sizeof(cl_uint) * (f.has_shadows() ? shadow_buffer_words(s.pixels(), words) : 1));
  if (words > 1) shadow_mask_hi = shadow_high_plane(shadow_mask, s.pixels());
  partial = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(float) * kImageMaxGroups);
}

void FrameBuffers::allocate_outputs(cl::Context& ctx, const DeviceScene& s, const Features& f) {
  // Host-allocated: mapping them for the read back is free on a CPU device.
  if (f.shade_writes_linear() && !hdr())
    hdr = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, sizeof(cls_float4) * s.pixels());
  if (f.output == FrameOutput::Rgba8 && !ldr())
    ldr = cl::Buffer(ctx, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, 4 * size_t(s.pixels()));
}

}  // namespace clshade::cl_runtime
