#include "opencl/passes/shade.h"

namespace clshade::cl_runtime {

ShadePass::ShadePass(const cl::Program& program, const Features& f, const DeviceScene& scene, FrameBuffers& buffers,
                     const RasterStream& stream, const DeviceTextures& textures)
    : ScenePass(program, f.shades_8_wide() ? "shade_pixels_x8" : "shade_pixels", scene, buffers),
      eight_wide_(f.shades_8_wide()),
      clears_visibility_(f.shade_clears_visibility()),
      textured_(f.textures_surface()),
      textures_(textures),
      out_(f.shade_writes_linear() ? buffers.hdr : buffers.ldr),
      stream_(stream) {}

void ShadePass::enqueue(FrameContext& frame) {
  const DeviceScene& s = scene_;
  const FrameBuffers& b = buffers_;
  if (textured_) {  // CLS_TEX_INPUTS before the output (kernels/surface_textures.h)
    const DeviceTextures& t = textures_;
    set_args(kernel_, b.vis, s.positions, s.normals, b.clip, s.triangles_buffer, s.objects, s.materials, s.lights,
             s.frame, b.poly_colour, s.poly_normals, b.vertex_lit, stream_.setup(), b.shadow_mask, t.object_space,
             t.material_textures, t.textures, t.levels, t.texels, t.solids, t.bump_frames, t.uvs, out_, b.tiles.buffer(),
             b.tiles.stamp());
  } else {
    set_args(kernel_, b.vis, s.positions, s.normals, b.clip, s.triangles_buffer, s.objects, s.materials, s.lights,
             s.frame, b.poly_colour, s.poly_normals, b.vertex_lit, stream_.setup(), b.shadow_mask, out_,
             b.tiles.buffer(), b.tiles.stamp());
  }
  if (eight_wide_)  // 8 pixels of a row per work-item
    frame.launch("shade", kernel_, size_t((s.width + 7) / 8) * s.height);
  else
    frame.launch("shade", kernel_, s.pixels());
  buffers_.vis_clear = clears_visibility_;
}

}  // namespace clshade::cl_runtime
