// Shadows on the kernels under stress (label stress; issue 10, SPEC §7):
// small scenes rendered by OpenCLRenderer with every kernel shadow method
// (auto, zfail, raycast, and zpass where the eye is outside every volume),
// their shadow masks compared per pixel with the host reference's exact ray
// test (ReferenceFrame::shadow, same bit layout). A disagreement is allowed
// only on a shadow boundary — a pixel whose 3×3 neighbourhood in the
// reference's mask is not uniform — or where the two rasterizers see another
// triangle (a silhouette or a coplanar pair), or on a triangle whose plane
// holds the light (N·L = 0: S_L is decided by rounding there and has no
// effect); the counts are printed. The linear image must hold no NaN or Inf.
// Where a test asks (check_image), the image is held to the reference too,
// as `clshade check` holds it (1 level away from discontinuities): with a
// transparent object that checks each layer's own shadow words, which the
// mask comparison (the opaque points') skips.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

#include "base/timing.h"
#include "geometry/scene_geometry.h"
#include "kernels/clshade_types.h"
#include "opencl/renderer.h"
#include "reference/renderer.h"
#include "reference/shadow_rays.h"
#include "verify/reference_comparison.h"
#include "scene/loader.h"
#include "support/kernel_harness.h"

using namespace clshade;

namespace {

constexpr int kWidth = 200, kHeight = 150;

// A scene with the given camera, lights and objects (JSON fragments); two
// materials, "floor" and "clay".
std::string scene_text(const std::string& camera, const std::string& lights, const std::string& objects,
                       int max_layers = 16) {
  return fmt::format(R"({{ "format": "clshade-scene/1",
    "image": {{ "width": {}, "height": {}, "background": [0.05, 0.05, 0.07], "max_layers": {} }},
    "camera": {},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [ {} ],
    "materials": {{ "floor": {{ "ka": 0.2, "kd": 0.7, "ks": 0.1, "n": 5, "Od": [0.6, 0.6, 0.6] }},
                   "clay": {{ "ka": 0.2, "kd": 0.6, "ks": 0.4, "n": 30, "Od": [0.8, 0.5, 0.3] }},
                   "glass": {{ "ka": 0.2, "kd": 0.8, "ks": 0.4, "n": 20, "Od": [0.5, 0.7, 0.9], "kt": 0.3 }} }},
    "objects": [ {} ] }})",
                     kWidth, kHeight, max_layers, camera, lights, objects);
}

const char* kCamera = R"({ "eye": [0.5, 3, 5], "target": [0, 0.4, 0], "fovy": 45, "near": 0.1, "far": 100 })";
const char* kFloor = R"({ "mesh": { "primitive": "plane", "size": 10 }, "material": "floor" })";

std::string point_light(double x, double y, double z, double intensity = 0.8) {
  return fmt::format(R"({{ "type": "point", "position": [{}, {}, {}], "intensity": [{}, {}, {}], "shadows": true }})",
                     x, y, z, intensity, intensity, intensity);
}

std::string directional_light(double x, double y, double z) {
  return fmt::format(R"({{ "type": "directional", "direction": [{}, {}, {}], "intensity": [0.8, 0.8, 0.8],
                          "shadows": true }})",
                     x, y, z);
}

std::string sphere(int subdivisions, double x, double y, double z, double scale = 1) {
  return fmt::format(R"({{ "mesh": {{ "primitive": "sphere", "subdivisions": {} }}, "material": "clay",
                          "transform": {{ "translate": [{}, {}, {}], "scale": {} }} }})",
                     subdivisions, x, y, z, scale);
}

std::string cube(double size, double x, double y, double z) {
  return fmt::format(R"({{ "mesh": {{ "primitive": "cube", "size": {} }}, "material": "clay",
                          "transform": {{ "translate": [{}, {}, {}] }} }})",
                     size, x, y, z);
}

