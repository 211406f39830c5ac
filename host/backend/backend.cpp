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

namespace {

// Every material a drawn surface uses: each object's and each of its details'.
template <class F>
void for_each_used_material(const Scene& scene, F f) {
  for (const Object& o : scene.objects) {
    f(scene.materials[size_t(o.material)]);
    for (const Detail& d : o.details) f(scene.materials[size_t(d.material)]);
  }
}

[[noreturn]] void refuse(const Scene& scene, const std::string& place, const char* what, const char* section) {
  throw InputError(scene.path, place,
                   fmt::format("{} are not drawn yet by this backend (SPEC {}); --backend host draws them", what,
                               section));
}

}  // namespace

void refuse_textures_until_implemented(const Scene& scene) {
  for_each_used_material(scene, [&](const Material& m) {
    if (!m.textures.empty()) refuse(scene, "/materials/" + m.name + "/texture", "textures", "§5");
  });
}

void refuse_bump_until_implemented(const Scene& scene) {
  for_each_used_material(scene, [&](const Material& m) {
    if (m.bump) refuse(scene, "/materials/" + m.name + "/bump", "bump maps", "§6");
  });
}

void refuse_solid_until_implemented(const Scene& scene) {
  for_each_used_material(scene, [&](const Material& m) {
    if (m.solid) refuse(scene, "/materials/" + m.name + "/solid", "solid textures", "§6");
  });
}

void refuse_details_until_implemented(const Scene& scene) {
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (!scene.objects[i].details.empty())
      refuse(scene, fmt::format("/objects/{}/details", i), "detail polygons", "§6");
}

}  // namespace clshade
