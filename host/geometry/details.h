// Detail polygons (SPEC §6): each detail mesh of an object loaded (a file or
// a primitive, through the same loaders as objects), its polygons matched to
// the base object's faces and placed in their 2D frames
// (geometry/detail_faces.h).
//
// Matching, in object space: a detail polygon belongs to every face of the
// base (an original polygon, before triangulation; a displaced base's moved
// triangles) whose plane — through its centroid, with its Newell normal —
// has every vertex of the detail polygon within 1e-6 × the base object's
// bounding-box diagonal, and whose extent in that plane overlaps the
// polygon's (a face the polygon cannot touch gets nothing to test). A detail
// polygon of zero area is left out; one in no face's plane is an InputError
// naming the object, the detail and the polygon, with its distance.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade {

// The base object's original polygons in object space, as the geometry
// builder keeps them.
struct BasePolygons {
  const std::vector<glm::dvec3>& unit_normals;  // per polygon, 0 for a zero-area one (never drawn)
  const std::vector<uint32_t>& ring_start;      // polygon k's corners: ring_points[ring_start[k] .. ring_start[k+1])
  const std::vector<glm::dvec3>& ring_points;
  glm::dvec3 box_lo, box_hi;                    // the drawn vertices' box
};

// The tolerance of "lying on" (SPEC §6): 1e-6 of the box's diagonal.
double detail_plane_tolerance(const glm::dvec3& box_lo, const glm::dvec3& box_hi);

// Appends object `object`'s details to g.detail_faces and points
// g.polygon_detail_face at them. The object must already be in g (its
// polygons are g.polygons[g.objects[object].first_polygon ...], in the order
// of `base`). Throws InputError for unreadable detail meshes, a detail
// polygon in no face's plane, a transparent detail material or a
// transparent base.
void attach_details(const Scene& scene, size_t object, const BasePolygons& base, SceneGeometry& g);

}  // namespace clshade
