#include "opencl/passes/readback.h"

#include <mutex>
#include <vector>

namespace clshade::cl_runtime {

struct ReadbackPass::Returned {
  std::mutex mutex;  // a frame may be dropped on another thread
  std::vector<cl::Buffer> buffers;
};

namespace {

// A lent frame's deleter: unmapped, the buffer can be drawn into again. A
// deleter must not throw; a buffer that will not unmap is dropped instead.
void give_back(ReadbackPass::Returned& back, cl::CommandQueue& queue, const cl::Buffer& lent, const uint8_t* p) {
  try {
    queue.enqueueUnmapMemObject(lent, const_cast<uint8_t*>(p));
    std::lock_guard<std::mutex> lock(back.mutex);
    back.buffers.push_back(lent);
  } catch (...) {
  }
}

}  // namespace

ReadbackPass::ReadbackPass(const Features& features, const DeviceScene& scene, FrameBuffers& buffers)
    : linear_(features.output == FrameOutput::Linear),
      scene_(scene),
      buffers_(buffers),
      returned_(std::make_shared<Returned>()) {}

void ReadbackPass::enqueue(FrameContext& ctx) {
  cl::CommandQueue& q = ctx.queue;
  q.finish();
  const auto t0 = Clock::now();
  const size_t pixels = scene_.pixels();
  Frame& frame = ctx.frame;
  if (linear_) {
    frame.linear = Image(scene_.width, scene_.height);
    auto* src = static_cast<const cls_float4*>(
        q.enqueueMapBuffer(buffers_.hdr, CL_TRUE, CL_MAP_READ, 0, sizeof(cls_float4) * pixels));
    for (size_t i = 0; i < pixels; ++i) {
      frame.linear.rgb[3 * i] = src[i].x;
      frame.linear.rgb[3 * i + 1] = src[i].y;
      frame.linear.rgb[3 * i + 2] = src[i].z;
    }
    q.enqueueUnmapMemObject(buffers_.hdr, const_cast<cls_float4*>(src));
  } else {
    // Mapping a host-allocated buffer is free on a CPU device: the frame
    // keeps the mapping, and dropping its last copy unmaps the buffer and
    // gives it back (the queue and buffer are reference-counted handles, so
    // that works after the renderer is gone too).
    const size_t bytes = 4 * pixels;
    cl::Buffer lent = buffers_.ldr;
    auto* src = static_cast<const uint8_t*>(q.enqueueMapBuffer(lent, CL_TRUE, CL_MAP_READ, 0, bytes));
    std::shared_ptr<Returned> back = returned_;
    cl::CommandQueue queue = q;
    auto give = [back, queue, lent](const uint8_t* p) mutable { give_back(*back, queue, lent, p); };
    frame.rgba8 = PixelBytes(std::shared_ptr<const uint8_t>(src, give), bytes);
    std::unique_lock<std::mutex> lock(returned_->mutex);
    if (!returned_->buffers.empty()) {
      buffers_.ldr = returned_->buffers.back();
      returned_->buffers.pop_back();
    } else {
      lock.unlock();
      buffers_.ldr = cl::Buffer(ctx.queue.getInfo<CL_QUEUE_CONTEXT>(), CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, bytes);
    }
  }
  q.finish();
  ctx.times.host("readback", ms_since(t0));
}

}  // namespace clshade::cl_runtime
