// The shadow-volume passes (kernels/shadow_volumes.cl) against their host
// twin: SPEC §7's exact definition in double — per visible pixel, whether
// the segment from the visible point to the light crosses a casting triangle
// farther than ε from both ends — on random soups, closed (icosphere), open
// and non-manifold casters under point, spot and directional lights, with
// the eye outside and inside a volume. Disagreements are reported and must
// lie on shadow boundaries: every one has a pixel of its 3×3 neighbourhood
// where the exact answer differs from its own. Also: the generated volume is
// closed, the device's facing and multiplicities equal the host's, depth
// culling changes no bit, masks are the same on 1 and 2 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <unistd.h>

#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "opencl/device_scene.h"
#include "opencl/frame_buffers.h"
#include "opencl/passes/raster.h"
#include "opencl/passes/shadow_volumes.h"
#include "opencl/passes/vertex_stage.h"
#include "opencl/raster_stream.h"
#include "opencl/renderer.h"
#include "opencl/shadow_geometry.h"
#include "scene/camera.h"
#include "support/cgal_data.h"
#include "support/kernel_harness.h"

using namespace clshade;
using namespace clshade::cl_runtime;
using clshade::testing::runtime;

namespace {

// --- scenes -------------------------------------------------------------

struct Mesh {
  std::vector<glm::dvec3> pos;
  std::vector<std::array<uint32_t, 3>> tris;
  bool casts = true;
};

// Appends a mesh as its own object (one polygon per triangle).
void add_mesh(Scene& s, SceneGeometry& g, const Mesh& m) {
  if (s.materials.empty()) s.materials.push_back(Material{});
  Object o;
  o.casts_shadows = m.casts;
  s.objects.push_back(o);
  ObjectRange r;
  r.first_vertex = uint32_t(g.vertices.size());
  r.first_triangle = uint32_t(g.triangles.size());
  r.first_polygon = uint32_t(g.polygons.size());
  for (const auto& p : m.pos) g.vertices.push_back({p, {0, 1, 0}, {0, 0}});
  for (const auto& t : m.tris) {
    const glm::dvec3 a = m.pos[t[0]], b = m.pos[t[1]], c = m.pos[t[2]];
    glm::dvec3 n = glm::cross(b - a, c - a);
    n = glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 1, 0);
    g.triangles.push_back({{t[0] + r.first_vertex, t[1] + r.first_vertex, t[2] + r.first_vertex},
                           uint32_t(s.objects.size() - 1), uint32_t(g.polygons.size())});
    g.polygons.push_back({n, (a + b + c) / 3.0, uint32_t(s.objects.size() - 1)});
  }
  r.vertex_count = uint32_t(m.pos.size());
  r.triangle_count = r.polygon_count = uint32_t(m.tris.size());
  g.objects.push_back(r);
  g.reports.emplace_back();
}

// A built-in primitive as SceneGeometry makes it (vertices split at uv seams).
Mesh primitive(const std::string& kind, int subdivisions, const Transform& tr) {
  Scene s;
  s.materials.push_back(Material{});
  Object o;
  Primitive p;
  p.kind = kind;
  p.subdivisions = subdivisions;
  o.mesh = p;
  o.transform = tr;
  s.objects.push_back(o);
  const SceneGeometry g = build_scene_geometry(s);
  Mesh m;
  for (const auto& v : g.vertices) m.pos.push_back(v.position);
  for (const auto& t : g.triangles) m.tris.push_back(t.v);
  return m;
}

Mesh floor_quad(double half, double y) {
  return Mesh{{{-half, y, -half}, {-half, y, half}, {half, y, half}, {half, y, -half}}, {{0, 1, 2}, {0, 2, 3}}, true};
}

// Random triangles of about `size` in the box [-1, 1] × [lo, hi] × [-1, 1].
Mesh soup(int n, double size, double lo, double hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), y(lo, hi), e(-size, size);
  Mesh m;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 c(u(rng), y(rng), u(rng));
    const uint32_t b = uint32_t(m.pos.size());
    for (int v = 0; v < 3; ++v) m.pos.push_back(c + glm::dvec3(e(rng), e(rng), e(rng)));
    m.tris.push_back({b, b + 1, b + 2});
  }
  return m;
}

Scene base_scene(int width = 200, int height = 150) {
  Scene s;
  s.image.width = width;
  s.image.height = height;
  s.camera.eye = {0.5, 3, 5};
  s.camera.target = {0, 0.4, 0};
  s.camera.fovy = 45;
  s.camera.near = 0.1;
  s.camera.far = 100;
  return s;
}

Light point_light(glm::dvec3 p, ShadowMethod m = ShadowMethod::Auto) {
  Light l;
  l.type = LightType::Point;
  l.position = p;
  l.shadows = true;
  l.shadow_method = m;
  return l;
}

Light directional_light(glm::dvec3 dir, ShadowMethod m = ShadowMethod::Auto) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(dir);
  l.shadows = true;
  l.shadow_method = m;
  return l;
}

Light spot_light(glm::dvec3 p, glm::dvec3 axis, ShadowMethod m = ShadowMethod::Auto) {
  Light l = point_light(p, m);
  l.type = LightType::Spot;
  l.direction = glm::normalize(axis);
  l.cutoff = 60;
  return l;
}

// --- the device: transform, clear, the raster stream, the shadow passes ----

struct Rig {
  Features features;
  DeviceScene scene;
  FrameBuffers buffers;
  RasterStream stream;
  ShadowVolumeScene volumes;
  cl::Program program;
  std::vector<std::unique_ptr<Pass>> passes;
  ShadowVolumesPass* shadow = nullptr;