// Two fans of slivers 1e-4 wide at their rim (radius 1, apex at the origin,
// in the plane y = 0): one of contiguous slivers, one with a sliver's gap
// between neighbours. Written as an OFF file into the build tree.
std::string sliver_fan_mesh() {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(CLSHADE_BINARY_DIR) / "data" / "sliver_fans.off";
  fs::create_directories(path.parent_path());
  constexpr int kSlivers = 2000;
  constexpr double kStep = 1e-4;  // rim width of one sliver (radius 1)
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;
  for (int fan = 0; fan < 2; ++fan) {
    const double start = fan == 0 ? 0.3 : 2.0;  // radians: the fans do not overlap
    const int apex = int(v.size());
    v.push_back({0, 0, 0});
    const int rim = int(v.size());
    const int points = fan == 0 ? kSlivers + 1 : 2 * kSlivers;
    for (int k = 0; k < points; ++k) v.push_back({std::cos(start + k * kStep), 0, -std::sin(start + k * kStep)});
    for (int k = 0; k < kSlivers; ++k) {
      const int a = fan == 0 ? rim + k : rim + 2 * k;  // the gap fan skips every other rim step
      f.push_back({apex, a, a + 1});
    }
  }
  const fs::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << "OFF\n" << v.size() << " " << f.size() << " 0\n";
    out.precision(17);
    for (const auto& p : v) out << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const auto& t : f) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  fs::rename(tmp, path);
  return path.string();
}

struct Counts {
  size_t visible = 0, shadowed = 0, differ = 0, on_boundary = 0, other_triangle = 0, in_light_plane = 0,
         off_boundary = 0, non_finite = 0;
};

// The reference's 3×3 neighbourhood of pixel (i, j) is not uniform.
bool on_shadow_boundary(const std::vector<uint64_t>& mask, int i, int j) {
  const uint64_t c = mask[size_t(j) * kWidth + i];
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int ni = i + di, nj = j + dj;
      if (ni >= 0 && nj >= 0 && ni < kWidth && nj < kHeight && mask[size_t(nj) * kWidth + ni] != c) return true;
    }
  return false;
}

struct Checked {
  ReferenceFrame reference;
  std::vector<uint64_t> kernel_mask;  // of the last method
  uint32_t first_object_triangles = 0;
};

