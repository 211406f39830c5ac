// The reference's shadows (SPEC §7): the exact ray test (reference/
// shadow_rays.h) and the chapter's scan-line shadows (reference/
// scanline_shadows.h) against closed forms and each other, the crossing count
// against a brute-force loop, and whole frames.
//
// Geometry is built here as SceneGeometry directly (no mesh loader).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "backend/backend.h"
#include "base/timing.h"
#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "reference/scanline_shadows.h"
#include "reference/shadow_rays.h"
#include "support/triangle_objects.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "verify/compare.h"

using namespace clshade;
using glm::dvec3;

namespace {

using Tri = std::array<uint32_t, 3>;

// ------------------------------------------------------------------ scenes --

Light point_light(dvec3 position) {
  Light l;
  l.type = LightType::Point;
  l.position = position;
  l.shadows = true;
  return l;
}

Light directional_light(dvec3 direction) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(direction);
  l.shadows = true;
  return l;
}

Light spot_light(dvec3 position, dvec3 axis, double cutoff) {
  Light l = point_light(position);
  l.type = LightType::Spot;
  l.direction = glm::normalize(axis);
  l.cutoff = cutoff;
  return l;
}

// A scene and its geometry, built object by object.
struct World {
  Scene scene;
  SceneGeometry g;

  World() {
    Material m;
    m.name = "test";
    m.ka = 0.25;
    m.kd = 0.5;
    m.Od = dvec3(0.8, 0.6, 0.4);
    scene.materials.push_back(m);
    scene.ambient = dvec3(1);
  }

  // Appends one object (one polygon per triangle, flat normals per vertex
  // from the first triangle: the normals do not matter to S_L).
  uint32_t add(const std::vector<dvec3>& positions, const std::vector<Tri>& tris, bool casts = true,
               Shading shading = Shading::Phong) {
    Object o;
    o.casts_shadows = casts;
    o.shading = shading;
    return clshade::testing::append_triangle_object(scene, g, positions, tris, o);
  }

  // The square [x0, x1] × [y0, y1] at height z, facing +z (or −z when flipped).
  uint32_t add_square(double x0, double x1, double y0, double y1, double z, bool casts = true, bool flip = false,
                      Shading shading = Shading::Phong) {
    const std::vector<dvec3> v = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    return add(v, flip ? std::vector<Tri>{{0, 2, 1}, {0, 3, 2}} : std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}, casts,
               shading);
  }
};

// The floor [−4, 4]² at z = 0 and a square occluder [−0.5, 0.5]² at z = 1.
World floor_and_occluder(bool occluder_casts = true, bool occluder_flipped = false) {
  World w;
  w.add_square(-4, 4, -4, 4, 0);
  w.add_square(-0.5, 0.5, -0.5, 0.5, 1, occluder_casts, occluder_flipped);
  return w;
}

// The icosphere of the given level (radius r about c), indexed, outward winding.
void icosphere(int level, double r, dvec3 c, std::vector<dvec3>& v, std::vector<Tri>& t) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
       {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  t = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]) / 2.0);
      return mid[key] = uint32_t(v.size() - 1);
    };
    std::vector<Tri> next;
    for (const Tri& f : t) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), d = midpoint(f[2], f[0]);
      next.insert(next.end(), {Tri{f[0], a, d}, Tri{f[1], b, a}, Tri{f[2], d, b}, Tri{a, b, d}});
    }
    t = next;
  }
  for (dvec3& x : v) x = c + r * glm::normalize(x);
}

// Both methods at P on receiving triangle `tri`: they must agree here (P is
// away from every shadow boundary); returns the answer.
bool both(const ref::ShadowCasters& casters, ref::ScanlineShadows& scan, const Light& light, uint32_t tri,
          const dvec3& P) {
  const bool ray = casters.blocked(light, P);
  EXPECT_EQ(scan.shadowed(tri, P), ray) << "at " << P.x << "," << P.y << "," << P.z;
  return ray;
}

// The brute-force crossing count: every casting triangle, the same test.
size_t brute_crossings(const ref::ShadowCasters& c, const Light& light, const dvec3& P) {
  const ref::ShadowSegment s = ref::shadow_segment(light, P, c.epsilon());
  if (!s.valid) return 0;
  size_t n = 0;
  for (size_t k = 0; k < c.size(); ++k) {
    double t;
    if (ref::intersect(c.caster(k), P, s.u, &t) && t > c.epsilon() && t < s.t_max) ++n;
  }
  return n;
}

// ---------------------------------------------- distance to a shadow boundary --

double segment_distance(const dvec3& p0, const dvec3& p1, const dvec3& q0, const dvec3& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection 5.1.9).
  const dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s = 0, t = 0;
  if (a == 0 && e == 0) return glm::length(r);
  if (a == 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e == 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), denom = a * e - b * b;
      s = denom != 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return glm::length((p0 + d1 * s) - (q0 + d2 * t));
}

// How close the segment from P toward the light (a long one for a
// directional light) passes to a caster's edge, or to a caster at one of the
// ends of the ε window: where a point's answer may change under rounding.
double boundary_distance(const ref::ShadowCasters& c, const Light& light, const dvec3& P, double far) {
  const ref::ShadowSegment s = ref::shadow_segment(light, P, c.epsilon());
  const dvec3 end = P + s.u * (light.type == LightType::Directional ? far : s.t_max + c.epsilon());
  double best = HUGE_VAL;
  for (size_t k = 0; k < c.size(); ++k) {
    const ref::CasterTriangle& t = c.caster(k);
    for (int e = 0; e < 3; ++e) best = std::min(best, segment_distance(P, end, t.vertex(e), t.vertex((e + 1) % 3)));
    double hit;
    if (ref::intersect(t, P, s.u, &hit)) {
      best = std::min(best, std::abs(hit - c.epsilon()));
      if (light.type != LightType::Directional) best = std::min(best, std::abs(hit - s.t_max));
    }
  }
  return best;
}

