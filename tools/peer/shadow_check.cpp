#include "shadow_check.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "scene/camera.h"

namespace clshade::peer {

ShadowTruth ray_test_truth(const ShadowRayTest& test, const Light& light, int width, int height,
                           const std::vector<int32_t>& triangle, const std::vector<glm::vec3>& position) {
  ShadowTruth t;
  const size_t pixels = size_t(width) * height;
  t.blocked.assign(pixels, -1);
  const unsigned workers = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (size_t row = w; row < size_t(height); row += workers)
        for (size_t p = row * width; p < (row + 1) * width; ++p)
          if (triangle[p] >= 0) t.blocked[p] = test.blocked(light, glm::dvec3(position[p]), triangle[p]) ? 1 : 0;
    });
  for (auto& th : pool) th.join();
  t.boundary.assign(pixels, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int8_t b = t.blocked[size_t(y) * width + x];
      if (b < 0) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= width || v >= height) continue;
          const int8_t n = t.blocked[size_t(v) * width + u];
          if (n >= 0 && n != b) t.boundary[size_t(y) * width + x] = 1;
        }
    }
  return t;
}

ShadowCheck check_stencil(const Scene& scene, const SceneGeometry& g, int light_index, const ShadowTruth& truth,
                          const std::vector<uint8_t>& counts, const std::vector<int32_t>& triangle,
                          const std::vector<glm::vec3>& position) {
  const Light& light = scene.lights[size_t(light_index)];
  const CameraMatrices cm = camera_matrices(scene.camera, scene.image.width, scene.image.height);
  ShadowCheck c;
  c.light = light_index;
  for (size_t p = 0; p < triangle.size(); ++p) {
    if (triangle[p] < 0) continue;
    ++c.visible;
    const DrawTriangle& t = g.triangles[size_t(triangle[p])];
    const glm::dvec3 a(glm::vec3(g.vertices[t.v[0]].position)), b(glm::vec3(g.vertices[t.v[1]].position)),
        cc(glm::vec3(g.vertices[t.v[2]].position));
    const glm::dvec3 n = glm::cross(b - a, cc - a), P(position[p]);
    const glm::dvec3 to_eye = cm.orthographic ? cm.ortho_view : scene.camera.eye - P;
    const glm::dvec3 to_light = light.type == LightType::Directional ? -light.direction : light.position - P;
    // The eye sees the side facing away from the light: z-fail counts the
    // point's own volume there unless its cap's tie is taken the other way
    // (gl_renderer.cpp), which these pixels check.
    c.unlit_side += !(glm::dot(n, to_eye) * glm::dot(n, to_light) > 0);
    if (truth.boundary[p]) {
      ++c.boundary;
      continue;
    }
    ++c.compared;
    c.in_shadow += truth.blocked[p] == 1;
    c.disagree += (counts[p] != 0) != (truth.blocked[p] == 1);
  }
  return c;
}

ReferenceFrame shadowed_reference(const Scene& scene, const SceneGeometry& geometry,
                                  const std::vector<ShadowTruth>& truths) {
  // The reference draws S_L = 1: render the ambient term and unshadowed lights
  // once, each shadowed light alone (no ambient, background or cue colour:
  // its s·I_L), and add the latter where the ray test says lit.
  Scene base = scene;
  base.lights.clear();
  for (const Light& l : scene.lights)
    if (!l.shadows) base.lights.push_back(l);
  ReferenceFrame r = render_reference(base, geometry);
  // Region bits (spot cones and flaps, reference/renderer.h) are per light of
  // the scene rendered: the shadowed lights' go after the base's, so that a
  // cone's edge still marks a discontinuity (only neighbours' differences count).
  int bit = int(base.lights.size());
  size_t k = 0;
  for (const Light& l : scene.lights) {
    if (!l.shadows) continue;
    Scene alone = scene;
    alone.lights = {l};
    alone.lights[0].shadows = false;
    alone.ambient = glm::dvec3(0);
    alone.image.background = glm::dvec3(0);
    if (alone.depth_cue) alone.depth_cue->color = glm::dvec3(0);
    const ReferenceFrame one = render_reference(alone, geometry);
    if (bit < 31)
      for (size_t p = 0; p < r.region.size(); ++p) r.region[p] |= (one.region[p] & 1u) << bit;
    ++bit;
    const ShadowTruth& truth = truths[k++];
    for (size_t p = 0; p < truth.blocked.size(); ++p)
      if (truth.blocked[p] == 0)
        for (int c = 0; c < 3; ++c) r.frame.linear.rgb[3 * p + c] += one.frame.linear.rgb[3 * p + c];
  }
  return r;
}

ReferenceComparison compare_with_shadowed_reference(const Scene& scene, const SceneGeometry& geometry,
                                                    const ReferenceFrame& reference, const Image& linear,
                                                    const std::vector<ShadowTruth>& truths) {
  ReferenceComparison r = compare_with_reference(scene, geometry, reference, linear);
  for (const ShadowTruth& t : truths)
    for (size_t p = 0; p < r.mask.size(); ++p) r.mask[p] |= t.boundary[p];
  r.comparison = compare_images(linear, reference.frame.linear, scene.image, r.mask);
  const auto k8 = encode_8bit(apply_mapping(linear, scene.image.mapping), scene.image.encoding);
  const auto r8 = encode_8bit(apply_mapping(reference.frame.linear, scene.image.mapping), scene.image.encoding);
  r.worst_smooth_8bit = 0;
  for (size_t i = 0; i < k8.size(); ++i)
    if (!r.mask[i / 3]) r.worst_smooth_8bit = std::max(r.worst_smooth_8bit, std::abs(int(k8[i]) - int(r8[i])));
  return r;
}

}  // namespace clshade::peer
