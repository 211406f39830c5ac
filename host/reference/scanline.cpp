// The chapter's scan-line algorithm (Foley & van Dam §16.2, "Sombreado de
// Gouraud"), in double precision. For each pixel row ys the two edges it
// crosses give the values at the span's ends,
//
//   Ia = I1 − (I1 − I2)(y1 − ys)/(y1 − y2)      Ib = I1 − (I1 − I3)(y1 − ys)/(y1 − y3)
//
// and across the span each pixel xp gets
//
//   Ip = Ib − (Ib − Ia)(xb − xp)/(xb − xa).
//
// "I" here is every quantity that is linear in screen space: the barycentric
// weights (the chapter's interpolation, with its perspective distortion),
// weights/w and 1/w (whose quotient is the perspective-correct weights), and
// z_ndc (the depth under orthographic projection).
//
// Coverage (SPEC §1, the top-left rule): pixel (i, j) is sampled at its centre
// (i + 0.5, j + 0.5). A centre strictly inside the polygon is covered; one
// exactly on an edge only if that edge is a top edge (horizontal, polygon
// below) or a left edge. For a convex polygon scanned row by row this is the
// half-open rule: rows with ymin ≤ ys < ymax, and on each row the centres with
// xa ≤ xp < xb. Every edge crossing is computed from the edge's upper vertex,
// so two triangles sharing an edge compute the same bits for it and split its
// centres exactly.
#include "reference/scanline.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace clshade::ref {

namespace {

// ---------------------------------------------------------------- clipping --

// A vertex of the clipped polygon: clip-space position and the original
// triangle's barycentric weights at that point (SPEC §1: clip, never wrap).
struct ClipVertex {
  glm::dvec4 c;
  glm::dvec3 weights;
};
using ClipPolygon = std::vector<ClipVertex>;

// Signed distances to the two planes kept in z (OpenGL clip space): inside
// where ≥ 0. x and y are not clipped: spans are clamped to the viewport.
double near_distance(const glm::dvec4& c) { return c.z + c.w; }  // z ≥ −w
double far_distance(const glm::dvec4& c) { return c.w - c.z; }   // z ≤ w

// Where the edge from an inside vertex to an outside one meets the plane.
// Always measured from the inside vertex, so triangles sharing the edge get
// the same point.
ClipVertex plane_crossing(const ClipVertex& in, double d_in, const ClipVertex& out, double d_out) {
  const double t = d_in / (d_in - d_out);
  return {in.c + (out.c - in.c) * t, in.weights + (out.weights - in.weights) * t};
}

// Sutherland–Hodgman against one plane. Sets `cut` when a vertex was outside.
template <class Distance>
ClipPolygon clip_against(const ClipPolygon& polygon, Distance distance, bool& cut) {
  ClipPolygon result;
  const size_t n = polygon.size();
  for (size_t k = 0; k < n; ++k) {
    const ClipVertex& a = polygon[k];
    const ClipVertex& b = polygon[(k + 1) % n];
    const double da = distance(a.c), db = distance(b.c);
    if (da >= 0) result.push_back(a);
    else cut = true;
    if ((da >= 0) != (db >= 0))
      result.push_back(da >= 0 ? plane_crossing(a, da, b, db) : plane_crossing(b, db, a, da));
  }
  return result;
}

// ------------------------------------------------------------- projection --

// The values the chapter interpolates linearly on the screen.
struct Varyings {
  glm::dvec3 weights{0};         // screen-space barycentrics
  glm::dvec3 weights_over_w{0};  // weights / w
  double inv_w = 0;              // 1 / w
  double z_ndc = 0;
};

Varyings operator-(const Varyings& a, const Varyings& b) {
  return {a.weights - b.weights, a.weights_over_w - b.weights_over_w, a.inv_w - b.inv_w,
          a.z_ndc - b.z_ndc};
}
Varyings operator*(const Varyings& a, double s) {
  return {a.weights * s, a.weights_over_w * s, a.inv_w * s, a.z_ndc * s};
}
Varyings operator/(const Varyings& a, double s) {
  return {a.weights / s, a.weights_over_w / s, a.inv_w / s, a.z_ndc / s};
}

// The chapter's I = I1 − (I1 − I2)(y1 − ys)/(y1 − y2) along an edge, or
// Ib − (Ib − Ia)(xb − xp)/(xb − xa) across a span, evaluated as written:
// multiplying before dividing keeps an exactly representable result exact,
// which decides the ties of pixel centres lying on edges.
double chapter_interpolate(double I1, double I2, double num, double den) {
  return I1 - (I1 - I2) * num / den;
}
Varyings chapter_interpolate(const Varyings& I1, const Varyings& I2, double num, double den) {
  return I1 - (I1 - I2) * num / den;
}

struct ScreenVertex {
  double x, y;  // pixel coordinates, y down
  Varyings v;
};

// x_px = (x_ndc + 1)/2·W, y_px = (1 − y_ndc)/2·H (SPEC §1: row 0 at the top).
ScreenVertex project(const ClipVertex& cv, int width, int height) {
  const double inv_w = 1.0 / cv.c.w;
  ScreenVertex s;
  s.x = (cv.c.x * inv_w + 1.0) / 2.0 * width;
  s.y = (1.0 - cv.c.y * inv_w) / 2.0 * height;
  s.v.weights = cv.weights;
  s.v.weights_over_w = cv.weights * inv_w;
  s.v.inv_w = inv_w;
  s.v.z_ndc = cv.c.z * inv_w;
  return s;
}

bool finite(const ScreenVertex& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.v.inv_w) &&
         std::isfinite(s.v.z_ndc);
}

