// kernels/shade.cl (one pixel per work-item) and kernels/shade_x8.cl (8
// pixels of a row per work-item): deferred shading of the visible surface.
#pragma once
#include "opencl/passes/pass.h"
#include "opencl/device_textures.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// "shade": shade_pixels or shade_pixels_x8, per pixel the triangle vis names
// shaded by its object's model (SPEC §2, §3): vis, positions, normals, clip,
// triangles, objects, materials, lights, frame, poly_colour, poly_normals,
// vertex_lit, setup (and with textures DeviceTextures' buffers) → hdr (linear float4) or ldr (mapped and encoded RGBA8);
// vis is left clear for the next frame unless kept for visibility().
class ShadePass : public ScenePass {
 public:
  static bool enabled(const Features&) { return true; }
  ShadePass(const cl::Program& program, const Features& features, const DeviceScene& scene, FrameBuffers& buffers,
            const RasterStream& stream, const DeviceTextures& textures);
  void enqueue(FrameContext& frame) override;
  bool runs_on_a_clear_frame() const override { return true; }  // background pixels read only vis

 private:
  const bool eight_wide_, clears_visibility_, textured_;
  const DeviceTextures& textures_;
  const cl::Buffer& out_;  // hdr or ldr
  const RasterStream& stream_;
};

}  // namespace clshade::cl_runtime
