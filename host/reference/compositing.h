// SPEC §8's compositing of the layers along one pixel's ray, from the back:
// interpolated I = (1 − kt1)·I1 + kt1·I2, filtered I = I1 + kt1·Ot⊙I2, with
// I1 the nearer layer's shaded (depth-cued, shadowed) colour and I2 the
// composite of everything behind it, ending with the nearest opaque surface
// or the background. Double precision; shares no code with the kernels.
#pragma once
#include <cstddef>
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace clshade::ref {

// One transparent surface on the ray: its colour and its material's terms.
struct Layer {
  glm::dvec3 I{0};   // shaded, depth-cued at its own distance
  double kt = 0;
  glm::dvec3 Ot{1};
  TransparencyMode mode = TransparencyMode::Interpolated;  // interpolated or filtered
};

// I1 over I2 for one layer.
glm::dvec3 over(const Layer& near, const glm::dvec3& behind);

// layers[0] is the nearest; `behind` the opaque surface's colour (or the
// background) behind the last one. Folded from the back: layers[count − 1]
// over `behind` first.
glm::dvec3 composite(const Layer* layers, size_t count, const glm::dvec3& behind);

}  // namespace clshade::ref
