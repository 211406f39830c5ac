// The host reference backend against values computed by hand: each term of the
// illumination equation (SPEC §2), the scan-line rasterizer's coverage and
// interpolation (SPEC §1, §3), whole frames with closed forms, the output
// mapping and encoding, image files, and the comparison used by `check`.
//
// Geometry is built here as SceneGeometry directly (no mesh loader), so these
// tests depend only on the reference and the image stage.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <unistd.h>

#include "scene/camera.h"
#include "verify/compare.h"
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "image/image.h"
#include "image/image_io.h"
#include "reference/illumination.h"
#include "reference/renderer.h"
#include "reference/scanline.h"
#include "scene/scene.h"

using namespace clshade;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

namespace {

const double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------ scenes --

Light point_light(dvec3 position, dvec3 intensity = dvec3(1)) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.intensity = intensity;
  return l;
}

Light directional_light(dvec3 direction, dvec3 intensity = dvec3(1)) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(direction);
  l.intensity = intensity;
  return l;
}

Light spot_light(dvec3 position, dvec3 axis, double exponent) {
  Light l = point_light(position);
  l.type = LightType::Spot;
  l.direction = glm::normalize(axis);
  l.exponent = exponent;
  return l;
}

Material plain_material() {
  Material m;
  m.name = "test";
  m.ka = 0.2;
  m.kd = 0.6;
  m.ks = 0;
  m.n = 1;
  m.Od = dvec3(0.8, 0.5, 0.2);
  return m;
}

// A W×H image, eye on +z looking at the origin, one material.
Scene make_scene(int width, int height) {
  Scene s;
  s.image.width = width;
  s.image.height = height;
  s.image.background = dvec3(0.05, 0.1, 0.15);
  s.camera.eye = dvec3(0, 0, 5);
  s.camera.target = dvec3(0);
  s.camera.fovy = 40;
  s.camera.near = 0.1;
  s.camera.far = 100;
  s.ambient = dvec3(1, 0.9, 0.8);
  s.materials.push_back(plain_material());
  return s;
}

Object make_object(Shading shading, Cull cull = Cull::Back) {
  Object o;
  o.mesh = Primitive{"test"};
  o.material = 0;
  o.shading = shading;
  o.cull = cull;
  return o;
}

// ---------------------------------------------------------------- geometry --

using Tri = std::array<uint32_t, 3>;

// Appends an object's vertices and triangles; `polygon_of[t]` groups triangles
// into original polygons (one polygon per triangle when empty). Polygon
// normals are Newell's (the normalised sum of the fan's cross products, the
// same for a planar polygon) and centroids the vertex average.
void add_object(SceneGeometry& g, const std::vector<DrawVertex>& vertices, const std::vector<Tri>& tris,
                std::vector<uint32_t> polygon_of = {}) {
  if (polygon_of.empty())
    for (uint32_t t = 0; t < tris.size(); ++t) polygon_of.push_back(t);
  ObjectRange range;
  range.first_vertex = uint32_t(g.vertices.size());
  range.vertex_count = uint32_t(vertices.size());
  range.first_triangle = uint32_t(g.triangles.size());
  range.triangle_count = uint32_t(tris.size());
  range.first_polygon = uint32_t(g.polygons.size());
  const uint32_t object = uint32_t(g.objects.size());
  uint32_t polygons = 0;
  for (uint32_t p : polygon_of) polygons = std::max(polygons, p + 1);
  range.polygon_count = polygons;

  std::vector<dvec3> normal_sum(polygons, dvec3(0)), centroid_sum(polygons, dvec3(0));
  std::vector<std::map<uint32_t, int>> members(polygons);
  for (size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    const dvec3 a = vertices[tri[0]].position, b = vertices[tri[1]].position, c = vertices[tri[2]].position;
    normal_sum[polygon_of[t]] += glm::cross(b - a, c - a);
    for (uint32_t v : tri) members[polygon_of[t]][v] = 1;
    DrawTriangle dt;
    dt.v = {tri[0] + range.first_vertex, tri[1] + range.first_vertex, tri[2] + range.first_vertex};
    dt.object = object;
    dt.polygon = range.first_polygon + polygon_of[t];
    g.triangles.push_back(dt);
  }
  for (uint32_t p = 0; p < polygons; ++p) {
    DrawPolygon poly;
    poly.normal = glm::normalize(normal_sum[p]);
    for (const auto& [v, unused] : members[p]) centroid_sum[p] += vertices[v].position;
    poly.centroid = centroid_sum[p] / double(members[p].size());
    poly.object = object;
    g.polygons.push_back(poly);
  }
  for (const DrawVertex& v : vertices) g.vertices.push_back(v);
  g.objects.push_back(range);
  g.reports.push_back({});
}

// The square [−h, h]² at height z, facing +z (counter-clockwise seen from +z),
// two triangles of one polygon; `flip` winds it the other way and points its
// normals to −z.
void add_square(SceneGeometry& g, double h, double z, bool flip = false) {
  const dvec3 n(0, 0, flip ? -1 : 1);
  std::vector<DrawVertex> v = {{{-h, -h, z}, n}, {{h, -h, z}, n}, {{h, h, z}, n}, {{-h, h, z}, n}};
  std::vector<Tri> tris = flip ? std::vector<Tri>{{0, 2, 1}, {0, 3, 2}} : std::vector<Tri>{{0, 1, 2}, {0, 2, 3}};
  add_object(g, v, tris, {0, 0});
}

// The octahedron |x| + |y| + |z| = r, faces counter-clockwise from outside,
// smooth vertex normals (the vertex directions), rotated by `rotation`.
void add_octahedron(SceneGeometry& g, double r, const glm::dmat3& rotation = glm::dmat3(1)) {
  const dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<DrawVertex> v;
  for (const dvec3& a : axes) v.push_back({rotation * (r * a), rotation * a});
  std::vector<Tri> tris;
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        const uint32_t x = sx, y = 2 + sy, z = 4 + sz;
        // (+x, +y, +z) is counter-clockwise from outside; each sign flip mirrors it.
        if ((sx + sy + sz) % 2 == 0) tris.push_back({x, y, z});
        else tris.push_back({x, z, y});
      }
  add_object(g, v, tris);
}

glm::dmat3 rotation_xyz(double ax, double ay, double az) {
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay),
               cz = std::cos(az), sz = std::sin(az);
  const glm::dmat3 Rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);
  const glm::dmat3 Ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
  const glm::dmat3 Rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
  return Rz * Ry * Rx;
}

// ---------------------------------------------------- independent coverage --

// SPEC §1's rule written with edge functions, independently of the scan-line
// code: a centre is covered when it is strictly inside every edge, or exactly
// on an edge that is a left edge (interior to its right) or a top edge
// (horizontal, interior below, y down). Exact for dyadic coordinates.
bool top_left_covers(const dvec2 v[3], double px, double py) {
  const double area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
  if (area == 0) return false;
  const double s = area > 0 ? 1 : -1;
  for (int k = 0; k < 3; ++k) {
    const dvec2 a = v[k], b = v[(k + 1) % 3];
    const double e = s * ((b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x));
    const dvec2 inward = s * dvec2(-(b.y - a.y), b.x - a.x);
    const bool left = inward.x > 0, top = b.y == a.y && inward.y > 0;
    if (e < 0 || (e == 0 && !left && !top)) return false;
  }
  return true;
}

// Clip-space vertices (w = 1) for pixel coordinates: exact when W, H are
// powers of two and the coordinates dyadic.
void screen_to_clip(const dvec2 v[3], int W, int H, dvec4 clip[3]) {
  for (int k = 0; k < 3; ++k) clip[k] = dvec4(2 * v[k].x / W - 1, 1 - 2 * v[k].y / H, 0, 1);
}

// Emits per pixel for one triangle; fails the test on a pixel outside the
// viewport or emitted twice.
std::vector<int> scan_counts(const dvec4 clip[3], int W, int H,
                             const ref::DepthConvention& dc = {}) {
  std::vector<int> count(size_t(W) * H, 0);
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment& f) {
    EXPECT_TRUE(f.i >= 0 && f.i < W && f.j >= 0 && f.j < H) << f.i << "," << f.j;
    if (f.i < 0 || f.i >= W || f.j < 0 || f.j >= H) return;
    ++count[size_t(f.j) * W + f.i];
  }, dc);
  for (int c : count) EXPECT_LE(c, 1);
  return count;
}

std::vector<dvec4> clip_positions(const SceneGeometry& g, const CameraMatrices& m) {
  std::vector<dvec4> clip;
  for (const DrawVertex& v : g.vertices) clip.push_back(m.view_projection * dvec4(v.position, 1));
  return clip;
}

