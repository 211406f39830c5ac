// kernels/shadow_raycast.cl against its host twin: the exact definition of
// SPEC §7 in double, brute force over every casting triangle, per visible
// pixel and light; and the BVH it walks (host/opencl/shadow_bvh.cpp).
//
// Where the two disagree, the pixel must lie within kBoundary of a shadow
// boundary: some casting triangle must come that close to changing its
// verdict — the ε-trimmed segment passing within kBoundary of one of its
// edges, or an end of the trimmed segment within kBoundary of it. Float P
// and float vertices are a few ulps (about 1e-7·D here) off their doubles;
// kBoundary = 1e-5·D leaves a factor of ten.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

#include "geometry/scene_geometry.h"
#include "opencl/kernel_source.h"
#include "opencl/passes/pass.h"
#include "opencl/program_cache.h"
#include "opencl/renderer.h"
#include "opencl/shadow_bvh.h"
#include "scene/camera.h"
#include "support/cli_harness.h"
#include "support/exact_shadows.h"
#include "support/kernel_harness.h"

using namespace clshade;
namespace fs = std::filesystem;
using glm::dvec3;
using namespace clshade::testing;

namespace {

constexpr double kBoundary = 1e-5;  // relative to D

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("clshade_shadow_raycast_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A soup of n triangles, each with its own vertices, none a sliver, inside
// [-2, 2] × [0.3, 2.5] × [-2, 2].
std::string write_soup(const std::string& name, unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<dvec3> v;
  while (int(v.size()) < 3 * n) {
    const dvec3 c(2 * u(rng), 1.4 + 1.1 * u(rng), 2 * u(rng));
    dvec3 p[3];
    for (dvec3& q : p) q = c + 0.5 * dvec3(u(rng), u(rng), u(rng));
    const double longest = std::max({glm::length(p[1] - p[0]), glm::length(p[2] - p[0]), glm::length(p[2] - p[1])});
    if (glm::length(glm::cross(p[1] - p[0], p[2] - p[0])) / longest < 0.1 * longest) continue;  // h/L < 0.1
    v.insert(v.end(), p, p + 3);
  }
  const fs::path path = scratch() / name;
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << v.size() << " " << n << " 0\n";
  for (const dvec3& p : v) out << p.x << " " << p.y << " " << p.z << "\n";
  for (int t = 0; t < n; ++t) out << "3 " << 3 * t << " " << 3 * t + 1 << " " << 3 * t + 2 << "\n";
  return path.string();
}

Light shadowed(Light l) {
  l.shadows = true;
  l.shadow_method = ShadowMethod::Raycast;
  return l;
}

// The three kinds, the same in every scene (so the binary builds one program):
// a point, a directional light, and a spot straight down above everything.
std::vector<Light> three_lights() {
  Light point, dir, spot;
  point.type = LightType::Point;
  point.position = {1.5, 6, 1};
  dir.type = LightType::Directional;
  dir.direction = glm::normalize(dvec3(-0.4, -1, -0.25));
  spot.type = LightType::Spot;
  spot.position = {-2, 5, 2};
  spot.direction = {0, -1, 0};
  return {shadowed(point), shadowed(dir), shadowed(spot)};
}

Object primitive(const std::string& kind, dvec3 translate, double scale, int subdivisions = 3) {
  Object o;
  Primitive p;
  p.kind = kind;
  p.subdivisions = subdivisions;
  o.mesh = p;
  o.transform.translate = translate;
  o.transform.scale = dvec3(scale);
  return o;
}

Object mesh_file(const std::string& path) {
  Object o;
  o.mesh = MeshFile{path};
  return o;
}

Scene floor_scene(int w, int h) {
  Scene s;
  s.image.width = w;
  s.image.height = h;
  s.camera.eye = {0, 5, 7};
  s.camera.target = {0, 0.6, 0};
  s.camera.fovy = 50;
  s.materials.push_back(Material{});
  s.lights = three_lights();
  s.objects.push_back(primitive("plane", {0, 0, 0}, 12));
  return s;
}

struct DeviceResult {
  std::vector<uint64_t> vis;
  std::vector<uint64_t> mask;
  std::vector<std::string> passes;
};

DeviceResult render(const Scene& scene, const SceneGeometry& g) {
  KernelOptions o;
  o.keep_visibility = true;
  OpenCLRenderer r(clshade::testing::runtime(), scene, g, o);
  const Frame f = r.render(FrameOutput::Linear);
  DeviceResult out{r.visibility(), r.shadow_masks(), {}};
  for (const PassTime& p : f.passes) out.passes.push_back(p.name);
  return out;
}

struct Comparison {
  size_t visible = 0, disagreements = 0, near_boundary = 0;
  std::vector<size_t> shadowed;  // per light, by the twin
  double worst_margin = 0;       // the largest boundary margin among disagreements (relative to D)
};

// Every visible pixel and shadowed light: device bit against the twin.
Comparison compare(const Scene& scene, const SceneGeometry& g, const DeviceResult& dev) {
  const CameraMatrices m = camera_matrices(scene.camera, scene.image.width, scene.image.height);
  const double D = diagonal(g), eps = 1e-6 * D, far = 10 * D + 1e3;
  const std::vector<uint32_t> casters = casters_of(scene, g);
  uint32_t ray_bits = 0;  // the mask bits this pass owns
  for (int k = 0, bit = 0; k < int(scene.lights.size()); ++k)
    if (scene.lights[k].shadows) {
      if (scene.lights[k].shadow_method == ShadowMethod::Raycast) ray_bits |= 1u << bit;
      ++bit;
    }
  Comparison c;
  c.shadowed.assign(scene.lights.size(), 0);
  for (int j = 0; j < scene.image.height; ++j)
    for (int i = 0; i < scene.image.width; ++i) {
      const size_t p = size_t(j) * scene.image.width + i;
      if (dev.vis[p] == CLS_BACKGROUND_KEY) {
        EXPECT_EQ(dev.mask[p] & ray_bits, 0u) << "background pixel " << i << "," << j;
        continue;
      }
      ++c.visible;
      const uint32_t own = uint32_t(dev.vis[p]);
      const dvec3 P = visible_point(m, scene, g, own, i, j);
      int bit = 0;
      for (size_t k = 0; k < scene.lights.size(); ++k) {
        const Light& l = scene.lights[k];
        if (!l.shadows) continue;
        const int b = bit++;
        if (l.shadow_method != ShadowMethod::Raycast) continue;
        const Segment s = shadow_segment(l, P, eps, far);
        const bool host = exactly_shadowed(g, casters, s);
        c.shadowed[k] += host;
        const bool device = (dev.mask[p] >> b) & 1u;
        if (host == device) continue;
        ++c.disagreements;
        const double margin = boundary_margin(g, casters, s, own);
        c.worst_margin = std::max(c.worst_margin, margin / D);
        if (margin < kBoundary * D) ++c.near_boundary;
        else
          ADD_FAILURE() << "pixel " << i << "," << j << " light " << k << ": device " << device << ", exact " << host
                        << ", " << margin / D << "·D from any boundary";
      }
    }
  return c;
}

void expect_agreement(const char* what, const Scene& scene, const SceneGeometry& g, const DeviceResult& dev,
                      double min_fraction = 0.02) {
  const Comparison c = compare(scene, g, dev);
  std::printf("%s: %zu visible pixels × %zu lights, %zu disagreements (all within %.0e·D of a boundary: %zu), "
              "worst margin %.2e·D; shadowed per light:",
              what, c.visible, scene.lights.size(), c.disagreements, kBoundary, c.near_boundary, c.worst_margin);
  for (size_t s : c.shadowed) std::printf(" %zu", s);
  std::printf("\n");
  EXPECT_GT(c.visible, 1000u) << what;
  EXPECT_LE(c.disagreements, c.visible * scene.lights.size() / 200) << what << ": more than 0.5% of the tests";
  for (size_t k = 0; k < scene.lights.size(); ++k) {  // each light both shadows and lights something
    EXPECT_GE(double(c.shadowed[k]), min_fraction * c.visible) << what << ", light " << k;
    EXPECT_LE(double(c.shadowed[k]), (1 - min_fraction) * c.visible) << what << ", light " << k;
  }
}

}  // namespace

// ---- the mask against the exact definition --------------------------------

TEST(ShadowRaycast, RandomSoupsMatchTheExactDefinition) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Scene s = floor_scene(160, 120);
    s.objects.push_back(mesh_file(write_soup("soup" + std::to_string(seed) + ".off", seed, 250)));
    const SceneGeometry g = build_scene_geometry(s);
    const DeviceResult dev = render(s, g);
    expect_agreement(("soup " + std::to_string(seed)).c_str(), s, g, dev);
  }
}