// Renders `text` with the reference (exact ray test) and the kernels with
// each method of `methods`, compares, prints, asserts.
// `zpass_must_fail`: z-pass is run too and must disagree off the boundaries
// (the eye or the near plane is inside a volume: the case is what it says).
// `check_image`: each method's linear image must also pass the reference
// comparison; pixels with transparent layers are left out of the mask's.
Checked check_scene(const std::string& name, const std::string& text, const std::vector<std::string>& methods,
                    bool zpass_must_fail = false, bool check_image = false) {
  Checked out;
  Scene scene = parse_scene(text, name, ".");
  const SceneGeometry geometry = build_scene_geometry(scene);
  out.first_object_triangles = geometry.objects.at(0).triangle_count;
  auto t0 = Clock::now();
  const ref::ShadowCasters casters(scene, geometry);
  out.reference = render_reference(scene, geometry, &casters, /*force_ray_test=*/true);
  const double ref_ms = ms_since(t0);
  const ReferenceFrame& ref = out.reference;
  EXPECT_EQ(ref.shadow.size(), size_t(kWidth) * kHeight) << name;
  // Per triangle, the shadowed lights its plane holds (N·L = 0 exactly): there
  // the segment to the light runs inside the plane, along the triangle and its
  // coplanar neighbours, so "meets a triangle" is decided by rounding — and
  // S_L has no effect, max(N·L, 0) and spec_L being 0 (SPEC §2).
  std::vector<uint64_t> holds_light(geometry.triangles.size(), 0);
  for (size_t t = 0; t < geometry.triangles.size(); ++t) {
    const auto& v = geometry.triangles[t].v;
    const glm::dvec3 a = geometry.vertices[v[0]].position, b = geometry.vertices[v[1]].position,
                     c = geometry.vertices[v[2]].position;
    const glm::dvec3 n = glm::cross(b - a, c - a);
    int k = 0;
    for (const Light& l : scene.lights) {
      if (!l.shadows) continue;
      const glm::dvec3 d = l.type == LightType::Directional ? l.direction : l.position - a;
      if (std::fabs(glm::dot(n, d)) <= 1e-12 * glm::length(n) * glm::length(d)) holds_light[t] |= uint64_t(1) << k;
      ++k;
    }
  }
  std::vector<std::string> run = methods;
  if (zpass_must_fail) run.push_back("zpass");
  for (const std::string& method : run) {
    for (Light& l : scene.lights)
      if (l.shadows)
        l.shadow_method = method == "auto"    ? ShadowMethod::Auto
                          : method == "zpass" ? ShadowMethod::ZPass
                          : method == "zfail" ? ShadowMethod::ZFail
                                              : ShadowMethod::Raycast;
    cl_runtime::KernelOptions o;
    o.keep_visibility = true;
    t0 = Clock::now();
    OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
    const Frame f = r.render(FrameOutput::Linear);
    const double ms = ms_since(t0);
    const std::vector<uint64_t> mask = r.shadow_masks();
    const std::vector<uint64_t> vis = r.visibility();
    if (mask.size() != ref.shadow.size() || vis.size() != ref.shadow.size()) {
      ADD_FAILURE() << name << " " << method << ": mask of " << mask.size() << ", visibility of " << vis.size()
                    << " pixels, reference " << ref.shadow.size();
      return out;
    }
    Counts c;
    for (float x : f.linear.rgb) c.non_finite += !std::isfinite(x);
    for (int j = 0; j < kHeight; ++j)
      for (int i = 0; i < kWidth; ++i) {
        const size_t p = size_t(j) * kWidth + i;
        const int64_t tri = vis[p] == CLS_BACKGROUND_KEY ? -1 : int64_t(vis[p] & 0xFFFFFFFFu);
        if (!ref.layers.empty() && ref.layers[p] > 0) continue;  // the nearest layer's bits: the image checks them
        c.visible += ref.triangle[p] >= 0;
        c.shadowed += ref.shadow[p] != 0;
        if (mask[p] == ref.shadow[p]) continue;
        ++c.differ;
        if (on_shadow_boundary(ref.shadow, i, j))
          ++c.on_boundary;
        else if (tri != ref.triangle[p])
          ++c.other_triangle;
        else if (tri >= 0 && ((mask[p] ^ ref.shadow[p]) & ~holds_light[size_t(tri)]) == 0)
          ++c.in_light_plane;
        else if (++c.off_boundary <= 3)  // the first few, to find them
          std::printf("  off a boundary: pixel (%d, %d), triangle %lld, kernels 0x%llx, reference 0x%llx\n", i, j,
                      (long long)tri, (unsigned long long)mask[p], (unsigned long long)ref.shadow[p]);
      }
    std::printf("[%s %s] %zu triangles; %zu visible, %zu shadowed (reference); %zu differ: %zu on a boundary, "
                "%zu another triangle, %zu in the light's plane, %zu off a boundary; %zu non-finite; kernels %.0f ms, reference %.0f ms\n",
                name.c_str(), method.c_str(), geometry.triangles.size(), c.visible, c.shadowed, c.differ,
                c.on_boundary, c.other_triangle, c.in_light_plane, c.off_boundary, c.non_finite, ms, ref_ms);
    std::fflush(stdout);
    EXPECT_EQ(c.non_finite, 0u) << name << " " << method;
    if (zpass_must_fail && method == "zpass") {
      EXPECT_GT(c.off_boundary, 0u) << name << ": z-pass should fail here";
      continue;
    }
    EXPECT_EQ(c.off_boundary, 0u) << name << " " << method;
    if (check_image) {
      const ReferenceComparison rc = compare_with_reference(scene, geometry, ref, f.linear);
      std::printf("[%s %s] image: worst smooth 8-bit difference %d, %.4f%% of values off by >1\n", name.c_str(),
                  method.c_str(), rc.worst_smooth_8bit, 100 * rc.comparison.all.share_8bit_off);
      EXPECT_LE(rc.worst_smooth_8bit, 1) << name << " " << method;
      EXPECT_LT(rc.comparison.all.share_8bit_off, 0.001) << name << " " << method;
    }
    EXPECT_LE(c.differ - c.in_light_plane, size_t(kWidth + kHeight) * 2) << name << " " << method << ": a few per boundary row at most";
    out.kernel_mask = mask;
  }
  return out;
}

