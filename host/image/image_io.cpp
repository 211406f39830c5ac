// Image files: PNG output with libpng (image/png_file.h), everything else
// through OpenImageIO, loaded on first use (image/oiio.h). Writes are atomic (SPEC §9: nothing
// half-written is left behind): the data goes to `<dir>/.<name>.tmp-<pid>`
// in the target's folder, which is renamed over the target only once the file
// is complete and closed; on any failure the temporary is removed.
#include "image/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "base/errors.h"
#include "image/oiio.h"
#include "image/png_file.h"

namespace clshade {

namespace fs = std::filesystem;

namespace {

enum class FileKind { EightBit, Float };

struct Format {
  const char* oiio_name;  // OIIO plugin, named outright: the temporary's name has no extension
  FileKind kind;
};

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

Format format_for(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".png") return {"png", FileKind::EightBit};
  if (ext == ".jpg" || ext == ".jpeg") return {"jpeg", FileKind::EightBit};
  if (ext == ".tif" || ext == ".tiff") return {"tiff", FileKind::EightBit};
  if (ext == ".exr") return {"openexr", FileKind::Float};
  if (ext == ".hdr") return {"hdr", FileKind::Float};
  throw InputError(path, "",
                   "unknown image format '" + ext + "' (expected .png, .jpg, .jpeg, .tif, .tiff, .exr or .hdr)");
}

fs::path temporary_path(const std::string& path) {
  const fs::path target(path);
  return target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
}

// The DateTime every written file carries: none by default, so that a file
// written twice is the same bytes (OpenImageIO 2.4's TIFF and OpenEXR writers
// stamp the current time unless DateTime is given, and take an empty one as
// "no date"); SOURCE_DATE_EPOCH's time, in UTC, when that is set (the
// reproducible-builds convention). docs/inputs.md "Reproducible outputs".
std::string output_datetime(const std::string& path) {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch) return "";
  const std::string s(epoch);
  if (s.size() > 15 || s.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(path, "", "SOURCE_DATE_EPOCH=\"" + s + "\" is not a number of seconds since 1970");
  const std::time_t t = std::time_t(std::stoll(s));
  std::tm utc{};
  char text[32];
  if (!gmtime_r(&t, &utc) || !std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &utc))
    throw InputError(path, "", "SOURCE_DATE_EPOCH=\"" + s + "\" is out of range");
  return text;
}

// Writes RGB pixels (floats or bytes) to the temporary, then renames it over `path`.
void write_atomically(const std::string& path, const Format& format, int width, int height, bool is_float,
                      const void* pixels) {
  const fs::path tmp = temporary_path(path);
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw RenderError("cannot write " + path + ": " + why);
  };
  const std::string datetime = output_datetime(path);
  std::string why;
  const bool png = !is_float && std::string(format.oiio_name) == "png";
  const bool ok = png ? write_png_rgb8(tmp.string(), width, height, static_cast<const uint8_t*>(pixels), datetime, &why)
                      : oiio().write(tmp.string(), format.oiio_name, width, height, is_float, pixels, datetime, &why);
  if (!ok) fail(why);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

}  // namespace

bool is_float_format(const std::string& path) { return format_for(path).kind == FileKind::Float; }

void write_image(const std::string& path, const Image& linear, const ImageSettings& settings) {
  const Format format = format_for(path);
  if (format.kind == FileKind::EightBit) {
    const std::vector<uint8_t> bytes = encode_8bit(apply_mapping(linear, settings.mapping), settings.encoding);
    write_atomically(path, format, linear.width, linear.height, false, bytes.data());
    return;
  }
  // SPEC §2: float files keep the linear values; only scale_image, which
  // changes every value by one factor, is applied to them.
  if (settings.mapping == Mapping::ScaleImage) {
    const Image mapped = apply_mapping(linear, settings.mapping);
    write_atomically(path, format, linear.width, linear.height, true, mapped.rgb.data());
  } else {
    write_atomically(path, format, linear.width, linear.height, true, linear.rgb.data());
  }
}

void write_image_8bit(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (rgb.size() != size_t(width) * height * 3)
    throw RenderError("cannot write " + path + ": pixel data does not match " + std::to_string(width) +
                      "x" + std::to_string(height) + " RGB");
  write_atomically(path, format_for(path), width, height, false, rgb.data());
}

Image read_image(const std::string& path) {
  std::string why;
  const std::unique_ptr<oiio_module::FileInput> in = oiio().open(path, false, &why);
  if (!in) throw InputError(path, "", "cannot read image: " + why);
  const oiio_module::FileHeader& spec = in->header();
  const int channels = spec.channels;
  std::vector<float> all(size_t(spec.width) * spec.height * channels);
  if (!in->read_float(channels, all.data(), &why)) throw InputError(path, "", "cannot read image: " + why);
  // RGB as stored; a grey image (with or without alpha) is replicated.
  Image image(spec.width, spec.height);
  for (size_t p = 0; p < size_t(spec.width) * spec.height; ++p)
    for (int c = 0; c < 3; ++c) image.rgb[3 * p + c] = all[p * channels + (channels >= 3 ? c : 0)];
  return image;
}

}  // namespace clshade