TEST(ShadowRaycast, ClosedIcosphereOverAPlaneMatchesTheExactDefinition) {
  Scene s = floor_scene(200, 150);
  s.objects.push_back(primitive("sphere", {0, 1.3, 0}, 1.0, 3));
  const SceneGeometry g = build_scene_geometry(s);
  const DeviceResult dev = render(s, g);
  expect_agreement("icosphere", s, g, dev);
  // the sphere's far side is in its own shadow: where its facet turns away
  // from the point light, the segment enters the convex solid and must
  // leave it through another facet
  const CameraMatrices m = camera_matrices(s.camera, s.image.width, s.image.height);
  size_t dark_side = 0, dark_side_shadowed = 0;
  for (size_t p = 0; p < dev.vis.size(); ++p) {
    const uint32_t t = uint32_t(dev.vis[p]);
    if (dev.vis[p] == CLS_BACKGROUND_KEY || g.triangles[t].object != 1) continue;
    const int i = int(p % s.image.width), j = int(p / s.image.width);
    const dvec3 P = visible_point(m, s, g, t, i, j);
    const dvec3 n = glm::normalize(glm::cross(position(g, t, 1) - position(g, t, 0), position(g, t, 2) - position(g, t, 0)));
    if (glm::dot(n, glm::normalize(s.lights[0].position - P)) < -0.01) {
      ++dark_side;
      dark_side_shadowed += dev.mask[p] & 1u;
    }
  }
  EXPECT_GT(dark_side, 100u);
  EXPECT_EQ(dark_side_shadowed, dark_side);
}

