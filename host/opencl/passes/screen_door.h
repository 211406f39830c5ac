// kernels/screen_door.cl: screen doors whose kt comes from a texture (SPEC
// §5, §8), drawn by raster with kt sampled at each covered centre.
#pragma once
#include "opencl/device_textures.h"
#include "opencl/passes/pass.h"
#include "opencl/raster_stream.h"

namespace clshade::cl_runtime {

// "door_raster": door_raster over the opaque stream's pairs, right after
// its raster (which leaves such doors out): each textured door's covered
// centres sample its kt texture at the pixel's visible point and pass the
// Bayer test with it, into vis like any opaque fragment. Runs only with
// SCREEN_DOOR_KT (Features::has_textured_screen_door()).
class DoorRasterPass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.has_textured_screen_door(); }
  DoorRasterPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers,
                 const RasterStream& stream, const DeviceTextures& textures);
  void enqueue(FrameContext& frame) override;

 private:
  const RasterStream& stream_;
  const DeviceTextures& textures_;
};

}  // namespace clshade::cl_runtime