  static KernelOptions keep(int tile) {
    KernelOptions o;
    o.keep_visibility = true;
    o.tile = tile;
    return o;
  }
  Rig(const Scene& s, const SceneGeometry& g, ShadowVolumeOptions options = {}, int tile = 16)
      : features(Features::of(s, g, keep(tile), FrameOutput::Linear)),
        scene(runtime().context, s, g, features),
        buffers(runtime().context, scene, features),
        stream(runtime().context,
               RasterInput{buffers.clip, scene.positions, scene.triangles_buffer, scene.objects, scene.frame,
                           scene.triangles},
               buffers.vis),
        volumes(runtime().context, s, g, features) {
    stream.tile_record = &buffers.tiles;  // as the renderer sets it: raster marks the tiles it draws in
    program = get_program(runtime(), assemble_program(features.defines(), render_program_files()),
                          features.build_options());
    passes.push_back(std::make_unique<TransformPass>(program, scene, buffers));
    passes.push_back(std::make_unique<ClearPass>(program, scene, buffers));
    stream.append_passes(program, passes);
    auto p = std::make_unique<ShadowVolumesPass>(program, features, volumes, scene, buffers, stream, options);
    shadow = p.get();
    passes.push_back(std::move(p));
  }
  // One frame; the shadow mask.
  std::vector<uint32_t> render(std::vector<PassTime>* times = nullptr) {
    Frame f;
    PassTimes t;
    FrameContext c{runtime().queue, t, f};
    for (auto& p : passes) p->enqueue(c);
    runtime().queue.finish();
    if (times) *times = t.resolve();
    return clshade::testing::read_back<uint32_t>(buffers.shadow_mask, scene.pixels());
  }
  std::vector<uint64_t> keys() { return clshade::testing::read_back<uint64_t>(buffers.vis, scene.pixels()); }
};

// --- the host twin: SPEC §7's definition in double --------------------------

double scene_epsilon(const SceneGeometry& g) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& t : g.triangles)
    for (uint32_t v : t.v) {
      lo = glm::min(lo, g.vertices[v].position);
      hi = glm::max(hi, g.vertices[v].position);
    }
  return 1e-6 * glm::length(hi - lo);
}

// The parameter s of o + s·d on triangle abc (Möller–Trumbore), or -1.
double segment_hit(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
                   const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0) return -1;
  const glm::dvec3 tv = o - a;
  const double u = glm::dot(tv, pv) / det;
  if (u < 0 || u > 1) return -1;
  const glm::dvec3 qv = glm::cross(tv, e1);
  const double v = glm::dot(d, qv) / det;
  if (v < 0 || u + v > 1) return -1;
  return glm::dot(e2, qv) / det;
}

// SPEC §7's definition in double at the visible point of the device's key
// (the pixel ray meeting that triangle's plane): bit k for the k-th shadowed light.
class ExactShadows {
 public:
  ExactShadows(const Scene& s, const SceneGeometry& g)
      : s_(s), g_(g), cam_(camera_matrices(s.camera, s.image.width, s.image.height)), eps_(scene_epsilon(g)) {
    for (const auto& t : g.triangles)
      if (s.objects[t.object].casts_shadows)
        casters_.push_back(
            {g.vertices[t.v[0]].position, g.vertices[t.v[1]].position, g.vertices[t.v[2]].position});
  }
  uint32_t at(const std::vector<uint64_t>& keys, int i, int j) const {
    const int W = s_.image.width, H = s_.image.height;
    const uint64_t key = keys[size_t(j) * W + i];
    if (key == CLS_BACKGROUND_KEY) return 0;
    const DrawTriangle& t = g_.triangles[key & 0xFFFFFFFFu];
    const glm::dvec3 a = g_.vertices[t.v[0]].position, b = g_.vertices[t.v[1]].position,
                     c = g_.vertices[t.v[2]].position, n = glm::cross(b - a, c - a);
    const Ray ray = camera_ray(cam_, pixel_ndc(i, j, W, H));
    const glm::dvec3 P = ray.origin + ray.direction * (glm::dot(n, a - ray.origin) / glm::dot(n, ray.direction));
    uint32_t mask = 0;
    int bit = 0;
    for (const Light& l : s_.lights) {
      if (!l.shadows) continue;
      const bool directional = l.type == LightType::Directional;
      const glm::dvec3 d = directional ? -l.direction : l.position - P;
      const double len = glm::length(d);
      for (const auto& tri : casters_) {
        const double u = segment_hit(P, d, tri[0], tri[1], tri[2]);
        if (u > 0 && u * len > eps_ && (directional || u * len < len - eps_)) {
          mask |= 1u << bit;
          break;
        }
      }
      ++bit;
    }
    return mask;
  }

 private:
  const Scene& s_;
  const SceneGeometry& g_;
  const CameraMatrices cam_;
  const double eps_;
  std::vector<std::array<glm::dvec3, 3>> casters_;
};

std::vector<uint32_t> exact_masks(const Scene& s, const SceneGeometry& g, const std::vector<uint64_t>& keys) {
  const ExactShadows exact(s, g);
  std::vector<uint32_t> mask(keys.size(), 0);
  for (int j = 0; j < s.image.height; ++j)
    for (int i = 0; i < s.image.width; ++i) mask[size_t(j) * s.image.width + i] = exact.at(keys, i, j);
  return mask;
}

struct MaskDiff {
  int drawn = 0, shadowed = 0;  // visible pixels; of those, in shadow by the host
  int differ = 0;               // device and host disagree
  int off_boundary = 0;         // ... where the host's 3×3 neighbourhood agrees with itself
};

MaskDiff compare(const std::vector<uint32_t>& dev, const std::vector<uint32_t>& host, const std::vector<uint64_t>& keys,
                 int W, int H, int bit) {
  MaskDiff d;
  auto at = [&](const std::vector<uint32_t>& m, int i, int j) { return (m[size_t(j) * W + i] >> bit) & 1u; };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (keys[size_t(j) * W + i] == CLS_BACKGROUND_KEY) {
        EXPECT_EQ(at(dev, i, j), 0u) << "background pixel " << i << "," << j << " marked in shadow";
        continue;
      }
      ++d.drawn;
      d.shadowed += at(host, i, j);
      if (at(dev, i, j) == at(host, i, j)) continue;
      ++d.differ;
      bool boundary = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int x = i + di, y = j + dj;
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          boundary = boundary || at(host, x, y) != at(host, i, j);
        }
      if (!boundary) {
        ++d.off_boundary;
        if (d.off_boundary <= 5) std::printf("    off the boundary: pixel (%d, %d), host %u\n", i, j, at(host, i, j));
      }
    }
  return d;
}

