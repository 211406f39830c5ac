// The light-independent part of the shadow volumes (SPEC §7), built once per
// scene on the host: the casting triangles over welded vertices and their
// edge table with each edge's incident casters. Per light only signs change
// (each caster's facing, each edge's multiplicity), which the kernels compute
// every frame (kernels/shadow_volumes.cl); the functions below are their host
// twins, and the eye-inside test that `"shadow_method": "auto"` decides by.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "kernels/shadow_types.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

struct ShadowTopology {
  // Welded vertices: every distinct float position (the device's positions,
  // -0 as +0) once, so that the copies SceneGeometry splits at creases and uv
  // seams are one vertex and their edges one edge.
  std::vector<cls_float4> positions;
  std::vector<ClsCaster> casters;    // triangles of objects with casts_shadows, three distinct welded vertices
  std::vector<ClsShadowEdge> edges;  // u < v, in order of first use
  std::vector<int32_t> incidence;    // per edge [first, first + count): caster + 1, negated where it runs v→u
  double epsilon = 0;                // SPEC §7: 1e-6 × the diagonal of every object's triangles' bounding box
};

ShadowTopology build_shadow_topology(const Scene& scene, const SceneGeometry& geometry);

// The light as the kernels take it: xyz the position and w = 1 (point, spot),
// or xyz the travel direction and w = 0 (directional).
cls_float4 shadow_light_vector(const Light& light);

// Host twins of shadow_facing and shadow_edges, in double: +1 where the
// caster's winding faces the light, −1 where it faces away, 0 where its plane
// holds the light; each edge's multiplicity from those.
std::vector<int> caster_facing(const ShadowTopology& topology, const Light& light);
std::vector<int> edge_multiplicity(const ShadowTopology& topology, const std::vector<int>& facing);

// How many casters the segment from `point` to the light (directional: the
// ray toward −direction) crosses, in double: the number of shadow volumes
// that contain the point. "auto" counts z-fail for a light whose volumes
// contain the eye (docs/decisions.md).
int volumes_containing(const ShadowTopology& topology, const Light& light, const glm::dvec3& point);

// volumes_containing's count, and whether it is clear of ties: no caster's
// boundary, plane or the light lies within a margin (1e-6 of the triangle's
// barycentrics, of the segment's length) of the segment, so the count is the
// exact one and the eye is not on a volume's boundary. z-fail counts over
// the z-pass lists plus this count only when it is clear (docs/shadows.md).
struct VolumeCount {
  int volumes = 0;
  bool clear = true;
};
VolumeCount count_volumes_at(const ShadowTopology& topology, const Light& light, const glm::dvec3& point);

}  // namespace clshade::cl_runtime
