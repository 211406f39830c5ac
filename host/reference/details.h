// Detail polygons in the reference (SPEC §6), in double: which detail, if
// any, shows at a visible point of a base face. Where the pixel's ray meets
// the base face at P, it meets the detail (projected onto the face's plane,
// geometry/detail_faces.h) exactly where P lies inside it; the later detail
// in the object's list wins. Shares nothing with the kernels' test
// (kernels/details.cl) but the geometry.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include "geometry/scene_geometry.h"

namespace clshade::ref {

// Inclusive of the edges and corners, either winding.
bool detail_triangle_contains(const DetailTriangle& t, const glm::dvec2& p);

// The index into the base object's `details` of the detail showing at world
// point P of polygon `polygon` (a global SceneGeometry::polygons index), or
// -1 where none does (or the polygon has no details).
int detail_at(const SceneGeometry& g, uint32_t polygon, const glm::dvec3& P);

}  // namespace clshade::ref