struct Agreement {
  size_t points = 0, on_edges = 0, shadowed = 0, disagreements = 0;
  double worst_boundary_distance = 0;  // of the disagreeing points
};

// Random points on random receiving triangles, half of them on shadow edges:
// scan-line against the ray test.
Agreement compare_methods(const World& w, const Light& light, size_t points, uint32_t seed) {
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  Agreement a;
  for (size_t n = 0; n < points; ++n) {
    const uint32_t t = uint32_t(rng() % w.g.triangles.size());
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const DrawTriangle& tri = w.g.triangles[t];
    const dvec3 A = w.g.vertices[tri.v[0]].position, B = w.g.vertices[tri.v[1]].position,
                C = w.g.vertices[tri.v[2]].position;
    dvec3 P = A + u * (B - A) + v * (C - A);
    uint32_t receiver = t;
    if (n % 2 == 1) {
      // Every other point on a shadow's edge: a random point of a random
      // caster's edge, followed away from the light to the first triangle
      // behind it (hidden by another caster or not).
      const ref::CasterTriangle& c = casters.caster(rng() % casters.size());
      const int e = int(rng() % 3);
      const dvec3 X = c.vertex(e) + unit(rng) * (c.vertex((e + 1) % 3) - c.vertex(e));
      const dvec3 dir = glm::normalize(light.type == LightType::Directional ? light.direction : X - light.position);
      double best = HUGE_VAL;
      for (uint32_t k = 0; k < w.g.triangles.size(); ++k) {
        const DrawTriangle& r = w.g.triangles[k];
        const ref::CasterTriangle rt{
            {w.g.vertices[r.v[0]].position, w.g.vertices[r.v[1]].position, w.g.vertices[r.v[2]].position}, k};
        double hit;
        if (k != c.triangle && ref::intersect(rt, X, dir, &hit) && hit > 1e-3 && hit < best) {
          best = hit;
          receiver = k;
        }
      }
      if (best == HUGE_VAL) continue;
      P = X + best * dir;
      ++a.on_edges;
    }
    const bool ray = casters.blocked(light, P);
    ++a.points;
    a.shadowed += ray;
    if (scan.shadowed(receiver, P) != ray) {
      ++a.disagreements;
      a.worst_boundary_distance = std::max(a.worst_boundary_distance, boundary_distance(casters, light, P, 100));
    }
  }
  return a;
}

// Every pixel's visible point on the floor z = 0 under an orthographic camera
// looking straight down (x to the right, y up on screen).
void top_view(World& w, int size, double height) {
  Scene& s = w.scene;
  s.image.width = s.image.height = size;
  s.image.background = dvec3(0);
  s.camera.eye = dvec3(0, 0, 10);
  s.camera.target = dvec3(0);
  s.camera.up = dvec3(0, 1, 0);
  s.camera.projection = Projection::Orthographic;
  s.camera.height = height;
  s.camera.near = 1;
  s.camera.far = 20;
}
dvec3 floor_point(const Scene& s, int i, int j) {
  const double h = s.camera.height, px = h / s.image.height;
  return {-h / 2 + (i + 0.5) * px, h / 2 - (j + 0.5) * px, 0};
}

}  // namespace

// ================================================================ closed forms ==

// A point light at (0, 0, 3) over the square [−½, ½]² at z = 1 shadows
// exactly [−¾, ¾]² of the floor (scale 3/(3 − 1)).
TEST(ShadowClosedForm, SquareUnderPointLight) {
  World w = floor_and_occluder();
  const Light light = point_light({0, 0, 3});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  int inside = 0;
  for (double x = -1.5; x <= 1.5; x += 0.0137)
    for (double y = -1.5; y <= 1.5; y += 0.0173) {
      const double edge = std::max(std::abs(x), std::abs(y));
      if (std::abs(edge - 0.75) < 1e-6) continue;
      const dvec3 P(x, y, 0);
      const uint32_t tri = x - y > 0 ? 0 : 1;  // the floor's two triangles meet on y = x
      const bool expected = edge < 0.75;
      EXPECT_EQ(both(casters, scan, light, tri, P), expected) << x << "," << y;
      inside += expected;
      if (expected && std::abs(x) != std::abs(y)) {
        EXPECT_EQ(casters.crossings(light, P), 1u);
      }
    }
  EXPECT_GT(inside, 1000);
}

// A directional light travelling along (1, 0, −2) moves the square's shadow by
// half its height along x: [0, 1] × [−½, ½].
TEST(ShadowClosedForm, SquareUnderDirectionalLight) {
  World w = floor_and_occluder();
  const Light light = directional_light({1, 0, -2});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  for (double x = -1.5; x <= 2; x += 0.0137)
    for (double y = -1.5; y <= 1.5; y += 0.0173) {
      if (std::abs(x) < 1e-6 || std::abs(x - 1) < 1e-6 || std::abs(std::abs(y) - 0.5) < 1e-6) continue;
      const bool expected = x > 0 && x < 1 && std::abs(y) < 0.5;
      EXPECT_EQ(both(casters, scan, light, x - y > 0 ? 0 : 1, {x, y, 0}), expected) << x << "," << y;
    }
}

