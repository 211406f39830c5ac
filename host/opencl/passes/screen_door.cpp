#include "opencl/passes/screen_door.h"

namespace clshade::cl_runtime {

DoorRasterPass::DoorRasterPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                               const RasterStream& stream, const DeviceTextures& textures)
    : ScenePass(program, "door_raster", scene, buffers), stream_(stream), textures_(textures) {}

void DoorRasterPass::enqueue(FrameContext& frame) {
  const RasterStream& s = stream_;
  if (s.pairs == 0) return;
  const DeviceTextures& t = textures_;
  // raster's arguments, then what the texturing stage reads (kernels/screen_door.cl)
  set_args(kernel_, s.setup_, s.offsets, s.pair_triangle, s.pairs, s.input.clip, s.input.triangles, s.input.frame,
           s.target, scene_.positions, scene_.normals, s.input.objects, scene_.poly_normals, t.object_space,
           t.material_textures, t.textures, t.levels, t.texels, t.solids, t.bump_frames, t.uvs);
  frame.launch("door_raster", kernel_, s.pairs);
}

}  // namespace clshade::cl_runtime