const std::vector<std::string> kAll = {"auto", "zpass", "zfail", "raycast"};
const std::vector<std::string> kEyeInside = {"auto", "zfail", "raycast"};

size_t count_set(const std::vector<uint64_t>& m) {
  size_t n = 0;
  for (uint64_t x : m) n += x != 0;
  return n;
}

}  // namespace

TEST(ShadowKernelStress, EyeInsideAVolume) {
  // A slab between the light and the camera: the eye is in its volume.
  const auto c = check_scene(
      "eye_inside",
      scene_text(kCamera, point_light(0.5, 9, 5.5),
                 std::string(kFloor) + "," + cube(1, 0.5, 6, 5) + "," + sphere(3, -0.5, 0.8, 0, 0.8)),
      kEyeInside, /*zpass_must_fail=*/true);
  EXPECT_GT(count_set(c.reference.shadow), size_t(kWidth) * kHeight / 50);
}

TEST(ShadowKernelStress, LightInsideAClosedMesh) {
  // Every point outside the sphere is shadowed: all of the visible floor.
  const auto c = check_scene(
      "light_inside_mesh",
      scene_text(kCamera, point_light(0, 1, 0), std::string(kFloor) + "," + sphere(3, 0, 1, 0, 0.6)),
      kEyeInside, /*zpass_must_fail=*/true);
  size_t floor_lit = 0, floor = 0;
  const size_t sphere_first = c.first_object_triangles;  // the floor's come first
  for (size_t p = 0; p < c.reference.triangle.size(); ++p)
    if (c.reference.triangle[p] >= 0 && size_t(c.reference.triangle[p]) < sphere_first) {
      ++floor;
      floor_lit += (c.kernel_mask[p] & 1u) == 0;
    }
  std::printf("[light_inside_mesh] %zu floor pixels, %zu lit by the kernels (raycast)\n", floor, floor_lit);
  EXPECT_GT(floor, size_t(kWidth) * kHeight / 4);
  EXPECT_EQ(floor_lit, 0u);
}

TEST(ShadowKernelStress, LightExactlyOnASurface) {
  // The light on the top face of a cube (y = 0.5 + 0.5) and on nothing else.
  check_scene("light_on_surface",
              scene_text(kCamera, point_light(0.2, 1.0, 0.1),
                         std::string(kFloor) + "," + cube(1, 0, 0.5, 0) + "," + sphere(2, 1.3, 1.6, 0.4, 0.3)),
              kAll);
}

TEST(ShadowKernelStress, LightFarAway) {
  const auto c = check_scene(
      "light_at_1e6",
      scene_text(kCamera, point_light(3e5, 1e6, 2e5),
                 std::string(kFloor) + "," + cube(1, 0.8, 0.5, 0) + "," + sphere(3, -0.8, 1, 0.3, 0.6)),
      kAll);
  EXPECT_GT(count_set(c.reference.shadow), size_t(kWidth) * kHeight / 50);
}

TEST(ShadowKernelStress, GrazingLight) {
  // N·L = 0.02 on the floor: long shadows across it; and exactly 0.
  check_scene("grazing",
              scene_text(kCamera, directional_light(-1, -0.02, -0.3),
                         std::string(kFloor) + "," + cube(0.6, 1.5, 0.3, 0) + "," + sphere(3, -1, 0.5, -1, 0.5)),
              kAll);
  check_scene("grazing_0",
              scene_text(kCamera, directional_light(-1, 0, -0.3),
                         std::string(kFloor) + "," + cube(0.6, 1.5, 0.3, 0) + "," + sphere(3, -1, 0.5, -1, 0.5)),
              kAll);
}

TEST(ShadowKernelStress, CoplanarCasterAndReceiver) {
  // A thin slab whose bottom face lies in the floor's plane, and a square
  // caster exactly in it.
  check_scene("coplanar",
              scene_text(kCamera, point_light(1, 5, 2),
                         std::string(kFloor) + "," +
                             R"({ "mesh": { "primitive": "plane", "size": 1.5 }, "material": "clay",
                                  "transform": { "translate": [-1, 0, 0.5] } },)" +
                             R"({ "mesh": { "primitive": "cube", "size": 1 }, "material": "clay",
                                  "transform": { "translate": [1, 0.05, 0], "scale": [1, 0.1, 1] } },)" +
                             sphere(3, 0, 1, 0, 0.5)),
              kAll);
}