bool front_facing_world(const SceneGeometry& g, const DrawTriangle& t, const CameraMatrices& m) {
  const dvec3 a = g.vertices[t.v[0]].position, b = g.vertices[t.v[1]].position,
              c = g.vertices[t.v[2]].position;
  const dvec3 toward = m.orthographic ? m.ortho_view : m.eye - a;
  return glm::dot(glm::cross(b - a, c - a), toward) > 0;
}

// Coverage count per pixel over the mesh's triangles (front faces only when
// `cull`).
std::vector<int> mesh_coverage(const SceneGeometry& g, const CameraMatrices& m, int W, int H, bool cull) {
  const std::vector<dvec4> clip = clip_positions(g, m);
  std::vector<int> count(size_t(W) * H, 0);
  for (const DrawTriangle& t : g.triangles) {
    if (cull && !front_facing_world(g, t, m)) continue;
    const dvec4 c[3] = {clip[t.v[0]], clip[t.v[1]], clip[t.v[2]]};
    const std::vector<int> one = scan_counts(c, W, H);
    for (size_t p = 0; p < count.size(); ++p) count[p] += one[p];
  }
  return count;
}

// Min over the ray of |x| + |y| + |z| (convex, piecewise linear: its minimum
// is at a ray origin or where a coordinate crosses zero). < 1: the ray enters
// the unit octahedron.
double ray_octahedron_l1(const Ray& r) {
  auto l1 = [&](double t) {
    const dvec3 p = r.origin + t * r.direction;
    return std::abs(p.x) + std::abs(p.y) + std::abs(p.z);
  };
  double best = l1(0);
  for (int k = 0; k < 3; ++k)
    if (r.direction[k] != 0) {
      const double t = -r.origin[k] / r.direction[k];
      if (t > 0) best = std::min(best, l1(t));
    }
  return best;
}

// Ray–triangle intersection: distance along the (unit) ray and barycentrics.
struct Hit {
  bool hit = false;
  double t = 0;
  dvec3 bary{0};
};
Hit intersect(const Ray& r, const dvec3 P[3]) {
  Hit h;
  const dvec3 e1 = P[1] - P[0], e2 = P[2] - P[0];
  const dvec3 q = glm::cross(r.direction, e2);
  const double det = glm::dot(e1, q);
  if (det == 0) return h;
  const dvec3 s = r.origin - P[0];
  const double u = glm::dot(s, q) / det;
  const dvec3 qq = glm::cross(s, e1);
  const double v = glm::dot(r.direction, qq) / det;
  h.t = glm::dot(e2, qq) / det;
  h.bary = dvec3(1 - u - v, u, v);
  h.hit = true;
  return h;
}

double min_component(const dvec3& v) { return std::min(v.x, std::min(v.y, v.z)); }

dvec3 pixel(const Image& im, int i, int j) {
  const float* p = im.at(i, j);
  return dvec3(p[0], p[1], p[2]);
}

void expect_near3(const dvec3& a, const dvec3& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

}  // namespace

// ======================================================= illumination terms ==

TEST(Illumination, LightVectorPointAndDirectional) {
  const ref::LightVector lv = ref::light_vector(point_light({3, 4, 0}), dvec3(0));
  EXPECT_TRUE(lv.valid);
  EXPECT_DOUBLE_EQ(lv.d, 5);
  expect_near3(lv.L, {0.6, 0.8, 0}, 1e-15);

  // Directional: L points against the travel direction, d is infinite.
  const ref::LightVector dl = ref::light_vector(directional_light({0, -2, 0}), dvec3(7, 8, 9));
  EXPECT_TRUE(dl.valid);
  EXPECT_EQ(dl.d, kInf);
  expect_near3(dl.L, {0, 1, 0}, 0);

  // A light exactly at P has no direction.
  EXPECT_FALSE(ref::light_vector(point_light({1, 2, 3}), dvec3(1, 2, 3)).valid);
}

TEST(Illumination, AttenuationClosedForms) {
  Light l = point_light(dvec3(0));
  EXPECT_EQ(ref::attenuation_factor(l, 10), 1);  // default [1, 0, 0]
  l.attenuation = {0, 0, 1};                       // the chapter's 1/d²
  EXPECT_DOUBLE_EQ(ref::attenuation_factor(l, 2), 0.25);
  EXPECT_EQ(ref::attenuation_factor(l, 0.5), 1);  // 1/d² = 4, min(1, ·)
  EXPECT_EQ(ref::attenuation_factor(l, 0), 1);    // denominator 0 → 1
  l.attenuation = {1, 1, 1};
  EXPECT_DOUBLE_EQ(ref::attenuation_factor(l, 1), 1.0 / 3);
  EXPECT_DOUBLE_EQ(ref::attenuation_factor(l, 2), 1.0 / 7);
  l.attenuation = {0.5, 0, 0};
  EXPECT_EQ(ref::attenuation_factor(l, 3), 1);  // 1/0.5 = 2, clamped
  l.attenuation = {0, 0.25, 0};
  EXPECT_DOUBLE_EQ(ref::attenuation_factor(l, 8), 0.5);
  // A directional light never attenuates, whatever its coefficients.
  Light d = directional_light({0, -1, 0});
  d.attenuation = {0, 0, 1};
  EXPECT_EQ(ref::attenuation_factor(d, kInf), 1);
}

// The spot's cone boundary tested bit-exactly: L is built so that −L·L′ is
// exactly cos δ, one ulp above and one below.
TEST(Illumination, SpotConeBoundary) {
  Light s = spot_light(dvec3(0), {0, -1, 0}, 2);
  s.cutoff = 60;
  const double c = std::cos(glm::radians(60.0));
  const dvec3 P(0);  // not used by the cone (no flaps)
  auto L_with_cos = [](double cos_gamma) { return dvec3(std::sqrt(1 - cos_gamma * cos_gamma), cos_gamma, 0); };
  EXPECT_TRUE(ref::spot_admits(s, P, L_with_cos(c)));  // exactly at δ: inside
  EXPECT_DOUBLE_EQ(ref::spot_factor(s, P, L_with_cos(c)), c * c);
  EXPECT_TRUE(ref::spot_admits(s, P, L_with_cos(std::nextafter(c, 2.0))));
  EXPECT_GT(ref::spot_factor(s, P, L_with_cos(std::nextafter(c, 2.0))), 0.2);
  EXPECT_FALSE(ref::spot_admits(s, P, L_with_cos(std::nextafter(c, 0.0))));
  EXPECT_EQ(ref::spot_factor(s, P, L_with_cos(std::nextafter(c, 0.0))), 0);
  // On the axis: cos γ = 1.
  EXPECT_EQ(ref::spot_factor(s, P, {0, 1, 0}), 1);
}

TEST(Illumination, SpotWarnExponent) {
  Light s = spot_light(dvec3(0), {0, -1, 0}, 3);
  const dvec3 P(0);
  EXPECT_DOUBLE_EQ(ref::spot_factor(s, P, {std::sqrt(0.75), 0.5, 0}), 0.125);  // (cos 60°)^3
  EXPECT_EQ(ref::spot_factor(s, P, {1, 0, 0}), 0);                            // 90°: cos γ = 0
  EXPECT_EQ(ref::spot_factor(s, P, {0, -1, 0}), 0);                           // behind the reflector
  s.exponent = 0;  // x^0 = 1, even for max(cos γ, 0) = 0
  EXPECT_EQ(ref::spot_factor(s, P, {0, -1, 0}), 1);
  // Not a spot: factor 1.
  EXPECT_EQ(ref::spot_factor(point_light(dvec3(0)), P, {0, -1, 0}), 1);
}

TEST(Illumination, SpotFlapsInclusiveBounds) {
  Light s = spot_light(dvec3(0, 5, 0), {0, -1, 0}, 1);
  s.flaps.has[0] = true;
  s.flaps.lo[0] = -1;
  s.flaps.hi[0] = 2;
  const dvec3 L(0, 1, 0);  // straight up to the light: cos γ = 1
  EXPECT_EQ(ref::spot_factor(s, {-1, 0, 0}, L), 1);  // on lo: inside
  EXPECT_EQ(ref::spot_factor(s, {2, 0, 0}, L), 1);   // on hi: inside
  EXPECT_EQ(ref::spot_factor(s, {std::nextafter(2.0, 3.0), 0, 0}, L), 0);
  EXPECT_EQ(ref::spot_factor(s, {std::nextafter(-1.0, -2.0), 0, 0}, L), 0);
  EXPECT_EQ(ref::spot_factor(s, {0, 1e9, -1e9}, L), 1);  // y and z are open
  s.flaps.has[2] = true;
  s.flaps.lo[2] = 0;
  s.flaps.hi[2] = 0;
  EXPECT_EQ(ref::spot_factor(s, {0, 0, 0}, L), 1);
  EXPECT_EQ(ref::spot_factor(s, {0, 0, 1e-300}, L), 0);
  EXPECT_FALSE(ref::spot_admits(s, {0, 0, 1e-300}, L));
}