// The kernels' z-fail as SPEC §7 words it: far caps, every polygon behind the points.
ShadowVolumeOptions counted_zfail(ShadowVolumeOptions o = {}) {
  o.zfail_from_eye = false;
  return o;
}

const char* method_name(ShadowMethod m) {
  return m == ShadowMethod::ZPass ? "zpass" : m == ShadowMethod::ZFail ? "zfail" : "auto";
}

// Renders `s` with every light's method set to `m` and compares each
// volume light's bit with the exact definition; returns the device mask.
std::vector<uint32_t> expect_exact(const char* what, Scene s, const SceneGeometry& g, ShadowMethod m,
                                   int max_differ_per_mille = 20) {
  for (Light& l : s.lights) l.shadow_method = m;
  Rig rig(s, g);
  const std::vector<uint32_t> dev = rig.render();
  if (m == ShadowMethod::ZFail) {
    // z-fail counted from the eye (the z-pass lists plus the eye's volumes)
    // is the kernels' count behind every point, bit for bit
    Rig behind(s, g, counted_zfail());
    EXPECT_EQ(behind.render(), dev) << what << ": z-fail from the eye against z-fail counted behind the points";
    const ShadowTopology topo = build_shadow_topology(s, g);
    for (const ShadowLightStats& st : rig.shadow->stats()) {
      const bool clear = count_volumes_at(topo, s.lights[size_t(st.light)], s.camera.eye).clear;
      EXPECT_EQ(st.from_eye, s.camera.projection == Projection::Perspective && clear) << what << ", light " << st.bit;
    }
    for (const ShadowLightStats& st : behind.shadow->stats()) EXPECT_FALSE(st.from_eye) << what;
  }
  const std::vector<uint64_t> keys = rig.keys();
  const std::vector<uint32_t> host = exact_masks(s, g, keys);
  const int W = s.image.width, H = s.image.height;
  for (size_t k = 0; k < rig.shadow->stats().size(); ++k) {
    const ShadowLightStats& st = rig.shadow->stats()[k];
    const MaskDiff d = compare(dev, host, keys, W, H, int(st.bit));
    std::printf("[%s, %s, light %u: %s] %d pixels drawn, %d in shadow; %d differ from the exact test, %d off a "
                "shadow boundary; %u polygons, %llu of %llu polygon-tile pairs kept (%llu whole-tile)\n",
                what, method_name(m), st.bit, st.zfail ? "z-fail" : "z-pass", d.drawn, d.shadowed, d.differ,
                d.off_boundary, st.polygons, (unsigned long long)st.kept, (unsigned long long)st.pairs,
                (unsigned long long)st.constant);
    EXPECT_GT(d.drawn, 1000) << what;
    EXPECT_GT(d.shadowed, 50) << what << ": the scene should show shadows";
    EXPECT_EQ(d.off_boundary, 0) << what;
    EXPECT_LE(d.differ * 1000, max_differ_per_mille * d.drawn) << what;
  }
  return dev;
}

void expect_all_methods(const char* what, const Scene& s, const SceneGeometry& g) {
  for (ShadowMethod m : {ShadowMethod::ZPass, ShadowMethod::ZFail, ShadowMethod::Auto}) expect_exact(what, s, g, m);
}

// --- the volume as a surface ----------------------------------------------

// Each directed edge of the generated polygons as often one way as the other
// (weighted by multiplicity). Vertices: welded ids; u∞ as ~u; a directional
// light's one point at infinity as ~0u >> 1.
void expect_closed(const ShadowTopology& t, const std::vector<ClsShadowPolygon>& polys, bool directional,
                   const char* what) {
  std::map<std::pair<uint64_t, uint64_t>, long> net;
  auto add = [&](uint64_t x, uint64_t y, long w) {
    if (x < y) net[{x, y}] += w;
    else net[{y, x}] -= w;
  };
  const uint64_t inf = 1ull << 40, delta = 1ull << 41;
  size_t live = 0;
  for (const ClsShadowPolygon& q : polys) {
    if (q.weight == 0) continue;
    ++live;
    std::vector<uint64_t> v;
    const uint32_t kind = CLS_SVP_KIND(q.flags);
    if (kind == CLS_SVP_SIDE) {
      const ClsShadowEdge& e = t.edges[q.source];
      v = {e.v, e.u};
      if (directional) v.push_back(delta);
      else v.insert(v.end(), {e.u + inf, e.v + inf});
    } else {
      const ClsCaster& c = t.casters[q.source];
      v = {c.a, c.b, c.c};
      if (q.flags & CLS_SVP_FLIPPED) std::swap(v[1], v[2]);
      if (kind == CLS_SVP_FAR) v = {v[0] + inf, v[2] + inf, v[1] + inf};
    }
    ASSERT_EQ(v.size(), CLS_SVP_EDGES(q.flags)) << what;
    for (size_t k = 0; k < v.size(); ++k) add(v[k], v[(k + 1) % v.size()], q.weight);
  }
  size_t open = 0;
  for (const auto& [edge, w] : net) open += w != 0;
  std::printf("[%s] %zu polygons, %zu distinct edges, %zu not closed\n", what, live, net.size(), open);
  EXPECT_GT(live, 0u) << what;
  EXPECT_EQ(open, 0u) << what;
}

// --- the scenes of the tests ------------------------------------------------

struct TestScene {
  Scene scene;
  SceneGeometry geometry;
};

TestScene soup_scene(uint32_t seed, Light light) {
  TestScene t;
  t.scene = base_scene();
  t.scene.lights.push_back(light);
  add_mesh(t.scene, t.geometry, floor_quad(4, 0));
  add_mesh(t.scene, t.geometry, soup(60, 0.35, 0.4, 1.6, seed));
  return t;
}

TestScene sphere_scene(Light light) {
  TestScene t;
  t.scene = base_scene();
  t.scene.lights.push_back(light);
  add_mesh(t.scene, t.geometry, floor_quad(4, 0));
  Transform tr;
  tr.translate = {0, 1, 0};
  tr.scale = glm::dvec3(0.7);
  add_mesh(t.scene, t.geometry, primitive("sphere", 2, tr));
  return t;
}

}  // namespace

