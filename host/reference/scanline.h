// The chapter's scan-line rasterizer (Foley & van Dam §16.2, the Ia/Ib/Ip
// formulas) in double precision: clips each triangle to the near and far
// planes, walks it one pixel row at a time, and calls back for each pixel
// centre it covers (top-left rule on ties) with the depth and the
// interpolation weights of the original triangle's vertices.
#pragma once
#include <functional>
#include <glm/glm.hpp>

namespace clshade::ref {

struct Fragment {
  int i, j;                       // pixel column, row (row 0 at the top)
  double depth;                   // dist = -z_view of the point (perspective) or view depth (orthographic)
  glm::dvec3 perspective_weights; // perspective-correct barycentrics of the original vertices
  glm::dvec3 screen_weights;      // screen-space (affine) barycentrics — the chapter's Ia/Ib/Ip
  bool clipped;                   // the triangle was cut by the near or far plane
};

// How Fragment::depth (SPEC §1's dist = -z_view) is read from clip space.
// Perspective (glm::perspective): dist = w. Orthographic (glm::ortho): w = 1
// and z_ndc is affine in z_view, so dist = near + (z_ndc + 1)/2·(far - near).
struct DepthConvention {
  bool orthographic = false;
  double near = 0, far = 1;  // orthographic only
};

// clip: the three vertices in clip space (OpenGL). Culling is the caller's.
void scan_triangle(const glm::dvec4 clip[3], int width, int height,
                   const std::function<void(const Fragment&)>& emit,
                   const DepthConvention& depth = {});

}  // namespace clshade::ref
