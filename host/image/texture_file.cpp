#include "image/texture_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>
#include <memory>
#include <fmt/format.h>
#include "base/errors.h"
#include "image/oiio.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

// libpng's default error handler, which OpenImageIO's PNG reader keeps,
// prints "libpng error: ..." to stderr before OpenImageIO reports the same
// failure; the InputError already says it, with the file. So stderr is sent
// to /dev/null while a file is opened and read (a few milliseconds, on the
// thread that builds the geometry), and restored after.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// OpenImageIO's messages can run over several lines; the first says what failed.
std::string first_line(const std::string& message) {
  const std::string line = message.substr(0, message.find('\n'));
  return line.empty() ? std::string("no reason given") : line;
}

std::unique_ptr<oiio_module::FileInput> open_checked(const std::string& path, TextureHeader& header) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "not a regular file");
  if (fs::file_size(path, ec) == 0) throw InputError(path, "", "the file is empty");
  // Alpha is ignored (SPEC §5): colours as stored, never premultiplied by
  // the reader (OpenImageIO's PNG and TIFF readers would multiply by alpha).
  std::string why;
  auto in = oiio().open(path, true, &why);
  if (!in) throw InputError(path, "", "cannot read the image: " + first_line(why));
  const oiio_module::FileHeader& spec = in->header();
  if (spec.width <= 0 || spec.height <= 0)
    throw InputError(path, "", fmt::format("the image is empty ({}×{} texels)", spec.width, spec.height));
  if (spec.depth > 1) throw InputError(path, "", fmt::format("a volume image ({} deep); expected 2D", spec.depth));
  const uint64_t texels = uint64_t(spec.width) * uint64_t(spec.height);
  if (texels > kMaxTextureTexels)
    throw InputError(path, "",
                     fmt::format("the image is {}×{} texels, over the budget of {} texels (8192×8192)", spec.width,
                                 spec.height, kMaxTextureTexels));
  if (spec.channels < 1) throw InputError(path, "", "the image has no channels");
  header.width = spec.width;
  header.height = spec.height;
  header.channels = spec.channels;
  header.format = spec.format;
  header.is_float = spec.is_float;
  header.bits = spec.bits;
  header.integer_max = spec.integer_max;
  return in;
}

}  // namespace

TextureHeader read_texture_header(const std::string& path) {
  const QuietStderr quiet;
  TextureHeader header;
  open_checked(path, header);
  return header;
}

std::vector<float> read_texture_channels(const std::string& path, int channels, TextureHeader& header) {
  const QuietStderr quiet;
  auto in = open_checked(path, header);
  const int n = std::min(channels, header.channels);
  std::vector<float> top_down(size_t(header.width) * size_t(header.height) * size_t(n));
  // Subimage 0, level 0, channels [0, n), converted to float: integer
  // formats come out as value / max, in [0, 1].
  std::string why;
  if (!in->read_float(n, top_down.data(), &why))
    throw InputError(path, "", "cannot read the pixels (truncated or corrupt?): " + first_line(why));
  return top_down;
}

HeightMap read_height_map(const std::string& path) {
  TextureHeader header;
  const std::vector<float> top_down = read_texture_channels(path, 1, header);
  const size_t w = size_t(header.width), h = size_t(header.height);
  HeightMap map;
  map.width = header.width;
  map.height = header.height;
  map.texels.resize(w * h);
  for (size_t row = 0; row < h; ++row) {  // file rows run top down; ours bottom up
    const float* src = &top_down[row * w];
    float* dst = &map.texels[(h - 1 - row) * w];
    for (size_t i = 0; i < w; ++i) {
      if (!std::isfinite(src[i]))
        throw InputError(path, fmt::format("texel ({}, {}) from the top left", i, row), "the value is not finite");
      dst[i] = src[i];
    }
  }
  return map;
}

}  // namespace clshade