TEST(ShadowRaycast, OpenMeshCastsFromEitherSide) {
  // an open square, tilted, over the floor; then the same square facing down
  for (double degrees : {25.0, 180.0 + 25.0}) {
    Scene s = floor_scene(160, 120);
    Object quad = primitive("plane", {0.3, 1.5, 0}, 2.5);
    quad.transform.rotate_axis = {1, 0, 0};
    quad.transform.rotate_degrees = degrees;
    quad.cull = Cull::None;
    s.objects.push_back(quad);
    const SceneGeometry g = build_scene_geometry(s);
    const DeviceResult dev = render(s, g);
    expect_agreement(("open square at " + std::to_string(int(degrees)) + "°").c_str(), s, g, dev);
  }
}

// ---- the float ray/triangle test: watertight ------------------------------

namespace {

// Counts, per ray, the triangles cls_ray_triangle (kernels/ray_triangle.h) hits.
const char* kWatertightProbe = R"CL(
kernel void probe_ray_triangle_hits(global const float4* o, global const float4* d, global const float* tmax,
                                    global const float4* tri, uint triangles, global uint* hits) {
  uint i = get_global_id(0);
  ClsShadowRay r = cls_shadow_ray(o[i].xyz, d[i].xyz, 0.0f, tmax[i]);
  uint n = 0;
  for (uint t = 0; t < triangles; ++t) n += cls_ray_triangle(&r, tri[3 * t].xyz, tri[3 * t + 1].xyz, tri[3 * t + 2].xyz);
  hits[i] = n;
}
)CL";

}  // namespace