TEST(ShadowVolume, RandomSoupsUnderAPointLight) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    TestScene t = soup_scene(seed, point_light({1.5, 4, 1}));
    ASSERT_EQ(volumes_containing(build_shadow_topology(t.scene, t.geometry), t.scene.lights[0], t.scene.camera.eye), 0);
    expect_all_methods(("soup " + std::to_string(seed)).c_str(), t.scene, t.geometry);
  }
}

TEST(ShadowVolume, ClosedMeshUnderPointSpotAndDirectionalLights) {
  expect_all_methods("icosphere, point", sphere_scene(point_light({1.5, 4, 1})).scene,
                     sphere_scene(point_light({1.5, 4, 1})).geometry);
  const TestScene spot = sphere_scene(spot_light({-1, 3.5, 1.5}, {0.3, -1, -0.4}));
  expect_all_methods("icosphere, spot", spot.scene, spot.geometry);
  const TestScene dir = sphere_scene(directional_light({-0.4, -1, -0.3}));
  expect_all_methods("icosphere, directional", dir.scene, dir.geometry);
}

TEST(ShadowVolume, OpenMeshAndNonManifoldFan) {
  TestScene t;
  t.scene = base_scene();
  t.scene.lights.push_back(point_light({0.5, 4, 1.5}));
  add_mesh(t.scene, t.geometry, floor_quad(4, 0));
  Transform tr;  // a tilted open plane
  tr.translate = {-0.8, 1.2, 0};
  tr.rotate_axis = {1, 0, 1};
  tr.rotate_degrees = 30;
  add_mesh(t.scene, t.geometry, primitive("plane", 3, tr));
  // a fan of four triangles around one edge (non-manifold), two wound each way
  Mesh fan;
  fan.pos = {{0.8, 0.6, -0.4}, {0.8, 1.4, -0.4}, {1.3, 1.0, -0.4}, {0.8, 1.0, 0.1}, {0.4, 1.0, -0.6}, {1.1, 0.9, -0.9}};
  fan.tris = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 0, 5}};
  add_mesh(t.scene, t.geometry, fan);
  expect_all_methods("open plane and fan", t.scene, t.geometry);
}

// The eye below where each test puts a roof at y = 2, over a floor, with a
// point light above: the two eye-inside-a-volume cases below.
TestScene eye_below_a_roof() {
  TestScene t;
  t.scene = base_scene();
  t.scene.camera.eye = {0, 1.2, 2.5};
  t.scene.camera.target = {0, 0.3, -1};
  t.scene.lights.push_back(point_light({0, 5, 1}));
  add_mesh(t.scene, t.geometry, floor_quad(4, 0));
  return t;
}

// z-pass counts w(P) − w(eye): wrong where the eye lies in a volume (the
// chapter's warning); z-fail and auto (which then picks z-fail) are right.
TEST(ShadowVolume, EyeInsideAVolume) {
  TestScene t = eye_below_a_roof();
  // a roof over the eye (seen from below: culled, yet it casts), with holes' worth of soup under it
  add_mesh(t.scene, t.geometry,
           Mesh{{{-1.5, 2, 0.5}, {1.5, 2, 0.5}, {1.5, 2, 3.5}, {-1.5, 2, 3.5}}, {{0, 2, 1}, {0, 3, 2}}, true});
  add_mesh(t.scene, t.geometry, soup(30, 0.3, 0.3, 1.2, 7));
  ASSERT_GT(volumes_containing(build_shadow_topology(t.scene, t.geometry), t.scene.lights[0], t.scene.camera.eye), 0);
  expect_exact("eye inside, zfail", t.scene, t.geometry, ShadowMethod::ZFail);
  expect_exact("eye inside, auto", t.scene, t.geometry, ShadowMethod::Auto);
  Scene zp = t.scene;
  zp.lights[0].shadow_method = ShadowMethod::ZPass;
  Rig rig(zp, t.geometry);
  const std::vector<uint32_t> dev = rig.render();
  const std::vector<uint64_t> keys = rig.keys();
  const MaskDiff d = compare(dev, exact_masks(zp, t.geometry, keys), keys, zp.image.width, zp.image.height, 0);
  std::printf("[eye inside, zpass] %d of %d pixels differ from the exact test (%d off a boundary)\n", d.differ,
              d.drawn, d.off_boundary);
  EXPECT_GT(d.differ * 10, d.drawn) << "z-pass should be visibly wrong with the eye inside a volume";
}

// The segment from the eye to the light runs along the shared diagonal of a
// roof's two triangles: the host's count of the eye's volumes is not clear
// of ties (it meets both triangles), so z-fail counts behind the points.
TEST(ShadowVolume, EyeOnATieCountsBehindThePoints) {
  TestScene t = eye_below_a_roof();
  add_mesh(t.scene, t.geometry, soup(30, 0.3, 0.3, 1.2, 7));
  const double z = 2.5 - 1.5 * (2 - 1.2) / 3.8;  // where the segment crosses y = 2
  add_mesh(t.scene, t.geometry,
           Mesh{{{-1, 2, z}, {0, 2, z + 1}, {1, 2, z}, {0, 2, z - 1}}, {{0, 1, 2}, {0, 2, 3}}, true});
  const VolumeCount at = count_volumes_at(build_shadow_topology(t.scene, t.geometry), t.scene.lights[0],
                                          t.scene.camera.eye);
  EXPECT_FALSE(at.clear);
  EXPECT_GT(at.volumes, 0);
  expect_exact("eye on a tie, zfail", t.scene, t.geometry, ShadowMethod::ZFail);
  VolumeCount off = count_volumes_at(build_shadow_topology(t.scene, t.geometry), t.scene.lights[0],
                                     t.scene.camera.eye + glm::dvec3(0, 0, 0.3));  // through the upper triangle
  EXPECT_TRUE(off.clear);
  EXPECT_EQ(off.volumes, 1);
}