// Lambert: I = Ip·kd·Od·cos θ, no negative light.
TEST(Illumination, LambertAtKnownAngles) {
  Scene scene = make_scene(4, 4);
  scene.ambient = dvec3(0);
  Material m = plain_material();
  m.kd = 1;
  m.Od = dvec3(1);
  const dvec3 N(0, 0, 1), V(0, 0, 1), P(0);
  auto lit = [&](double degrees) {
    const double a = glm::radians(degrees);
    scene.lights = {directional_light(-dvec3(std::sin(a), 0, std::cos(a)))};
    return ref::illuminate(scene, m, P, N, V).x;
  };
  EXPECT_NEAR(lit(0), 1, 1e-15);
  EXPECT_NEAR(lit(60), 0.5, 1e-15);
  EXPECT_NEAR(lit(45), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(lit(90), 0, 1e-15);
  EXPECT_EQ(lit(120), 0);
}

// Phong's R·V and Blinn's N·H at one geometry: L at 45° from N in the xz
// plane, V = N. R = (s, 0, s) so R·V = cos 45°; H bisects L and V, N·H = cos 22.5°.
TEST(Illumination, PhongVersusBlinn) {
  const double s = std::sqrt(0.5);
  const dvec3 N(0, 0, 1), L(-s, 0, s), V(0, 0, 1);
  EXPECT_NEAR(ref::specular_factor(SpecularModel::Phong, N, L, V, 10), std::pow(s, 10), 1e-15);
  EXPECT_NEAR(ref::specular_factor(SpecularModel::Blinn, N, L, V, 10),
              std::pow(std::cos(glm::radians(22.5)), 10), 1e-14);
  // Phong's highlight is tighter than Blinn's at the same n: (N·H)^n ≠ (R·V)^n.
  EXPECT_LT(ref::specular_factor(SpecularModel::Phong, N, L, V, 10),
            ref::specular_factor(SpecularModel::Blinn, N, L, V, 10));
  // V along R: the peak.
  EXPECT_NEAR(ref::specular_factor(SpecularModel::Phong, N, L, {s, 0, s}, 50), 1, 1e-13);
}

TEST(Illumination, SpecularZeroCases) {
  const dvec3 N(0, 0, 1);
  // Light behind the surface: no highlight for either model, whatever V.
  EXPECT_EQ(ref::specular_factor(SpecularModel::Phong, N, {0, 0, -1}, {0, 0, -1}, 1), 0);
  EXPECT_EQ(ref::specular_factor(SpecularModel::Blinn, N, {1, 0, 0}, {1, 0, 0}, 1), 0);  // N·L = 0
  // Blinn with V = −L: |L + V| = 0.
  const dvec3 L = glm::normalize(dvec3(1, 0, 1));
  EXPECT_EQ(ref::specular_factor(SpecularModel::Blinn, N, L, -L, 1), 0);
  // R·V < 0 clamps to 0.
  EXPECT_EQ(ref::specular_factor(SpecularModel::Phong, N, L, {1, 0, 0}, 3), 0);  // R = (−s, 0, s)
}

TEST(Illumination, ExponentZeroIsOne) {
  EXPECT_EQ(ref::power(0, 0), 1);
  EXPECT_EQ(ref::power(0.3, 0), 1);
  EXPECT_EQ(ref::power(0, 2), 0);
  EXPECT_DOUBLE_EQ(ref::power(0.5, 3), 0.125);
  // n = 0: a constant highlight wherever N·L > 0, even where R·V ≤ 0.
  const dvec3 N(0, 0, 1), L = glm::normalize(dvec3(1, 0, 1));
  EXPECT_EQ(ref::specular_factor(SpecularModel::Phong, N, L, {1, 0, 0}, 0), 1);  // R·V < 0
  EXPECT_EQ(ref::specular_factor(SpecularModel::Blinn, N, L, {0, 0, 1}, 0), 1);
}

TEST(Illumination, LightAtThePointContributesNothing) {
  Scene scene = make_scene(4, 4);
  Material m = plain_material();
  m.ks = 1;
  const dvec3 P(1, 2, 3), N(0, 0, 1), V(0, 0, 1);
  scene.lights = {point_light(P, dvec3(5))};
  const dvec3 ambient = scene.ambient * m.ka * m.Od;
  expect_near3(ref::illuminate(scene, m, P, N, V), ambient, 0);
  scene.lights = {spot_light(P, {0, 0, -1}, 1)};
  expect_near3(ref::illuminate(scene, m, P, N, V), ambient, 0);
}

// The whole equation with coloured terms, two lights, summed by hand.
TEST(Illumination, FullEquationClosedForm) {
  Scene scene = make_scene(4, 4);
  scene.ambient = dvec3(0.2, 0.4, 0.6);
  Material m;
  m.ka = 0.5;
  m.kd = 0.7;
  m.ks = 0.3;
  m.n = 2;
  m.Od = dvec3(0.8, 0.5, 0.2);
  m.Os = dvec3(1, 0.9, 0.5);
  const dvec3 P(0), N(0, 0, 1), V(0, 0, 1);
  // Light 1: directional straight down onto the surface (N·L = 1, R·V = 1).
  // Light 2: point at (0, 3, 4), d = 5, attenuation 1/d² (1/25);
  //   L = (0, 0.6, 0.8): N·L = 0.8, R = 2·0.8·N − L = (0, −0.6, 0.8), R·V = 0.8.
  Light l2 = point_light({0, 3, 4}, dvec3(1, 2, 3));
  l2.attenuation = {0, 0, 1};
  scene.lights = {directional_light({0, 0, -1}, dvec3(0.5, 1, 1.5)), l2};
  const dvec3 expected = scene.ambient * m.ka * m.Od +
                         dvec3(0.5, 1, 1.5) * (m.kd * m.Od * 1.0 + m.ks * m.Os * 1.0) +
                         (1.0 / 25) * dvec3(1, 2, 3) * (m.kd * m.Od * 0.8 + m.ks * m.Os * 0.64);
  expect_near3(ref::illuminate(scene, m, P, N, V), expected, 1e-14);
  // Gouraud's split gives the same value: Od ⊙ D + Sp.
  const ref::GouraudTerms t = ref::gouraud_terms(scene, m, P, N, V);
  expect_near3(m.Od * t.D + t.Sp, expected, 1e-14);
  expect_near3(t.D, scene.ambient * m.ka + dvec3(0.5, 1, 1.5) * m.kd + (0.8 / 25) * dvec3(1, 2, 3) * m.kd,
               1e-14);
}

TEST(Illumination, DepthCue) {
  DepthCue dc;
  dc.front = 2;
  dc.back = 6;
  dc.s_front = 1;
  dc.s_back = 0.2;
  dc.color = dvec3(0.1, 0.2, 0.3);
  const dvec3 I(1, 0.5, 0);
  expect_near3(ref::apply_depth_cue(dc, I, 1), I, 0);      // dist ≤ df: sf = 1
  expect_near3(ref::apply_depth_cue(dc, I, 2), I, 0);
  expect_near3(ref::apply_depth_cue(dc, I, 6), 0.2 * I + 0.8 * dc.color, 1e-15);  // dist ≥ db: sb
  expect_near3(ref::apply_depth_cue(dc, I, 60), 0.2 * I + 0.8 * dc.color, 1e-15);
  expect_near3(ref::apply_depth_cue(dc, I, 4), 0.6 * I + 0.4 * dc.color, 1e-15);  // halfway
  // df = db: a step at df, no division.
  dc.front = dc.back = 3;
  expect_near3(ref::apply_depth_cue(dc, I, 3), I, 0);
  expect_near3(ref::apply_depth_cue(dc, I, std::nextafter(3.0, 4.0)), 0.2 * I + 0.8 * dc.color, 1e-15);
}

// ================================================================ scan line ==

// Random triangles on a half-pixel grid (so vertices and edges land exactly on
// pixel centres all the time), some reaching off screen: the scan-line
// coverage equals the edge-function top-left rule pixel for pixel.
TEST(ScanLine, MatchesTopLeftRuleOnExactTies) {
  const int W = 16, H = 16;
  std::mt19937 rng(1234);
  for (double step : {0.5, 0.25}) {
    std::uniform_int_distribution<int> coord(int(-4 / step), int(20 / step));
    for (int trial = 0; trial < 1500; ++trial) {
      dvec2 v[3];
      for (auto& p : v) p = dvec2(coord(rng) * step, coord(rng) * step);
      if (trial % 5 == 0) v[2].y = v[1].y;  // plenty of horizontal edges
      if (trial % 7 == 0) v[2].x = v[0].x;  // and vertical ones
      dvec4 clip[3];
      screen_to_clip(v, W, H, clip);
      const std::vector<int> count = scan_counts(clip, W, H);
      for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i)
          ASSERT_EQ(count[size_t(j) * W + i], top_left_covers(v, i + 0.5, j + 0.5) ? 1 : 0)
              << "pixel " << i << "," << j << " triangle (" << v[0].x << "," << v[0].y << ") ("
              << v[1].x << "," << v[1].y << ") (" << v[2].x << "," << v[2].y << ")";
    }
  }
}

