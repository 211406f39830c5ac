// host/image: the output mapping in parts and RGBA → RGB.
#include <gtest/gtest.h>

#include "image/image.h"

using namespace clshade;

TEST(Image, RgbFromRgbaDropsAlpha) {
  EXPECT_EQ(rgb_from_rgba({1, 2, 3, 255, 4, 5, 6, 0}), (std::vector<uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(rgb_from_rgba({}).empty());
}

TEST(Image, ScaleImageInPartsWithTheWholesPeakEqualsTheWhole) {
  Image whole(4, 1);
  whole.rgb = {0.5f, 4.0f, -1.0f, 2.0f, 0.25f, 1.0f, 3.0f, 0.0f, 8.0f, 0.1f, 0.2f, 0.3f};
  EXPECT_EQ(scale_image_peak(whole.rgb.data(), whole.rgb.size()), 8.0f);  // negatives count as 0
  const Image mapped = apply_mapping(whole, Mapping::ScaleImage);
  EXPECT_FLOAT_EQ(mapped.rgb[1], 0.5f);
  EXPECT_EQ(mapped.rgb[2], 0.0f);
  for (int first = 0; first < 4; first += 2) {
    Image part(2, 1);
    part.rgb.assign(whole.rgb.begin() + 3 * first, whole.rgb.begin() + 3 * (first + 2));
    const Image m = apply_mapping(part, Mapping::ScaleImage, 8.0f);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(m.rgb[k], mapped.rgb[3 * first + k]) << first << " " << k;
  }
  // A peak at or below 1 leaves values as they are (then clamps).
  Image dim(1, 1);
  dim.rgb = {0.5f, 0.25f, 1.5f};
  EXPECT_EQ(apply_mapping(dim, Mapping::ScaleImage, 1.0f).rgb, (std::vector<float>{0.5f, 0.25f, 1.0f}));
}
