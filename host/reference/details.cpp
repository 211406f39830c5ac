#include "reference/details.h"

namespace clshade::ref {

namespace {
double edge(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}
}  // namespace

bool detail_triangle_contains(const DetailTriangle& t, const glm::dvec2& p) {
  const double e0 = edge(t.corner[0], t.corner[1], p), e1 = edge(t.corner[1], t.corner[2], p),
               e2 = edge(t.corner[2], t.corner[0], p);
  return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

int detail_at(const SceneGeometry& g, uint32_t polygon, const glm::dvec3& P) {
  if (g.polygon_detail_face.empty()) return -1;
  const int32_t index = g.polygon_detail_face[polygon];
  if (index < 0) return -1;
  const DetailFace& face = g.detail_faces[size_t(index)];
  const glm::dvec2 p = detail_plane_point(face, P);
  for (size_t k = face.triangles.size(); k-- > 0;)  // the later detail wins: look from the end
    if (detail_triangle_contains(face.triangles[k], p)) return int(face.triangles[k].detail);
  return -1;
}

}  // namespace clshade::ref