// A grid of quads with every vertex on a pixel centre, split along alternating
// diagonals: every centre in the half-open region [x0, x1) × [y0, y1) is
// covered exactly once, the rest never.
TEST(ScanLine, SharedEdgesThroughPixelCentres) {
  const int W = 32, H = 32;
  std::vector<int> count(size_t(W) * H, 0);
  const double x0 = 3.5, y0 = 4.5, cell = 4;  // 6 × 5 cells
  const int cols = 6, rows = 5;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const dvec2 a(x0 + c * cell, y0 + r * cell), b = a + dvec2(cell, 0), d = a + dvec2(0, cell),
                  e = a + dvec2(cell, cell);
      std::vector<std::array<dvec2, 3>> tris;
      if ((r + c) % 2) tris = {{a, b, e}, {a, e, d}};
      else tris = {{a, b, d}, {b, e, d}};
      for (auto& t : tris) {
        dvec4 clip[3];
        screen_to_clip(t.data(), W, H, clip);
        const std::vector<int> one = scan_counts(clip, W, H);
        for (size_t p = 0; p < count.size(); ++p) count[p] += one[p];
      }
    }
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const bool inside = i + 0.5 >= x0 && i + 0.5 < x0 + cols * cell && j + 0.5 >= y0 &&
                          j + 0.5 < y0 + rows * cell;
      EXPECT_EQ(count[size_t(j) * W + i], inside ? 1 : 0) << i << "," << j;
    }
}

// Near ties with inexact coordinates: an edge aimed through a pixel centre
// (within rounding) shared by two triangles, traversed in opposite directions
// as in a mesh. Whichever side rounding puts the centre on, exactly one of
// the two covers it, because both compute the edge from the same end.
TEST(ScanLine, SharedEdgeNearTiesAreSplitExactly) {
  const int W = 24, H = 20;  // not powers of two: the projection rounds too
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 3000; ++trial) {
    const dvec2 C(4 + int(u(rng) * 16) + 0.5, 4 + int(u(rng) * 12) + 0.5);
    const dvec2 A(u(rng) * W, u(rng) * H);
    const dvec2 B = A + (1.5 + 2 * u(rng)) * (C - A);
    const dvec2 side = 3.0 * glm::normalize(dvec2(-(B - A).y, (B - A).x));
    const dvec2 mid = 0.5 * (A + B);
    const dvec2 t1[3] = {A, B, mid + side}, t2[3] = {B, A, mid - side};
    dvec4 c1[3], c2[3];
    screen_to_clip(t1, W, H, c1);
    screen_to_clip(t2, W, H, c2);
    const std::vector<int> n1 = scan_counts(c1, W, H), n2 = scan_counts(c2, W, H);
    const size_t p = size_t(C.y) * W + size_t(C.x);
    ASSERT_EQ(n1[p] + n2[p], 1) << "trial " << trial;
    for (size_t q = 0; q < n1.size(); ++q) ASSERT_LE(n1[q] + n2[q], 1) << "trial " << trial;
  }
}

// A closed octahedron seen in perspective: with culling off each pixel inside
// the silhouette is covered exactly twice (front and back), outside never;
// with culling exactly once. The first view puts a vertex on a pixel centre
// and edges along a pixel-centre row and column (odd image size, axis-aligned);
// the second is a generic rotation.
TEST(ScanLine, ClosedMeshCoveredExactlyOnce) {
  for (int view = 0; view < 2; ++view) {
    const int W = view ? 64 : 41, H = view ? 48 : 41;
    SceneGeometry g;
    const glm::dmat3 R = view ? rotation_xyz(0.3, 0.7, 0.2) : glm::dmat3(1);
    add_octahedron(g, 1.0, R);
    Scene scene = make_scene(W, H);
    const CameraMatrices m = camera_matrices(scene.camera, W, H);
    const std::vector<int> both = mesh_coverage(g, m, W, H, false);
    const std::vector<int> front = mesh_coverage(g, m, W, H, true);
    int inside = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        const size_t p = size_t(j) * W + i;
        EXPECT_TRUE(both[p] == 0 || both[p] == 2) << "view " << view << " pixel " << i << "," << j;
        EXPECT_EQ(front[p] * 2, both[p]) << "view " << view << " pixel " << i << "," << j;
        // The silhouette from an exact ray test (in object space), with a margin.
        Ray ray = camera_ray(m, pixel_ndc(i, j, W, H));
        ray.origin = glm::transpose(R) * ray.origin;
        ray.direction = glm::transpose(R) * ray.direction;
        const double l1 = ray_octahedron_l1(ray);
        if (l1 < 1 - 1e-6) EXPECT_EQ(front[p], 1) << i << "," << j;
        if (l1 > 1 + 1e-6) EXPECT_EQ(front[p], 0) << i << "," << j;
        inside += front[p];
      }
    EXPECT_GT(inside, W * H / 20);
    if (view == 0) EXPECT_EQ(front[size_t(H / 2) * W + W / 2], 1);  // the vertex pixel
  }
}

// A triangle through the near plane (one vertex behind the eye): clipped, not
// wrapped. Every fragment is in the viewport, in front of the near plane, and
// its perspective weights and depth are those of the ray's hit point.
TEST(ScanLine, TriangleThroughNearPlane) {
  const int W = 64, H = 48;
  Scene scene = make_scene(W, H);
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const dvec3 P[3] = {{-1, -1, 0}, {1.5, -0.5, 0}, {0.2, 0.4, 9}};  // eye at z = 5
  dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
  ASSERT_LT(clip[2].w, 0);  // behind the eye
  std::vector<int> count(size_t(W) * H, 0);
  int fragments = 0;
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment& f) {
    ASSERT_TRUE(f.i >= 0 && f.i < W && f.j >= 0 && f.j < H);
    ++count[size_t(f.j) * W + f.i];
    ++fragments;
    EXPECT_TRUE(f.clipped);
    EXPECT_GE(f.depth, scene.camera.near * (1 - 1e-12));
    const Hit h = intersect(camera_ray(m, pixel_ndc(f.i, f.j, W, H)), P);
    ASSERT_TRUE(h.hit);
    expect_near3(f.perspective_weights, h.bary, 1e-9, "weights");
    EXPECT_NEAR(f.perspective_weights.x + f.perspective_weights.y + f.perspective_weights.z, 1, 1e-12);
    // dist = −z_view of the hit point.
    const dvec3 hit = m.eye + h.t * camera_ray(m, pixel_ndc(f.i, f.j, W, H)).direction;
    EXPECT_NEAR(f.depth, -(m.view * dvec4(hit, 1)).z, 1e-9 * f.depth);
  });
  EXPECT_GT(fragments, 100);
  // Coverage agrees with the ray test wherever the answer is clear.
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Ray r = camera_ray(m, pixel_ndc(i, j, W, H));
      const Hit h = intersect(r, P);
      const double dist = -(m.view * dvec4(r.origin + h.t * r.direction, 1)).z;
      const bool in = h.hit && h.t > 0 && min_component(h.bary) > 1e-6 && dist > scene.camera.near + 1e-6;
      const bool out = !h.hit || h.t < 0 || min_component(h.bary) < -1e-6 || dist < scene.camera.near - 1e-6;
      if (in) EXPECT_EQ(count[size_t(j) * W + i], 1) << i << "," << j;
      if (out) EXPECT_EQ(count[size_t(j) * W + i], 0) << i << "," << j;
    }
}

