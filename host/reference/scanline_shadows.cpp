// The chapter's scan-line shadows, per receiving triangle
// (reference/scanline_shadows.h says what each step does and why).
#include "reference/scanline_shadows.h"

#include <algorithm>
#include <cmath>

namespace clshade::ref {

namespace {

constexpr int kMaxPolygon = 12;  // a triangle clipped by 2 planes (5) then 4 lines (9)
constexpr int kMaxGridSide = 256;

struct Polygon2 {
  glm::dvec2 v[kMaxPolygon];
  int n = 0;
};

struct Polygon3 {
  glm::dvec3 v[kMaxPolygon];
  double h[kMaxPolygon];
  int n = 0;
};

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// The edge function of a → b at q, positive to the left, computed from the
// lexicographically smaller end: two polygons sharing the edge (in opposite
// directions) get exactly negated values, so a point on it lies in at least
// one of them — no cracks between a mesh's shadow polygons.
double edge_value(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& q) {
  if (a.x < b.x || (a.x == b.x && a.y < b.y)) return cross2(b - a, q - a);
  return -cross2(a - b, q - b);
}

// Sutherland–Hodgman against h ≥ floor (keep_above) or h ≤ ceiling.
Polygon3 clip_height(const Polygon3& in, double bound, bool keep_above) {
  Polygon3 out;
  for (int k = 0; k < in.n; ++k) {
    const int next = (k + 1) % in.n;
    const double a = keep_above ? in.h[k] - bound : bound - in.h[k];
    const double b = keep_above ? in.h[next] - bound : bound - in.h[next];
    if (a >= 0) {
      out.v[out.n] = in.v[k];
      out.h[out.n++] = in.h[k];
    }
    if ((a >= 0) != (b >= 0)) {
      // Always from the inside vertex toward the outside one, so an edge
      // shared by two casters is cut at the same point.
      const int from = a >= 0 ? k : next, to = a >= 0 ? next : k;
      const double fa = a >= 0 ? a : b, fb = a >= 0 ? b : a;
      const double w = fa / (fa - fb);
      out.v[out.n] = in.v[from] + w * (in.v[to] - in.v[from]);
      out.h[out.n++] = bound;
    }
  }
  return out;
}

// Sutherland–Hodgman against one axis line of the rectangle: keep
// sign·(v[axis] − bound) ≥ 0.
Polygon2 clip_line(const Polygon2& in, int axis, double bound, double sign) {
  Polygon2 out;
  for (int k = 0; k < in.n; ++k) {
    const int next = (k + 1) % in.n;
    const double a = sign * (in.v[k][axis] - bound), b = sign * (in.v[next][axis] - bound);
    if (a >= 0) out.v[out.n++] = in.v[k];
    if ((a >= 0) != (b >= 0)) {
      const int from = a >= 0 ? k : next, to = a >= 0 ? next : k;
      const double fa = a >= 0 ? a : b, fb = a >= 0 ? b : a;
      glm::dvec2 p = in.v[from] + (fa / (fa - fb)) * (in.v[to] - in.v[from]);
      p[axis] = bound;
      out.v[out.n++] = p;
    }
  }
  return out;
}

// Clipping a caster that touches the receiver's plane at a vertex leaves
// two vertices a rounding error apart; the edge between them has no
// direction, and its edge function's sign is noise that put points inside
// the polygon outside it (a 21-level error on the armadillo). Consecutive
// vertices within `tolerance` of each other become one.
Polygon2 drop_repeated_vertices(const Polygon2& in, double tolerance) {
  Polygon2 out;
  out.n = 0;
  for (int k = 0; k < in.n; ++k) {
    const glm::dvec2& v = in.v[k];
    if (out.n > 0 && glm::length(v - out.v[out.n - 1]) <= tolerance) continue;
    out.v[out.n++] = v;
  }
  while (out.n > 1 && glm::length(out.v[out.n - 1] - out.v[0]) <= tolerance) --out.n;
  return out;
}

double signed_area(const Polygon2& p) {
  double a = 0;
  for (int k = 0; k < p.n; ++k) a += cross2(p.v[k], p.v[(k + 1) % p.n]);
  return a / 2;
}

}  // namespace

// One receiving triangle's shadow polygons in its plane's coordinates
// (origin, e1, e2), and the grid over them.
struct ScanlineShadows::Receiver {
  struct ShadowPolygon {
    uint32_t first = 0, count = 0;  // vertices in `points`, counter-clockwise
    glm::dvec2 lo, hi;
    uint32_t caster = 0;            // index into ShadowCasters::caster()
    bool near = false;              // the caster comes within ε of the plane or the light's height
  };
  bool by_rays = false;
  glm::dvec3 origin{0}, e1{0}, e2{0};
  glm::dvec2 lo{0}, hi{0};          // the receiver's rectangle, widened by ε
  int gx = 1, gy = 1;
  glm::dvec2 cell{1};
  std::vector<glm::dvec2> points;
  std::vector<ShadowPolygon> polygons;
  std::vector<uint8_t> covered;      // per cell
  std::vector<uint32_t> cell_first;  // per cell + 1, into cell_list
  std::vector<uint32_t> cell_list;

