// The interface of libclshade_oiio.so, the one place that calls OpenImageIO.
//
// Debian's libOpenImageIO brings about 260 shared libraries (OpenCV, DCMTK,
// ffmpeg, GDAL, ...); loading and relocating them costs a process 0.2–0.4 s
// before main (docs/performance.md, "Start-up"). So clshade does not link
// it: this module does, and image/oiio.h opens it with dlopen the first time
// a command reads an image or writes a format other than PNG (PNG output is
// written with libpng directly, image/png_file.h). A render of a scene
// without textures to a PNG never loads it.
//
// Both sides are built from this header in one build, so the interface is
// plain C++; it throws nothing across the boundary (errors come back as
// text) and is looked up with dlsym under one C name, which carries a
// version number that a stale module fails to match.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace clshade::oiio_module {

constexpr int kVersion = 1;
constexpr const char* kEntryPoint = "clshade_oiio_module_v1";

// What OpenImageIO says of an image file's first subimage.
struct FileHeader {
  int width = 0, height = 0, depth = 1, channels = 0;
  std::string format;  // OpenImageIO's name ("png", "openexr", ...)
  bool is_float = false;
  int bits = 0;               // oiio:BitsPerSample, else the type's size in bits
  unsigned integer_max = 0;   // 255 / 65535 for UINT8 / UINT16 data, else 0
};

// An opened image file.
class FileInput {
 public:
  virtual ~FileInput() = default;
  virtual const FileHeader& header() const = 0;
  // Subimage 0, level 0, channels [0, channels), converted to float, top row
  // first. False with *error set when the pixels cannot be read.
  virtual bool read_float(int channels, float* out, std::string* error) = 0;
};

// A float RGB picture to compose a contact sheet on (OpenImageIO's ImageBuf).
class Canvas {
 public:
  virtual ~Canvas() = default;
  // Copies a width × height RGB float image (top row first) with its top
  // left corner at (x, y).
  virtual bool paste(int x, int y, int width, int height, const float* rgb, std::string* error) = 0;
  virtual bool draw_text(int x, int y, const std::string& text, int size, const std::string& font,
                         const float colour[3], std::string* error) = 0;  // centred on x, top at y
  // The whole canvas as 8-bit RGB, top row first.
  virtual bool get_rgb8(std::vector<unsigned char>* out, std::string* error) = 0;
};

struct Functions {
  int version;
  // nullptr with *error set where OpenImageIO cannot open the file.
  // unassociated_alpha: keep colours as stored (oiio:UnassociatedAlpha).
  std::unique_ptr<FileInput> (*open)(const std::string& path, bool unassociated_alpha, std::string* error);
  // Writes a complete file with OpenImageIO's writer `format` ("openexr",
  // "jpeg", ...): RGB, float or 8-bit pixels, top row first; DateTime as
  // given ("" for none).
  bool (*write)(const std::string& path, const char* format, int width, int height, bool is_float,
                const void* pixels, const std::string& datetime, std::string* error);
  // The width in pixels of `text` drawn at `size` with `font`; -1 with *error set where it cannot be drawn.
  int (*text_width)(const std::string& text, int size, const std::string& font, std::string* error);
  std::unique_ptr<Canvas> (*canvas)(int width, int height, const float background[3]);
};

}  // namespace clshade::oiio_module

// The module's one exported symbol.
extern "C" const clshade::oiio_module::Functions* clshade_oiio_module_v1();
