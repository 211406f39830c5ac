// Texture images shared by everything that names the same file (SPEC §5):
// one read per distinct (file, colorspace), the colorspace resolved first
// (an unset one is SPEC §5's default for the file, from its header alone), so
// that "colorspace": "srgb" and no colorspace on an 8-bit file are one image.
//
// The cache holds its images weakly: an image lives while some SceneGeometry
// (or anyone else) holds it, so a batch's geometry cache shares images across
// renders without keeping every texture it ever read.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "image/texture_image.h"

namespace clshade {

// SPEC §5's default for a file: sRGB for integer files of at most 8 bits,
// linear otherwise. Reads the header only; throws InputError as
// read_texture_header does.
ColorSpace default_texture_colorspace(const std::string& path);

class TextureImageCache {
 public:
  // The image of `path` decoded as `colorspace` (unset: the file's default),
  // read now unless a live one is held. Throws InputError (texture_image.h).
  std::shared_ptr<const TextureImage> get(const std::string& path, std::optional<ColorSpace> colorspace);
  // How many files were read (decoded), for tests and reports.
  size_t reads() const { return reads_; }

 private:
  std::map<std::pair<std::string, ColorSpace>, std::weak_ptr<const TextureImage>> images_;
  size_t reads_ = 0;
};

}  // namespace clshade
