// Scenes built by hand in tests: one object of triangles appended straight to
// a Scene and its SceneGeometry, without a mesh file, as
// build_scene_geometry would lay it out (one polygon per triangle with its
// normal and centroid; vertex normals summed from the triangles).
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::testing {

// Appends `object` (its mesh is set to a placeholder primitive) with the
// triangles `tris` over `positions`; returns its index.
inline uint32_t append_triangle_object(Scene& scene, SceneGeometry& g, const std::vector<glm::dvec3>& positions,
                                       const std::vector<std::array<uint32_t, 3>>& tris, Object object) {
  object.mesh = Primitive{"test"};
  scene.objects.push_back(object);
  ObjectRange r;
  r.first_vertex = uint32_t(g.vertices.size());
  r.vertex_count = uint32_t(positions.size());
  r.first_triangle = uint32_t(g.triangles.size());
  r.triangle_count = uint32_t(tris.size());
  r.first_polygon = uint32_t(g.polygons.size());
  r.polygon_count = uint32_t(tris.size());
  const uint32_t index = uint32_t(g.objects.size());
  std::vector<glm::dvec3> normal(positions.size(), glm::dvec3(0));
  for (const auto& t : tris) {
    const glm::dvec3 n = glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]);
    for (uint32_t v : t) normal[v] += n;
    DrawTriangle dt;
    dt.v = {t[0] + r.first_vertex, t[1] + r.first_vertex, t[2] + r.first_vertex};
    dt.object = index;
    dt.polygon = uint32_t(g.polygons.size());
    g.triangles.push_back(dt);
    g.polygons.push_back({glm::normalize(n), (positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0, index});
  }
  for (size_t v = 0; v < positions.size(); ++v)
    g.vertices.push_back(
        {positions[v], glm::length(normal[v]) > 0 ? glm::normalize(normal[v]) : glm::dvec3(0, 0, 1)});
  g.objects.push_back(r);
  g.reports.push_back({});
  return index;
}

}  // namespace clshade::testing
