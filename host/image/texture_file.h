// Texture files (SPEC §5, §6) read with OpenImageIO: any format it reads.
// Two readers share the checks below: the height map's here (displacement and
// bump maps) and the colour texture's (image/texture_image.h).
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
  bool is_float = false;  // half, float or double channels
  int bits = 0;           // per channel as stored (a 4-bit PNG says 4; OpenImageIO widens it to 8)
  // The largest code of the integer type OpenImageIO reads the channels as
  // (255 for 8 bits and below, 65535 for 16); 0 for float files and for
  // integer types converted otherwise (signed, 32-bit).
  uint32_t integer_max = 0;
};

// Opens the file and checks its header (the list above). Throws InputError.
TextureHeader read_texture_header(const std::string& path);

// SPEC §5's default decode of a colour texture: sRGB for integer files of at
// most 8 bits, linear for everything else (16-bit, half, float).
inline bool texture_defaults_to_srgb(const TextureHeader& h) { return !h.is_float && h.bits <= 8; }

// The first min(channels, the file's) channels of subimage 0, level 0, after
// the checks above: row-major, the image's *top* row first, interleaved,
// converted to float by OpenImageIO (integer codes divided by integer_max, so
// code = round(value × integer_max) recovers them exactly; floats as stored).
// `header` receives the header. Throws InputError (truncated, corrupt).
std::vector<float> read_texture_channels(const std::string& path, int channels, TextureHeader& header);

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