TEST(ShadowRaycast, RayTriangleTestIsWatertight) {
  // A bumpy 16×16 grid of quads, two triangles each, and rays aimed at points
  // on its interior edges and at its interior vertices — where a test that
  // is not watertight lets a ray through between two triangles. Every ray
  // must hit at least one triangle.
  const int n = 16;
  auto vertex = [&](int a, int b) {
    return dvec3(a / double(n) * 2 - 1, 0.05 * std::sin(1.7 * a) * std::cos(2.3 * b), b / double(n) * 2 - 1);
  };
  std::vector<cls_float4> tris;
  auto put = [&](dvec3 p) { tris.push_back(cls_float4{float(p.x), float(p.y), float(p.z), 0}); };
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      put(vertex(a, b)), put(vertex(a + 1, b)), put(vertex(a + 1, b + 1));
      put(vertex(a, b)), put(vertex(a + 1, b + 1)), put(vertex(a, b + 1));
    }
  auto fv = [&](int a, int b) {  // the float vertex, as the triangles hold it
    const dvec3 p = vertex(a, b);
    return dvec3(float(p.x), float(p.y), float(p.z));
  };
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cell(1, n - 1);
  std::uniform_real_distribution<double> u(0, 1);
  // Each ray runs from one side of the surface (|y| ≥ 0.5) through the target
  // to the other side (|y| = 0.2, past every bump), over the grid's interior:
  // it must cross the surface somewhere. (A ray that only touched a ridge at
  // its target could miss once its direction is rounded: not a gap.)
  std::vector<cls_float4> origins, dirs;
  std::vector<float> tmax;
  int kind = 0;
  while (origins.size() < 30000) {
    const int a = cell(rng), b = cell(rng);
    dvec3 target;
    switch (kind) {
      case 0: target = fv(a, b); break;                                       // a vertex
      case 1: target = glm::mix(fv(a, b), fv(a + 1, b), u(rng)); break;       // an edge along a
      case 2: target = glm::mix(fv(a, b), fv(a, b + 1), u(rng)); break;       // an edge along b
      default: target = glm::mix(fv(a, b), fv(a + 1, b + 1), u(rng)); break;  // a diagonal
    }
    const double side = origins.size() % 2 ? 1 : -1;  // from above and from below
    const dvec3 o(4 * u(rng) - 2, side * (0.5 + 3 * u(rng)), 4 * u(rng) - 2);
    const dvec3 d = dvec3(glm::vec3(target - o));  // as the kernel gets it
    const double t_end = (o.y + side * 0.2) / -d.y;
    const dvec3 end = o + t_end * d;
    if (!(std::fabs(end.x) < 0.95 && std::fabs(end.z) < 0.95 && std::fabs(target.x) < 0.95 && std::fabs(target.z) < 0.95))
      continue;
    kind = (kind + 1) % 4;
    origins.push_back(cls_float4{float(o.x), float(o.y), float(o.z), 0});
    dirs.push_back(cls_float4{float(d.x), float(d.y), float(d.z), 0});
    tmax.push_back(float(t_end));
  }
  const std::string src = cl_runtime::assemble_program("", {}) + cl_runtime::kernel_file("ray_triangle.h") +
                          kWatertightProbe;
  cl::Program program = cl_runtime::get_program(clshade::testing::runtime(), src, "-cl-std=CL1.2");
  cl::Kernel k(program, "probe_ray_triangle_hits");
  cl::Buffer hits = clshade::testing::output_buffer<cl_uint>(origins.size());
  const cl::Buffer o = clshade::testing::buffer_of(origins), d = clshade::testing::buffer_of(dirs),
                   te = clshade::testing::buffer_of(tmax), t = clshade::testing::buffer_of(tris);  // alive until run
  cl_runtime::set_args(k, o, d, te, t, cl_uint(tris.size() / 3), hits);
  clshade::testing::run_1d(k, origins.size());
  const std::vector<cl_uint> h = clshade::testing::read_back<cl_uint>(hits, origins.size());
  size_t missed = 0, twice = 0;
  for (size_t r = 0; r < h.size(); ++r) {
    missed += h[r] == 0;
    twice += h[r] > 1;
    if (h[r] == 0 && missed <= 5) ADD_FAILURE() << "ray " << r << " (kind " << r % 4 << ") passes through the grid";
  }
  std::printf("%zu rays at edges and vertices: %zu missed, %zu hit more than one triangle\n", h.size(), missed, twice);
  EXPECT_EQ(missed, 0u);
  EXPECT_GT(twice, h.size() / 20) << "rays at shared vertices and edges hit their neighbours too";
}

// ---- the definition's edge cases ------------------------------------------

