// The pieces of scene math every backend shares: the object transform
// (SPEC §1), the depth-cue factor (SPEC §2), the defaults that follow a
// material's transparency (SPEC §8).
#include "scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace clshade {

glm::dmat4 Transform::matrix() const {
  const glm::dmat4 I(1.0);
  const glm::dmat4 T = glm::translate(I, translate);
  // A zero angle or zero axis is the identity; normalising a zero axis would
  // put NaN into every vertex (the loader rejects a zero axis, but a Transform
  // can also be built in code).
  glm::dmat4 R = I;
  const double len = glm::length(rotate_axis);
  if (rotate_degrees != 0 && len > 0)
    R = glm::rotate(I, glm::radians(rotate_degrees), rotate_axis / len);
  const glm::dmat4 S = glm::scale(I, scale);
  return T * R * S;
}

double depth_cue_factor(const DepthCue& dc, double dist) {
  // Tested in this order so that df == db is a step at df (dist == df gets
  // s_front) and the division below only happens when df < dist < db.
  if (dist <= dc.front) return dc.s_front;
  if (dist >= dc.back) return dc.s_back;
  return dc.s_front + (dist - dc.front) * (dc.s_back - dc.s_front) / (dc.back - dc.front);
}

int shadowed_light_count(const Scene& scene) {
  int n = 0;
  for (const Light& l : scene.lights) n += l.shadows ? 1 : 0;
  return n;
}

void apply_material_defaults(Scene& scene) {
  for (Object& o : scene.objects) {
    const bool transparent = is_transparent(scene.materials[size_t(o.material)]);
    if (!o.cull_given) o.cull = transparent ? Cull::None : Cull::Back;
    if (!o.casts_shadows_given) o.casts_shadows = !transparent;
  }
}

bool has_transparency(const Scene& scene) {
  for (const Object& o : scene.objects)
    if (is_transparent(scene.materials[size_t(o.material)])) return true;
  return false;
}

bool has_layers(const Scene& scene) {
  for (const Object& o : scene.objects)
    if (makes_layers(scene.materials[size_t(o.material)])) return true;
  return false;
}

}  // namespace clshade