// A spot's shadow is the point light's: the cone limits the light, not the
// shadow (S_L is geometric; spot_L multiplies it).
TEST(ShadowClosedForm, SpotShadowsLikeAPointLight) {
  World w = floor_and_occluder();
  const Light light = spot_light({0.2, -0.1, 3}, {0, 0, -1}, 30);
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  // Scale 3/2 about the light's foot (0.2, −0.1).
  for (double x = -1.5; x <= 1.5; x += 0.0191)
    for (double y = -1.5; y <= 1.5; y += 0.0173) {
      const double sx = 0.2 + 1.5 * (-0.5 - 0.2), ex = 0.2 + 1.5 * (0.5 - 0.2);
      const double sy = -0.1 + 1.5 * (-0.5 + 0.1), ey = -0.1 + 1.5 * (0.5 + 0.1);
      if (std::min({std::abs(x - sx), std::abs(x - ex), std::abs(y - sy), std::abs(y - ey)}) < 1e-6) continue;
      const bool expected = x > sx && x < ex && y > sy && y < ey;
      EXPECT_EQ(both(casters, scan, light, x - y > 0 ? 0 : 1, {x, y, 0}), expected) << x << "," << y;
    }
}

// ====================================================== what casts and what not ==

// A triangle never shadows its own points, from either side, and a point on a
// closed mesh's far side is shadowed by the mesh's near side.
TEST(ShadowCasters, OwnTriangleNeverShadows) {
  World w;
  w.add({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const ref::ShadowCasters casters(w.scene, w.g);
  for (const Light& light : {point_light({0.2, 0.2, 2}), point_light({0.2, 0.2, -2}), directional_light({0, 0, 1}),
                             directional_light({1, 1, -1})}) {
    ref::ScanlineShadows scan(casters, w.g, light);
    for (const dvec3 P : {dvec3(0.25, 0.25, 0), dvec3(0, 0, 0), dvec3(0.5, 0.5, 0), dvec3(1e-9, 0.3, 0)})
      EXPECT_FALSE(both(casters, scan, light, 0, P));
  }
}

// Casters within ε of the point along the segment (or of the light) do not
// count; just beyond ε they do. D = the diagonal of every triangle's box.
TEST(ShadowCasters, CastersNearerThanEpsilonIgnored) {
  for (const double factor : {0.5, 2.0}) {
    World w;
    w.add_square(-1, 1, -1, 1, 0, /*casts=*/false);  // the receiver: D = √(2²+2²+h²) ≈ 2√2
    const double D = std::sqrt(8.0);
    const double eps = 1e-6 * D;
    const double h = factor * eps;
    w.add_square(-0.1, 0.1, -0.1, 0.1, h);  // a caster hovering h over the receiver
    const ref::ShadowCasters casters(w.scene, w.g);
    EXPECT_NEAR(casters.epsilon(), 1e-6 * std::sqrt(8 + h * h), 1e-18);
    const Light light = point_light({0, 0, 1});
    ref::ScanlineShadows scan(casters, w.g, light);
    EXPECT_EQ(both(casters, scan, light, 0, {0.01, -0.02, 0}), factor > 1) << factor;
    // Near the light: a caster h below a light straight above the point.
    World near_light;
    near_light.add_square(-1, 1, -1, 1, 0, false);
    near_light.add_square(-0.1, 0.1, -0.1, 0.1, 1 - h);
    const ref::ShadowCasters c2(near_light.scene, near_light.g);
    EXPECT_EQ(c2.blocked(point_light({0, 0, 1}), {0.01, -0.02, 0}), factor > 1) << factor;
  }
}

// A caster in the receiver's own plane (a decal) never shadows it, under any
// light on either side.
TEST(ShadowCasters, CoplanarCasterAndReceiver) {
  World w;
  w.add_square(-1, 1, -1, 1, 0, /*casts=*/false);
  w.add_square(-0.5, 0.7, -0.6, 0.4, 0);
  const ref::ShadowCasters casters(w.scene, w.g);
  for (const Light& light : {point_light({0.1, 0.2, 1}), point_light({0.3, -0.2, -2}), directional_light({1, 1, -1})}) {
    ref::ScanlineShadows scan(casters, w.g, light);
    EXPECT_FALSE(both(casters, scan, light, 0, {0.2, -0.1, 0}));
    EXPECT_FALSE(both(casters, scan, light, 1, {-0.2, 0.1, 0}));
    EXPECT_FALSE(both(casters, scan, light, 3, {-0.2, 0.1, 0}));  // on the caster itself
  }
}

// Two triangles of the armadillo (tools/bench/armadillo_floor.json) that
// share a vertex: clipping the caster to the receiver's plane left two of its
// projection's vertices 2e-17 apart, whose edge's sign was noise, and the
// scan-line method missed a caster 8.6e-3 away that the ray test (and the
// kernels) find: a 21-level error at 1920×1080. A floor gives the scene its ε.
TEST(ScanlineVersusRays, CasterSharingAVertexWithTheReceiver) {
  World w;
  w.add_square(-4, 4, -4, 4, -0.74, /*casts=*/false);
  const uint32_t receiver = uint32_t(w.g.triangles.size());
  w.add({{-0.019033096000000086, 0.57295260000000003, 0.71048732000000003},
         {-0.016861344000000091, 0.58702147999999998, 0.72424688000000004},
         {-0.027916352000000085, 0.57776260000000002, 0.7178014800000001},
         {-0.023324948000000085, 0.59282159999999995, 0.71700819999999998},
         {-0.011081677600000089, 0.58992968000000001, 0.72318128000000004}},
        {{0, 1, 2}, {3, 1, 4}});
  const Light light = point_light({2, 3, 2});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  EXPECT_TRUE(both(casters, scan, light, receiver, {-0.022261827097609561, 0.58166007147254883, 0.72024322818908404}));
}

// Back faces block: the occluder wound away from the light shadows the same.
TEST(ShadowCasters, BackFacingCastersBlock) {
  World w = floor_and_occluder(true, /*flipped=*/true);
  const Light light = point_light({0, 0, 3});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  EXPECT_TRUE(both(casters, scan, light, 0, {0.3, 0.1, 0}));
  EXPECT_TRUE(both(casters, scan, light, 1, {-0.7, 0.7, 0}));
  EXPECT_FALSE(both(casters, scan, light, 1, {-0.8, 0.7, 0}));
}

// casts_shadows false: the object receives but never casts.
TEST(ShadowCasters, CastsShadowsFalseIgnored) {
  World w = floor_and_occluder(/*occluder_casts=*/false);
  const ref::ShadowCasters casters(w.scene, w.g);
  EXPECT_EQ(casters.size(), 2u);
  const Light light = point_light({0, 0, 3});
  ref::ScanlineShadows scan(casters, w.g, light);
  EXPECT_FALSE(both(casters, scan, light, 0, {0.3, 0.1, 0}));
  EXPECT_EQ(casters.crossings(light, {0.3, 0.1, 0}), 0u);
}

// An open mesh: a tube (64 sides, radius ½, from z = 1 to z = 2, no caps)
// under a light on its axis at z = 3 shadows the ring 1.5r ≤ ρ ≤ 3r of the
// floor (the segment from ρ reaches the wall's radius between the tube's
// ends), crossing the wall once; inside the ring the light shines through.
TEST(ShadowCasters, OpenMeshTube) {
  World w;
  w.add_square(-4, 4, -4, 4, 0);
  const int n = 64;
  const double r = 0.5;
  std::vector<dvec3> v;
  std::vector<Tri> t;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    v.push_back({r * std::cos(a), r * std::sin(a), 1});
    v.push_back({r * std::cos(a), r * std::sin(a), 2});
  }
  for (uint32_t k = 0; k < uint32_t(n); ++k) {
    const uint32_t a = 2 * k, b = 2 * ((k + 1) % n);
    t.push_back({a, b, b + 1});
    t.push_back({a, b + 1, a + 1});
  }
  w.add(v, t);
  const Light light = point_light({0, 0, 3});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), radius(0, 2);
  int counted = 0;
  for (int k = 0; k < 3000; ++k) {
    const double a = angle(rng), rho = radius(rng);
    // The polygon's walls lie between r·cos(π/64) and r: keep 1% from the ring's edges.
    if (std::abs(rho - 1.5 * r) < 0.01 || std::abs(rho - 3 * r) < 0.02) continue;
    const dvec3 P(rho * std::cos(a), rho * std::sin(a), 0);
    const bool expected = rho > 1.5 * r && rho < 3 * r;
    EXPECT_EQ(both(casters, scan, light, P.x - P.y > 0 ? 0 : 1, P), expected) << rho;
    if (expected && casters.crossings(light, P) == 1) ++counted;
  }
  EXPECT_GT(counted, 500);
}

