#include "scene/camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace clshade {

CameraMatrices camera_matrices(const Camera& c, int width, int height) {
  CameraMatrices m;
  m.view = glm::lookAt(c.eye, c.target, c.up);
  const double aspect = double(width) / double(height);
  m.orthographic = c.projection == Projection::Orthographic;
  if (m.orthographic) {
    const double h = c.height / 2, w = h * aspect;
    m.projection = glm::ortho(-w, w, -h, h, c.near, c.far);
  } else {
    m.projection = glm::perspective(glm::radians(c.fovy), aspect, c.near, c.far);
  }
  m.view_projection = m.projection * m.view;
  m.inverse_view_projection = glm::inverse(m.view_projection);
  m.eye = c.eye;
  m.ortho_view = glm::normalize(c.eye - c.target);
  return m;
}

glm::dvec2 pixel_ndc(int i, int j, int width, int height) {
  return {2.0 * (i + 0.5) / width - 1.0, 1.0 - 2.0 * (j + 0.5) / height};
}

Ray camera_ray(const CameraMatrices& m, glm::dvec2 ndc) {
  glm::dvec4 a = m.inverse_view_projection * glm::dvec4(ndc, -1.0, 1.0);
  glm::dvec4 b = m.inverse_view_projection * glm::dvec4(ndc, 1.0, 1.0);
  glm::dvec3 pa = glm::dvec3(a) / a.w, pb = glm::dvec3(b) / b.w;
  Ray r;
  r.origin = m.orthographic ? pa : m.eye;
  r.direction = glm::normalize(pb - pa);
  return r;
}

}  // namespace clshade
