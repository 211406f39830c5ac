// A frame is the list of its enabled passes, each a small object that holds
// the buffers it reads and writes and enqueues its kernel (or does its host
// step). Each pass is named after its kernel file (kernels/setup.cl ↔
// host/opencl/passes/setup.cpp); the names they time under are the report's.
#pragma once
#include <CL/opencl.hpp>
#include <cstddef>
#include <vector>

#include "backend/frame.h"
#include "base/timing.h"
#include "opencl/device_scene.h"
#include "opencl/frame_buffers.h"

namespace clshade::cl_runtime {

// Fixed: PoCL compiles each kernel again for every new local size.
constexpr size_t kLocal = 64;

// One frame's timings in execution order: device passes by their profiling
// events (read once the queue has finished), host passes by the wall clock.
class PassTimes {
 public:
  void device(const char* name, const cl::Event& event) { entries_.push_back({name, event, 0}); }
  void host(const char* name, double ms) { entries_.push_back({name, cl::Event(), ms}); }
  std::vector<PassTime> resolve() const;  // after the queue has finished

 private:
  struct Entry {
    const char* name;
    cl::Event event;  // null for a host pass
    double ms;
  };
  std::vector<Entry> entries_;
};

// What a pass enqueues into.
struct FrameContext {
  cl::CommandQueue& queue;
  PassTimes& times;
  Frame& frame;  // what readback fills
  // Enqueues `kernel` over `items` work-items (rounded up to kLocal) and times it as `name`.
  void launch(const char* name, cl::Kernel& kernel, size_t items);
};

class Pass {
 public:
  virtual ~Pass() = default;
  // Enqueues this frame's work (a pass may find nothing to do, e.g. clear
  // when shade left the visibility buffer clear) and records its time.
  virtual void enqueue(FrameContext& frame) = 0;
  // Safe to enqueue on a frame whose visibility buffer holds only background
  // and whose other buffers hold anything: it reads nothing else that an
  // earlier pass writes where vis shows background. OpenCLRenderer::compile_ahead
  // runs these (a cold start's helper process compiling the frame's last kernels).
  virtual bool runs_on_a_clear_frame() const { return false; }
};

// A pass that runs one kernel over the scene's buffers and the frame's.
class ScenePass : public Pass {
 protected:
  ScenePass(const cl::Program& program, const char* kernel, const DeviceScene& scene, FrameBuffers& buffers)
      : kernel_(program, kernel), scene_(scene), buffers_(buffers) {}
  cl::Kernel kernel_;
  const DeviceScene& scene_;
  FrameBuffers& buffers_;
};

// A profiled command's device time.
double event_ms(const cl::Event& e);

// k.setArg(0, a0); k.setArg(1, a1); ... (the kernel's argument order).
template <class... Args>
void set_args(cl::Kernel& k, const Args&... args) {
  cl_uint i = 0;
  (k.setArg(i++, args), ...);
}

}  // namespace clshade::cl_runtime
