#include "reference/compositing.h"

namespace clshade::ref {

glm::dvec3 over(const Layer& near, const glm::dvec3& behind) {
  if (near.mode == TransparencyMode::Filtered) return near.I + near.kt * (near.Ot * behind);
  return (1 - near.kt) * near.I + near.kt * behind;
}

glm::dvec3 composite(const Layer* layers, size_t count, const glm::dvec3& behind) {
  glm::dvec3 I = behind;
  for (size_t k = count; k-- > 0;) I = over(layers[k], I);
  return I;
}

}  // namespace clshade::ref
