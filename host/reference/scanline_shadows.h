// The chapter's scan-line shadows (SPEC §7; Foley & van Dam §16.4.1, "Scan-line
// generation of shadows"): for each receiving polygon, its shadow polygons are
// the other casting polygons projected from the light onto its plane; a
// visible point of the receiver is in shadow where it lies inside one of them.
// Projections whose extents on a sphere around the light cannot overlap the
// receiver's are skipped (for a directional light: extents on the plane
// perpendicular to its direction).
//
// Per receiving triangle, built the first time one of its points is asked
// about and kept:
//   1. candidates: the receiver's extent seen from the light is the cone (a
//      prism for a directional light) through its three edges, widened by ε;
//      the casters' BVH (ShadowCasters::in_region) gives every caster not
//      wholly outside that cone or wholly on the far side of the plane — the
//      pairs whose extents cannot overlap are never looked at;
//   2. each candidate is clipped to the part strictly on the light's side of
//      the receiver's plane (0 ≤ h; for a point or spot light also h ≤ s − ε,
//      s the light's height over the plane), projected from the light onto
//      the plane and clipped to the receiver's rectangle widened by ε, in the
//      plane's own 2D coordinates: a convex shadow polygon;
//   3. a uniform grid over that rectangle lists the polygons per cell, and
//      marks a cell covered when one polygon of a caster lying wholly beyond
//      ε (ε < h < s − ε) contains the whole cell.
// A point is in shadow when its cell is covered or it lies inside (edges
// inclusive) one of the cell's polygons; for a polygon of a caster that comes
// within ε of the plane or of the light's height, the hit's distance along
// the segment must also lie in (ε, d − ε), as the exact definition says.
// Receivers whose plane passes within ε of a point or spot light (or runs
// parallel to a directional one) have no projection; their points are
// tested with the exact ray test instead (counted in Stats).
//
// The answer is the exact definition's (ShadowCasters::blocked) except
// within rounding of a shadow boundary and where a caster passes within
// ε/cos α of the light (α the angle at which the light sees the receiver).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>
#include <glm/glm.hpp>
#include "geometry/scene_geometry.h"
#include "reference/shadow_rays.h"
#include "scene/scene.h"

namespace clshade::ref {

// SPEC §7: the reference uses the scan-line method up to this many casting
// triangles and the ray test above.
constexpr size_t kScanlineShadowLimit = 100000;
inline bool use_scanline_shadows(const ShadowCasters& casters) { return casters.size() <= kScanlineShadowLimit; }

class ScanlineShadows {
 public:
  // One light; `casters` and `geometry` must outlive this object.
  ScanlineShadows(const ShadowCasters& casters, const SceneGeometry& geometry, const Light& light);
  ~ScanlineShadows();

  // S_L = 0 at P, a point of receiving triangle `triangle` (its global index
  // in SceneGeometry::triangles; any triangle, casting or not).
  bool shadowed(uint32_t triangle, const glm::dvec3& P);

  struct Stats {
    size_t receivers = 0;          // receivers built
    size_t candidates = 0;         // caster-receiver pairs whose extents may overlap
    size_t shadow_polygons = 0;    // projections kept (non-empty after clipping)
    size_t ray_receivers = 0;      // receivers tested with the ray test (no projection)
  };
  const Stats& stats() const { return stats_; }

 private:
  struct Receiver;
  std::unique_ptr<Receiver> build(uint32_t triangle);

  const ShadowCasters& casters_;
  const SceneGeometry& geometry_;
  const Light& light_;
  std::vector<std::unique_ptr<Receiver>> receivers_;  // per triangle, built on first use
  Stats stats_;
};

}  // namespace clshade::ref