TEST(ShadowRaycast, TheOwnTriangleNeverShadowsEvenFarFromTheOrigin) {
  // One triangle of 2 units at x, z ≈ 3000, alone: D = 2.8, ε = 2.8e-6, but
  // float P lies up to ~2e-4 off the triangle's plane; skipped by index, its
  // own triangle cannot shadow it. The lights above it reach every point.
  Scene s;
  s.image.width = 96;
  s.image.height = 72;
  s.materials.push_back(Material{});
  const fs::path path = scratch() / "one_triangle.off";
  {
    std::ofstream out(path);
    out << "OFF\n3 1 0\n2999 0 3001\n3001 0 3001\n3000 0.3 2999\n3 0 1 2\n";
  }
  Object tri = mesh_file(path.string());
  tri.cull = Cull::None;
  s.objects.push_back(tri);
  s.camera.eye = {3000, 1.6, 3002.2};
  s.camera.target = {3000, 0, 3000};
  s.lights = three_lights();
  for (Light& l : s.lights) l.position += dvec3(3000, 0, 3000);
  s.lights[2].position.x = 3000;  // above the triangle
  const SceneGeometry g = build_scene_geometry(s);
  const DeviceResult dev = render(s, g);
  size_t visible = 0;
  for (size_t p = 0; p < dev.vis.size(); ++p) {
    if (dev.vis[p] == CLS_BACKGROUND_KEY) continue;
    ++visible;
    ASSERT_EQ(dev.mask[p], 0u) << "pixel " << p;
  }
  EXPECT_GT(visible, 1000u);
}

TEST(ShadowRaycast, ObjectsThatDoNotCastShadowsAreIgnored) {
  Scene s = floor_scene(160, 120);
  s.objects.push_back(primitive("sphere", {0, 1.3, 0}, 1.0, 3));
  s.objects[1].casts_shadows = false;
  const SceneGeometry g = build_scene_geometry(s);
  const DeviceResult dev = render(s, g);
  size_t visible = 0;
  for (size_t p = 0; p < dev.vis.size(); ++p) {
    visible += dev.vis[p] != CLS_BACKGROUND_KEY;
    ASSERT_EQ(dev.mask[p], 0u) << "pixel " << p << ": only the floor casts, and it cannot shadow itself";
  }
  EXPECT_GT(visible, 1000u);
  s.objects[1].casts_shadows = true;  // the same sphere casting: shadows appear
  const DeviceResult casting = render(s, build_scene_geometry(s));
  EXPECT_GT(std::count_if(casting.mask.begin(), casting.mask.end(), [](uint64_t w) { return w != 0; }), 1000);
}

TEST(ShadowRaycast, CastersNearerThanEpsilonAreIgnored) {
  // A square facing down (culled: the camera sees the floor under it) at
  // height h over the floor. ε = 1e-6·D ≈ 1.7e-5: at 0.3ε it shadows nothing,
  // at 5ε the square's shadow, as the twin says.
  for (double h_in_eps : {0.3, 5.0}) {
    Scene s = floor_scene(160, 120);
    s.camera.eye = {0, 6, 0.5};
    s.camera.target = {0, 0, 0};
    Object quad = primitive("plane", {0, 0, 0}, 2);
    quad.transform.rotate_axis = {1, 0, 0};
    quad.transform.rotate_degrees = 180;  // normal −y: back-facing, culled
    s.objects.push_back(quad);
    SceneGeometry g0 = build_scene_geometry(s);
    const double eps = 1e-6 * diagonal(g0);
    s.objects[1].transform.translate.y = h_in_eps * eps;
    const SceneGeometry g = build_scene_geometry(s);
    const DeviceResult dev = render(s, g);
    size_t shadowed = 0;
    for (size_t p = 0; p < dev.vis.size(); ++p) {
      if (dev.vis[p] == CLS_BACKGROUND_KEY) continue;
      ASSERT_EQ(g.triangles[uint32_t(dev.vis[p])].object, 0u) << "the square is culled; the floor is what shows";
      shadowed += dev.mask[p] != 0;
    }
    if (h_in_eps < 1) {
      EXPECT_EQ(shadowed, 0u) << "a caster at 0.3ε";
    } else {
      EXPECT_GT(shadowed, 1000u) << "a caster at 5ε";
      expect_agreement("square at 5ε", s, g, dev, 0.0);
    }
  }
}

TEST(ShadowRaycast, WritesOnlyItsOwnLightsBitsAfterTheOtherMethods) {
  // Lights: unshadowed, z-pass (bit 0, the volume pass's), raycast (bit 1).
  Scene s = floor_scene(128, 96);
  s.objects.push_back(primitive("sphere", {0, 1.3, 0}, 1.0, 2));
  std::vector<Light> l = three_lights();
  Light plain = l[0];
  plain.shadows = false;
  Light volumes = l[1];
  volumes.shadow_method = ShadowMethod::ZPass;
  s.lights = {plain, volumes, l[0]};
  const SceneGeometry g = build_scene_geometry(s);
  const DeviceResult dev = render(s, g);
  const Comparison c = compare(s, g, dev);  // checks bit 1 only: the twin skips non-raycast lights
  EXPECT_GT(c.shadowed[2], c.visible / 50);
  EXPECT_EQ(c.disagreements, c.near_boundary);
}

