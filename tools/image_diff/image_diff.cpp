// clshade_image_diff A B: compares two images' pixels (any format OpenImageIO
// reads) exactly, ignoring metadata such as the time EXR files are stamped
// with. Prints "identical" or the number of differing values and the largest
// difference (in 8-bit levels for 8-bit files); exit 0 when identical, 1 when
// not, 2 when a file cannot be read or the sizes differ (tools/compare_builds.sh).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

bool read(const std::string& path, OIIO::ImageSpec& spec, std::vector<float>& px) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), OIIO::geterror().c_str());
    return false;
  }
  spec = in->spec();
  px.resize(size_t(spec.width) * spec.height * spec.nchannels);
  bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data());
  if (!ok) std::fprintf(stderr, "%s: %s\n", path.c_str(), in->geterror().c_str());
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: clshade_image_diff A B\n");
    return 2;
  }
  OIIO::ImageSpec sa, sb;
  std::vector<float> a, b;
  if (!read(argv[1], sa, a) || !read(argv[2], sb, b)) return 2;
  if (sa.width != sb.width || sa.height != sb.height || sa.nchannels != sb.nchannels || sa.format != sb.format) {
    std::printf("different sizes or formats\n");
    return 2;
  }
  size_t differing = 0;
  double largest = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] != b[i] && !(std::isnan(a[i]) && std::isnan(b[i]))) {
      ++differing;
      largest = std::max(largest, double(std::fabs(a[i] - b[i])));
    }
  }
  if (differing == 0) {
    std::printf("identical\n");
    return 0;
  }
  const bool eight_bit = sa.format == OIIO::TypeDesc::UINT8;
  std::printf("%zu of %zu values differ, largest %g%s\n", differing, a.size(), eight_bit ? largest * 255 : largest,
              eight_bit ? " levels" : "");
  return 1;
}
