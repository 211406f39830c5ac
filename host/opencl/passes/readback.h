// The last pass of every frame (no kernel): the image to the host.
#pragma once
#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

// "readback": hdr → Frame::linear (RGB floats) or ldr → Frame::rgba8. Waits
// for the kernels first, so its time is the copy alone.
class ReadbackPass : public Pass {
 public:
  static bool enabled(const Features&) { return true; }
  ReadbackPass(const Features& features, const DeviceScene& scene, const FrameBuffers& buffers)
      : linear_(features.output == FrameOutput::Linear), scene_(scene), buffers_(buffers) {}
  void enqueue(FrameContext& frame) override;

 private:
  const bool linear_;
  const DeviceScene& scene_;
  const FrameBuffers& buffers_;
};

}  // namespace clshade::cl_runtime