TEST(ShadowVolume, OrthographicCameraCountsZFail) {
  TestScene t = sphere_scene(point_light({1.5, 4, 1}));
  t.scene.camera.projection = Projection::Orthographic;
  t.scene.camera.height = 5;
  expect_exact("orthographic, auto", t.scene, t.geometry, ShadowMethod::Auto);
  expect_exact("orthographic, zfail", t.scene, t.geometry, ShadowMethod::ZFail);
  TestScene d = soup_scene(4, directional_light({0.3, -1, 0.2}));
  d.scene.camera.projection = Projection::Orthographic;
  d.scene.camera.height = 5;
  expect_exact("orthographic soup, directional", d.scene, d.geometry, ShadowMethod::ZPass);
  expect_exact("orthographic soup, directional", d.scene, d.geometry, ShadowMethod::Auto);
}

TEST(ShadowVolume, MethodsAgreeWithTheEyeOutside) {
  TestScene t = sphere_scene(point_light({1.5, 4, 1}));
  add_mesh(t.scene, t.geometry, soup(40, 0.3, 0.4, 1.8, 11));
  std::vector<uint32_t> masks[3];
  int k = 0;
  for (ShadowMethod m : {ShadowMethod::ZPass, ShadowMethod::ZFail, ShadowMethod::Auto}) {
    Scene s = t.scene;
    s.lights[0].shadow_method = m;
    Rig rig(s, t.geometry);
    masks[k++] = rig.render();
  }
  size_t zp_zf = 0, zp_auto = 0;
  for (size_t p = 0; p < masks[0].size(); ++p) {
    zp_zf += masks[0][p] != masks[1][p];
    zp_auto += masks[0][p] != masks[2][p];
  }
  std::printf("[methods] z-pass and z-fail differ in %zu of %zu pixels, z-pass and auto in %zu\n", zp_zf,
              masks[0].size(), zp_auto);
  EXPECT_EQ(zp_auto, 0u) << "auto counts z-pass with the eye outside every volume";
  EXPECT_LE(zp_zf * 1000, masks[0].size() * 2);
}

TEST(ShadowVolume, VolumesAreClosedAndSignsMatchTheHostTwin) {
  struct Case {
    const char* what;
    TestScene t;
  };
  std::vector<Case> cases;
  cases.push_back({"soup, point", soup_scene(5, point_light({1.5, 4, 1}, ShadowMethod::ZFail))});
  cases.push_back({"icosphere, spot", sphere_scene(spot_light({-1, 3.5, 1.5}, {0.3, -1, -0.4}, ShadowMethod::ZFail))});
  cases.push_back({"icosphere, directional",  // z-fail: z-pass leaves out the drawn caps
                   sphere_scene(directional_light({-0.4, -1, -0.3}, ShadowMethod::ZFail))});
  cases.push_back({"soup, light inside", soup_scene(6, point_light({0.1, 1.0, 0.1}, ShadowMethod::ZFail))});
  for (Case& c : cases) {
    Rig rig(c.t.scene, c.t.geometry, counted_zfail());  // with far caps: a closed surface
    rig.render();
    const std::vector<ClsShadowPolygon> polys = rig.shadow->last_polygons(runtime().queue);
    const ShadowTopology& topo = rig.volumes.topology;
    const Light& light = c.t.scene.lights[0];
    expect_closed(topo, polys, light.type == LightType::Directional, c.what);
    // the device's facing (caps' flipped bits) and multiplicities (sides' weights) against the host twin's
    const std::vector<int> facing = caster_facing(topo, light), m = edge_multiplicity(topo, facing);
    const size_t C = topo.casters.size();
    // the polygons come densely, in no fixed order: each names its caster or edge
    std::vector<int> dev_facing(C, 0), dev_m(topo.edges.size(), 0), near_caps(C, 0), sides(topo.edges.size(), 0);
    for (const ClsShadowPolygon& q : polys) {
      ASSERT_NE(q.weight, 0) << c.what << ": only polygons with a weight are written";
      if (CLS_SVP_KIND(q.flags) == CLS_SVP_NEAR) {
        dev_facing[q.source] = (q.flags & CLS_SVP_FLIPPED) ? -1 : 1;
        ++near_caps[q.source];
      } else if (CLS_SVP_KIND(q.flags) == CLS_SVP_SIDE) {
        dev_m[q.source] = q.weight;
        ++sides[q.source];
      }
    }
    EXPECT_EQ(*std::max_element(near_caps.begin(), near_caps.end()), 1) << c.what;
    EXPECT_LE(*std::max_element(sides.begin(), sides.end()), 1) << c.what;
    int facing_differ = 0, m_differ = 0;
    for (size_t i = 0; i < C; ++i) facing_differ += dev_facing[i] != facing[i];
    for (size_t e = 0; e < topo.edges.size(); ++e) m_differ += dev_m[e] != m[e];
    std::printf("[%s] %zu casters, %zu edges: facing differs for %d, multiplicity for %d\n", c.what, C,
                topo.edges.size(), facing_differ, m_differ);
    EXPECT_EQ(facing_differ, 0) << c.what;
    EXPECT_EQ(m_differ, 0) << c.what;
  }
}

// An edge shared by two casters cancels (multiplicity 0): two coplanar
// triangles sharing an edge cast their union quad's shadow, whichever
// diagonal splits it, and a soup of the same triangles (every triangle its
// own vertices, welded by position) the same.
TEST(ShadowVolume, SharedEdgesCancel) {
  const std::vector<glm::dvec3> q = {{-0.7, 1.2, -0.6}, {0.8, 1.2, -0.5}, {0.7, 1.3, 0.6}, {-0.6, 1.3, 0.7}};
  const std::vector<Mesh> variants = {
      Mesh{q, {{0, 2, 1}, {0, 3, 2}}, true},                                      // one diagonal
      Mesh{q, {{0, 3, 1}, {1, 3, 2}}, true},                                      // the other
      Mesh{{q[0], q[2], q[1], q[0], q[3], q[2]}, {{0, 1, 2}, {3, 4, 5}}, true}};  // a soup
  std::vector<std::vector<uint32_t>> masks;
  for (const Mesh& m : variants) {
    TestScene t;
    t.scene = base_scene();
    t.scene.lights.push_back(point_light({0.3, 4, 0.5}));
    add_mesh(t.scene, t.geometry, floor_quad(4, 0));
    add_mesh(t.scene, t.geometry, m);
    masks.push_back(expect_exact("quad", t.scene, t.geometry, ShadowMethod::Auto));
    Rig rig(t.scene, t.geometry);
    rig.render();
    EXPECT_EQ(rig.shadow->stats()[0].polygons, 4u + 8u) << "the quad's and the floor's two caps and four sides each";
  }
  int differ = 0;
  for (size_t p = 0; p < masks[0].size(); ++p) differ += (masks[0][p] != masks[1][p]) + (masks[0][p] != masks[2][p]);
  EXPECT_EQ(differ, 0);
}

