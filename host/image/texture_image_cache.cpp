#include "image/texture_image_cache.h"

#include "image/texture_file.h"

namespace clshade {

ColorSpace default_texture_colorspace(const std::string& path) {
  return texture_defaults_to_srgb(read_texture_header(path)) ? ColorSpace::SRGB : ColorSpace::Linear;
}

std::shared_ptr<const TextureImage> TextureImageCache::get(const std::string& path,
                                                           std::optional<ColorSpace> colorspace) {
  const ColorSpace cs = colorspace ? *colorspace : default_texture_colorspace(path);
  std::weak_ptr<const TextureImage>& slot = images_[{path, cs}];
  if (auto live = slot.lock()) return live;
  auto image = std::make_shared<const TextureImage>(read_texture_image(path, cs));
  ++reads_;
  slot = image;
  return image;
}

}  // namespace clshade