// A closed mesh and the same mesh as a triangle soup (every triangle its own
// vertices) and with reversed winding cast the same shadows; a segment
// through the sphere crosses it twice.
TEST(ShadowCasters, ClosedMeshSoupAndReversedWindingAgree) {
  std::vector<dvec3> v;
  std::vector<Tri> t;
  icosphere(2, 0.6, {0.1, 0, 1.2}, v, t);
  std::vector<dvec3> soup;
  std::vector<Tri> soup_t, reversed;
  for (const Tri& f : t) {
    const uint32_t b = uint32_t(soup.size());
    for (uint32_t k : f) soup.push_back(v[k]);
    soup_t.push_back({b, b + 1, b + 2});
    reversed.push_back({f[0], f[2], f[1]});
  }
  World a, b, c;
  for (World* w : {&a, &b, &c}) w->add_square(-4, 4, -4, 4, 0);
  a.add(v, t);
  b.add(soup, soup_t);
  c.add(v, reversed);
  const ref::ShadowCasters ca(a.scene, a.g), cb(b.scene, b.g), cc(c.scene, c.g);
  const Light light = point_light({0, 0, 4});
  ref::ScanlineShadows sa(ca, a.g, light), sb(cb, b.g, light), sc(cc, c.g, light);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  int through = 0;
  for (int k = 0; k < 3000; ++k) {
    const dvec3 P(u(rng), u(rng), 0);
    const uint32_t tri = P.x - P.y > 0 ? 0 : 1;
    const bool sa_ = sa.shadowed(tri, P);
    EXPECT_EQ(sb.shadowed(tri, P), sa_);
    EXPECT_EQ(sc.shadowed(tri, P), sa_);
    EXPECT_EQ(ca.blocked(light, P), sa_);
    const size_t n = ca.crossings(light, P);
    EXPECT_EQ(cb.crossings(light, P), n);
    EXPECT_EQ(cc.crossings(light, P), n);
    EXPECT_TRUE(n == 0 || n == 2 || n == 3 || n == 4) << n;  // 2, or more through an edge (shared edges count per triangle)
    through += n == 2;
  }
  EXPECT_GT(through, 300);
}

