#include "opencl/layer_records.h"

#include <fmt/format.h>

#include "base/errors.h"

namespace clshade::cl_runtime {

uint32_t screen_door_cover(double kt) {
  uint32_t cover = 0;
  for (int b = 0; b < 16; ++b)
    if ((b + 0.5) / 16.0 < 1.0 - kt) cover = uint32_t(b) + 1;
  return cover;
}

uint32_t opaque_stream_flags(const Material& m) {
  if (makes_layers(m)) return CLS_OBJ_NO_RASTER;
  if (is_transparent(m)) {  // a screen door: its cover, or raster samples its kt texture per centre
    const uint32_t cover = m.texture_for(TextureTarget::kt) ? CLS_DOOR_TEXTURED : screen_door_cover(m.kt);
    return CLS_OBJ_SCREEN_DOOR | (cover << CLS_DOOR_SHIFT);
  }
  return 0;
}

std::vector<ClsObject> layer_stream_objects(const Scene& scene, std::vector<ClsObject> objects) {
  for (size_t o = 0; o < objects.size() && o < scene.objects.size(); ++o) {
    const Material& m = scene.materials[size_t(scene.objects[o].material)];
    objects[o].flags &= ~(CLS_OBJ_NO_RASTER | CLS_OBJ_SCREEN_DOOR | (31u << CLS_DOOR_SHIFT));
    if (!makes_layers(m)) objects[o].flags |= CLS_OBJ_NO_RASTER;
  }
  return objects;
}

ClsLayerMaterial make_layer_material(const Material& m) {
  ClsLayerMaterial c{};
  c.Ot_kt = cls_float4{float(m.Ot.x), float(m.Ot.y), float(m.Ot.z), float(m.kt)};
  c.mode = m.transparency == TransparencyMode::Filtered ? CLS_LAYER_FILTERED : CLS_LAYER_INTERPOLATED;
  return c;
}

size_t layer_buffer_bytes(const Scene& scene) {
  const size_t pixels = size_t(scene.image.width) * size_t(scene.image.height);
  const int shadowed = shadowed_light_count(scene);  // a 32-bit shadow word per 32 shadowed lights
  const size_t per_slot = shadowed > 32 ? 16 : shadowed > 0 ? 12 : 8;
  return pixels * (per_slot * size_t(scene.image.max_layers) + 8);
}

void check_layer_memory(const Scene& scene) {
  if (!has_layers(scene)) return;
  const size_t bytes = layer_buffer_bytes(scene);
  if (bytes > kLayerMemoryBudget)
    throw InputError(scene.path, "/image/max_layers",
                     fmt::format("{} layers per pixel at {}x{} need {} MiB of layer buffers, over the OpenCL "
                                 "backend's budget of {} MiB (8 bytes per layer and pixel, 12 with shadows, 16 with more than 32 shadowed lights; SPEC §8); lower "
                                 "max_layers or the image size",
                                 scene.image.max_layers, scene.image.width, scene.image.height,
                                 (bytes + (1 << 20) - 1) >> 20, kLayerMemoryBudget >> 20));
}

}  // namespace clshade::cl_runtime
