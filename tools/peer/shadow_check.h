// The peer's shadows checked without clshade's reference (which does not draw
// shadows yet): each shadowed light's stencil count, read back, against the
// exact definition of SPEC §7 tested by rays (shadow_ray_test.h) from the
// peer's own visible points (its visibility pass: triangle and world position
// per pixel). And, for the error against the reference, the reference's
// image recombined with those S_L: the reference without the shadowed lights
// plus each shadowed light's own reference image times S_L.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "reference/renderer.h"
#include "shadow_ray_test.h"
#include "verify/reference_comparison.h"

namespace clshade::peer {

// The ray test's answer per pixel for one light, at the visible points.
struct ShadowTruth {
  std::vector<int8_t> blocked;    // -1 background, 0 lit, 1 in shadow
  std::vector<uint8_t> boundary;  // 1 where a visible 8-neighbour's answer differs
};
ShadowTruth ray_test_truth(const ShadowRayTest& test, const Light& light, int width, int height,
                           const std::vector<int32_t>& triangle, const std::vector<glm::vec3>& position);

struct ShadowCheck {
  int light = 0;                  // scene index
  size_t visible = 0;             // pixels showing a surface
  size_t unlit_side = 0;          // the eye sees the side of the visible triangle facing away from the light
                                  // (Phong's and Gouraud's normals may still see it): compared too
  size_t boundary = 0;            // at a shadow boundary of the exact answer (not compared)
  size_t compared = 0;
  size_t in_shadow = 0;           // of the compared, by the ray test
  size_t disagree = 0;            // of the compared: stencil count > 0 ≠ ray test
};
ShadowCheck check_stencil(const Scene& scene, const SceneGeometry& geometry, int light, const ShadowTruth& truth,
                          const std::vector<uint8_t>& counts, const std::vector<int32_t>& triangle,
                          const std::vector<glm::vec3>& position);

// The reference recombined with the ray test's S_L (one truth per shadowed
// light, in scene order), and the comparison with the shadow boundaries
// added to the discontinuity mask.
ReferenceFrame shadowed_reference(const Scene& scene, const SceneGeometry& geometry,
                                  const std::vector<ShadowTruth>& truths);
ReferenceComparison compare_with_shadowed_reference(const Scene& scene, const SceneGeometry& geometry,
                                                    const ReferenceFrame& reference, const Image& linear,
                                                    const std::vector<ShadowTruth>& truths);

}  // namespace clshade::peer