// A non-manifold fan: three rectangles hinged on one edge (x ∈ [−1, 1] at
// y = 0, z = 2) hanging at different angles, light straight above the hinge.
// A floor point's segment crosses every page whose line it meets; the count
// matches a brute-force loop, and scan-line matches the ray test.
TEST(ShadowCasters, NonManifoldFan) {
  World w;
  w.add_square(-4, 4, -4, 4, 0);
  std::vector<dvec3> v = {{-1, 0, 2}, {1, 0, 2}};
  std::vector<Tri> t;
  for (const double angle : {20.0, 50.0, 80.0}) {
    const double a = glm::radians(angle);
    const dvec3 d(0, std::cos(a), -std::sin(a));
    const uint32_t b = uint32_t(v.size());
    v.push_back(dvec3(-1, 0, 2) + 1.5 * d);
    v.push_back(dvec3(1, 0, 2) + 1.5 * d);
    t.push_back({0, 1, b + 1});
    t.push_back({0, b + 1, b});
  }
  w.add(v, t);
  const Light light = point_light({0, -0.2, 3});
  const ref::ShadowCasters casters(w.scene, w.g);
  ref::ScanlineShadows scan(casters, w.g, light);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-2, 2), y(-1, 6);
  size_t multiple = 0;
  for (int k = 0; k < 3000; ++k) {
    const dvec3 P(x(rng), y(rng), 0);
    const size_t n = casters.crossings(light, P);
    EXPECT_EQ(n, brute_crossings(casters, light, P));
    if (boundary_distance(casters, light, P, 100) > 1e-9) {
      EXPECT_EQ(scan.shadowed(P.x - P.y > 0 ? 0 : 1, P), n > 0);
    }
    multiple += n >= 2;
  }
  EXPECT_GT(multiple, 100);
}

// Watertight: a tilted sheet of 2·16² triangles over the floor; floor points
// on the projections of its inner edges (random points of those edges seen
// from the light) all lie inside the sheet's shadow, and both methods must
// say so — no segment slips between two triangles sharing an edge.
TEST(ShadowCasters, NoCracksBetweenTrianglesSharingAnEdge) {
  World w;
  w.add_square(-4, 4, -4, 4, 0, /*casts=*/false);
  std::vector<dvec3> v;
  std::vector<Tri> t;
  const int n = 16;
  const dvec3 origin(-0.37, -0.41, 1.13), du(0.83 / n, 0.11 / n, 0.07 / n), dv(-0.09 / n, 0.79 / n, 0.13 / n);
  for (int r = 0; r <= n; ++r)
    for (int c = 0; c <= n; ++c) v.push_back(origin + double(c) * du + double(r) * dv);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const uint32_t a = r * (n + 1) + c, b = a + 1, d = a + n + 1, e = d + 1;
      t.push_back({a, b, e});
      t.push_back({a, e, d});
    }
  w.add(v, t);
  const ref::ShadowCasters casters(w.scene, w.g);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0, 1);
  for (const Light& light : {point_light({0.1, 0.05, 2.9}), directional_light({0.3, -0.2, -1})}) {
    ref::ScanlineShadows scan(casters, w.g, light);
    int blocked = 0, scanned = 0, mt_cracks = 0;
    const int points = 4000;
    for (int k = 0; k < points; ++k) {
      // An inner edge: between grid points (c, r) and (c + 1, r + 1) (a
      // diagonal), (c + 1, r) or (c, r + 1), with 1 ≤ c, r ≤ n − 2.
      const int c = 1 + int(rng() % (n - 2)), r = 1 + int(rng() % (n - 2)), kind = int(rng() % 3);
      const dvec3 a = v[r * (n + 1) + c];
      const dvec3 b = kind == 0 ? v[(r + 1) * (n + 1) + c + 1] : kind == 1 ? v[r * (n + 1) + c + 1] : v[(r + 1) * (n + 1) + c];
      const dvec3 X = a + unit(rng) * (b - a);
      const dvec3 dir = light.type == LightType::Directional ? light.direction : X - light.position;
      const dvec3 P = X + dir * (-X.z / dir.z);
      blocked += casters.blocked(light, P);
      scanned += scan.shadowed(P.x - P.y > 0 ? 0 : 1, dvec3(P.x, P.y, 0));
      // For comparison: plain Möller–Trumbore (edges from p0) over the same
      // triangles, inclusive edges, no BVH.
      const ref::ShadowSegment seg = ref::shadow_segment(light, P, casters.epsilon());
      bool mt = false;
      for (size_t q = 0; q < casters.size() && !mt; ++q) {
        const ref::CasterTriangle& tri = casters.caster(q);
        const dvec3 e1 = tri.p[1] - tri.p[0], e2 = tri.p[2] - tri.p[0], pv = glm::cross(seg.u, e2);
        const double det = glm::dot(e1, pv);
        if (det == 0) continue;
        const dvec3 tv = P - tri.p[0], qv = glm::cross(tv, e1);
        const double bu = glm::dot(tv, pv) / det, bv = glm::dot(seg.u, qv) / det, tt = glm::dot(e2, qv) / det;
        mt = bu >= 0 && bv >= 0 && bu + bv <= 1 && tt > casters.epsilon() && tt < seg.t_max;
      }
      mt_cracks += !mt;
    }
    std::printf("light %d: %d points on projected inner edges; plain Moller-Trumbore slips through %d\n",
                int(light.type), points, mt_cracks);
    EXPECT_EQ(blocked, points) << int(light.type);
    EXPECT_EQ(scanned, points) << int(light.type);
  }
}

// ================================================== scan-line against the rays ==

