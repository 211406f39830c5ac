// Colour textures (SPEC §5) read with OpenImageIO, decoded to linear RGB.
//
// The header checks and the memory budget are texture_file.h's (the same as
// a height map's): a missing, unreadable, truncated, empty or oversized file
// is an InputError naming the file and the problem, before any pixel is
// allocated. A single channel is replicated to RGB; alpha is ignored.
// `colorspace` unset follows SPEC §5: sRGB for integer files of at most 8
// bits (decoded with the exact piecewise curve), linear for everything else.
//
// Both backends start from this level 0; each builds its own MIP pyramid
// (the reference in double, the kernels' for upload), so the twins compare
// independent pyramid builders on identical texels.
#pragma once
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>
#include "scene/scene.h"

namespace clshade {

// Level 0 of a texture in linear RGB, SPEC §5's convention: texel (i, r) has
// column i from the left and row r counted from the *bottom* row (v = 0).
struct TextureImage {
  std::string path;  // as resolved by the loader, for messages and reports
  int width = 0, height = 0;
  ColorSpace colorspace = ColorSpace::Linear;  // the decode that was applied
  int file_bits = 0;                           // bits per channel in the file (8, 16, 32, ...)
  std::vector<glm::vec3> texels;               // row-major, row 0 the image's bottom row
  const glm::vec3& at(int i, int r) const { return texels[size_t(r) * size_t(width) + size_t(i)]; }
};

// Reads and decodes one texture file. Throws InputError (see above), also
// for a non-finite texel of a float file.
TextureImage read_texture_image(const std::string& path, std::optional<ColorSpace> colorspace);

}  // namespace clshade
