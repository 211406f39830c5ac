#include "geometry/float_weld.h"

#include <cstring>

namespace clshade {

namespace {
uint32_t float_bits(float f) {
  if (f == 0.0f) f = 0.0f;  // -0 and +0 are one position
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}
}  // namespace

uint32_t FloatWelder::operator()(uint32_t v) {
  if (weld_of_[v] != UINT32_MAX) return weld_of_[v];
  const glm::vec3 p(geometry_.vertices[v].position);
  auto [it, fresh] = ids_.emplace(Key{float_bits(p.x), float_bits(p.y), float_bits(p.z)}, uint32_t(positions_.size()));
  if (fresh) positions_.push_back(p);
  return weld_of_[v] = it->second;
}

}  // namespace clshade