// Random triangle soups (triangles crossing each other, every size), each
// triangle a receiver: thousands of random points. Every disagreement must
// lie within 1e-9·D of a shadow boundary (the segment passes that close to a
// caster's edge, or meets a caster that close to an end of the ε window);
// the count is printed.
TEST(ScanlineVersusRays, RandomSoups) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> box(-1, 1), size(0.02, 0.8);
    World w;
    std::vector<dvec3> v;
    std::vector<Tri> t;
    for (uint32_t k = 0; k < 300; ++k) {
      const dvec3 c(box(rng), box(rng), box(rng));
      const double s = size(rng);
      for (int e = 0; e < 3; ++e) v.push_back(c + s * dvec3(box(rng), box(rng), box(rng)));
      t.push_back({3 * k, 3 * k + 1, 3 * k + 2});
    }
    w.add(v, t);
    const double D = ref::shadow_epsilon(w.g) / 1e-6;
    for (const Light& light : {point_light({0.3, 2.5, 0.4}), point_light({0.05, -0.1, 0.2}),
                               directional_light({-0.3, -1, 0.2}), spot_light({2, 2, 2}, {-1, -1, -1}, 40)}) {
      const Agreement a = compare_methods(w, light, 5000, seed * 17);
      std::printf("soup %u, light %d: %zu points (%zu on shadow edges), %zu shadowed, %zu disagreements "
                  "(worst boundary distance %.3g D)\n",
                  seed, int(light.type), a.points, a.on_edges, a.shadowed, a.disagreements,
                  a.worst_boundary_distance / D);
      EXPECT_LE(a.worst_boundary_distance, 1e-9 * D);
      EXPECT_GT(a.shadowed, a.points / 20);
      EXPECT_LT(a.shadowed, a.points);
    }
  }
}

// A closed mesh (an icosphere of 1280 triangles) over a floor: self-shadowing
// on the sphere's far side, its shadow on the floor.
TEST(ScanlineVersusRays, ClosedIcosphereOverAFloor) {
  World w;
  w.add_square(-4, 4, -4, 4, 0);
  std::vector<dvec3> v;
  std::vector<Tri> t;
  icosphere(3, 0.8, {0, 0, 1.2}, v, t);
  w.add(v, t);
  const double D = ref::shadow_epsilon(w.g) / 1e-6;
  for (const Light& light : {point_light({1, 0.5, 4}), directional_light({0.4, 0.2, -1})}) {
    const Agreement a = compare_methods(w, light, 20000, 11);
    std::printf("icosphere, light %d: %zu points (%zu on shadow edges), %zu shadowed, %zu disagreements "
                "(worst boundary distance %.3g D)\n",
                int(light.type), a.points, a.on_edges, a.shadowed, a.disagreements, a.worst_boundary_distance / D);
    EXPECT_LE(a.worst_boundary_distance, 1e-9 * D);
    EXPECT_GT(a.shadowed, a.points / 4);  // about half the sphere faces away
  }
}

// The stress positions of the light, each scan-line against the rays
// (compare_methods asserts nothing; the bound is checked here) and a closed
// form: a point light 1e6 away shadows like a directional light; a light
// inside a closed sphere lights the sphere's inside and leaves the floor
// dark; a light on the occluder's own plane (at its centre) is not blocked by
// it (the window ends ε before the light); a grazing light (N·L = 0.01).
TEST(ScanlineVersusRays, StressPositionsOfTheLight) {
  struct Case {
    const char* name;
    Light light;
    bool sphere;
    double occluder_height = 1;
  };
  const Case cases[] = {
      {"point light at 1e6", point_light(1e6 * glm::normalize(dvec3(-1, 0, 2))), false},
      {"inside a closed sphere", point_light({0.05, 0.02, 1.2}), true},
      {"on the occluder's plane", point_light({0, 0, 1}), false},
      {"on the floor", point_light({2, 1, 0}), false},
      {"grazing", directional_light({1, 0.3, -0.01}), false, 0.02},
  };
  for (const Case& c : cases) {
    World w;
    w.add_square(-4, 4, -4, 4, 0);
    if (c.sphere) {
      std::vector<dvec3> v;
      std::vector<Tri> t;
      icosphere(2, 0.5, {0, 0, 1.2}, v, t);
      w.add(v, t);
    } else {
      w.add_square(-0.5, 0.5, -0.5, 0.5, c.occluder_height);
    }
    const double D = ref::shadow_epsilon(w.g) / 1e-6;
    const Agreement a = compare_methods(w, c.light, 6000, 23);
    std::printf("%s: %zu points (%zu on shadow edges), %zu shadowed, %zu disagreements (worst %.3g D)\n", c.name,
                a.points, a.on_edges, a.shadowed, a.disagreements, a.worst_boundary_distance / D);
    EXPECT_LE(a.worst_boundary_distance, 1e-9 * D) << c.name;
    const ref::ShadowCasters casters(w.scene, w.g);
    ref::ScanlineShadows scan(casters, w.g, c.light);
    if (c.light.type == LightType::Point && c.light.position.z > 1e5) {
      // Nearly parallel rays along (1, 0, −2)/√5·(−1): the shadow is the
      // square moved by half its height along x, to within 1e-6.
      EXPECT_TRUE(both(casters, scan, c.light, 0, {0.5, 0.1, 0}));
      EXPECT_FALSE(both(casters, scan, c.light, 0, {1.01, 0, 0}));
      EXPECT_FALSE(both(casters, scan, c.light, 1, {-0.01, 0.2, 0}));
    } else if (c.sphere) {
      EXPECT_TRUE(both(casters, scan, c.light, 0, {1, -0.5, 0}));
      EXPECT_EQ(casters.crossings(c.light, {1, -0.5, 0}), 1u);
      const DrawTriangle& tri = w.g.triangles[100];
      const dvec3 P = (w.g.vertices[tri.v[0]].position + w.g.vertices[tri.v[1]].position +
                       w.g.vertices[tri.v[2]].position) / 3.0;
      EXPECT_FALSE(both(casters, scan, c.light, 100, P));
    } else if (c.light.position == dvec3(0, 0, 1)) {
      EXPECT_FALSE(both(casters, scan, c.light, 0, {0.3, 0.1, 0}));
    } else if (c.light.type == LightType::Directional) {
      // The occluder 0.02 over the floor, the light climbing 0.01 per unit:
      // the shadow is the square moved by (2, 0.6).
      EXPECT_TRUE(both(casters, scan, c.light, 0, {2, 0.6, 0}));
      EXPECT_TRUE(both(casters, scan, c.light, 0, {1.6, 1.0, 0}));
      EXPECT_FALSE(both(casters, scan, c.light, 0, {2.6, 0.6, 0}));
      EXPECT_FALSE(both(casters, scan, c.light, 0, {1.4, 0.6, 0}));
    }
  }
}