TEST(ShadowKernelStress, SliverTrianglesCasting) {
  const std::string mesh = sliver_fan_mesh();
  const auto c = check_scene(
      "slivers",
      scene_text(kCamera, point_light(0.3, 6, 0.2),
                 std::string(kFloor) + R"(, { "mesh": ")" + mesh +
                     R"(", "material": "clay", "transform": { "translate": [0, 1.2, 0], "scale": 1.5 } })"),
      kAll);
  EXPECT_GT(count_set(c.reference.shadow), 50u);
}

TEST(ShadowKernelStress, NearPlaneCutsAVolume) {
  // An occluder just above and in front of the eye, the light above it: the
  // volume passes through the near plane's rectangle, the eye stays outside
  // (so z-pass, counting analytically along the ray from the eye, holds).
  const char* camera = R"({ "eye": [0, 1, 4], "target": [0, 0.5, 0], "fovy": 50, "near": 0.5, "far": 100 })";
  const std::string text = scene_text(
      camera, point_light(0, 4, 3.9),
      std::string(kFloor) + "," + cube(0.2, 0.05, 1.35, 3.6) + "," + sphere(3, 0, 0.6, 0, 0.6));
  check_scene("near_plane", text, kAll);
  // The case is what it says: points of the near rectangle lie in the volume.
  const Scene scene = parse_scene(text, "near_plane", ".");
  const SceneGeometry geometry = build_scene_geometry(scene);
  const ref::ShadowCasters casters(scene, geometry);
  const Light& light = scene.lights.at(0);
  const glm::dvec3 eye = scene.camera.eye, f = glm::normalize(scene.camera.target - eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0))), u = glm::cross(r, f);
  const double h = scene.camera.near * std::tan(scene.camera.fovy * M_PI / 360), w = h * kWidth / kHeight;
  int inside = 0, samples = 0;
  for (int j = 0; j <= 30; ++j)
    for (int i = 0; i <= 40; ++i, ++samples)
      inside += casters.crossings(light, eye + scene.camera.near * f + (i / 20.0 - 1) * w * r +
                                             (j / 15.0 - 1) * h * u) > 0;
  std::printf("[near_plane] %d of %d points of the near rectangle inside the volume; eye crossings %zu\n", inside,
              samples, casters.crossings(light, eye));
  EXPECT_GT(inside, 0);
  EXPECT_LT(inside, samples);
  EXPECT_EQ(casters.crossings(light, eye), 0u);
}

TEST(ShadowKernelStress, ThirtyTwoShadowedLights) {
  std::string lights;
  for (int k = 0; k < 32; ++k) {
    const double a = 2 * M_PI * k / 32;
    lights += (k ? "," : "") + point_light(3 * std::cos(a), 4 + 0.1 * k, 3 * std::sin(a), 0.03);
  }
  const auto c = check_scene(
      "32_lights",
      scene_text(kCamera, lights,
                 std::string(kFloor) + "," + cube(0.8, 0.8, 0.4, 0) + "," + sphere(3, -0.7, 0.8, 0.3, 0.5)),
      kAll);
  uint64_t bits = 0;
  for (uint64_t m : c.reference.shadow) bits |= m;
  EXPECT_EQ(bits, 0xFFFFFFFFu) << "every one of the 32 lights shadows some visible pixel";
}

