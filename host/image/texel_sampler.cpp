#include "image/texel_sampler.h"

#include <algorithm>
#include <cmath>

namespace clshade {

int wrap_index(double i, int n, Wrap wrap) {
  const double dn = n;
  switch (wrap) {
    case Wrap::Repeat: {
      double k = std::fmod(i, dn);
      if (k < 0) k += dn;
      return int(k);
    }
    case Wrap::Clamp: return int(std::clamp(i, 0.0, dn - 1));
    case Wrap::Mirror: {
      double k = std::fmod(i, 2 * dn);
      if (k < 0) k += 2 * dn;
      return int(k < dn ? k : 2 * dn - 1 - k);
    }
  }
  return 0;
}

BilinearFootprint bilinear_footprint(double s, double t, int width, int height, Wrap wrap) {
  const double x = std::isfinite(s) ? s - 0.5 : -0.5;
  const double y = std::isfinite(t) ? t - 0.5 : -0.5;
  const double i0 = std::floor(x), r0 = std::floor(y);
  BilinearFootprint f;
  f.i0 = wrap_index(i0, width, wrap);
  f.i1 = wrap_index(i0 + 1, width, wrap);
  f.r0 = wrap_index(r0, height, wrap);
  f.r1 = wrap_index(r0 + 1, height, wrap);
  f.alpha = x - i0;
  f.beta = y - r0;
  return f;
}

double sample_bilinear(const HeightMap& map, double s, double t, Wrap wrap) {
  const BilinearFootprint f = bilinear_footprint(s, t, map.width, map.height, wrap);
  const double bottom = (1 - f.alpha) * map.at(f.i0, f.r0) + f.alpha * map.at(f.i1, f.r0);
  const double top = (1 - f.alpha) * map.at(f.i0, f.r1) + f.alpha * map.at(f.i1, f.r1);
  return (1 - f.beta) * bottom + f.beta * top;
}

double sample_bilinear_uv(const HeightMap& map, const glm::dvec2& uv, Wrap wrap) {
  return sample_bilinear(map, uv.x * map.width, uv.y * map.height, wrap);
}

glm::dvec3 sample_bilinear(const TextureImage& image, double s, double t, Wrap wrap) {
  const BilinearFootprint f = bilinear_footprint(s, t, image.width, image.height, wrap);
  const auto at = [&](int i, int r) { return glm::dvec3(image.at(i, r)); };
  const glm::dvec3 bottom = (1 - f.alpha) * at(f.i0, f.r0) + f.alpha * at(f.i1, f.r0);
  const glm::dvec3 top = (1 - f.alpha) * at(f.i0, f.r1) + f.alpha * at(f.i1, f.r1);
  return (1 - f.beta) * bottom + f.beta * top;
}

glm::dvec3 sample_bilinear_uv(const TextureImage& image, const glm::dvec2& uv, Wrap wrap) {
  return sample_bilinear(image, uv.x * image.width, uv.y * image.height, wrap);
}

}  // namespace clshade
