// Colour texture files (SPEC §5, image/texture_image.h): sRGB decoding
// exact at known codes, 16-bit and float files linear by default, one channel
// replicated, alpha ignored, rows bottom first, odd sizes, and every kind of
// bad file refused as an InputError naming the file and the problem.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "base/errors.h"
#include "image/texture_file.h"
#include "image/texture_image.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

const fs::path& temp_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / fmt::format("clshade_texture_image_test_{}", ::getpid());
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes an image of `channels` channels stored as `type`; `top_down` holds
// the values in the pixel type `data` (rows top first, as files store them).
template <class T>
std::string write_image(const std::string& name, int w, int h, int channels, OIIO::TypeDesc type,
                        const std::vector<T>& top_down, OIIO::TypeDesc data) {
  const std::string path = (temp_dir() / name).string();
  auto out = OIIO::ImageOutput::create(path);
  EXPECT_TRUE(out) << OIIO::geterror();
  EXPECT_TRUE(out->open(path, OIIO::ImageSpec(w, h, channels, type))) << out->geterror();
  EXPECT_TRUE(out->write_image(data, top_down.data())) << out->geterror();
  out->close();
  return path;
}

std::string write_u8(const std::string& name, int w, int h, int channels, const std::vector<uint8_t>& v) {
  return write_image(name, w, h, channels, OIIO::TypeDesc::UINT8, v, OIIO::TypeDesc::UINT8);
}

std::string write_bytes(const std::string& name, const std::string& bytes) {
  const std::string path = (temp_dir() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

template <class F>
std::string input_error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// The exact sRGB curve at 8-bit codes, computed independently in Python
// (IEC 61966-2-1, double, then rounded to float).
struct KnownCode {
  uint8_t code;
  float linear;
};
const KnownCode kSrgb[] = {{0, 0.0f},
                           {10, 0.0030352699104696512f},  // 10/255 = 0.0392 ≤ 0.04045: the linear segment
                           {11, 0.0033465358428657055f},  // the first code on the power segment
                           {51, 0.03310476616024971f},
                           {128, 0.2158605009317398f},
                           {188, 0.5028864741325378f},
                           {255, 1.0f}};

}  // namespace

TEST(TextureImage, EightBitSrgbDecodedExactlyAtKnownCodes) {
  std::vector<uint8_t> px;
  for (const KnownCode& k : kSrgb) px.insert(px.end(), {k.code, k.code, k.code});
  const int n = int(std::size(kSrgb));
  const std::string path = write_u8("srgb8.png", n, 1, 3, px);
  const TextureImage t = read_texture_image(path, std::nullopt);
  EXPECT_EQ(t.colorspace, ColorSpace::SRGB);  // the default for 8-bit integer files
  EXPECT_EQ(t.file_bits, 8);
  EXPECT_EQ(t.path, path);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::abs(t.at(i, 0)[c] - kSrgb[i].linear)));
    EXPECT_EQ(t.at(i, 0).x, kSrgb[i].linear) << "code " << int(kSrgb[i].code);
  }
  std::printf("8-bit sRGB decode at %d known codes: worst error %.3g (tolerance 0: exact)\n", n, worst);
  // "linear" asked for: code / 255, no curve.
  const TextureImage l = read_texture_image(path, ColorSpace::Linear);
  EXPECT_EQ(l.colorspace, ColorSpace::Linear);
  for (int i = 0; i < n; ++i) EXPECT_EQ(l.at(i, 0).y, float(kSrgb[i].code / 255.0)) << int(kSrgb[i].code);
}

TEST(TextureImage, ChannelsKeepTheirOrder) {
  const TextureImage t = read_texture_image(write_u8("rgb.png", 1, 1, 3, {255, 128, 0}), std::nullopt);
  EXPECT_EQ(t.at(0, 0), glm::vec3(1.0f, 0.2158605009317398f, 0.0f));
}

