// Camera matrices and pixel rays (SPEC §1). Both backends take their matrices
// from here; each then does its own rasterization and lighting.
#pragma once
#include <glm/glm.hpp>
#include "scene/scene.h"

namespace clshade {

struct CameraMatrices {
  glm::dmat4 view;        // glm::lookAt(eye, target, up)
  glm::dmat4 projection;  // glm::perspective / glm::ortho, OpenGL clip space
  glm::dmat4 view_projection;
  glm::dmat4 inverse_view_projection;
  bool orthographic = false;
  glm::dvec3 eye;
  glm::dvec3 ortho_view;  // V = normalize(eye - target) for orthographic
};

CameraMatrices camera_matrices(const Camera& c, int width, int height);

// NDC of the centre of pixel (i, j): x = 2(i+0.5)/W - 1, y = 1 - 2(j+0.5)/H.
glm::dvec2 pixel_ndc(int i, int j, int width, int height);

struct Ray {
  glm::dvec3 origin, direction;  // direction unit
};
// The ray through a point in NDC (x, y): from the eye (perspective) or from the
// near plane along the view axis (orthographic).
Ray camera_ray(const CameraMatrices& m, glm::dvec2 ndc);

}  // namespace clshade