TEST(ShadowVolume, DepthCullingChangesNoBit) {
  for (ShadowMethod m : {ShadowMethod::ZPass, ShadowMethod::ZFail}) {
    TestScene t = sphere_scene(point_light({1.5, 4, 1}, m));
    add_mesh(t.scene, t.geometry, soup(40, 0.3, 0.4, 1.8, 12));
    ShadowVolumeOptions on = counted_zfail(), off = counted_zfail();  // z-fail: its own culling, before the points
    off.depth_cull = false;
    Rig culled(t.scene, t.geometry, on), all(t.scene, t.geometry, off);
    const std::vector<uint32_t> a = culled.render(), b = all.render();
    EXPECT_EQ(a, b) << method_name(m);
    const ShadowLightStats &sa = culled.shadow->stats()[0], &sb = all.shadow->stats()[0];
    std::printf("[culling, %s] %llu polygon-tile pairs, %llu met by a ray, %llu kept with depth culling\n",
                method_name(m), (unsigned long long)sa.pairs, (unsigned long long)sa.met,
                (unsigned long long)sa.kept);
    EXPECT_EQ(sa.pairs, sb.pairs);
    EXPECT_EQ(sa.met, sb.met);
    EXPECT_EQ(sb.kept, sb.met);
    EXPECT_LT(sa.kept, sa.met) << "depth culling should remove some pairs here";
  }
}

// The tile rows' column spans (rounded inward, with twice the tile test's
// margin) hold every tile the tile test admits: binning each polygon over
// its whole box meets and keeps the same pairs and gives the same mask.
TEST(ShadowVolume, RowSpansHoldEveryTileMet) {
  for (ShadowMethod m : {ShadowMethod::ZPass, ShadowMethod::ZFail}) {
    TestScene t = sphere_scene(point_light({1.5, 4, 1}, m));
    add_mesh(t.scene, t.geometry, soup(60, 0.2, 0.4, 1.8, 21));
    ShadowVolumeOptions box = counted_zfail();
    box.row_spans = false;
    Rig spans(t.scene, t.geometry, counted_zfail()), whole(t.scene, t.geometry, box);
    const std::vector<uint32_t> a = spans.render(), b = whole.render();
    EXPECT_EQ(a, b) << method_name(m);
    const ShadowLightStats &sa = spans.shadow->stats()[0], &sb = whole.shadow->stats()[0];
    std::printf("[row spans, %s] %llu pairs in the spans, %llu in the boxes; %llu met, %llu kept\n", method_name(m),
                (unsigned long long)sa.pairs, (unsigned long long)sb.pairs, (unsigned long long)sa.met,
                (unsigned long long)sa.kept);
    EXPECT_EQ(sa.met, sb.met) << method_name(m);
    EXPECT_EQ(sa.kept, sb.kept) << method_name(m);
    EXPECT_LT(sa.pairs, sb.pairs) << "the spans should leave out some tiles of the boxes here";
  }
}

// shadow_count_x8 gives shadow_count's mask bit for bit.
TEST(ShadowVolume, EightWideCountsTheSame) {
  std::vector<std::pair<const char*, TestScene>> cases;
  cases.push_back({"soup, z-pass", soup_scene(8, point_light({1.5, 4, 1}, ShadowMethod::ZPass))});
  cases.push_back({"icosphere, z-fail", sphere_scene(point_light({1.5, 4, 1}, ShadowMethod::ZFail))});
  TestScene ortho = sphere_scene(directional_light({-0.4, -1, -0.3}));
  ortho.scene.camera.projection = Projection::Orthographic;
  ortho.scene.camera.height = 5;
  cases.push_back({"orthographic", ortho});
  for (auto& [what, t] : cases)
    for (int tile : {16, 8}) {  // row_groups' run bits: 16 rows of 2 runs, 8 rows of 1
      ShadowVolumeOptions scalar = counted_zfail();
      scalar.eight_wide = false;
      Rig a(t.scene, t.geometry, counted_zfail(), tile), b(t.scene, t.geometry, scalar, tile);
      const std::vector<uint32_t> ma = a.render(), mb = b.render();
      size_t shadowed = 0;
      for (uint32_t m : ma) shadowed += m != 0;
      std::printf("[8-wide, %s, tile %d] %zu pixels in shadow\n", what, tile, shadowed);
      EXPECT_GT(shadowed, 100u) << what;
      EXPECT_EQ(ma, mb) << what << ", tile " << tile;
    }
}

TEST(ShadowVolume, SeveralLightsKeepTheirOwnBits) {
  TestScene t = sphere_scene(point_light({1.5, 4, 1}, ShadowMethod::ZPass));
  t.scene.lights.push_back(directional_light({-0.4, -1, -0.3}, ShadowMethod::ZFail));
  Light unshadowed = point_light({0, 5, 0});
  unshadowed.shadows = false;
  t.scene.lights.push_back(unshadowed);
  t.scene.lights.push_back(spot_light({-1, 3.5, 1.5}, {0.3, -1, -0.4}));
  const std::vector<uint32_t> dev = expect_exact("three shadowed lights", t.scene, t.geometry, ShadowMethod::Auto);
  uint32_t bits = 0;
  for (uint32_t m : dev) bits |= m;
  EXPECT_EQ(bits, 7u);
}

