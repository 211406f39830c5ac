#include "backend/backend.h"

#include "backend/backends.h"
#include "base/errors.h"

namespace clshade {

std::unique_ptr<Backend> open_backend(const std::string& kind, const std::string& device) {
  if (kind == "opencl") return open_opencl_backend(device);
  if (kind == "host") return open_host_backend();
  throw RenderError("unknown backend \"" + kind + "\" (expected opencl or host)");
}

}  // namespace clshade