TEST(ScanLine, TriangleBehindTheEyeDrawsNothing) {
  const int W = 32, H = 32;
  const CameraMatrices m = camera_matrices(make_scene(W, H).camera, W, H);
  // Behind the eye (z > 5), and a mirror image of a visible triangle that a
  // wrapping rasterizer would draw.
  const dvec3 P[3] = {{-1, -1, 8}, {1, -1, 8}, {0, 1, 8}};
  dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
  int fragments = 0;
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment&) { ++fragments; });
  EXPECT_EQ(fragments, 0);
  // Between the eye and the near plane: nothing either.
  const dvec3 Q[3] = {{-1, -1, 4.95}, {1, -1, 4.95}, {0, 1, 4.95}};
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(Q[k], 1);
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment&) { ++fragments; });
  EXPECT_EQ(fragments, 0);
}

// A vertex a hair past the near plane projects millions of pixels away: the
// spans are clamped to the viewport (this finishes at once) and the coverage
// is still right.
TEST(ScanLine, HugeProjectedCoordinates) {
  const int W = 64, H = 48;
  Scene scene = make_scene(W, H);
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const double z = 5 - scene.camera.near - 1e-9;
  const dvec3 P[3] = {{-1, -1, 0}, {1, -1, 0}, {300, 400, z}};
  dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
  ASSERT_GT(std::abs(clip[2].x / clip[2].w) * W, 1e5);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<int> count = scan_counts(clip, W, H);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const Ray r = camera_ray(m, pixel_ndc(i, j, W, H));
      const Hit h = intersect(r, P);
      const bool in = h.hit && h.t > 0 && min_component(h.bary) > 1e-6;
      const bool out = !h.hit || h.t < 0 || min_component(h.bary) < -1e-6;
      if (in) EXPECT_EQ(count[size_t(j) * W + i], 1) << i << "," << j;
      if (out) EXPECT_EQ(count[size_t(j) * W + i], 0) << i << "," << j;
    }
}

TEST(ScanLine, FarPlaneClips) {
  const int W = 32, H = 32;
  Scene scene = make_scene(W, H);
  scene.camera.far = 10;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const dvec3 P[3] = {{-2, -1, 0}, {2, -1, 0}, {0, 0, -30}};  // reaches 35 from the eye
  dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
  int fragments = 0;
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment& f) {
    ++fragments;
    EXPECT_TRUE(f.clipped);
    EXPECT_LE(f.depth, scene.camera.far * (1 + 1e-12));
  });
  EXPECT_GT(fragments, 10);
}

// Slivers: one that is exact in binary (checked against the rule pixel for
// pixel), one far thinner than a pixel, and a degenerate one.
TEST(ScanLine, Slivers) {
  const int W = 16, H = 16;
  const dvec2 thin[3] = {{0.5, 0.5}, {15.5, 8.5}, {15.5, 8.5 + 1.0 / 64}};
  dvec4 clip[3];
  screen_to_clip(thin, W, H, clip);
  std::vector<int> count = scan_counts(clip, W, H);
  int covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      EXPECT_EQ(count[size_t(j) * W + i], top_left_covers(thin, i + 0.5, j + 0.5) ? 1 : 0) << i << "," << j;
      covered += count[size_t(j) * W + i];
    }
  EXPECT_LE(covered, 2);

  const dvec2 hair[3] = {{0.3, 0.2}, {15.7, 15.1}, {15.7 + 1e-9, 15.1}};
  screen_to_clip(hair, W, H, clip);
  covered = 0;
  for (int c : scan_counts(clip, W, H)) covered += c;
  EXPECT_LE(covered, 1);

  const dvec2 line[3] = {{0.5, 0.5}, {8.5, 8.5}, {12.5, 12.5}};  // collinear
  screen_to_clip(line, W, H, clip);
  covered = 0;
  for (int c : scan_counts(clip, W, H)) covered += c;
  EXPECT_EQ(covered, 0);
}

// The chapter's distortion: on a slanted triangle the screen-space (affine)
// weights differ from the perspective-correct ones; on a camera-facing one
// (equal w) they agree.
TEST(ScanLine, ScreenVersusPerspectiveWeights) {
  const int W = 64, H = 64;
  const CameraMatrices m = camera_matrices(make_scene(W, H).camera, W, H);
  auto max_difference = [&](const dvec3 P[3]) {
    dvec4 clip[3];
    for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
    double worst = 0;
    int fragments = 0;
    ref::scan_triangle(clip, W, H, [&](const ref::Fragment& f) {
      ++fragments;
      EXPECT_FALSE(f.clipped);
      EXPECT_NEAR(f.screen_weights.x + f.screen_weights.y + f.screen_weights.z, 1, 1e-12);
      worst = std::max(worst, glm::length(f.screen_weights - f.perspective_weights));
    });
    EXPECT_GT(fragments, 100);
    return worst;
  };
  const dvec3 facing[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  EXPECT_LT(max_difference(facing), 1e-12);
  const dvec3 slanted[3] = {{-1, -1, 2}, {1, -1, 2}, {0, 1, -6}};
  EXPECT_GT(max_difference(slanted), 0.05);
}

TEST(ScanLine, OrthographicDepthIsViewDistance) {
  const int W = 32, H = 32;
  Scene scene = make_scene(W, H);
  scene.camera.projection = Projection::Orthographic;
  scene.camera.height = 3;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const dvec3 P[3] = {{-1, -1, 0}, {1, -1, 2}, {0, 1, -1}};  // view distances 5, 3, 6
  dvec4 clip[3];
  for (int k = 0; k < 3; ++k) clip[k] = m.view_projection * dvec4(P[k], 1);
  const ref::DepthConvention dc{true, scene.camera.near, scene.camera.far};
  int fragments = 0;
  ref::scan_triangle(clip, W, H, [&](const ref::Fragment& f) {
    ++fragments;
    const dvec3 w = f.perspective_weights;
    expect_near3(w, f.screen_weights, 1e-12);  // w = 1: no perspective
    EXPECT_NEAR(f.depth, 5 * w.x + 3 * w.y + 6 * w.z, 1e-9);
  }, dc);
  EXPECT_GT(fragments, 30);
}

// ============================================================= whole frames ==

namespace {

// The square [−1, 1]² at z = 0 facing the eye, under a directional light
// along the view axis (N·L = 1 and, at every point, R = N).
struct SquareFrame {
  Scene scene = make_scene(48, 32);
  SceneGeometry geometry;
  SquareFrame(Shading shading, Cull cull = Cull::Back, bool flip = false) {
    scene.lights = {directional_light({0, 0, -1}, dvec3(0.9, 0.8, 0.7))};
    scene.objects = {make_object(shading, cull)};
    add_square(geometry, 1, 0, flip);
  }
  dvec3 closed_form() const {
    const Material& m = scene.materials[0];
    return scene.ambient * m.ka * m.Od + scene.lights[0].intensity * m.kd * m.Od;
  }
};

int count_covered(const ReferenceFrame& f) {
  int n = 0;
  for (int32_t t : f.triangle) n += t >= 0;
  return n;
}

// Every pixel: the closed form where covered, the background elsewhere.
void expect_uniform(const ReferenceFrame& f, const Scene& scene, const dvec3& inside, double tol) {
  const Image& im = f.frame.linear;
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const bool covered = f.triangle[size_t(j) * im.width + i] >= 0;
      const std::string where = std::to_string(i) + "," + std::to_string(j);
      if (covered) {
        expect_near3(pixel(im, i, j), inside, tol, where);
      } else {
        // The image holds floats: the background is exactly its float value.
        // (Compared as floats: GCC 12.2 -O2 folds a paired double→float→double
        // round trip away, see the report.)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(im.at(i, j)[c], float(scene.image.background[c])) << where;
      }
    }
}

}  // namespace

TEST(ReferenceFrame, FlatSquareClosedFormInEveryModel) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    SquareFrame s(shading);
    const ReferenceFrame f = render_reference(s.scene, s.geometry);
    ASSERT_EQ(f.frame.linear.width, 48);
    ASSERT_EQ(f.triangle.size(), size_t(48 * 32));
    // The square spans 2/(2·5·tan 20°) of the height: ≈ 0.549 · 32 rows.
    const double side = 32 * 2 / (2 * 5 * std::tan(glm::radians(20.0)));
    EXPECT_NEAR(count_covered(f), side * side, 2 * 2 * side + 4);
    expect_uniform(f, s.scene, s.closed_form(), 1e-6);
    EXPECT_FALSE(f.frame.passes.empty());
  }
}

