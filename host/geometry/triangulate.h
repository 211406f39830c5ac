// Polygon → triangles in the polygon's own plane (SPEC §3): a fan for convex
// polygons, ear clipping for concave ones.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

namespace clshade {

using CornerTriangle = std::array<uint32_t, 3>;  // indices into the polygon's corners

// Triangulates the polygon whose corners are `ring`, in order. Every triangle
// keeps the polygon's winding (its normal points along the polygon's Newell
// normal); zero-area triangles (geometry/polygon.h's test) are left out, so a polygon
// of zero area gives none.
//  - Corners at the position of the previous kept corner are skipped.
//  - Convex (every turn left or straight, turning once around): the fan from
//    the first remaining corner.
//  - Otherwise ear clipping on the projection to the plane of the dominant
//    axis. A polygon it cannot finish (self-intersecting) keeps clipping its
//    most convex corner; every step removes a corner, so it always ends.
std::vector<CornerTriangle> triangulate_polygon(const std::vector<glm::dvec3>& ring);

}  // namespace clshade
