// Level-0 texel lookups (SPEC §5), the host's one implementation: wrap modes
// and OpenGL's bilinear rule, in double. The height map of displacement (and
// of bump maps) samples through it; colour textures reuse the footprint.
//
// (s, t) = (u·W, v·H); texel (i, r) has its centre at (i + ½, r + ½), r from
// the bottom row. Bilinear takes the four texels around (s − ½, t − ½):
// i0 = ⌊s − ½⌋, α = (s − ½) − i0 (likewise r0, β), each index wrapped, and
// (1−β)((1−α)T(i0,r0) + αT(i0+1,r0)) + β((1−α)T(i0,r1) + αT(i0+1,r1)).
// A non-finite s or t (a coordinate overflowed) is taken as 0.
#pragma once
#include <glm/glm.hpp>
#include "image/texture_file.h"
#include "image/texture_image.h"
#include "scene/scene.h"

namespace clshade {

// An integer index i (held in a double, any size) brought into [0, n − 1]:
// repeat: floor-mod n; clamp: to [0, n − 1]; mirror: k = i mod 2n,
// k < n ? k : 2n − 1 − k. Exact for every finite i (fmod is exact).
int wrap_index(double i, int n, Wrap wrap);

// The four texels and two weights of one bilinear lookup.
struct BilinearFootprint {
  int i0, i1, r0, r1;  // wrapped columns and rows
  double alpha, beta;  // weights of i1 and r1
};
BilinearFootprint bilinear_footprint(double s, double t, int width, int height, Wrap wrap);

// Bilinear on level 0 at texel coordinates (s, t).
double sample_bilinear(const HeightMap& map, double s, double t, Wrap wrap);
// The same at texture coordinates (u, v): (s, t) = (u·W, v·H).
double sample_bilinear_uv(const HeightMap& map, const glm::dvec2& uv, Wrap wrap);
// The same rule on a colour texture's level 0, per channel (the mesh tool's
// baking; each backend samples textures with its own filters).
glm::dvec3 sample_bilinear(const TextureImage& image, double s, double t, Wrap wrap);
glm::dvec3 sample_bilinear_uv(const TextureImage& image, const glm::dvec2& uv, Wrap wrap);

}  // namespace clshade