// Flat with a highlight: the centroid is on the axis, V = L = N, R·V = 1, so
// the constant colour is ka·Ia·Od + Ip(kd·Od + ks·Os).
TEST(ReferenceFrame, FlatSquareWithHighlight) {
  SquareFrame s(Shading::Flat);
  Material& m = s.scene.materials[0];
  m.ks = 0.4;
  m.n = 30;
  m.Os = dvec3(1, 0.5, 1);
  const ReferenceFrame f = render_reference(s.scene, s.geometry);
  expect_uniform(f, s.scene, s.closed_form() + s.scene.lights[0].intensity * m.ks * m.Os, 1e-6);
}

TEST(ReferenceFrame, OrthographicSquare) {
  SquareFrame s(Shading::Phong);
  s.scene.camera.projection = Projection::Orthographic;
  s.scene.camera.height = 4;
  s.scene.materials[0].ks = 0.5;  // V = ortho_view = L everywhere: constant highlight
  const ReferenceFrame f = render_reference(s.scene, s.geometry);
  // 2 of 4 world units tall: half the rows, and 2/(4·1.5) of the columns.
  EXPECT_EQ(count_covered(f), 16 * 16);
  const Material& m = s.scene.materials[0];
  expect_uniform(f, s.scene, s.closed_form() + s.scene.lights[0].intensity * m.ks * m.Os, 1e-6);
}

TEST(ReferenceFrame, BackFaceCulledOrLitTwoSided) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    SquareFrame culled(shading, Cull::Back, /*flip=*/true);
    EXPECT_EQ(count_covered(render_reference(culled.scene, culled.geometry)), 0);
    // Two-sided: the back face is lit with its normals (−z) negated (+z).
    SquareFrame two_sided(shading, Cull::None, /*flip=*/true);
    const ReferenceFrame f = render_reference(two_sided.scene, two_sided.geometry);
    EXPECT_GT(count_covered(f), 200);
    expect_uniform(f, two_sided.scene, two_sided.closed_form(), 1e-6);
  }
}

TEST(ReferenceFrame, NearestWinsAndTiesGoToTheLowerIndex) {
  Scene scene = make_scene(32, 32);
  scene.lights = {directional_light({0, 0, -1})};
  scene.materials.push_back(plain_material());
  scene.materials[1].Od = dvec3(0, 1, 0);
  scene.objects = {make_object(Shading::Phong), make_object(Shading::Phong), make_object(Shading::Phong)};
  scene.objects[1].material = 1;
  SceneGeometry g;
  add_square(g, 1, -1);    // object 0: behind
  add_square(g, 0.5, 0);   // object 1: in front
  add_square(g, 0.5, 0);   // object 2: exactly coincides with object 1
  const ReferenceFrame f = render_reference(scene, g);
  std::map<uint32_t, int> pixels_of;
  for (int32_t t : f.triangle)
    if (t >= 0) ++pixels_of[g.triangles[size_t(t)].object];
  EXPECT_GT(pixels_of[0], 0);   // the rim of the larger square
  EXPECT_GT(pixels_of[1], 0);
  EXPECT_EQ(pixels_of[2], 0);   // every tie lost to object 1
  // The centre shows object 1's material.
  const dvec3 centre = pixel(f.frame.linear, 16, 16);
  EXPECT_NEAR(centre.x, 0, 1e-7);
  EXPECT_GT(centre.y, 0.5);
}

TEST(ReferenceFrame, NothingBeyondTheFarPlane) {
  SquareFrame s(Shading::Phong);
  s.scene.camera.far = 4.5;  // the square is at distance 5
  EXPECT_EQ(count_covered(render_reference(s.scene, s.geometry)), 0);
}

TEST(ReferenceFrame, DepthCueAtThePixelsDistance) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    SquareFrame s(shading);
    DepthCue dc;
    dc.front = 4;
    dc.back = 6;
    dc.s_front = 1;
    dc.s_back = 0;
    dc.color = dvec3(0.1, 0.2, 0.3);
    s.scene.depth_cue = dc;
    // The square is at dist 5 everywhere (z_view = −5): s = 0.5.
    ReferenceFrame f = render_reference(s.scene, s.geometry);
    expect_uniform(f, s.scene, 0.5 * s.closed_form() + 0.5 * dc.color, 1e-6);
    for (uint32_t r : f.region) EXPECT_EQ(r, 0u);
    // A step (df = db) in front of the square: s = sb = 0, region bit 31.
    dc.front = dc.back = 4.5;
    s.scene.depth_cue = dc;
    f = render_reference(s.scene, s.geometry);
    expect_uniform(f, s.scene, dc.color, 1e-6);
    for (size_t p = 0; p < f.region.size(); ++p) EXPECT_EQ(f.region[p], f.triangle[p] >= 0 ? 1u << 31 : 0u);
  }
}

// Gouraud and Phong agree at a vertex (both evaluate the equation there) and
// differ elsewhere on a curved surface with a highlight. The octahedron's
// front vertex projects onto the centre of the middle pixel (odd size).
TEST(ReferenceFrame, GouraudEqualsPhongAtAVertexPixel) {
  const int W = 41, H = 41;
  Image images[2];
  for (int k = 0; k < 2; ++k) {
    Scene scene = make_scene(W, H);
    scene.materials[0].ks = 0.6;
    scene.materials[0].n = 20;
    scene.lights = {point_light({1, 2, 5})};
    scene.objects = {make_object(k ? Shading::Phong : Shading::Gouraud)};
    SceneGeometry g;
    add_octahedron(g, 1);
    images[k] = render_reference(scene, g).frame.linear;
  }
  expect_near3(pixel(images[0], W / 2, H / 2), pixel(images[1], W / 2, H / 2), 1e-6);
  double worst = 0;
  for (size_t k = 0; k < images[0].rgb.size(); ++k)
    worst = std::max(worst, double(std::abs(images[0].rgb[k] - images[1].rgb[k])));
  EXPECT_GT(worst, 0.02);
}

// Gouraud with "screen" interpolation shows the chapter's distortion on a
// slanted quad and none on a camera-facing one.
TEST(ReferenceFrame, GouraudScreenVersusPerspective) {
  for (bool slanted : {false, true}) {
    Image images[2];
    for (int k = 0; k < 2; ++k) {
      Scene scene = make_scene(48, 48);
      Light l = point_light({-1.5, 1.5, 1}, dvec3(10));  // near one corner: strongly varying D
      l.attenuation = {0, 0, 1};
      scene.lights = {l};
      scene.objects = {make_object(Shading::Gouraud)};
      scene.objects[0].interpolation = k ? Interpolation::Screen : Interpolation::Perspective;
      SceneGeometry g;
      const dvec3 n = glm::normalize(slanted ? dvec3(0, 0.8, 1) : dvec3(0, 0, 1));
      const double zb = slanted ? 1.5 : 0, zt = slanted ? -3 : 0;
      add_object(g, {{{-1, -1, zb}, n}, {{1, -1, zb}, n}, {{1, 1, zt}, n}, {{-1, 1, zt}, n}},
                 {{0, 1, 2}, {0, 2, 3}}, {0, 0});
      images[k] = render_reference(scene, g).frame.linear;
    }
    double worst = 0;
    for (size_t k = 0; k < images[0].rgb.size(); ++k)
      worst = std::max(worst, double(std::abs(images[0].rgb[k] - images[1].rgb[k])));
    if (slanted) EXPECT_GT(worst, 0.01);
    else EXPECT_LT(worst, 1e-6);
  }
}

// Region bits mark where a spot's cone admits the shaded point (Phong, flat);
// Gouraud leaves them 0.
TEST(ReferenceFrame, SpotRegionBits) {
  for (Shading shading : {Shading::Phong, Shading::Flat, Shading::Gouraud}) {
    Scene scene = make_scene(40, 40);
    scene.lights = {directional_light({0, 0, -1}), spot_light({0, 0, 3}, {0, 0, -1}, 1)};
    scene.lights[1].cutoff = 10;  // radius 3·tan 10° ≈ 0.53 on the square
    scene.objects = {make_object(shading)};
    SceneGeometry g;
    add_square(g, 1, 0);
    const ReferenceFrame f = render_reference(scene, g);
    const uint32_t centre = f.region[20 * 40 + 20], corner = f.region[14 * 40 + 14];
    ASSERT_GE(f.triangle[14 * 40 + 14], 0);
    if (shading == Shading::Phong) {
      EXPECT_EQ(centre, 2u);  // bit 1: light index 1
      EXPECT_EQ(corner, 0u);
      EXPECT_GT(pixel(f.frame.linear, 20, 20).x, pixel(f.frame.linear, 14, 14).x);
    } else if (shading == Shading::Flat) {
      // Each triangle's polygon is the whole square: its centroid is on the axis.
      EXPECT_EQ(centre, 2u);
      EXPECT_EQ(corner, 2u);
    } else {
      for (uint32_t r : f.region) EXPECT_EQ(r, 0u);
    }
  }
}