  glm::dvec2 to_plane(const glm::dvec3& X) const {
    const glm::dvec3 r = X - origin;
    return {glm::dot(r, e1), glm::dot(r, e2)};
  }
  bool inside(const ShadowPolygon& poly, const glm::dvec2& q) const {
    const glm::dvec2* v = &points[poly.first];
    for (uint32_t k = 0; k < poly.count; ++k) {
      const glm::dvec2& a = v[k];
      const glm::dvec2& b = v[(k + 1) % poly.count];
      if (edge_value(a, b, q) < 0) return false;
    }
    return true;
  }
  int cell_x(double x) const { return std::clamp(int((x - lo.x) / cell.x), 0, gx - 1); }
  int cell_y(double y) const { return std::clamp(int((y - lo.y) / cell.y), 0, gy - 1); }
};

ScanlineShadows::ScanlineShadows(const ShadowCasters& casters, const SceneGeometry& geometry, const Light& light)
    : casters_(casters), geometry_(geometry), light_(light), receivers_(geometry.triangles.size()) {}

ScanlineShadows::~ScanlineShadows() = default;

std::unique_ptr<ScanlineShadows::Receiver> ScanlineShadows::build(uint32_t triangle) {
  auto r = std::make_unique<Receiver>();
  ++stats_.receivers;
  const double eps = casters_.epsilon();
  const DrawTriangle& tri = geometry_.triangles[triangle];
  glm::dvec3 R[3];
  for (int k = 0; k < 3; ++k) R[k] = geometry_.vertices[tri.v[k]].position;
  glm::dvec3 n = glm::cross(R[1] - R[0], R[2] - R[0]);
  const double length = glm::length(n);
  const bool directional = light_.type == LightType::Directional;
  const glm::dvec3 L = directional ? -glm::normalize(light_.direction) : glm::dvec3(0);
  const glm::dvec3& Lp = light_.position;

  // The light's side of the plane: n is turned toward it. s: the light's
  // height over the plane (point, spot) or n·L (directional).
  double s = 0;
  if (length > 0) {
    n /= length;
    s = directional ? glm::dot(n, L) : glm::dot(n, Lp - R[0]);
    if (s < 0) {
      n = -n;
      s = -s;
    }
  }
  if (length == 0 || (directional ? s <= 1e-12 : s <= eps)) {
    r->by_rays = true;
    ++stats_.ray_receivers;
    return r;
  }

  r->origin = R[0];
  r->e1 = glm::normalize(R[1] - R[0]);
  r->e2 = glm::cross(n, r->e1);
  glm::dvec2 q[3];
  for (int k = 0; k < 3; ++k) q[k] = r->to_plane(R[k]);
  r->lo = glm::min(q[0], glm::min(q[1], q[2])) - eps;
  r->hi = glm::max(q[0], glm::max(q[1], q[2])) + eps;

  // The receiver's extent seen from the light: the cone (prism) through its
  // edges, widened by ε, and the slab between the plane and the light.
  std::vector<HalfSpace> region;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 &a = R[k], &b = R[(k + 1) % 3], &opposite = R[(k + 2) % 3];
    glm::dvec3 m = directional ? glm::cross(b - a, L) : glm::cross(a - Lp, b - Lp);
    if (glm::dot(m, opposite - a) < 0) m = -m;
    region.push_back({m, glm::dot(m, a) - glm::length(m) * eps});
  }
  const double plane = glm::dot(n, R[0]);
  region.push_back({n, plane});
  if (!directional) region.push_back({-n, -(plane + s - eps)});
  // The cone's box: the light and the receiver, widened by ε; for a
  // directional light the receiver's box swept toward the light.
  glm::dvec3 box_lo = glm::min(R[0], glm::min(R[1], R[2])) - eps;
  glm::dvec3 box_hi = glm::max(R[0], glm::max(R[1], R[2])) + eps;
  for (int a = 0; a < 3; ++a) {
    if (!directional) {
      box_lo[a] = std::min(box_lo[a], Lp[a] - eps);
      box_hi[a] = std::max(box_hi[a], Lp[a] + eps);
    } else if (L[a] > 0) {
      box_hi[a] = HUGE_VAL;
    } else if (L[a] < 0) {
      box_lo[a] = -HUGE_VAL;
    }
  }
  const std::vector<uint32_t> candidates = casters_.in_region(region, box_lo, box_hi);
  stats_.candidates += candidates.size();

