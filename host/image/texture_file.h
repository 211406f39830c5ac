// Texture files (SPEC §5, §6) read with OpenImageIO: any format it reads.
// Today the one reader is the height map's (displacement; bump maps will use
// it too); colour textures will add theirs beside it on the same header check.
//
// Every file is checked before a pixel is read: it must exist and be a
// regular file, OpenImageIO must open it, its size must be at least 1×1 and at
// most kMaxTextureTexels texels (the memory budget below), and it must be a
// 2D image. A file that fails any check, or whose pixels cannot be read
// (truncated, corrupt), is an InputError naming the file and the problem.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace clshade {

// The memory budget for one texture: 8192 × 8192 texels, i.e. 256 MiB for a
// single channel in float. A header declaring more is refused before the
// pixels are read, so a 100000 × 100000 header costs nothing.
constexpr uint64_t kMaxTextureTexels = uint64_t(8192) * 8192;

struct TextureHeader {
  int width = 0, height = 0, channels = 0;
  std::string format;  // OpenImageIO's name for it ("png", "openexr", ...)
};

// Opens the file and checks its header (the list above). Throws InputError.
TextureHeader read_texture_header(const std::string& path);

// A single-channel grid of level-0 texels, SPEC §5's convention: texel (i, r)
// has column i from the left and row r counted from the *bottom* row of the
// image (v = 0), its centre at (i + ½, r + ½) in (s, t).
struct HeightMap {
  int width = 0, height = 0;
  std::vector<float> texels;  // row-major, row 0 the image's bottom row
  float at(int i, int r) const { return texels[size_t(r) * size_t(width) + size_t(i)]; }
};

// A height map (SPEC §6): the file's first channel, as stored, normalised
// to [0, 1] for integer formats (OpenImageIO's conversion: value / max) and
// kept as it is for float formats; never colour-decoded (no sRGB curve, no
// gamma: a height map is data). Throws InputError as above, and for a texel
// that is not finite (a float file), naming it.
HeightMap read_height_map(const std::string& path);

}  // namespace clshade