// The scale the reference must handle: 1920×1080, ~50k triangles, a few
// seconds single-threaded (the bound here is loose, to catch a pathology).
TEST(ReferenceFrame, FullHdFiftyThousandTriangles) {
  Scene scene = make_scene(1920, 1080);
  scene.lights = {point_light({2, 3, 6}), directional_light({-1, -1, -1}, dvec3(0.3))};
  scene.materials[0].ks = 0.5;
  scene.materials[0].n = 30;
  scene.objects = {make_object(Shading::Phong)};
  const int N = 160;  // 160² quads = 51200 triangles, a wavy sheet filling the view
  std::vector<DrawVertex> v;
  for (int r = 0; r <= N; ++r)
    for (int c = 0; c <= N; ++c) {
      const double x = -4 + 8.0 * c / N, y = -2.5 + 5.0 * r / N;
      const double z = 0.2 * std::sin(3 * x) * std::cos(2 * y);
      const dvec3 n = glm::normalize(dvec3(-0.6 * std::cos(3 * x) * std::cos(2 * y),
                                           0.4 * std::sin(3 * x) * std::sin(2 * y), 1));
      v.push_back({{x, y, z}, n});
    }
  std::vector<Tri> tris;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) {
      const uint32_t a = r * (N + 1) + c, b = a + 1, d = a + N + 1, e = d + 1;
      tris.push_back({a, b, e});
      tris.push_back({a, e, d});
    }
  SceneGeometry g;
  add_object(g, v, tris);
  ASSERT_EQ(g.triangles.size(), 51200u);
  const auto start = std::chrono::steady_clock::now();
  const ReferenceFrame f = render_reference(scene, g);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string passes;
  for (const PassTime& p : f.frame.passes) passes += " " + p.name + "=" + std::to_string(p.ms) + "ms";
  std::printf("1920x1080, 51200 triangles: %.2f s (%s)\n", seconds, passes.c_str());
  EXPECT_LT(seconds, 30);
  EXPECT_GT(count_covered(f), 1920 * 1080 * 9 / 10);
  for (float x : f.frame.linear.rgb) ASSERT_TRUE(std::isfinite(x));
}

// ================================================================== mapping ==

TEST(Mapping, Clamp) {
  Image im(2, 1);
  const float values[6] = {-0.5f, 0.5f, 1.5f, 0.f, 1.f, 0.25f};
  std::copy(values, values + 6, im.rgb.begin());
  const Image m = apply_mapping(im, Mapping::Clamp);
  const float expected[6] = {0.f, 0.5f, 1.f, 0.f, 1.f, 0.25f};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(m.rgb[k], expected[k]);
}

TEST(Mapping, ScalePixelKeepsHue) {
  Image im(2, 1);
  const float values[6] = {2.f, 1.f, 0.5f, 0.5f, 0.2f, -1.f};
  std::copy(values, values + 6, im.rgb.begin());
  const Image m = apply_mapping(im, Mapping::ScalePixel);
  const float expected[6] = {1.f, 0.5f, 0.25f, 0.5f, 0.2f, 0.f};  // second pixel ≤ 1: untouched
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(m.rgb[k], expected[k]);
}

TEST(Mapping, ScaleImageByItsLargestValue) {
  Image im(2, 1);
  const float values[6] = {2.f, 1.f, 0.f, 0.5f, -0.5f, 4.f};
  std::copy(values, values + 6, im.rgb.begin());
  const Image m = apply_mapping(im, Mapping::ScaleImage);
  const float expected[6] = {0.5f, 0.25f, 0.f, 0.125f, 0.f, 1.f};
  for (int k = 0; k < 6; ++k) EXPECT_FLOAT_EQ(m.rgb[k], expected[k]);
  // Peak ≤ 1: nothing changes (besides negatives).
  Image dim(1, 1);
  dim.rgb = {0.5f, 0.9f, 0.1f};
  const Image d = apply_mapping(dim, Mapping::ScaleImage);
  EXPECT_EQ(d.rgb, dim.rgb);
}

TEST(Mapping, SrgbCurveAndEightBit) {
  EXPECT_EQ(srgb_encode(0), 0);
  EXPECT_NEAR(srgb_encode(1), 1, 1e-15);
  EXPECT_NEAR(srgb_encode(0.001), 0.01292, 1e-15);                     // linear toe
  EXPECT_NEAR(srgb_encode(0.0031308), 0.040449936, 1e-9);              // the joint
  EXPECT_NEAR(srgb_encode(0.5), 0.7353569830524495, 1e-12);            // 1.055·0.5^(1/2.4) − 0.055
  EXPECT_NEAR(srgb_encode(0.2), 0.48452920448170694, 1e-12);
  Image im(2, 2);
  im.rgb = {0.f, 1.f, 0.5f, 0.2f, 0.001f, 0.0031308f, 0.25f, 0.75f, 0.1f, 0.9f, 0.05f, 0.6f};
  const std::vector<uint8_t> lin = encode_8bit(im, Encoding::Linear);
  EXPECT_EQ(lin[0], 0);
  EXPECT_EQ(lin[1], 255);
  EXPECT_EQ(lin[2], 128);  // 127.5 rounds up
  EXPECT_EQ(lin[3], 51);
  const std::vector<uint8_t> srgb = encode_8bit(im, Encoding::SRGB);
  EXPECT_EQ(srgb[0], 0);
  EXPECT_EQ(srgb[1], 255);
  EXPECT_EQ(srgb[2], 188);  // 187.52
  EXPECT_EQ(srgb[3], 124);  // 123.55
  EXPECT_EQ(srgb[4], 3);    // 3.29
  EXPECT_EQ(srgb[5], 10);   // 10.31
}

// =============================================================== image files ==

namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("clshade_test_reference_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
  size_t entries() const {
    size_t n = 0;
    for (auto it = std::filesystem::directory_iterator(path); it != std::filesystem::directory_iterator(); ++it) ++n;
    return n;
  }
};

Image test_pattern() {
  Image im(5, 3);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) {
      float* p = im.at(i, j);
      p[0] = 0.2f * i;
      p[1] = 0.5f * j;
      p[2] = i == 4 && j == 2 ? 3.5f : 0.1f;  // one value above 1
    }
  return im;
}

}  // namespace

TEST(ImageFiles, PngRoundTripIsMappedAndEncoded) {
  TempDir dir;
  const Image im = test_pattern();
  ImageSettings settings;
  settings.mapping = Mapping::Clamp;
  settings.encoding = Encoding::Linear;
  write_image(dir.file("out.png"), im, settings);
  EXPECT_FALSE(is_float_format(dir.file("out.png")));
  const Image back = read_image(dir.file("out.png"));
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 3);
  const std::vector<uint8_t> expected = encode_8bit(apply_mapping(im, Mapping::Clamp), Encoding::Linear);
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(back.rgb[k], expected[k] / 255.0, 1e-6) << k;
  EXPECT_NEAR(back.at(4, 2)[2], 1.0, 1e-6);  // 3.5 clamped
  EXPECT_NEAR(back.at(0, 0)[0], 0.0, 1e-6);  // row 0 is the top row
  EXPECT_NEAR(back.at(0, 2)[1], 1.0, 1e-6);
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left
}

TEST(ImageFiles, ExrRoundTripKeepsLinearValues) {
  TempDir dir;
  const Image im = test_pattern();
  ImageSettings settings;
  settings.mapping = Mapping::Clamp;  // not applied to float files
  write_image(dir.file("out.exr"), im, settings);
  EXPECT_TRUE(is_float_format(dir.file("out.exr")));
  Image back = read_image(dir.file("out.exr"));
  ASSERT_EQ(back.rgb.size(), im.rgb.size());
  for (size_t k = 0; k < im.rgb.size(); ++k) EXPECT_EQ(back.rgb[k], im.rgb[k]) << k;
  // scale_image is the one mapping float files get.
  settings.mapping = Mapping::ScaleImage;
  write_image(dir.file("scaled.exr"), im, settings);
  back = read_image(dir.file("scaled.exr"));
  for (size_t k = 0; k < im.rgb.size(); ++k) EXPECT_FLOAT_EQ(back.rgb[k], im.rgb[k] / 3.5f) << k;
  EXPECT_EQ(dir.entries(), 2u);
}

