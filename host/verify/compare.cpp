// `clshade check`: how far a backend's image is from the reference, over all
// pixels and over the smooth ones. Near a discontinuity (a silhouette, a flat
// polygon's border, a spot cone's rim, a depth-cue step) a sub-pixel shift of
// the edge changes a pixel completely, so those pixels are reported apart.
#include "verify/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "base/errors.h"

namespace clshade {

namespace {

// What a pixel shows, as far as discontinuities go: the object (or the
// background), the polygon where the object is flat shaded, the region bits.
struct PixelClass {
  int64_t object = -1;
  int64_t polygon = -1;
  uint32_t region = 0;
  bool operator!=(const PixelClass& o) const {
    return object != o.object || polygon != o.polygon || region != o.region;
  }
};

PixelClass classify(const DiscontinuityInputs& in, size_t p) {
  PixelClass c;
  const int32_t t = (*in.triangle)[p];
  if (t >= 0) {
    c.object = in.triangle_object[size_t(t)];
    if (in.object_flat[size_t(c.object)]) c.polygon = in.triangle_polygon[size_t(t)];
  }
  if (in.region) c.region = (*in.region)[p];
  return c;
}

// Accumulates one ErrorStats.
struct Accumulator {
  size_t values = 0, off = 0;
  double max_abs = 0, sum_sq = 0;

  void add(float test, float ref, uint8_t test8, uint8_t ref8) {
    const double diff = std::abs(double(test) - double(ref));
    ++values;
    max_abs = std::max(max_abs, diff);
    sum_sq += diff * diff;
    if (std::abs(int(test8) - int(ref8)) > 1) ++off;
  }

  ErrorStats stats() const {
    ErrorStats s;
    s.values = values;
    if (values == 0) {
      s.psnr = std::numeric_limits<double>::infinity();
      return s;
    }
    const double mse = sum_sq / double(values);
    s.max_abs = max_abs;
    s.rmse = std::sqrt(mse);
    // Peak 1: the mapped values are in [0, 1].
    s.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
    s.count_8bit_off = off;
    s.share_8bit_off = double(off) / double(values);
    return s;
  }
};

}  // namespace

// Two visible triangles of one object meet continuously on screen only when
// they share a vertex (index: a crease splits vertices, and shading does jump
// there); otherwise one occludes the other — a silhouette inside the object.
static bool surface_continues(const DiscontinuityInputs& in, int32_t a, int32_t b) {
  if (a == b || a < 0 || b < 0 || in.triangle_vertices.empty()) return true;
  const auto& va = in.triangle_vertices[size_t(a)];
  const auto& vb = in.triangle_vertices[size_t(b)];
  for (uint32_t x : va)
    for (uint32_t y : vb)
      if (x == y) return true;
  return false;
}

std::vector<uint8_t> discontinuity_mask(const DiscontinuityInputs& in) {
  const size_t pixels = size_t(in.width) * in.height;
  if (!in.triangle || in.triangle->size() != pixels || (in.region && in.region->size() != pixels))
    throw RenderError("discontinuity_mask: buffers do not match the image size");
  std::vector<PixelClass> classes(pixels);
  for (size_t p = 0; p < pixels; ++p) classes[p] = classify(in, p);

  std::vector<uint8_t> mask(pixels, 0);
  for (int j = 0; j < in.height; ++j)
    for (int i = 0; i < in.width; ++i) {
      const PixelClass& here = classes[size_t(j) * in.width + i];
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || nj < 0 || ni >= in.width || nj >= in.height) continue;
          const size_t q = size_t(nj) * in.width + ni;
          if (classes[q] != here || !surface_continues(in, (*in.triangle)[size_t(j) * in.width + i], (*in.triangle)[q]))
            mask[size_t(j) * in.width + i] = 1;
        }
    }
  return mask;
}

Comparison compare_images(const Image& test, const Image& reference, const ImageSettings& settings,
                          const std::vector<uint8_t>& discontinuity) {
  if (test.width != reference.width || test.height != reference.height)
    throw RenderError("cannot compare a " + std::to_string(test.width) + "x" + std::to_string(test.height) +
                      " image with a " + std::to_string(reference.width) + "x" +
                      std::to_string(reference.height) + " reference");
  const size_t pixels = size_t(test.width) * test.height;
  if (!discontinuity.empty() && discontinuity.size() != pixels)
    throw RenderError("compare_images: the discontinuity mask does not match the image size");

  // Both sides as they would be stored: mapped to [0, 1], then encoded.
  const Image a = apply_mapping(test, settings.mapping);
  const Image b = apply_mapping(reference, settings.mapping);
  const std::vector<uint8_t> a8 = encode_8bit(a, settings.encoding);
  const std::vector<uint8_t> b8 = encode_8bit(b, settings.encoding);

  Accumulator all, smooth;
  for (size_t p = 0; p < pixels; ++p) {
    const bool is_smooth = discontinuity.empty() || discontinuity[p] == 0;
    for (size_t k = 3 * p; k < 3 * p + 3; ++k) {
      all.add(a.rgb[k], b.rgb[k], a8[k], b8[k]);
      if (is_smooth) smooth.add(a.rgb[k], b.rgb[k], a8[k], b8[k]);
    }
  }
  return {all.stats(), smooth.stats()};
}

}  // namespace clshade
