// PNG output with libpng directly, so that writing the usual 8-bit result
// needs neither OpenImageIO nor its 260 libraries (image/oiio_module.h).
// The settings are OpenImageIO 2.4's PNG writer's, chunk for chunk (IHDR,
// oFFs 0 0, tIME when a DateTime is given, IDAT at zlib level 6 with the
// default strategy and libpng's adaptive filters, IEND), so a file is the
// same bytes as before (tests/image/png_file_test.cpp compares them).
#pragma once
#include <cstdint>
#include <string>

namespace clshade {

// Writes width × height RGB bytes (top row first) to `path` as a whole file.
// `datetime` is "YYYY:MM:DD HH:MM:SS" for a tIME chunk, or "" for none.
// False with *error set on failure (the file may then be partly written).
bool write_png_rgb8(const std::string& path, int width, int height, const uint8_t* rgb, const std::string& datetime,
                    std::string* error);

}  // namespace clshade