// ---- the pass list ---------------------------------------------------------

TEST(ShadowRaycast, RunsAfterRasterBeforeShadeOnlyWhenALightCastsRays) {
  Scene s = floor_scene(64, 48);
  s.objects.push_back(primitive("sphere", {0, 1.3, 0}, 1.0, 1));
  const SceneGeometry g = build_scene_geometry(s);
  const auto passes = render(s, g).passes;
  const auto at = [&](const char* n) { return std::find(passes.begin(), passes.end(), n) - passes.begin(); };
  ASSERT_LT(at("shadow_raycast"), long(passes.size()));
  EXPECT_EQ(at("shadow_raycast"), at("raster") + 1);
  EXPECT_EQ(at("shade"), at("shadow_raycast") + 1);
  for (Light& l : s.lights) l.shadows = false;
  const auto none = render(s, g).passes;
  EXPECT_EQ(std::count(none.begin(), none.end(), "shadow_raycast"), 0);
  for (Light& l : s.lights) l.shadows = true, l.shadow_method = ShadowMethod::ZFail;
  const auto volumes = render(s, g).passes;
  EXPECT_EQ(std::count(volumes.begin(), volumes.end(), "shadow_raycast"), 0);
}

// ---- determinism -------------------------------------------------------------

namespace {

std::vector<uint64_t> soup_mask() {
  Scene s = floor_scene(160, 120);
  s.objects.push_back(mesh_file(write_soup("soup_determinism.off", 7, 250)));
  return render(s, build_scene_geometry(s)).mask;
}

std::string bytes_of(const std::vector<uint64_t>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(uint64_t));
}

}  // namespace

// Also the child of the next test: with CLSHADE_TEST_MASK_OUT set it writes the mask there.
TEST(ShadowRaycast, SameMaskOnEveryRun) {
  const std::vector<uint64_t> a = soup_mask(), b = soup_mask();
  ASSERT_EQ(a, b);
  EXPECT_GT(std::count_if(a.begin(), a.end(), [](uint64_t w) { return w != 0; }), 1000);
  if (const char* out = std::getenv("CLSHADE_TEST_MASK_OUT")) std::ofstream(out, std::ios::binary) << bytes_of(a);
}

TEST(ShadowRaycast, SameMaskOnOneAndTwoPoclThreads) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string expected = bytes_of(soup_mask());
  for (int threads : {1, 2}) {
    const fs::path out = scratch() / ("mask_" + std::to_string(threads) + ".bin");
    const std::string cmd = "POCL_MAX_PTHREAD_COUNT=" + std::to_string(threads) + " CLSHADE_TEST_MASK_OUT='" +
                            out.string() + "' '" + self + "' --gtest_filter=ShadowRaycast.SameMaskOnEveryRun >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_TRUE(clshade::testing::read_bytes(out) == expected) << threads << " thread(s)";
  }
}

// ---- the BVH ---------------------------------------------------------------