// The renderer runs the pass right after the raster stream.
TEST(ShadowVolume, RendererRunsThePasses) {
  TestScene t = sphere_scene(point_light({1.5, 4, 1}));
  KernelOptions keep;
  keep.keep_visibility = true;
  OpenCLRenderer r(runtime(), t.scene, t.geometry, keep);
  Frame f = r.render(FrameOutput::Linear);
  bool timed = false;
  for (const PassTime& p : f.passes) timed = timed || p.name == "shadow_count";
  EXPECT_TRUE(timed);
  Rig rig(t.scene, t.geometry);
  const std::vector<uint32_t> rig_mask = rig.render();
  EXPECT_EQ(r.shadow_masks(), std::vector<uint64_t>(rig_mask.begin(), rig_mask.end()));
  TestScene plain = sphere_scene(point_light({1.5, 4, 1}));
  plain.scene.lights[0].shadows = false;
  OpenCLRenderer u(runtime(), plain.scene, plain.geometry, keep);
  Frame g = u.render(FrameOutput::Linear);
  for (const PassTime& p : g.passes) EXPECT_EQ(p.name.rfind("shadow", 0), std::string::npos) << p.name;
  EXPECT_TRUE(u.shadow_masks().empty());
}

// The masks of a fixed scene, for DeterministicAcrossThreadCounts: written
// to $CLSHADE_SHADOW_MASK_OUT when set.
TEST(ShadowVolume, DISABLED_WriteMasks) {
  const char* out = std::getenv("CLSHADE_SHADOW_MASK_OUT");
  ASSERT_NE(out, nullptr);
  TestScene t = sphere_scene(point_light({1.5, 4, 1}, ShadowMethod::ZPass));
  add_mesh(t.scene, t.geometry, soup(60, 0.3, 0.4, 1.8, 21));
  t.scene.lights.push_back(spot_light({-1, 3.5, 1.5}, {0.3, -1, -0.4}, ShadowMethod::ZFail));
  Rig rig(t.scene, t.geometry);
  std::ofstream f(out, std::ios::binary);
  for (int k = 0; k < 2; ++k) {
    const std::vector<uint32_t> m = rig.render();
    f.write(reinterpret_cast<const char*>(m.data()), std::streamsize(4 * m.size()));
  }
}

