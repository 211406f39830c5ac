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

void refuse_kt_textures_until_implemented(const Scene& scene) {
  auto check = [&](int material) {
    const Material& m = scene.materials[size_t(material)];
    for (size_t k = 0; k < m.textures.size(); ++k)
      if (m.textures[k].target == TextureTarget::kt)
        throw InputError(scene.path,
                         fmt::format("/materials/{}/texture{}", m.name, m.textures.size() > 1 ? fmt::format("/{}", k) : ""),
                         "a \"kt\" texture is not drawn yet by this backend (SPEC §5, §8: its layers and screen "
                         "doors take the material's constant kt); --backend host draws it");
  };
  for (const Object& o : scene.objects) {
    check(o.material);
    for (const Detail& d : o.details) check(d.material);
  }
}

}  // namespace clshade