  // Project each candidate (step 2 of the header).
  double area_sum = 0;
  for (uint32_t c : candidates) {
    const CasterTriangle& caster = casters_.caster(c);
    if (caster.triangle == triangle) continue;  // its own triangle never shadows it
    Polygon3 p;
    p.n = 3;
    double h_min = HUGE_VAL, h_max = -HUGE_VAL;
    for (int k = 0; k < 3; ++k) {
      p.v[k] = caster.vertex(k);
      p.h[k] = glm::dot(n, p.v[k]) - plane;
      h_min = std::min(h_min, p.h[k]);
      h_max = std::max(h_max, p.h[k]);
    }
    p = clip_height(p, 0, true);
    if (!directional) p = clip_height(p, s - eps, false);
    if (p.n < 3) continue;
    Polygon2 shadow;
    shadow.n = p.n;
    for (int k = 0; k < p.n; ++k) {
      const glm::dvec3 X = directional ? p.v[k] - L * (p.h[k] / s) : Lp + (p.v[k] - Lp) * (s / (s - p.h[k]));
      shadow.v[k] = r->to_plane(X);
    }
    shadow = clip_line(shadow, 0, r->lo.x, 1);
    shadow = clip_line(shadow, 0, r->hi.x, -1);
    shadow = clip_line(shadow, 1, r->lo.y, 1);
    shadow = clip_line(shadow, 1, r->hi.y, -1);
    shadow = drop_repeated_vertices(shadow, 1e-12 * glm::length(r->hi - r->lo));
    if (shadow.n < 3) continue;
    const double area = signed_area(shadow);
    if (area == 0) continue;  // seen edge-on from the light: no shadow (the ray test's zero determinant)
    if (area < 0) std::reverse(shadow.v, shadow.v + shadow.n);
    Receiver::ShadowPolygon poly;
    poly.first = uint32_t(r->points.size());
    poly.count = uint32_t(shadow.n);
    poly.lo = poly.hi = shadow.v[0];
    for (int k = 0; k < shadow.n; ++k) {
      r->points.push_back(shadow.v[k]);
      poly.lo = glm::min(poly.lo, shadow.v[k]);
      poly.hi = glm::max(poly.hi, shadow.v[k]);
    }
    poly.caster = c;
    poly.near = !(h_min > eps && (directional || h_max < s - eps));
    area_sum += (poly.hi.x - poly.lo.x) * (poly.hi.y - poly.lo.y);
    r->polygons.push_back(poly);
  }
  stats_.shadow_polygons += r->polygons.size();

