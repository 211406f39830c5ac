// Writing images with OpenImageIO, atomically: a temporary file in the same
// folder is renamed over the target only once it is complete.
#pragma once
#include <string>
#include "image/image.h"

namespace clshade {

// True when the extension stores floats (EXR, HDR, float TIFF is not chosen by
// extension: .tif gets 8 bits).
bool is_float_format(const std::string& path);
// Writes the image the way SPEC §2 says for the file's kind: 8-bit formats get
// the mapped, encoded values; float formats the linear values (mapped only for
// scale_image). Throws InputError for an unknown extension, RenderError for I/O.
void write_image(const std::string& path, const Image& linear, const ImageSettings& settings);
// Writes 8-bit RGB data as it is.
void write_image_8bit(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
// Reads an image as float RGB (for tests and tools).
Image read_image(const std::string& path);

}  // namespace clshade
