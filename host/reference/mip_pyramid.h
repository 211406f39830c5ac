// The reference's MIP pyramid (SPEC §5), in double: level 0 is the texture as
// decoded (linear RGB); level k is max(1, ⌊W_{k−1}/2⌋) × max(1, ⌊H_{k−1}/2⌋),
// down to 1×1, and its texel (i, r) is the area-weighted mean of level k−1
// over the footprint [i·W_{k−1}/W_k, (i+1)·W_{k−1}/W_k) × [r·H_{k−1}/H_k,
// (r+1)·H_{k−1}/H_k). For even sizes that is the mean of a 2×2 block; for
// odd ones (5 → 2: footprints of 2.5 texels) the edge texels of the parent
// count with the fraction of them the footprint covers. The footprint is a
// product of two intervals, so each level is a separable filter: the weights
// along x times those along y, exact in double.
//
// Built from SPEC and the chapter alone; the kernels' pyramid builder
// (devtex) is a different implementation checked against this one.
#pragma once
#include <vector>
#include <glm/glm.hpp>
#include "image/texture_image.h"

namespace clshade::ref {

struct MipLevel {
  int width = 0, height = 0;
  std::vector<glm::dvec3> texels;  // row-major, row 0 the bottom row (v = 0)
  const glm::dvec3& at(int i, int r) const { return texels[size_t(r) * size_t(width) + size_t(i)]; }
};

struct MipPyramid {
  std::vector<MipLevel> levels;  // levels[0] is the texture itself, the last is 1×1
  int last() const { return int(levels.size()) - 1; }
  const MipLevel& base() const { return levels.front(); }
  // The texture's mean (the 1×1 level): the area filter's value for a
  // footprint that reaches the horizon.
  const glm::dvec3& mean() const { return levels.back().texels.front(); }
};

// Level k's size from level k−1's: max(1, ⌊n/2⌋).
inline int next_level_size(int n) { return n / 2 > 0 ? n / 2 : 1; }

// One pyramid level from the one above it.
MipLevel downsample(const MipLevel& parent);
// Every level from level 0 (width, height ≥ 1).
MipPyramid build_mip_pyramid(MipLevel level0);
MipPyramid build_mip_pyramid(const TextureImage& image);

// The weights of parent texels j for child texel i along one axis of sizes
// parent → child: the length of [j, j+1) ∩ [i·parent/child, (i+1)·parent/child)
// divided by parent/child. `first` is the first j with a weight.
struct AxisWeights {
  int first = 0;
  std::vector<double> weights;
};
AxisWeights footprint_weights(int i, int parent, int child);

}  // namespace clshade::ref
