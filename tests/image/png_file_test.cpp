// host/image/png_file.h: clshade's own PNG writer gives the same bytes as
// OpenImageIO 2.4's, which wrote every PNG before it (and still writes the
// other formats); and image_io.h's writes reach it and OpenImageIO's module.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "image/image_io.h"
#include "image/png_file.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("clshade_png_file_" + std::to_string(getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_with_oiio(const std::string& name, int w, int h, const std::vector<uint8_t>& rgb,
                            const std::string& datetime) {
  const std::string path = (temp_dir() / name).string();
  auto out = OIIO::ImageOutput::create("png");
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("DateTime", datetime);
  EXPECT_TRUE(out && out->open(path, spec));
  EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgb.data()));
  EXPECT_TRUE(out->close());
  return bytes_of(path);
}

std::string write_with_libpng(const std::string& name, int w, int h, const std::vector<uint8_t>& rgb,
                              const std::string& datetime) {
  const std::string path = (temp_dir() / name).string();
  std::string error;
  EXPECT_TRUE(write_png_rgb8(path, w, h, rgb.data(), datetime, &error)) << error;
  return bytes_of(path);
}

// Noise (incompressible, filters matter), smooth gradients (where the
// adaptive filter choice and zlib's matches matter) and flat runs.
std::vector<uint8_t> picture(int w, int h, int kind) {
  std::vector<uint8_t> rgb(size_t(w) * h * 3);
  std::mt19937 rng(1234 + kind);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        uint8_t& v = rgb[(size_t(y) * w + x) * 3 + c];
        if (kind == 0) v = uint8_t(rng());
        if (kind == 1) v = uint8_t((x * (c + 1) + y * 3) / 4);
        if (kind == 2) v = (x / 7 + y / 5) % 2 ? 200 : uint8_t(c * 40);
      }
  return rgb;
}

}  // namespace

TEST(PngFile, SameBytesAsOpenImageIO) {
  const int sizes[][2] = {{1, 1}, {33, 7}, {640, 480}, {1000, 600}, {3, 2000}};
  for (const auto& s : sizes)
    for (int kind = 0; kind < 3; ++kind) {
      const std::vector<uint8_t> rgb = picture(s[0], s[1], kind);
      const std::string a = write_with_oiio("a.png", s[0], s[1], rgb, "");
      const std::string b = write_with_libpng("b.png", s[0], s[1], rgb, "");
      EXPECT_GT(a.size(), 60u);
      EXPECT_TRUE(a == b) << s[0] << "x" << s[1] << " kind " << kind << ": " << a.size() << " vs " << b.size()
                          << " bytes";
    }
}

TEST(PngFile, DateTimeBecomesTheSameTimeChunk) {
  const std::vector<uint8_t> rgb = picture(16, 9, 1);
  const std::string a = write_with_oiio("a.png", 16, 9, rgb, "2023:11:14 22:13:20");
  const std::string b = write_with_libpng("b.png", 16, 9, rgb, "2023:11:14 22:13:20");
  EXPECT_NE(a.find("tIME"), std::string::npos);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(write_with_libpng("c.png", 16, 9, rgb, "").find("tIME"), std::string::npos);
}

TEST(PngFile, AnUnwritablePathIsAnErrorNamingIt) {
  std::string error;
  const std::vector<uint8_t> rgb(3, 0);
  EXPECT_FALSE(write_png_rgb8("/nonexistent-dir/x.png", 1, 1, rgb.data(), "", &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.png"), std::string::npos) << error;
}

// image_io.h: PNG through libpng, EXR through the OpenImageIO module, both
// read back (through the module) to the values written.
TEST(PngFile, ImageIoWritesAndReadsBothWays) {
  Image linear(5, 3);
  for (size_t i = 0; i < linear.rgb.size(); ++i) linear.rgb[i] = float(i) / float(linear.rgb.size());
  const std::string png = (temp_dir() / "io.png").string(), exr = (temp_dir() / "io.exr").string();
  write_image(png, linear, ImageSettings{});
  write_image(exr, linear, ImageSettings{});
  const Image from_exr = read_image(exr);
  EXPECT_EQ(from_exr.rgb, linear.rgb);
  const Image from_png = read_image(png);
  const std::vector<uint8_t> bytes = encode_8bit(apply_mapping(linear, ImageSettings{}.mapping),
                                                 ImageSettings{}.encoding);
  ASSERT_EQ(from_png.rgb.size(), bytes.size());
  for (size_t i = 0; i < bytes.size(); ++i) EXPECT_EQ(std::lround(from_png.rgb[i] * 255.0f), bytes[i]) << i;
  EXPECT_THROW(write_image((temp_dir() / "no-such-dir" / "x.png").string(), linear, ImageSettings{}), RenderError);
  EXPECT_FALSE(fs::exists(temp_dir() / "no-such-dir"));
}
