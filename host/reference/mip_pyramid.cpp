#include "reference/mip_pyramid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clshade::ref {

AxisWeights footprint_weights(int i, int parent, int child) {
  // Footprint [lo, hi) in parent texels, held as exact fractions over
  // `child`: lo = i·parent/child, hi = (i+1)·parent/child.
  const long long lo_num = (long long)i * parent, hi_num = (long long)(i + 1) * parent;
  AxisWeights out;
  out.first = int(lo_num / child);
  const int last = int((hi_num - 1) / child);  // the last parent texel the half-open footprint reaches
  for (int j = out.first; j <= last; ++j) {
    const long long a = std::max(lo_num, (long long)j * child), b = std::min(hi_num, (long long)(j + 1) * child);
    out.weights.push_back(double(b - a) / double(parent));  // overlap / footprint length, both × child
  }
  return out;
}

MipLevel downsample(const MipLevel& parent) {
  MipLevel child;
  child.width = next_level_size(parent.width);
  child.height = next_level_size(parent.height);
  child.texels.assign(size_t(child.width) * size_t(child.height), glm::dvec3(0));
  std::vector<AxisWeights> wx(size_t(child.width));
  for (int i = 0; i < child.width; ++i) wx[size_t(i)] = footprint_weights(i, parent.width, child.width);
  for (int r = 0; r < child.height; ++r) {
    const AxisWeights wy = footprint_weights(r, parent.height, child.height);
    for (int i = 0; i < child.width; ++i) {
      const AxisWeights& x = wx[size_t(i)];
      glm::dvec3 sum(0);
      for (size_t b = 0; b < wy.weights.size(); ++b) {
        glm::dvec3 row(0);
        for (size_t a = 0; a < x.weights.size(); ++a) row += x.weights[a] * parent.at(x.first + int(a), wy.first + int(b));
        sum += wy.weights[b] * row;
      }
      child.texels[size_t(r) * size_t(child.width) + size_t(i)] = sum;
    }
  }
  return child;
}

MipPyramid build_mip_pyramid(MipLevel level0) {
  if (level0.width < 1 || level0.height < 1 ||
      level0.texels.size() != size_t(level0.width) * size_t(level0.height))
    throw std::invalid_argument("build_mip_pyramid: level 0 must hold width × height ≥ 1 texels");
  MipPyramid p;
  p.levels.push_back(std::move(level0));
  while (p.levels.back().width > 1 || p.levels.back().height > 1) p.levels.push_back(downsample(p.levels.back()));
  return p;
}

MipPyramid build_mip_pyramid(const TextureImage& image) {
  MipLevel level0;
  level0.width = image.width;
  level0.height = image.height;
  level0.texels.assign(image.texels.begin(), image.texels.end());
  return build_mip_pyramid(std::move(level0));
}

}  // namespace clshade::ref