TEST(ShadowVolume, DeterministicAcrossThreadCounts) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("clshade_svol_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<std::string> files;
  for (const char* threads : {"1", "2", "2"}) {
    const fs::path out = dir / (std::string("mask_") + threads + "_" + std::to_string(files.size()));
    const std::string cmd = std::string("POCL_MAX_PTHREAD_COUNT=") + threads + " CLSHADE_SHADOW_MASK_OUT='" +
                            out.string() + "' '" + fs::read_symlink("/proc/self/exe").string() +
                            "' --gtest_also_run_disabled_tests --gtest_filter=ShadowVolume.DISABLED_WriteMasks"
                            " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(out, std::ios::binary);
    files.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  fs::remove_all(dir);
  ASSERT_GT(files[0].size(), 0u);
  const size_t half = files[0].size() / 2;
  EXPECT_EQ(files[0].substr(0, half), files[0].substr(half)) << "two frames of one run differ";
  EXPECT_EQ(files[0], files[1]) << "1 and 2 threads differ";
  EXPECT_EQ(files[1], files[2]) << "two runs differ";
  size_t shadowed = 0;
  for (size_t k = 0; k + 4 <= files[0].size(); k += 4) shadowed += files[0][k] != 0;
  EXPECT_GT(shadowed, 1000u);
}

// The armadillo on its floor (52 002 casters, self-shadowing, a jagged
// terminator) at 960×540: the device's mask against the exact test at every
// 7th pixel, z-pass and z-fail; a disagreement must have an exact answer
// that differs in its 3×3 neighbourhood.
Scene armadillo_scene(int width, SceneGeometry* g) {
  const std::string mesh = clshade::testing::cgal_mesh("armadillo.off");
  EXPECT_FALSE(mesh.empty()) << "needs Debian's libcgal-demo (" << clshade::testing::kCgalArchive << ")";
  Scene s = base_scene(width, width * 9 / 16);
  s.camera.eye = {0, 0.3, 3.7};
  s.camera.target = {0, 0.05, 0};
  s.camera.fovy = 40;
  s.materials.push_back(Material{});
  Object o;
  o.mesh = MeshFile{mesh};
  o.transform.translate = {0, -0.318, 0};
  o.transform.rotate_degrees = 180;
  o.transform.scale = glm::dvec3(0.0148);
  s.objects.push_back(o);
  s.lights.push_back(point_light({2, 3, 2.5}, ShadowMethod::ZPass));
  *g = build_scene_geometry(s);
  double lo = 1e300;
  for (const auto& v : g->vertices) lo = std::min(lo, v.position.y);
  add_mesh(s, *g, floor_quad(3, lo));
  return s;
}

TEST(ShadowVolume, ArmadilloAgainstTheExactTest) {
  SceneGeometry g;
  Scene s = armadillo_scene(960, &g);
  if (g.triangles.empty()) return;
  for (ShadowMethod m : {ShadowMethod::ZPass, ShadowMethod::ZFail}) {
    s.lights[0].shadow_method = m;
    Rig rig(s, g);
    const std::vector<uint32_t> dev = rig.render();
    const std::vector<uint64_t> keys = rig.keys();
    if (m == ShadowMethod::ZFail) {  // from the eye, and counted behind the points: the same bits
      ASSERT_TRUE(rig.shadow->stats()[0].from_eye);
      Rig behind(s, g, counted_zfail());
      EXPECT_EQ(behind.render(), dev) << "z-fail from the eye against z-fail counted behind the points";
    }
    const ExactShadows exact(s, g);
    const int W = s.image.width, H = s.image.height;
    int sampled = 0, shadowed = 0, differ = 0, off_boundary = 0;
    for (size_t p = 0; p < keys.size(); p += 7) {
      if (keys[p] == CLS_BACKGROUND_KEY) continue;
      const int i = int(p % W), j = int(p / W);
      const uint32_t host = exact.at(keys, i, j) & 1u;
      ++sampled;
      shadowed += host;
      if ((dev[p] & 1u) == host) continue;
      ++differ;
      bool boundary = false;
      for (int dj = -1; dj <= 1 && !boundary; ++dj)
        for (int di = -1; di <= 1 && !boundary; ++di) {
          const int x = i + di, y = j + dj;
          if (x >= 0 && y >= 0 && x < W && y < H) boundary = (exact.at(keys, x, y) & 1u) != host;
        }
      if (!boundary) {
        ++off_boundary;
        std::printf("    off the boundary: pixel (%d, %d), exact %u\n", i, j, host);
      }
    }
    const ShadowLightStats& st = rig.shadow->stats()[0];
    std::printf("[armadillo 960x540, %s] %d pixels sampled, %d in shadow; %d differ from the exact test, %d off a "
                "shadow boundary; %llu of %llu polygon-tile pairs kept\n",
                method_name(m), sampled, shadowed, differ, off_boundary, (unsigned long long)st.kept,
                (unsigned long long)st.pairs);
    EXPECT_GT(sampled, 10000);
    EXPECT_GT(shadowed, 1000);
    EXPECT_EQ(off_boundary, 0);
    EXPECT_LE(differ * 200, sampled) << "at most 0.5 % of the sampled pixels may differ";
  }
}

// --- measurement (docs/performance.md, "Shadows"), run by hand: ---------------
//   build/tests/shadow_volume_test --gtest_also_run_disabled_tests \
//       --gtest_filter=ShadowVolume.DISABLED_MeasureArmadillo
// CGAL's armadillo over a floor at 1920×1080, one shadowed point light,
// z-pass, with and without the tiles' depth culling: the median pass times
// over 9 frames, the polygon-tile pairs, the unshadowed frame for scale, and
// the host twin of the per-light geometry (facing and multiplicities) timed
// against the device's.
namespace {

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::map<std::string, double> median_passes(const std::vector<std::vector<PassTime>>& frames) {
  std::map<std::string, std::vector<double>> t;
  for (const auto& f : frames)
    for (const auto& p : f) t[p.name].push_back(p.ms);
  std::map<std::string, double> out;
  for (auto& [name, v] : t) out[name] = median_of(v);
  return out;
}

}  // namespace

TEST(ShadowVolume, DISABLED_MeasureArmadillo) {
  const char* w = std::getenv("CLSHADE_MEASURE_WIDTH");  // smaller for a quick look; 1920 by default
  SceneGeometry g;
  Scene s = armadillo_scene(w ? std::atoi(w) : 1920, &g);
  ASSERT_FALSE(g.triangles.empty());
  const char* n = std::getenv("CLSHADE_MEASURE_FRAMES");
  const int frames = n ? std::atoi(n) : 9;
  for (bool cull : {true, false}) {
    ShadowVolumeOptions opt;
    opt.depth_cull = cull;
    Rig rig(s, g, opt);
    rig.render();
    std::vector<std::vector<PassTime>> times(frames);
    for (auto& t : times) rig.render(&t);
    const ShadowLightStats& st = rig.shadow->stats()[0];
    std::printf("[armadillo %dx%d, z-pass, depth culling %s] %zu casters, %zu edges; %u polygons; "
                "%llu polygon-tile pairs in the row spans, %llu met by a ray, %llu kept, %llu of them whole-tile\n",
                s.image.width, s.image.height, cull ? "on" : "off", rig.volumes.topology.casters.size(),
                rig.volumes.topology.edges.size(), st.polygons, (unsigned long long)st.pairs,
                (unsigned long long)st.met, (unsigned long long)st.kept, (unsigned long long)st.constant);
    double total = 0;
    for (const auto& [name, ms] : median_passes(times)) {
      if (name.rfind("shadow", 0) != 0) continue;
      std::printf("    %-20s %8.2f ms\n", name.c_str(), ms);
      total += ms;
    }
    std::printf("    %-20s %8.2f ms\n", "shadow passes", total);
    std::fflush(stdout);
  }
  {  // the host twin of the per-light part of shadow_geometry
    const ShadowTopology topo = build_shadow_topology(s, g);
    std::vector<double> ms;
    for (int k = 0; k < frames; ++k) {
      const auto t0 = Clock::now();
      const std::vector<int> m = edge_multiplicity(topo, caster_facing(topo, s.lights[0]));
      ms.push_back(ms_since(t0));
      ASSERT_EQ(m.size(), topo.edges.size());
    }
    // the same two steps on the device: shadow_facing and shadow_edges alone
    Rig rig(s, g);
    cl::Kernel facing(rig.program, "shadow_facing"), edges(rig.program, "shadow_edges");
    const cl_uint C = cl_uint(topo.casters.size()), E = cl_uint(topo.edges.size());
    cl::Buffer f = clshade::testing::output_buffer<cl_int>(C), m = clshade::testing::output_buffer<cl_int>(E);
    const cls_float4 lv = shadow_light_vector(s.lights[0]);
    const cl_float4 light{{lv.x, lv.y, lv.z, lv.w}};
    set_args(facing, rig.volumes.casters, rig.volumes.positions, light, C, f);
    set_args(edges, rig.volumes.edges, rig.volumes.incidence, f, E, m);
    std::vector<double> dev;
    for (int k = 0; k < frames + 1; ++k) {
      cl::Event a, b;
      auto range = [](size_t n) { return cl::NDRange((n + kLocal - 1) / kLocal * kLocal); };
      runtime().queue.enqueueNDRangeKernel(facing, cl::NullRange, range(C), cl::NDRange(kLocal), nullptr, &a);
      runtime().queue.enqueueNDRangeKernel(edges, cl::NullRange, range(E), cl::NDRange(kLocal), nullptr, &b);
      runtime().queue.finish();
      if (k) dev.push_back(event_ms(a) + event_ms(b));
    }
    std::printf("    host facing + multiplicity (double, one thread): %.2f ms; device shadow_facing + "
                "shadow_edges: %.2f ms\n", median_of(ms), median_of(dev));
  }
  for (bool shadows : {false, true}) {  // the renderer's whole frame (shade does not read the mask yet)
    Scene u = s;
    u.lights[0].shadows = shadows;
    OpenCLRenderer r(runtime(), u, g);
    r.render(FrameOutput::Rgba8);
    std::vector<double> ms;
    for (int k = 0; k < frames; ++k) {
      const Frame f = r.render(FrameOutput::Rgba8);
      double t = 0;
      for (const PassTime& p : f.passes) t += p.ms;
      ms.push_back(t);
    }
    std::printf("[armadillo frame, renderer, %s] %.2f ms (sum of passes, median of %d)\n",
                shadows ? "one shadowed light" : "unshadowed", median_of(ms), frames);
  }
}