  // The grid (step 3): about two cells per polygon, fewer where the polygons
  // overlap deeply, at most 256 a side, shaped like the rectangle.
  const glm::dvec2 size = r->hi - r->lo;
  const double depth = area_sum / (size.x * size.y);
  const double cells = std::clamp(2.0 * double(r->polygons.size()) / (1.0 + depth), 1.0,
                                  double(kMaxGridSide) * kMaxGridSide);
  r->gx = std::clamp(int(std::lround(std::sqrt(cells * size.x / size.y))), 1, kMaxGridSide);
  r->gy = std::clamp(int(std::lround(std::sqrt(cells * size.y / size.x))), 1, kMaxGridSide);
  r->cell = size / glm::dvec2(r->gx, r->gy);
  const size_t cell_count = size_t(r->gx) * r->gy;
  r->covered.assign(cell_count, 0);
  auto for_cells = [&](const Receiver::ShadowPolygon& poly, auto visit) {
    const int x0 = r->cell_x(poly.lo.x), x1 = r->cell_x(poly.hi.x);
    const int y0 = r->cell_y(poly.lo.y), y1 = r->cell_y(poly.hi.y);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(size_t(y) * r->gx + x, x, y);
  };
  for (const auto& poly : r->polygons) {
    if (poly.near) continue;
    for_cells(poly, [&](size_t cell, int x, int y) {
      if (r->covered[cell]) return;
      const glm::dvec2 c0 = r->lo + glm::dvec2(x, y) * r->cell, c1 = c0 + r->cell;
      if (r->inside(poly, c0) && r->inside(poly, {c1.x, c0.y}) && r->inside(poly, c1) &&
          r->inside(poly, {c0.x, c1.y}))
        r->covered[cell] = 1;
    });
  }
  r->cell_first.assign(cell_count + 1, 0);
  for (const auto& poly : r->polygons)
    for_cells(poly, [&](size_t cell, int, int) { r->cell_first[cell + 1] += !r->covered[cell]; });
  for (size_t k = 0; k < cell_count; ++k) r->cell_first[k + 1] += r->cell_first[k];
  r->cell_list.resize(r->cell_first[cell_count]);
  std::vector<uint32_t> fill(r->cell_first.begin(), r->cell_first.end() - 1);
  for (uint32_t k = 0; k < r->polygons.size(); ++k)
    for_cells(r->polygons[k], [&](size_t cell, int, int) {
      if (!r->covered[cell]) r->cell_list[fill[cell]++] = k;
    });
  return r;
}

bool ScanlineShadows::shadowed(uint32_t triangle, const glm::dvec3& P) {
  std::unique_ptr<Receiver>& slot = receivers_[triangle];
  if (!slot) slot = build(triangle);
  const Receiver& r = *slot;
  if (r.by_rays) return casters_.blocked(light_, P);
  const glm::dvec2 q = r.to_plane(P);
  const size_t cell = size_t(r.cell_y(q.y)) * r.gx + r.cell_x(q.x);
  if (r.covered[cell]) return true;
  const double eps = casters_.epsilon();
  for (uint32_t k = r.cell_first[cell]; k < r.cell_first[cell + 1]; ++k) {
    const Receiver::ShadowPolygon& poly = r.polygons[r.cell_list[k]];
    if (q.x < poly.lo.x || q.x > poly.hi.x || q.y < poly.lo.y || q.y > poly.hi.y) continue;
    if (!r.inside(poly, q)) continue;
    if (!poly.near) return true;
    // The exact definition's distance window, along the segment to the light.
    const CasterTriangle& caster = casters_.caster(poly.caster);
    const glm::dvec3 nc = glm::cross(caster.p[1] - caster.p[0], caster.p[2] - caster.p[0]);
    const ShadowSegment seg = shadow_segment(light_, P, eps);
    const double along = glm::dot(nc, seg.u);
    if (!seg.valid || along == 0) continue;
    const double t = glm::dot(nc, caster.p[0] - P) / along;
    if (t > eps && t < seg.t_max) return true;
  }
  return false;
}

}  // namespace clshade::ref