// The eye-inside test's count: the BVH's crossings against every triangle,
// from random points anywhere (inside the sphere, in the soup, outside).
TEST(ShadowCasters, CrossingsMatchBruteForce) {
  World w;
  std::vector<dvec3> v;
  std::vector<Tri> t;
  icosphere(2, 1, {0, 0, 0}, v, t);
  w.add(v, t);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> box(-1.5, 1.5);
  std::vector<dvec3> soup;
  std::vector<Tri> st;
  for (uint32_t k = 0; k < 200; ++k) {
    const dvec3 c(box(rng), box(rng), box(rng));
    for (int e = 0; e < 3; ++e) soup.push_back(c + 0.3 * dvec3(box(rng), box(rng), box(rng)));
    st.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  }
  w.add(soup, st);
  const ref::ShadowCasters casters(w.scene, w.g);
  size_t total = 0;
  for (const Light& light : {point_light({0.2, 0.1, 3}), point_light({0.1, 0, 0.1}), directional_light({1, 2, -3})})
    for (int k = 0; k < 2000; ++k) {
      const dvec3 P(box(rng), box(rng), box(rng));
      const size_t n = casters.crossings(light, P);
      ASSERT_EQ(n, brute_crossings(casters, light, P));
      EXPECT_EQ(casters.blocked(light, P), n > 0);
      total += n;
    }
  EXPECT_GT(total, 2000u);
}

// ================================================================= frames ==

// The floor seen from straight above, the square occluder under a directional
// light along (1, 0, −2): the shadow is [0, 1] × [−½, ½]. In every shading
// model a pixel well inside the shadow shows only the ambient term and one
// well outside the closed form of the lit floor; the shadow bits say which.
TEST(ShadowFrame, HostBackendDrawsTheExactShadow) {
  for (Shading shading : {Shading::Phong, Shading::Gouraud, Shading::Flat}) {
    World w;
    w.add_square(-4, 4, -4, 4, 0, true, false, shading);
    w.add_square(-0.5, 0.5, -0.5, 0.5, 1, true, false, shading);
    w.scene.objects[1].cull = Cull::Back;
    top_view(w, 64, 3);
    Scene& s = w.scene;
    Light lit_too = directional_light({0, 0, -1});
    lit_too.shadows = false;
    lit_too.intensity = dvec3(0.1);
    s.lights = {directional_light({1, 0, -2}), lit_too};
    const Material& m = s.materials[0];
    const double NL = 2 / std::sqrt(5.0);
    const dvec3 ambient = s.ambient * m.ka * m.Od;
    const dvec3 lit = ambient + m.kd * m.Od * (NL + 0.1);
    const dvec3 dark = ambient + m.kd * m.Od * 0.1;

    const ReferenceFrame f = render_reference(s, w.g);
    ASSERT_EQ(f.shadow.size(), size_t(64 * 64));
    EXPECT_EQ(f.shadow_method, "scanline");
    bool timed = false;
    for (const PassTime& p : f.frame.passes) timed |= p.name == "shadows";
    EXPECT_TRUE(timed);
    const std::unique_ptr<Backend> host = open_backend("host", "");
    const Frame frame = host->load(s, w.g, {})->render(FrameOutput::Linear);
    EXPECT_EQ(frame.linear.rgb, f.frame.linear.rgb);

    int in_shadow = 0, in_light = 0;
    const double px = 3.0 / 64;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const dvec3 P = floor_point(s, i, j);
        const size_t p = size_t(j) * 64 + i;
        if (std::abs(P.x) <= 0.5 + px && std::abs(P.y) <= 0.5 + px) continue;  // the occluder itself
        const double edge = std::min({std::abs(P.x), std::abs(P.x - 1), std::abs(std::abs(P.y) - 0.5)});
        if (edge < px) continue;
        const bool shadowed = P.x > 0 && P.x < 1 && std::abs(P.y) < 0.5;
        EXPECT_EQ(f.shadow[p], shadowed ? 1u : 0u) << i << "," << j;
        const float* rgb = f.frame.linear.at(i, j);
        const dvec3 expected = shadowed ? dark : lit;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], expected[c], 1e-6) << i << "," << j << " " << int(shading);
        (shadowed ? in_shadow : in_light)++;
      }
    EXPECT_GT(in_shadow, 20);
    EXPECT_GT(in_light, 1000);
  }
}

