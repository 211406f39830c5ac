// The last pass of every frame (no kernel): the image to the host.
#pragma once
#include <memory>

#include "opencl/passes/pass.h"

namespace clshade::cl_runtime {

// "readback": hdr → Frame::linear (RGB floats), or ldr → Frame::rgba8 with
// no copy: the host-allocated buffer shade (or map_encode) wrote is mapped
// and lent to the frame, and the next frame draws into another one — one
// the frames given out before have returned (so two, while a caller keeps
// one frame at a time), or a new one. Waits for the kernels first, so its
// time is the mapping alone.
class ReadbackPass : public Pass {
 public:
  static bool enabled(const Features&) { return true; }
  ReadbackPass(const Features& features, const DeviceScene& scene, FrameBuffers& buffers);
  void enqueue(FrameContext& frame) override;

  struct Returned;  // the buffers lent frames have given back (shared with their deleters)

 private:
  const bool linear_;
  const DeviceScene& scene_;
  FrameBuffers& buffers_;  // its ldr changes hands every frame
  std::shared_ptr<Returned> returned_;
};

}  // namespace clshade::cl_runtime