TEST(ImageFiles, EightBitWriterAndOtherFormats) {
  TempDir dir;
  const std::vector<uint8_t> rgb = {0, 64, 128, 255, 10, 20};
  write_image_8bit(dir.file("raw.tif"), 2, 1, rgb);
  const Image back = read_image(dir.file("raw.tif"));
  for (size_t k = 0; k < rgb.size(); ++k) EXPECT_NEAR(back.rgb[k], rgb[k] / 255.0, 1e-6);
  ImageSettings settings;
  write_image(dir.file("a.jpg"), test_pattern(), settings);
  write_image(dir.file("a.hdr"), test_pattern(), settings);
  EXPECT_EQ(read_image(dir.file("a.jpg")).width, 5);
  EXPECT_NEAR(read_image(dir.file("a.hdr")).at(4, 2)[2], 3.5, 0.05);  // RGBE: ~1% precision
}

TEST(ImageFiles, UnknownExtensionIsAnInputError) {
  TempDir dir;
  const std::string path = dir.file("out.bmpx");
  try {
    write_image(path, test_pattern(), ImageSettings{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(is_float_format("x.gif"), InputError);
  EXPECT_EQ(dir.entries(), 0u);
}

// Failures leave nothing behind: a missing folder, and a target that cannot
// be replaced (a directory), where the temporary was complete before the
// rename failed.
TEST(ImageFiles, FailedWriteLeavesNoFile) {
  TempDir dir;
  const std::string missing = dir.file("no/such/folder/out.png");
  EXPECT_THROW(write_image(missing, test_pattern(), ImageSettings{}), RenderError);
  EXPECT_FALSE(std::filesystem::exists(missing));
  EXPECT_EQ(dir.entries(), 0u);

  const std::string blocked = dir.file("out.exr");
  std::filesystem::create_directories(std::filesystem::path(blocked) / "inside");
  EXPECT_THROW(write_image(blocked, test_pattern(), ImageSettings{}), RenderError);
  EXPECT_TRUE(std::filesystem::is_directory(blocked));
  EXPECT_EQ(dir.entries(), 1u);  // only the directory itself: the temporary is gone
}

TEST(ImageFiles, ReadingAMissingFileIsAnInputError) {
  EXPECT_THROW(read_image("/nonexistent/clshade/none.png"), InputError);
}

// ================================================================ compare ==

TEST(Compare, IdenticalImages) {
  const Image im = test_pattern();
  const Comparison c = compare_images(im, im, ImageSettings{}, {});
  EXPECT_EQ(c.all.values, im.rgb.size());
  EXPECT_EQ(c.all.max_abs, 0);
  EXPECT_EQ(c.all.rmse, 0);
  EXPECT_EQ(c.all.psnr, kInf);
  EXPECT_EQ(c.all.count_8bit_off, 0u);
}

// One value off by 0.1 among 12 (2×2 RGB): MSE = 0.01/12, 8-bit 25.5 apart.
// Masking that pixel leaves the smooth set identical.
TEST(Compare, KnownDifferences) {
  Image a(2, 2), b(2, 2);
  for (size_t k = 0; k < a.rgb.size(); ++k) a.rgb[k] = b.rgb[k] = 0.5f;
  b.rgb[4] = 0.6f;  // pixel 1, green
  a.rgb[0] = 1.7f;  // mapped (clamped) to 1
  b.rgb[0] = 1.2f;
  const std::vector<uint8_t> mask = {0, 1, 0, 0};
  const Comparison c = compare_images(a, b, ImageSettings{}, mask);
  const double diff = double(0.6f) - 0.5;
  EXPECT_NEAR(c.all.max_abs, diff, 1e-12);
  EXPECT_NEAR(c.all.rmse, std::sqrt(diff * diff / 12), 1e-12);
  EXPECT_NEAR(c.all.psnr, 10 * std::log10(12 / (diff * diff)), 1e-9);
  EXPECT_EQ(c.all.count_8bit_off, 1u);
  EXPECT_NEAR(c.all.share_8bit_off, 1.0 / 12, 1e-15);
  EXPECT_EQ(c.smooth.values, 9u);
  EXPECT_EQ(c.smooth.max_abs, 0);
  EXPECT_EQ(c.smooth.psnr, kInf);
  // One 8-bit step is tolerated: 0.5 vs 0.5 + 1/255 is not "off".
  b.rgb[4] = 0.5f + 1.f / 255;
  EXPECT_EQ(compare_images(a, b, ImageSettings{}, {}).all.count_8bit_off, 0u);
}

TEST(Compare, DiscontinuityMask) {
  // 6×3: object 0 (smooth, triangles 0 and 1) in columns 0–1, object 1 (flat,
  // triangles 2 and 3 of polygons 2 and 3) in columns 2–4, background in column 5;
  // a region change at row 2 of column 0.
  const int W = 6, H = 3;
  std::vector<int32_t> tri(W * H);
  std::vector<uint32_t> region(W * H, 0);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      int32_t t = -1;
      if (i < 2) t = j == 0 ? 0 : 1;            // a triangle border inside a smooth object
      else if (i < 4) t = 2;
      else if (i < 5) t = 3;                    // a polygon border inside a flat object
      tri[j * W + i] = t;
    }
  DiscontinuityInputs in;
  in.width = W;
  in.height = H;
  in.triangle = &tri;
  in.region = &region;
  in.triangle_object = {0, 0, 1, 1};
  in.triangle_polygon = {0, 1, 2, 3};
  in.object_flat = {false, true};
  std::vector<uint8_t> m = discontinuity_mask(in);
  // Column 0 is smooth (same object either side), columns 1..5 touch a change.
  const std::vector<uint8_t> expected = {0, 1, 1, 1, 1, 1,  //
                                         0, 1, 1, 1, 1, 1,  //
                                         0, 1, 1, 1, 1, 1};
  EXPECT_EQ(m, expected);
  region[2 * W + 0] = 4;  // a spot rim at (0, 2)
  m = discontinuity_mask(in);
  EXPECT_EQ(m[1 * W + 0], 1);
  EXPECT_EQ(m[2 * W + 0], 1);
  EXPECT_EQ(m[0 * W + 0], 0);
}

// One object occluding itself: neighbouring pixels on triangles that share no
// vertex are an inner silhouette and marked; triangles sharing a vertex are
// one continuous surface and not.
TEST(Compare, InnerSilhouetteOfOneObject) {
  const int W = 6, H = 1;
  std::vector<int32_t> tri = {0, 0, 0, 1, 1, 1};
  std::vector<uint32_t> region(W * H, 0);
  DiscontinuityInputs in;
  in.width = W;
  in.height = H;
  in.triangle = &tri;
  in.region = &region;
  in.triangle_object = {0, 0};
  in.triangle_polygon = {0, 1};
  in.object_flat = {false};
  in.triangle_vertices = {{0, 1, 2}, {3, 4, 5}};  // disjoint: one occludes the other
  std::vector<uint8_t> m = discontinuity_mask(in);
  EXPECT_EQ(m, (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
  in.triangle_vertices = {{0, 1, 2}, {2, 1, 5}};  // sharing an edge: smooth
  m = discontinuity_mask(in);
  EXPECT_EQ(m, (std::vector<uint8_t>(6, 0)));
}

// Small triangles: pixels a step apart on one continuous surface can lie on
// triangles that share no vertex. Within two rings (a vertex of one shares a
// triangle with a vertex of the other) they are one surface and not marked;
// farther apart they are one surface occluding another and marked.
TEST(Compare, TrianglesTwoRingsApartAreOneSurface) {
  const int W = 6, H = 1;
  std::vector<int32_t> tri = {0, 0, 0, 3, 3, 3};
  std::vector<uint32_t> region(W * H, 0);
  DiscontinuityInputs in;
  in.width = W;
  in.height = H;
  in.triangle = &tri;
  in.region = &region;
  in.triangle_object = {0, 0, 0, 0, 0};
  in.triangle_polygon = {0, 1, 2, 3, 4};
  in.object_flat = {false};
  // a strip 0-1-2-3: triangles 0 and 3 share no vertex, but 2–3, 2–4 and 1–3
  // are edges of triangles 1 and 2
  in.triangle_vertices = {{0, 1, 2}, {1, 3, 2}, {2, 3, 4}, {3, 5, 4}, {6, 7, 8}};
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>(6, 0)));
  tri = {0, 0, 0, 4, 4, 4};  // triangle 4 is not connected to 0: an occluder
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
  in.triangle_vertices[4] = {5, 9, 10};  // three rings from triangle 0 (0-1-3-5): still apart
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
}
