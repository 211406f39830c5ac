#include "backend/backend.h"

#include "backend/backends.h"
#include "base/errors.h"

#include <fmt/format.h>

namespace clshade {

std::unique_ptr<Backend> open_backend(const std::string& kind, const std::string& device) {
  if (kind == "opencl") return open_opencl_backend(device);
  if (kind == "host") return open_host_backend();
  throw RenderError("unknown backend \"" + kind + "\" (expected opencl or host)");
}

void refuse_transparency_until_implemented(const Scene& scene) {
  for (const Object& o : scene.objects) {
    const Material& m = scene.materials[size_t(o.material)];
    if (is_transparent(m))
      throw InputError(scene.path, "/materials/" + m.name + "/kt",
                       "transparent materials (kt > 0) are not drawn yet by this backend (SPEC §8); "
                       "--backend host draws them");
  }
}

}  // namespace clshade
