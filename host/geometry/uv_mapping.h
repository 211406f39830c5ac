// Texture coordinates at a point (SPEC §5), on the host: the mesh's own
// per-corner uv, or one computed from the object-space point p on the
// mesh's bounding box [lo, hi] with centre c, then (u, v) ⊙ scale_uv + offset.
// Displacement maps at each vertex through it (on the box of the mesh as
// loaded, SPEC §6); textures and bump maps will at their points.
//
//   planar, axis z: u = (p.x − lo.x)/(hi.x − lo.x), v = (p.y − lo.y)/(hi.y − lo.y)
//   planar, axis y: u as for z,                      v = (hi.z − p.z)/(hi.z − lo.z)
//   planar, axis x: u = (hi.z − p.z)/(hi.z − lo.z),  v as for z
//   planar, auto:   along the box's thinnest extent; ties go to z, then y, then x
//   cylindrical:    u = ½ + atan2(p.x − c.x, p.z − c.z)/2π, v as for z
//   spherical:      u as cylindrical, v = ½ + asin((p.y − c.y)/|p − c|)/π
//                   (the asin argument clamped to [−1, 1] against rounding;
//                   at p = c, where it is 0/0, v = ½ — the project's choice)
#pragma once
#include <string>
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace clshade {

struct MappingBox {
  glm::dvec3 lo{0}, hi{0};
  glm::dvec3 centre() const { return 0.5 * (lo + hi); }
  glm::dvec3 extent() const { return hi - lo; }
};

// Auto → the thinnest extent's axis (ties: z, then y, then x); others as given.
PlanarAxis resolve_planar_axis(PlanarAxis axis, const MappingBox& box);

// Empty when the mapping can be computed on the box; else the problem: a
// zero extent in a direction the mapping divides by ("the box has zero
// extent in y, which the planar mapping along z divides by").
std::string mapping_box_problem(const TextureCoordinates& c, const MappingBox& box);

// The computed mapping at p, before scale_uv and offset. `mapping` is not Uv;
// `axis` is resolved (not Auto).
glm::dvec2 computed_uv(UvMapping mapping, PlanarAxis axis, const MappingBox& box, const glm::dvec3& p);

// One object's mapping, its planar axis resolved once.
class UvMapper {
 public:
  UvMapper(const TextureCoordinates& c, const MappingBox& box);
  // The final (u, v) at object-space point p whose mesh corner carries
  // corner_uv (used by the uv mapping only).
  glm::dvec2 at(const glm::dvec3& p, const glm::dvec2& corner_uv) const;

 private:
  TextureCoordinates c_;
  MappingBox box_;
};

}  // namespace clshade
