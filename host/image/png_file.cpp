#include "image/png_file.h"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace clshade {
namespace {

// libpng reports errors through longjmp; the message is kept for the caller.
struct ErrorSink {
  char message[256] = "";
};

void on_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// OpenImageIO's reading of a DateTime into the chunk: six numbers or no chunk.
bool parse_datetime(const std::string& text, png_time* t) {
  int year, month, day, hour, minute, second;
  if (std::sscanf(text.c_str(), "%4d:%02d:%02d %02d:%02d:%02d", &year, &month, &day, &hour, &minute, &second) != 6)
    return false;
  t->year = png_uint_16(year);
  t->month = png_byte(month);
  t->day = png_byte(day);
  t->hour = png_byte(hour);
  t->minute = png_byte(minute);
  t->second = png_byte(second);
  return true;
}

// Everything libpng touches between setjmp and longjmp is here, outside the
// C++ objects of the caller.
bool encode(std::FILE* file, int width, int height, const uint8_t* rgb, const png_time* time, ErrorSink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, on_error, on_warning);
  if (!png) {
    std::snprintf(sink->message, sizeof sink->message, "cannot create the PNG writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (!sink->message[0]) std::snprintf(sink->message, sizeof sink->message, "PNG library error");
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, 6);
  png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  if (time) png_set_tIME(png, info, time);
  png_write_info(png, info);
  const size_t row_bytes = size_t(width) * 3;
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(rgb + size_t(y) * row_bytes));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool write_png_rgb8(const std::string& path, int width, int height, const uint8_t* rgb, const std::string& datetime,
                    std::string* error) {
  png_time time{};
  const bool has_time = !datetime.empty() && parse_datetime(datetime, &time);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) {
    *error = "could not open \"" + path + "\": " + std::strerror(errno);
    return false;
  }
  ErrorSink sink;
  bool ok = encode(file, width, height, rgb, has_time ? &time : nullptr, &sink);
  if (!ok) *error = sink.message;
  if (ok && std::ferror(file)) {
    ok = false;
    *error = std::string("write failed: ") + std::strerror(errno);
  }
  if (std::fclose(file) != 0 && ok) {
    ok = false;
    *error = std::string("write failed: ") + std::strerror(errno);
  }
  return ok;
}

}  // namespace clshade
