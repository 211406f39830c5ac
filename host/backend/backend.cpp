#include "backend/backend.h"

#include "backend/backends.h"
#include "base/errors.h"

namespace clshade {

bool kernels_likely_compiled(const std::string& kind, const std::string& device, const Scene& scene,
                             const KernelOptions& options, FrameOutput output) {
  if (kind != "opencl") return true;  // the host reference compiles nothing
  return opencl_kernels_likely_compiled(device, scene, options, output);
}

void note_kernels_compiled(const std::string& kind, const std::string& device, const Scene& scene,
                           const KernelOptions& options, FrameOutput output) {
  if (kind == "opencl") note_opencl_kernels_compiled(device, scene, options, output);
}

std::unique_ptr<Backend> open_backend(const std::string& kind, const std::string& device) {
  if (kind == "opencl") return open_opencl_backend(device);
  if (kind == "host") return open_host_backend();
  throw RenderError("unknown backend \"" + kind + "\" (expected opencl or host)");
}

}  // namespace clshade
