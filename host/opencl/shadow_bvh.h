// The BVH over a scene's casting triangles that the ray-cast shadow pass
// walks (kernels/shadow_raycast.cl): built on the host once per scene,
// binned SAH, flattened depth first (kernels/shadow_bvh_types.h).
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "kernels/shadow_bvh_types.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

struct ShadowBvhOptions {
  int max_leaf = 8;  // a node with this many triangles or fewer is a leaf (8: measured best with packets)
  int bins = 16;     // SAH bins per axis (all three axes are binned)
};

struct ShadowBvh {
  std::vector<ClsBvhNode> nodes;               // depth first; node 0 the root (empty without casters)
  std::vector<ClsShadowTriangle> triangles;    // the casters, in leaf order
  int depth = 0;                               // levels on the deepest path (root alone: 1)
  size_t leaves = 0;
  double build_ms = 0;
};

// The triangles of objects with casts_shadows (SPEC §7; either facing), each
// vertex rounded to float as the device's positions are.
ShadowBvh build_shadow_bvh(const Scene& scene, const SceneGeometry& geometry, const ShadowBvhOptions& options = {});

// SPEC §7's ε = 1e-6·D, D the diagonal of the bounding box of every
// object's triangles as drawn (casting or not); 0 without triangles.
double shadow_epsilon(const SceneGeometry& geometry);

}  // namespace clshade::cl_runtime
