// Stencil shadow volumes as a GL program builds them on the CPU, once per
// shadowed light and frame (SPEC §7): every casting triangle oriented to face
// the light (a back-facing one is flipped: back faces block light too), its
// edges extruded away from the light with multiplicity — the sum of their
// orientations in the oriented triangles, over vertices welded by position,
// so edges inside a light-facing patch cancel, silhouettes of closed meshes
// count twice, open boundaries once, and soups and non-manifold edges come
// out right — the triangles as near caps and their projections as far caps.
//
// The adjacency (welded vertices, undirected edges, each triangle's edges and
// their directions) depends only on the static geometry: it is built once at
// set-up, as an application precomputes its adjacency. Per light and frame:
// each triangle's facing, each edge's multiplicity, and the vertices written.
//
// Output: indices into a static vertex buffer of the welded positions, each
// twice: vertex i < N is (p, 1), vertex N + i is p's extrusion, which the
// vertex shader (shaders/shadow_volume.vert) computes from the light: with a
// perspective camera the point at infinity (p - light, 0), or (direction, 0)
// for a directional light, drawn with GL_DEPTH_CLAMP so that it lands on the
// far plane at depth 1 instead of being clipped (the scene's own projection
// is unchanged). An orthographic camera cannot project points at infinity
// (their clip w is 0), so there the vertices are extruded to a finite
// distance past every point of the scene's bounding box, which closes the
// same volumes where a visible point can lie. So the CPU writes only indices
// per light and frame, as GL programs with vertex-shader extrusion do.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::peer {

struct ShadowVolume {
  std::vector<uint32_t> indices;  // triangles: the three batches below, in this order
  // Near caps in the triangles' own vertex order (so their depth equals the
  // surface's bit for bit and a visible point's own cap counts as crossed in
  // z-fail): light-facing ones, then back-facing ones, which are drawn with
  // the stencil's front and back operations swapped (their oriented cap has
  // the opposite winding); first those of objects drawn without a geometry
  // stage, then those of Gouraud "screen" objects, whose surfaces go through
  // one (shaders/surface.geom) and whose caps must too, to get the same depth.
  size_t facing_caps = 0, flipped_caps = 0;          // all of them
  size_t facing_caps_geom = 0, flipped_caps_geom = 0;  // of which Gouraud "screen" objects' (drawn last)
  size_t sides_and_far_caps = 0;     // triangles: silhouette quads (two each, one for a directional light), far caps
  size_t silhouette_edges = 0;       // edges with multiplicity ≠ 0
  size_t silhouette_quads = 0;       // Σ |multiplicity| over those edges
};

class ShadowCasters {
 public:
  // The casting triangles (objects with casts_shadows), welded by position.
  // closed_form: objects that are closed, consistently oriented meshes (each
  // welded edge joins exactly two of the object's triangles, in opposite
  // directions) are drawn as GL programs with closed meshes draw them — the
  // light-facing triangles as near caps, the back-facing ones as far caps,
  // each silhouette once — which halves their count (still positive exactly
  // where the full form's is) and their fill; other objects keep the full form.
  ShadowCasters(const Scene& scene, const SceneGeometry& geometry, bool closed_form = false);

  size_t triangle_count() const { return triangles_.size(); }
  // The static vertex buffer's first half (the second is the same with w = 0).
  const std::vector<glm::vec3>& positions() const { return positions_; }
  // Orthographic cameras: how far past a vertex its extrusion goes (the header).
  float orthographic_reach(const Light& light) const;
  size_t edge_count() const { return edges_.size(); }
  bool any_geometry_stage() const { return any_geometry_stage_; }
  size_t closed_objects() const { return closed_objects_; }  // drawn in the closed form

  // The volume of `light` into `out` (its storage reused frame to frame).
  void build(const Light& light, ShadowVolume& out) const;

  // The invariant of a correct volume: a closed oriented surface, each
  // directed edge as often one way as the other (flipped caps taken in their
  // oriented winding; a directional light's extruded vertices, one point at
  // infinity under a perspective camera, as one vertex).
  bool is_closed(const Light& light, const ShadowVolume& volume) const;

 private:
  struct Edge {
    uint32_t lo, hi;  // welded vertex ids, lo < hi
    bool closed = false;  // an edge of a closed object drawn in the closed form: its multiplicity is halved
  };
  struct Triangle {
    std::array<uint32_t, 3> v;       // welded vertex ids in the triangle's own order
    std::array<uint32_t, 3> edge;    // edge k runs v[k] → v[(k+1) % 3]
    std::array<int8_t, 3> sign;      // +1 where that is lo → hi
    bool geometry_stage;             // its object is Gouraud "screen": drawn through surface.geom
    bool closed;                     // closed_form and its object is closed
  };
  std::vector<glm::vec3> positions_;  // welded
  std::vector<Triangle> triangles_;
  std::vector<Edge> edges_;
  bool any_geometry_stage_ = false;
  size_t closed_objects_ = 0;
  bool orthographic_ = false;  // far caps of a directional light are drawn only then
  glm::dvec3 box_centre_{0};
  double box_diagonal_ = 0;
  mutable std::vector<int8_t> facing_;    // per triangle, per build
  mutable std::vector<int32_t> multiplicity_;  // per edge, per build
};

}  // namespace clshade::peer