TEST(TextureImage, SixteenBitIsLinearByDefault) {
  const std::vector<uint16_t> px = {0, 32768, 65535, 1};
  const std::string path = write_image("grey16.png", 4, 1, 1, OIIO::TypeDesc::UINT16, px, OIIO::TypeDesc::UINT16);
  const TextureImage t = read_texture_image(path, std::nullopt);
  EXPECT_EQ(t.colorspace, ColorSpace::Linear);
  EXPECT_EQ(t.file_bits, 16);
  EXPECT_EQ(t.at(0, 0), glm::vec3(0));
  EXPECT_EQ(t.at(1, 0).x, float(32768 / 65535.0));  // 0.50000763
  EXPECT_EQ(t.at(2, 0).z, 1.0f);
  EXPECT_EQ(t.at(3, 0).y, float(1 / 65535.0));
  // sRGB asked for on a 16-bit file: the curve at code / 65535.
  const TextureImage s = read_texture_image(path, ColorSpace::SRGB);
  EXPECT_EQ(s.colorspace, ColorSpace::SRGB);
  EXPECT_EQ(s.at(1, 0).x, 0.21404820680618286f);  // Python, as above
}

TEST(TextureImage, FloatFilesKeepTheirValues) {
  const std::vector<float> px = {-0.25f, 0.5f, 4.0f, 1e-30f, 0.75f, 65504.0f};
  const TextureImage t =
      read_texture_image(write_image("rgb.exr", 2, 1, 3, OIIO::TypeDesc::FLOAT, px, OIIO::TypeDesc::FLOAT), std::nullopt);
  EXPECT_EQ(t.colorspace, ColorSpace::Linear);
  EXPECT_EQ(t.file_bits, 32);
  EXPECT_EQ(t.at(0, 0), glm::vec3(-0.25f, 0.5f, 4.0f));
  EXPECT_EQ(t.at(1, 0), glm::vec3(1e-30f, 0.75f, 65504.0f));
  const std::vector<float> bad = {0, 0, 0, 0, 0, 0, 0, INFINITY, 0, 0, 0, 0};
  const std::string inf = write_image("inf.exr", 2, 2, 3, OIIO::TypeDesc::HALF, bad, OIIO::TypeDesc::FLOAT);
  const std::string msg = input_error_of([&] { read_texture_image(inf, std::nullopt); });
  EXPECT_NE(msg.find(inf), std::string::npos) << msg;
  EXPECT_NE(msg.find("texel (0, 1) from the top left, channel 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
}

TEST(TextureImage, OneChannelReplicatedAlphaIgnored) {
  const TextureImage grey = read_texture_image(write_u8("grey.png", 2, 1, 1, {128, 255}), std::nullopt);
  EXPECT_EQ(grey.colorspace, ColorSpace::SRGB);
  EXPECT_EQ(grey.at(0, 0), glm::vec3(0.2158605009317398f));
  EXPECT_EQ(grey.at(1, 0), glm::vec3(1.0f));
  // Grey and alpha: the grey replicated, the alpha (0 here) changes nothing.
  const TextureImage ga = read_texture_image(write_u8("grey_alpha.png", 1, 1, 2, {128, 0}), std::nullopt);
  EXPECT_EQ(ga.at(0, 0), glm::vec3(0.2158605009317398f));
  // RGBA with alpha 0: RGB as stored (PNG stores it unpremultiplied).
  const TextureImage rgba = read_texture_image(write_u8("rgba.png", 1, 1, 4, {255, 0, 128, 0}), std::nullopt);
  EXPECT_EQ(rgba.at(0, 0), glm::vec3(1.0f, 0.0f, 0.2158605009317398f));
}

TEST(TextureImage, OddSizeBottomRowFirst) {
  // 5 × 3, red = column × 50, green = row from the top × 100, blue = 7.
  std::vector<uint8_t> px;
  for (int row = 0; row < 3; ++row)
    for (int i = 0; i < 5; ++i) px.insert(px.end(), {uint8_t(i * 50), uint8_t(row * 100), 7});
  const TextureImage t = read_texture_image(write_u8("odd.png", 5, 3, 3, px), ColorSpace::Linear);
  ASSERT_EQ(t.width, 5);
  ASSERT_EQ(t.height, 3);
  ASSERT_EQ(t.texels.size(), 15u);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 5; ++i) {
      const int row_from_top = 2 - r;  // r = 0 is the image's bottom row (v = 0)
      EXPECT_EQ(t.at(i, r), glm::vec3(float(i * 50 / 255.0), float(row_from_top * 100 / 255.0), float(7 / 255.0)))
          << i << " " << r;
    }
}

TEST(TextureImage, TheShippedTexturesRead) {
  const std::string dir = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";
  const struct {
    const char* file;
    int w, h, bits;
    ColorSpace cs;
  } shipped[] = {{"checker.png", 256, 256, 8, ColorSpace::SRGB},  {"world.png", 256, 128, 8, ColorSpace::SRGB},
                 {"bricks.png", 128, 128, 8, ColorSpace::SRGB},   {"ramp16.png", 64, 64, 16, ColorSpace::Linear},
                 {"odd5x3.png", 5, 3, 8, ColorSpace::SRGB}};
  for (const auto& s : shipped) {
    const TextureImage t = read_texture_image(dir + s.file, std::nullopt);
    EXPECT_EQ(t.width, s.w) << s.file;
    EXPECT_EQ(t.height, s.h) << s.file;
    EXPECT_EQ(t.file_bits, s.bits) << s.file;
    EXPECT_EQ(t.colorspace, s.cs) << s.file;
  }
  // ramp16.png: u along x from 0 to 1 in 16-bit codes (tools/make_textures.py).
  const TextureImage ramp = read_texture_image(dir + "ramp16.png", std::nullopt);
  EXPECT_EQ(ramp.at(0, 0).x, 0.0f);
  EXPECT_EQ(ramp.at(63, 17).x, 1.0f);
  // odd5x3.png: texel (i, r) = (i · 60, r · 120, 200) from the bottom row.
  const TextureImage odd = read_texture_image(dir + "odd5x3.png", ColorSpace::Linear);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 5; ++i)
      EXPECT_EQ(odd.at(i, r), glm::vec3(float(i * 60 / 255.0), float(r * 120 / 255.0), float(200 / 255.0)));
}