// 64 shadowed lights (two 32-bit shadow words, SHADOW_WORDS 2) on a ring, a
// transparent sphere under a small cube that shadows it from most of them
// (its layers get their own 64 bits): masks per pixel and the image against
// the reference, on every method. Lights 33-64 are the brighter, so that a
// layer losing its second word's bits shows in the image. The opaque sphere
// is Gouraud-shaded and the cube flat (each shadowed light's own terms, 64 of
// them); the 8-wide and the one-pixel kernels must give the same bits.
TEST(ShadowKernelStress, SixtyFourShadowedLights) {
  std::string lights;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    lights += (k ? "," : "") + point_light(3 * std::cos(a), 4 + 0.05 * k, 3 * std::sin(a), k < 32 ? 0.006 : 0.025);
  }
  const std::string glass = R"({ "mesh": { "primitive": "sphere", "subdivisions": 3 }, "material": "glass",
                                 "transform": { "translate": [0.9, 0.6, 1.2], "scale": 0.45 } })";
  const std::string flat_cube = R"({ "mesh": { "primitive": "cube", "size": 0.8 }, "material": "clay",
                                     "shading": "flat", "transform": { "translate": [0.8, 0.4, 0] } })";
  const std::string gouraud_sphere = R"({ "mesh": { "primitive": "sphere", "subdivisions": 3 }, "material": "clay",
      "shading": "gouraud", "transform": { "translate": [-0.7, 0.8, 0.3], "scale": 0.5 } })";
  const std::string text = scene_text(kCamera, lights,
                                      std::string(kFloor) + "," + flat_cube + "," + gouraud_sphere + "," +
                                          cube(0.4, 0.9, 1.7, 1.2) + "," + glass);
  const auto c = check_scene("64_lights", text, kAll, false, /*check_image=*/true);
  for (const ShadowMethod method : {ShadowMethod::Auto, ShadowMethod::Raycast}) {
    Scene scene = parse_scene(text, "64_lights", ".");
    for (Light& l : scene.lights) l.shadow_method = method;
    const SceneGeometry geometry = build_scene_geometry(scene);
    std::vector<float> image[2];
    std::vector<uint64_t> mask[2];
    for (int simd = 0; simd < 2; ++simd) {
      cl_runtime::KernelOptions o;
      o.simd = simd == 1;
      OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, o);
      image[simd] = r.render(FrameOutput::Linear).linear.rgb;
      mask[simd] = r.shadow_masks();
    }
    EXPECT_TRUE(image[0] == image[1]) << "8-wide and one-pixel kernels differ, method " << int(method);
    EXPECT_TRUE(mask[0] == mask[1]) << "method " << int(method);
  }
  uint64_t bits = 0;
  for (uint64_t m : c.reference.shadow) bits |= m;
  EXPECT_EQ(bits, ~uint64_t(0)) << "every one of the 64 lights shadows some visible pixel";
  size_t layered = 0;
  for (uint8_t n : c.reference.layers) layered += n > 0;
  EXPECT_GT(layered, size_t(kWidth) * kHeight / 100) << "the glass sphere shows";
}

// Light 40 alone casts: lights 1-39 have shadows but sit at the eye, where
// nothing visible is in their shadow — so every set bit is bit 39, in the
// second word, and the kernels must agree with the reference there.
TEST(ShadowKernelStress, FortiethLightInTheSecondWord) {
  std::string lights;
  for (int k = 0; k < 39; ++k) lights += fmt::format(R"({{ "type": "point", "position": [0.5, 3, 5],
      "intensity": [0.01, 0.01, 0.01], "shadows": true }},)");
  lights += point_light(1.5, 5, 1, 0.6);
  const auto c = check_scene(
      "light_40",
      scene_text(kCamera, lights,
                 std::string(kFloor) + "," + cube(0.8, 0.8, 0.4, 0) + "," + sphere(3, -0.7, 0.8, 0.3, 0.5)),
      kAll, false, /*check_image=*/true);
  size_t fortieth = 0, others = 0;
  for (uint64_t m : c.kernel_mask) {
    fortieth += (m >> 39) & 1u;
    others += (m & ((uint64_t(1) << 39) - 1)) != 0;
  }
  std::printf("[light_40] kernels: %zu pixels in light 40's shadow, %zu in another's\n", fortieth, others);
  EXPECT_GT(fortieth, size_t(kWidth) * kHeight / 50);
  EXPECT_LE(others, size_t(kWidth + kHeight)) << "lights at the eye shadow at most a silhouette's pixels";
}

TEST(ShadowKernelStress, LargeCaster) {
  // An icosphere of level 7: 327 680 casting triangles.
  check_scene("icosphere_7",
              scene_text(kCamera, point_light(1.5, 5, 1.5), std::string(kFloor) + "," + sphere(7, 0, 1, 0, 0.8)),
              kAll);
}