// A frame without shadowed lights has no shadow word and no shadow passes.
TEST(ShadowFrame, NoShadowedLightCostsNothing) {
  World w = floor_and_occluder();
  top_view(w, 16, 3);
  Light l = point_light({0, 0, 3});
  l.shadows = false;
  w.scene.lights = {l};
  const ReferenceFrame f = render_reference(w.scene, w.g);
  EXPECT_TRUE(f.shadow.empty());
  EXPECT_EQ(f.shadow_method, "");
  for (const PassTime& p : f.frame.passes) EXPECT_TRUE(p.name != "shadows" && p.name != "shadow_bvh") << p.name;
}

// Gouraud keeps a shadowed light's terms apart: under two shadowed point
// lights, a pixel lit by both equals the sum of the frames lit by each alone.
TEST(ShadowFrame, GouraudSplitsShadowedLights) {
  World w = floor_and_occluder();
  w.scene.objects[0].shading = Shading::Gouraud;
  top_view(w, 48, 6);
  const Light a = point_light({1.5, 0, 3}), b = point_light({-1.5, 0.5, 2.5});
  w.scene.lights = {a, b};
  const ReferenceFrame both_lights = render_reference(w.scene, w.g);
  w.scene.lights = {a};
  const ReferenceFrame only_a = render_reference(w.scene, w.g);
  w.scene.lights = {b};
  const ReferenceFrame only_b = render_reference(w.scene, w.g);
  const dvec3 ambient = w.scene.ambient * w.scene.materials[0].ka * w.scene.materials[0].Od;
  int both_dark = 0, one_dark = 0;
  for (size_t p = 0; p < both_lights.shadow.size(); ++p) {
    if (both_lights.triangle[p] < 0 || w.g.triangles[size_t(both_lights.triangle[p])].object != 0) continue;
    EXPECT_EQ(both_lights.shadow[p] & 1u, only_a.shadow[p]);
    EXPECT_EQ(both_lights.shadow[p] >> 1, only_b.shadow[p]);
    both_dark += both_lights.shadow[p] == 3;
    one_dark += both_lights.shadow[p] == 1 || both_lights.shadow[p] == 2;
    for (int c = 0; c < 3; ++c) {
      const double sum = double(only_a.frame.linear.rgb[3 * p + c]) + only_b.frame.linear.rgb[3 * p + c] - ambient[c];
      EXPECT_NEAR(both_lights.frame.linear.rgb[3 * p + c], sum, 1e-6);
    }
  }
  EXPECT_GT(one_dark, 20);
}

// The discontinuity mask marks both sides of a change in the shadow bits.
TEST(ShadowFrame, MaskMarksShadowBoundaries) {
  const int W = 6, H = 1;
  std::vector<int32_t> tri(W * H, 0);
  std::vector<uint32_t> region(W * H, 0);
  std::vector<uint64_t> shadow = {0, 0, 0, 2, 2, 2};
  DiscontinuityInputs in;
  in.width = W;
  in.height = H;
  in.triangle = &tri;
  in.region = &region;
  in.triangle_object = {0};
  in.triangle_polygon = {0};
  in.object_flat = {false};
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>(6, 0)));
  in.shadow = &shadow;
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>{0, 0, 1, 1, 0, 0}));
  std::vector<uint64_t> none;
  in.shadow = &none;  // a frame without shadowed lights
  EXPECT_EQ(discontinuity_mask(in), (std::vector<uint8_t>(6, 0)));
}

// SPEC §7's switch: the scan-line method up to 100 000 casting triangles, the
// ray test above. A grid of small casting triangles over a floor that does not
// cast; the scan-line frame's shadow bits are the ray test's.
TEST(ShadowFrame, RayTestAboveOneHundredThousandCasters) {
  for (const size_t target : {ref::kScanlineShadowLimit, ref::kScanlineShadowLimit + 1}) {
    World w;
    w.add_square(-4, 4, -4, 4, 0, /*casts=*/false);
    std::vector<dvec3> v;
    std::vector<Tri> t;
    const int side = 224;  // 2·224² = 100 352 triangles, trimmed to the target
    for (int r = 0; r <= side; ++r)
      for (int c = 0; c <= side; ++c) v.push_back({-0.5 + double(c) / side, -0.5 + double(r) / side, 1});
    for (int r = 0; r < side; ++r)
      for (int c = 0; c < side; ++c) {
        const uint32_t a = r * (side + 1) + c, b = a + 1, d = a + side + 1, e = d + 1;
        if (t.size() < target) t.push_back({a, b, e});
        if (t.size() < target) t.push_back({a, e, d});
      }
    w.add(v, t);
    top_view(w, 40, 3);
    w.scene.lights = {point_light({0, 0, 3})};
    const auto start = Clock::now();
    const ref::ShadowCasters casters(w.scene, w.g);
    std::printf("%zu casting triangles: BVH built in %.1f ms\n", casters.size(), ms_since(start));
    ASSERT_EQ(casters.size(), target);
    const ReferenceFrame f = render_reference(w.scene, w.g, &casters);
    EXPECT_EQ(f.shadow_method, target <= ref::kScanlineShadowLimit ? "scanline" : "raycast");
    const ReferenceFrame rays = render_reference(w.scene, w.g, &casters, /*force_ray_test=*/true);
    EXPECT_EQ(rays.shadow_method, "raycast");
    EXPECT_EQ(f.shadow, rays.shadow);
    size_t shadowed = 0;
    for (uint64_t bits : f.shadow) shadowed += bits != 0;
    EXPECT_GT(shadowed, 100u);
  }
}
