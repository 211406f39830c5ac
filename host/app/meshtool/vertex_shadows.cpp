#include "app/meshtool/vertex_shadows.h"

#include "geometry/normals.h"
#include "geometry/polygon.h"
#include "geometry/scene_geometry.h"
#include "geometry/triangulate.h"
#include "reference/shadow_rays.h"

namespace clshade {

std::vector<uint64_t> vertex_shadow_masks(const Scene& scene, const PolyMesh& mesh, const VertexLayout& layout) {
  if (shadowed_light_count(scene) == 0) return {};
  // The mesh as one casting object, in its own coordinates (the tool lights it there).
  SceneGeometry g;
  g.vertices.reserve(mesh.n_vertices());
  for (OpenMesh::VertexHandle v : mesh.vertices()) {
    const PolyMesh::Point& p = mesh.point(v);
    g.vertices.push_back({glm::dvec3(p[0], p[1], p[2]), glm::dvec3(0, 0, 1), glm::dvec2(0)});
  }
  for (OpenMesh::FaceHandle f : mesh.faces()) {
    const std::vector<glm::dvec3> ring = face_ring(mesh, f);
    if (is_zero_area(ring, newell_vector(ring))) continue;
    std::vector<uint32_t> corners;
    for (OpenMesh::VertexHandle v : mesh.fv_range(f)) corners.push_back(uint32_t(v.idx()));
    for (const CornerTriangle& t : triangulate_polygon(ring))
      g.triangles.push_back({{corners[t[0]], corners[t[1]], corners[t[2]]}, 0u, uint32_t(f.idx())});
  }
  Scene casting = scene;
  casting.objects = {Object{}};  // casts_shadows by default
  g.objects.push_back({0, uint32_t(g.vertices.size()), 0, uint32_t(g.triangles.size()), 0, 0});
  const ref::ShadowCasters casters(casting, g);

  std::vector<uint64_t> masks(layout.size(), 0u);
  for (size_t v = 0; v < layout.size(); ++v) {
    const PolyMesh::Point& p = mesh.point(OpenMesh::VertexHandle(int(layout.source(v))));
    const glm::dvec3 P(p[0], p[1], p[2]);
    uint32_t bit = 0;
    for (const Light& light : scene.lights) {
      if (!light.shadows) continue;
      if (casters.blocked(light, P)) masks[v] |= uint64_t(1) << bit;
      ++bit;
    }
  }
  return masks;
}

}  // namespace clshade
