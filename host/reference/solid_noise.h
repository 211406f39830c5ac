// The reference's solid textures (SPEC §6), in double: Perlin's improved
// noise (Perlin 2002, "Improving Noise", its reference implementation: its
// permutation table, fade 6t⁵ − 15t⁴ + 10t³, the 12 gradients picked by
// hash & 15), turbulence and the four patterns, as functions of the
// object-space point p.
#pragma once
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace clshade::ref {

// Perlin's improved noise at p, in [−1, 1]; 0 at every lattice point.
double perlin_noise(const glm::dvec3& p);
// turbulence(p) = Σ_{k<octaves} |noise(2^k·p)| / 2^k.
double turbulence(const glm::dvec3& p, int octaves);
// The pattern's blend factor t at p (marble, wood, noise, turbulence; SPEC §6).
double solid_blend(const SolidTexture& solid, const glm::dvec3& p);
// Od = (1 − t)·c0 + t·c1.
glm::dvec3 solid_color(const SolidTexture& solid, const glm::dvec3& p);
// Perlin's permutation table (entries 0 … 255), for the twins' tests.
const int* perlin_permutation();

}  // namespace clshade::ref
