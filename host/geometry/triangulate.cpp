// Polygon triangulation: fan for convex polygons, ear clipping otherwise. All
// decisions are made on a 2D projection that keeps the polygon counter-
// clockwise, so "left turn" means "convex corner" throughout.
// Cost: the fan is linear; ear clipping O(n²) as a rule and O(n³) for a
// self-intersecting polygon, which is why the mesh readers refuse faces of more
// than kMaxFaceCorners (geometry/prescan.h): 4096 random corners take 1.4 s.
#include "geometry/triangulate.h"

#include <cmath>
#include "geometry/polygon.h"

namespace clshade {
namespace {

using Ring2 = std::vector<glm::dvec2>;

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Drops the axis along which the normal is largest: exact (no rounding of the
// projected coordinates) and never degenerate for a polygon of non-zero area.
// One coordinate is negated when needed so the polygon turns counter-clockwise.
Ring2 project(const std::vector<glm::dvec3>& ring, const glm::dvec3& normal) {
  const glm::dvec3 a = glm::abs(normal);
  const int axis = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
  const double flip = normal[axis] < 0 ? -1.0 : 1.0;
  Ring2 out;
  out.reserve(ring.size());
  for (const glm::dvec3& p : ring) out.emplace_back(p[(axis + 1) % 3], flip * p[(axis + 2) % 3]);
  return out;
}

// Corner indices with repeats of the previous corner's position left out
// (cyclically: a last corner equal to the first goes too).
std::vector<uint32_t> distinct_corners(const std::vector<glm::dvec3>& ring) {
  std::vector<uint32_t> kept;
  for (uint32_t i = 0; i < ring.size(); ++i)
    if (kept.empty() || ring[i] != ring[kept.back()]) kept.push_back(i);
  while (kept.size() > 1 && ring[kept.back()] == ring[kept.front()]) kept.pop_back();
  return kept;
}

// Every turn left or straight ahead (a turn back is a spike), and the turns add
// up to one revolution (a pentagram turns left everywhere but twice around).
bool is_convex(const Ring2& q, const std::vector<uint32_t>& idx) {
  const size_t n = idx.size();
  double turning = 0;
  for (size_t k = 0; k < n; ++k) {
    const glm::dvec2 e1 = q[idx[k]] - q[idx[(k + n - 1) % n]];
    const glm::dvec2 e2 = q[idx[(k + 1) % n]] - q[idx[k]];
    const double cr = e1.x * e2.y - e1.y * e2.x, dt = glm::dot(e1, e2);
    if (cr < 0 || (cr == 0 && dt < 0)) return false;
    turning += std::atan2(cr, dt);
  }
  return turning < 3 * M_PI;
}

class Emitter {
 public:
  explicit Emitter(const std::vector<glm::dvec3>& ring) : ring_(ring) {}
  void emit(uint32_t a, uint32_t b, uint32_t c) {
    const std::vector<glm::dvec3> tri{ring_[a], ring_[b], ring_[c]};
    if (!is_zero_area(tri, newell_vector(tri))) out.push_back({a, b, c});
  }
  std::vector<CornerTriangle> out;

 private:
  const std::vector<glm::dvec3>& ring_;
};

// Is any remaining corner other than the ear's own (by position) inside or on
// the ear triangle (p, i, n)?
bool ear_blocked(const Ring2& q, const std::vector<uint32_t>& idx, uint32_t p, uint32_t i, uint32_t n) {
  for (uint32_t r : idx) {
    if (q[r] == q[p] || q[r] == q[i] || q[r] == q[n]) continue;
    if (cross2(q[p], q[i], q[r]) >= 0 && cross2(q[i], q[n], q[r]) >= 0 && cross2(q[n], q[p], q[r]) >= 0)
      return true;
  }
  return false;
}

// Picks the corner to clip next, searching from `start`: a collinear corner
// (removing it changes no area), else a true ear, else (a polygon no ear
// clipping can finish) the most convex corner. Returns -1 when no corner turns
// left at all: what is left has no positive area to cover.
long choose_corner(const Ring2& q, const std::vector<uint32_t>& idx, size_t start) {
  const size_t m = idx.size();
  long ear = -1, most_convex = -1;
  double best = 0;
  for (size_t s = 0; s < m; ++s) {
    const size_t k = (start + s) % m;
    const uint32_t p = idx[(k + m - 1) % m], i = idx[k], n = idx[(k + 1) % m];
    const double cr = cross2(q[p], q[i], q[n]);
    if (cr == 0) return long(k);
    if (cr > 0 && ear < 0 && !ear_blocked(q, idx, p, i, n)) ear = long(k);
    if (cr > best) best = cr, most_convex = long(k);
  }
  return ear >= 0 ? ear : most_convex;
}

void clip_ears(const Ring2& q, std::vector<uint32_t> idx, Emitter& out) {
  size_t cursor = 0;
  while (idx.size() > 3) {
    const long k = choose_corner(q, idx, cursor);
    if (k < 0) return;
    const size_t m = idx.size();
    const uint32_t p = idx[(k + m - 1) % m], i = idx[k], n = idx[(k + 1) % m];
    if (cross2(q[p], q[i], q[n]) > 0) out.emit(p, i, n);
    idx.erase(idx.begin() + k);
    cursor = size_t(k) % idx.size();  // go on from the corner after the clipped one
  }
  if (cross2(q[idx[0]], q[idx[1]], q[idx[2]]) > 0) out.emit(idx[0], idx[1], idx[2]);
}

}  // namespace

std::vector<CornerTriangle> triangulate_polygon(const std::vector<glm::dvec3>& ring) {
  Emitter out(ring);
  const std::vector<uint32_t> idx = distinct_corners(ring);
  if (idx.size() < 3) return {};
  const glm::dvec3 normal = newell_vector(ring);
  if (is_zero_area(ring, normal)) return {};
  if (idx.size() == 3) {
    out.emit(idx[0], idx[1], idx[2]);
    return out.out;
  }
  const Ring2 q = project(ring, normal);
  if (is_convex(q, idx)) {
    for (size_t k = 1; k + 1 < idx.size(); ++k) out.emit(idx[0], idx[k], idx[k + 1]);
  } else {
    clip_ears(q, idx, out);
  }
  return out.out;
}

}  // namespace clshade