namespace {

void expect_bvh_invariants(const cl_runtime::ShadowBvh& bvh, const std::vector<uint32_t>& casters,
                           const SceneGeometry& g) {
  ASSERT_EQ(bvh.triangles.size(), casters.size());
  if (casters.empty()) {
    EXPECT_TRUE(bvh.nodes.empty());
    return;
  }
  // every caster exactly once, its vertices the floats of its positions
  std::multiset<uint32_t> seen;
  for (const ClsShadowTriangle& c : bvh.triangles) {
    seen.insert(c.triangle);
    const cls_float4* v[3] = {&c.v0, &c.v1, &c.v2};
    for (int k = 0; k < 3; ++k) {
      const dvec3 p = position(g, c.triangle, k);
      EXPECT_TRUE(v[k]->x == float(p.x) && v[k]->y == float(p.y) && v[k]->z == float(p.z));
    }
  }
  EXPECT_EQ(seen, std::multiset<uint32_t>(casters.begin(), casters.end()));
  // depth first: walk it, checking that each child lies in its parent and the
  // leaves cover [0, n) once, in order
  uint32_t next_triangle = 0, leaves = 0, visited = 0;
  int deepest = 0;
  struct Item {
    uint32_t node;
    int depth;
  };
  std::vector<Item> stack{{0, 1}};
  const auto inside = [](const ClsBvhNode& in, float x, float y, float z) {
    return x >= in.lo_x && y >= in.lo_y && z >= in.lo_z && x <= in.hi_x && y <= in.hi_y && z <= in.hi_z;
  };
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    ASSERT_LT(it.node, bvh.nodes.size());
    ASSERT_EQ(it.node, visited) << "nodes are stored in depth-first order";
    ++visited;
    deepest = std::max(deepest, it.depth);
    const ClsBvhNode& n = bvh.nodes[it.node];
    if (n.count) {
      ++leaves;
      EXPECT_EQ(n.index, next_triangle);
      next_triangle += n.count;
      for (uint32_t k = n.index; k < n.index + n.count && k < bvh.triangles.size(); ++k)
        for (const cls_float4* v : {&bvh.triangles[k].v0, &bvh.triangles[k].v1, &bvh.triangles[k].v2})
          EXPECT_TRUE(inside(n, v->x, v->y, v->z)) << "leaf " << it.node;
    } else {
      ASSERT_GT(n.index, it.node + 1);
      for (uint32_t child : {it.node + 1, n.index}) {
        const ClsBvhNode& c = bvh.nodes[child];
        EXPECT_TRUE(inside(n, c.lo_x, c.lo_y, c.lo_z) && inside(n, c.hi_x, c.hi_y, c.hi_z)) << "node " << child;
      }
      stack.push_back({n.index, it.depth + 1});
      stack.push_back({it.node + 1, it.depth + 1});
    }
  }
  EXPECT_EQ(next_triangle, casters.size());
  EXPECT_EQ(visited, bvh.nodes.size());
  EXPECT_EQ(leaves, bvh.leaves);
  EXPECT_EQ(bvh.nodes.size(), 2 * size_t(leaves) - 1);
  EXPECT_EQ(deepest, bvh.depth);
  EXPECT_LE(bvh.depth, CLS_BVH_MAX_DEPTH);
}


}  // namespace

TEST(ShadowBvh, EveryCasterInExactlyOneLeafAndBoundsContainTheirChildren) {
  Scene s = floor_scene(16, 16);
  s.objects.push_back(mesh_file(write_soup("soup_bvh.off", 11, 2000)));
  s.objects.push_back(primitive("sphere", {0, 1.3, 0}, 1.0, 4));
  for (bool floor_casts : {true, false}) {
    s.objects[0].casts_shadows = floor_casts;
    const SceneGeometry g = build_scene_geometry(s);
    const cl_runtime::ShadowBvh bvh = cl_runtime::build_shadow_bvh(s, g);
    expect_bvh_invariants(bvh, casters_of(s, g), g);
    std::printf("%zu casters: %zu nodes, %zu leaves, depth %d, %.1f ms\n", bvh.triangles.size(), bvh.nodes.size(),
                bvh.leaves, bvh.depth, bvh.build_ms);
    EXPECT_LE(double(bvh.triangles.size()) / bvh.leaves, 4.0 * 4);
  }
}

TEST(ShadowBvh, DegenerateInputs) {
  // 1000 copies of one triangle (every centre the same point), a single
  // triangle, and no casters at all.
  Scene s;
  s.objects.push_back(Object{});
  SceneGeometry g;
  for (const dvec3& p : {dvec3(0, 0, 0), dvec3(1, 0, 0), dvec3(0, 1, 0)}) g.vertices.push_back(DrawVertex{p, {0, 0, 1}});
  for (uint32_t n : {1000u, 1u}) {
    g.triangles.assign(n, DrawTriangle{{0, 1, 2}, 0, 0});
    const cl_runtime::ShadowBvh bvh = cl_runtime::build_shadow_bvh(s, g);
    expect_bvh_invariants(bvh, casters_of(s, g), g);
  }
  s.objects[0].casts_shadows = false;
  const cl_runtime::ShadowBvh none = cl_runtime::build_shadow_bvh(s, g);
  EXPECT_TRUE(none.nodes.empty() && none.triangles.empty());
}