TEST(TextureImage, BadFilesAreInputErrors) {
  const std::string good = write_u8("good.png", 16, 16, 3, std::vector<uint8_t>(768, 100));
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string missing = (temp_dir() / "missing.png").string();
  const std::string truncated = write_bytes("truncated.png", bytes.substr(0, bytes.size() / 2));
  const std::string empty = write_bytes("empty.png", "");
  const std::string zero = write_bytes("zero.ppm", "P6\n0 0\n255\n");
  const std::string huge = write_bytes("huge.ppm", "P6\n100000 100000\n255\n");  // 1e10 texels declared
  const std::string over = write_bytes("over.ppm", "P6\n8192 8193\n255\n");
  const std::string garbage = write_bytes("garbage.jpg", "not a JPEG");
  const std::string folder = (temp_dir() / "folder.png").string();
  fs::create_directories(folder);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {missing, "no such file"},  {truncated, "cannot read"}, {empty, "the file is empty"},
      {zero, ""},                 {huge, "over the budget"},  {over, "over the budget"},
      {garbage, "cannot read"},   {folder, "not a regular file"}};
  for (const auto& [path, problem] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string msg = input_error_of([&] { read_texture_image(path, std::nullopt); });
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %s (%.1f ms)\n", fs::path(path).filename().c_str(), msg.c_str(), ms);
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    EXPECT_LT(ms, 1000) << "refused before reading pixels";
  }
  EXPECT_NO_THROW(read_texture_image(good, std::nullopt));
}
