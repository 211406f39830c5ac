// kernels/output.cl: SPEC §2 scale_image for an 8-bit frame, whose divisor
// (the image's largest channel value, when above 1) needs every pixel
// shaded first; and any mapping of an 8-bit frame with transparent layers
// (SPEC §8), mapped once they are composited. Other frames are mapped by
// shade itself.
#pragma once
#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

constexpr size_t kImageMaxGroups = 64;  // image_max's work-groups: partial maxima

// "image_max": image_max, hdr → partial (each work-group's largest channel value).
class ImageMaxPass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.scales_image(); }
  ImageMaxPass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "image_max", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
  bool runs_on_a_clear_frame() const override { return true; }  // any hdr values do
};

// "image_max_host": partial → the frame's output_scale (1/peak when the
// peak exceeds 1), written to the device's ClsFrame.
class ImageMaxHostPass : public Pass {
 public:
  static bool enabled(const Features& f) { return f.scales_image(); }
  ImageMaxHostPass(DeviceScene& scene, FrameBuffers& buffers) : scene_(scene), buffers_(buffers) {}
  void enqueue(FrameContext& frame) override;

 private:
  DeviceScene& scene_;  // writes frame_host.output_scale and frame
  FrameBuffers& buffers_;
};

// "map_encode": map_encode, hdr, frame → ldr (mapped, encoded RGBA8).
class MapEncodePass : public ScenePass {
 public:
  static bool enabled(const Features& f) { return f.maps_after_shade(); }
  MapEncodePass(const cl::Program& program, const DeviceScene& scene, FrameBuffers& buffers)
      : ScenePass(program, "map_encode", scene, buffers) {}
  void enqueue(FrameContext& frame) override;
  bool runs_on_a_clear_frame() const override { return true; }  // any hdr values do
};

}  // namespace clshade::cl_runtime