// Twice the signed screen area (shoelace); 0 for a degenerate polygon.
double doubled_area(const std::vector<ScreenVertex>& polygon) {
  double sum = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const ScreenVertex& a = polygon[k];
    const ScreenVertex& b = polygon[(k + 1) % polygon.size()];
    sum += a.x * b.y - b.x * a.y;
  }
  return sum;
}

// ------------------------------------------------------------ scan lines --

// The first k in [0, n] whose pixel centre k + 0.5 is ≥ x (n when none is).
// Clamping first keeps huge coordinates away from the integer conversion; the
// two loops correct a rounded x − 0.5.
int first_centre_at_or_after(double x, int n) {
  if (!(x > 0.5)) return 0;
  if (x > n - 0.5) return n;
  int k = int(std::ceil(x - 0.5));
  while (k + 0.5 < x) ++k;
  while (k > 0 && k - 0.5 >= x) --k;
  return k;
}

// One end of a span: where the row meets an edge, with the values there.
struct SpanEnd {
  double x = 0;
  Varyings v;
};

// The row ys meets edge (a, b) when top.y ≤ ys < bottom.y (half-open, so a
// vertex is met once by the edge below it and a bottom vertex not at all).
bool edge_crossing(const ScreenVertex& a, const ScreenVertex& b, double ys, SpanEnd& end) {
  if (a.y == b.y) return false;  // horizontal edges bound rows, not spans
  const ScreenVertex& top = a.y < b.y ? a : b;
  const ScreenVertex& bottom = a.y < b.y ? b : a;
  if (!(top.y <= ys && ys < bottom.y)) return false;
  end.x = chapter_interpolate(top.x, bottom.x, top.y - ys, top.y - bottom.y);
  end.v = chapter_interpolate(top.v, bottom.v, top.y - ys, top.y - bottom.y);
  return true;
}

// The span of row ys: the leftmost and rightmost crossings (a convex polygon
// has exactly two; taking the extremes keeps rounding from breaking that).
bool row_span(const std::vector<ScreenVertex>& polygon, double ys, SpanEnd& a, SpanEnd& b) {
  int crossings = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    SpanEnd end;
    if (!edge_crossing(polygon[k], polygon[(k + 1) % polygon.size()], ys, end)) continue;
    if (crossings == 0 || end.x < a.x) a = end;
    if (crossings == 0 || end.x > b.x) b = end;
    ++crossings;
  }
  return crossings >= 2;
}

Fragment make_fragment(int i, int j, const Varyings& I, bool clipped, const DepthConvention& dc) {
  Fragment f;
  f.i = i;
  f.j = j;
  f.screen_weights = I.weights;
  // Perspective correction: weights/w and 1/w are linear on the screen, their
  // quotient is the true barycentric of the surface point.
  f.perspective_weights = I.weights_over_w / I.inv_w;
  f.depth = dc.orthographic ? dc.near + (I.z_ndc + 1.0) / 2.0 * (dc.far - dc.near)
                            : 1.0 / I.inv_w;  // w = −z_view = dist
  f.clipped = clipped;
  return f;
}

void scan_span(int j, const SpanEnd& a, const SpanEnd& b, int width, bool clipped,
               const DepthConvention& dc, const std::function<void(const Fragment&)>& emit) {
  const int first = first_centre_at_or_after(a.x, width);
  const int end = first_centre_at_or_after(b.x, width);  // xp < xb: exclusive
  for (int i = first; i < end; ++i) {
    const double xp = i + 0.5;
    const Varyings Ip = chapter_interpolate(b.v, a.v, b.x - xp, b.x - a.x);
    emit(make_fragment(i, j, Ip, clipped, dc));
  }
}

}  // namespace

void scan_triangle(const glm::dvec4 clip[3], int width, int height,
                   const std::function<void(const Fragment&)>& emit, const DepthConvention& depth) {
  ClipPolygon polygon = {{clip[0], {1, 0, 0}}, {clip[1], {0, 1, 0}}, {clip[2], {0, 0, 1}}};
  bool clipped = false;
  polygon = clip_against(polygon, near_distance, clipped);
  polygon = clip_against(polygon, far_distance, clipped);
  if (polygon.size() < 3) return;  // wholly in front of near or beyond far

  std::vector<ScreenVertex> screen;
  for (const ClipVertex& cv : polygon) {
    // After the near clip w ≥ near > 0 (perspective) or w = 1 (orthographic);
    // anything else is a broken input, drawn as nothing.
    if (!(cv.c.w > 0)) return;
    screen.push_back(project(cv, width, height));
    if (!finite(screen.back())) return;
  }
  if (doubled_area(screen) == 0) return;  // degenerate: edge-on or collapsed

  double ymin = screen[0].y, ymax = screen[0].y;
  for (const ScreenVertex& s : screen) {
    ymin = std::min(ymin, s.y);
    ymax = std::max(ymax, s.y);
  }
  // Rows whose centre satisfies ymin ≤ ys < ymax, clamped to the viewport.
  const int row_end = first_centre_at_or_after(ymax, height);
  for (int j = first_centre_at_or_after(ymin, height); j < row_end; ++j) {
    SpanEnd a, b;
    if (row_span(screen, j + 0.5, a, b)) scan_span(j, a, b, width, clipped, depth, emit);
  }
}

}  // namespace clshade::ref
