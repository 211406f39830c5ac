// Numerical stability stress tests (issue #3, ctest label `stress`). Every
// case renders one scene with the kernels and with the double-precision
// reference (`check_scene`) and asserts
//   - finite output: no NaN or Inf anywhere in the kernel's linear frame or
//     in the reference's;
//   - agreement: `clshade check`'s rule, CheckResult::passes(1, 0.001) — away
//     from discontinuities no 8-bit value differs by more than 1, and fewer
//     than 0.1 % of all values do — unless a case states another tolerance
//     and why;
//   - the invariant the case names (scale invariance, summation, ...).
// Each case prints its largest errors next to its tolerance. Images are small
// (48×48 or 64×64) except the 8192-pixel ones, so the label stays well under
// a minute on two cores.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "verify/check.h"
#include "base/errors.h"
#include "support/backend_harness.h"
#include "support/kernel_harness.h"
#include "opencl/renderer.h"
#include "scene/loader.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

const fs::path& temp_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("clshade_stress_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
} cleanup;

// A small OFF file in the temp dir; returns its file name.
std::string write_off(const std::string& name, const std::vector<glm::dvec3>& v,
                      const std::vector<std::vector<int>>& faces) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << v.size() << " " << faces.size() << " 0\n";
  for (const auto& p : v) s << p.x << " " << p.y << " " << p.z << "\n";
  for (const auto& f : faces) {
    s << f.size();
    for (int i : f) s << " " << i;
    s << "\n";
  }
  std::ofstream(temp_dir() / name) << s.str();
  return name;
}

Scene parse(const std::string& json, const std::string& name) {
  return parse_scene(json, name, temp_dir().string());
}

size_t non_finite(const Image& img) {
  size_t n = 0;
  for (float v : img.rgb) n += !std::isfinite(v);
  return n;
}

size_t drawn_pixels(const ReferenceFrame& r) {
  size_t n = 0;
  for (int32_t t : r.triangle) n += t >= 0;
  return n;
}

// Most cases use the generic (all-features) kernels: one program serves
// them all, where each specialisation would cost PoCL seconds to compile in a
// fresh cache (the label must stay under a minute in CI). The generic and the
// specialised kernels give the same results (scenes_test); the cases that
// matter most for the specialised code (scale invariance, 64 lights) use it.
cl_runtime::KernelOptions generic() {
  cl_runtime::KernelOptions o;
  o.specialise = false;
  return o;
}
const cl_runtime::KernelOptions kSpecialised{};

// check_scene plus the finiteness assertions and the printed errors.
CheckResult run_case(const std::string& name, const Scene& scene, int tolerance = 1, double max_share = 0.001,
                     const cl_runtime::KernelOptions& options = generic()) {
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, options);
  const auto& a = r.comparison.all;
  std::printf("[stress %s, %dx%d, %s] all: max %.3g RMSE %.3g, %zu values off by >1 (%.4f%%, limit %.2f%%); "
              "smooth: max %.3g, worst 8-bit difference %d (tolerance %d); %zu of %zu pixels drawn\n",
              name.c_str(), scene.image.width, scene.image.height, r.variant.c_str(), a.max_abs, a.rmse,
              a.count_8bit_off, 100 * a.share_8bit_off, 100 * max_share, r.comparison.smooth.max_abs,
              r.worst_smooth_8bit, tolerance, drawn_pixels(r.reference),
              size_t(scene.image.width) * scene.image.height);
  EXPECT_EQ(non_finite(r.kernel.linear), 0u) << name << ": kernel frame has NaN/Inf";
  EXPECT_EQ(non_finite(r.reference.frame.linear), 0u) << name << ": reference frame has NaN/Inf";
  EXPECT_TRUE(r.passes(tolerance, max_share))
      << name << ": worst smooth 8-bit " << r.worst_smooth_8bit << ", share off " << a.share_8bit_off;
  return r;
}

// 8-bit values of a linear kernel frame under the scene's mapping.
std::vector<uint8_t> bytes_of(const Image& linear, const Scene& s) {
  return encode_8bit(apply_mapping(linear, s.image.mapping), s.image.encoding);
}

// Largest 8-bit difference and share of values differing by more than 1.
std::pair<int, double> byte_diff(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  EXPECT_EQ(a.size(), b.size());
  int worst = 0;
  size_t off = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const int d = std::abs(int(a[i]) - int(b[i]));
    worst = std::max(worst, d);
    off += d > 1;
  }
  return {worst, a.empty() ? 0.0 : double(off) / a.size()};
}

std::string vec(glm::dvec3 v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return s.str();
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// A front view of the z = 0 plane, orthographic, square [-1, 1]² filling the image.
std::string front_view_scene(const std::string& mesh, const std::string& object_extra, int size = 64,
                             const std::string& shading = "phong") {
  return R"({
    "image": {"width": )" + std::to_string(size) + R"(, "height": )" + std::to_string(size) + R"(},
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "projection": "orthographic", "height": 2, "near": 0.1, "far": 10},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [{"type": "point", "position": [0.7, 0.5, 2], "intensity": [0.8, 0.7, 0.6]},
               {"type": "directional", "direction": [0.3, -0.2, -1], "intensity": [0.3, 0.4, 0.5]}],
    "materials": {"m": {"ka": 0.3, "kd": 0.6, "ks": 0.4, "n": 12, "Od": [0.9, 0.6, 0.3]}},
    "objects": [{"mesh": ")" + mesh + R"(", "material": "m", "shading": ")" + shading + R"(")" + object_extra + R"(}]
  })";
}

const char* kShadings[] = {"flat", "gouraud", "phong"};

}  // namespace

// ---------------------------------------------------------------------------
// Degenerate geometry
// ---------------------------------------------------------------------------

// Zero-area (collinear, coincident positions) and repeated-vertex faces and an
// isolated vertex beside a normal quad: the loader drops or skips them, the
// normals stay finite, the quad renders as usual.
TEST(StressDegenerate, ZeroAreaCollinearRepeatedAndIsolated) {
  const std::vector<glm::dvec3> v = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0},  // quad
                                     {0, -1, 0},                                      // on edge 0-1
                                     {1, 1, 0},                                       // = vertex 2
                                     {5, 5, 5},                                       // isolated
                                     {0.2, 0.2, 0}, {0.4, 0.4, 0}, {0.6, 0.6, 0}};    // collinear
  const std::string off = write_off("degenerate.off", v,
                                    {{0, 1, 2}, {0, 2, 3},
                                     {0, 4, 1},        // collinear, zero area
                                     {1, 2, 5},        // two coincident positions
                                     {3, 0, 0, 2},     // repeated vertex (3 distinct, non-zero area)
                                     {7, 8, 9},        // collinear inside the quad
                                     {2, 2, 2}});      // one distinct vertex
  for (const char* shading : kShadings) {
    Scene s = parse(front_view_scene(off, R"(, "cull": "none")", 48, shading), "degenerate");
    CheckResult r = run_case(std::string("degenerate faces, ") + shading, s);
    EXPECT_GT(drawn_pixels(r.reference), 48u * 48 * 9 / 10);
  }
}

// Slivers 1e-6 wide along the square's diagonal, which passes exactly through
// pixel centres (the orthographic square fills the image), so the top-left
// rule may give those centres to the sliver; plus a fan of slivers around a
// vertex.
TEST(StressDegenerate, Slivers) {
  const double w = 1e-6;
  const std::vector<glm::dvec3> v = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0},
                                     {1, 1 - w, 0}, {-1 + w, 1, 0}, {-1, -1 + w, 0}};
  // A-B-E, A-E-C (sliver), A-C-F (sliver), A-F-D, and the sliver G-A-B... (G is
  // 1e-6 above A on the left edge: G-A-... slivers along the left and bottom).
  const std::string off =
      write_off("slivers.off", v, {{0, 1, 4}, {0, 4, 2}, {0, 2, 5}, {0, 5, 3}, {6, 0, 3}});
  for (const char* shading : kShadings) {
    Scene s = parse(front_view_scene(off, "", 64, shading), "slivers");
    // Flat: the 64 pixel centres exactly on the diagonal A-C are shared by
    // the sliver A-E-C and A-C-F. The reference (exact, unsnapped) gives them
    // by the top-left rule; the kernels snap vertices to 1/256 pixel, which
    // moves E onto C and F onto D, so the slivers cover nothing there and the
    // centres go to a neighbour, whose flat colour (another centroid) differs.
    // Those pixels are polygon edges (masked), so the smooth rule stays at 1
    // level; the share of all values may reach that one row: 64 of 4096 pixels.
    const double share = shading == std::string("flat") ? 64.0 / 4096 + 1e-9 : 0.001;
    CheckResult r = run_case(std::string("slivers 1e-6, ") + shading, s, 1, share);
    EXPECT_GT(drawn_pixels(r.reference), 64u * 64 * 9 / 10);
  }
  // The same in perspective, tilted.
  Scene s = parse(front_view_scene(off, R"(, "transform": {"rotate": [1, 1, 0, 35]})", 64), "slivers_persp");
  s.camera.projection = Projection::Perspective;
  s.camera.fovy = 50;
  run_case("slivers 1e-6, perspective", s);
}

// T-junctions: vertex m (the centre) lies on the diagonal 0-2 of triangle
// (0, 2, 3) without being one of its vertices. Interior pixels must not crack
// (a crack would show background where the reference has surface).
TEST(StressDegenerate, TJunctions) {
  const std::vector<glm::dvec3> v = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 0}, {0.5, 0.5, 0}};
  const std::string off = write_off("tjunction.off", v, {{0, 1, 4}, {4, 1, 5}, {5, 1, 2}, {0, 2, 3}});
  for (const char* shading : kShadings) {
    Scene s = parse(front_view_scene(off, "", 64, shading), "tjunction");
    s.camera.projection = Projection::Perspective;
    s.camera.fovy = 30;  // the square covers the middle of the image
    CheckResult r = run_case(std::string("T-junctions, ") + shading, s);
    // No pixel inside the square shows background in the kernel image where the reference has surface.
    size_t holes = 0;
    for (size_t p = 0; p < r.reference.triangle.size(); ++p) {
      if (r.reference.triangle[p] < 0) continue;
      const float* k = &r.kernel.linear.rgb[3 * p];
      holes += k[0] == 0 && k[1] == 0 && k[2] == 0;
    }
    EXPECT_EQ(holes, 0u);
  }
}

// Vertices whose face normals cancel: a butterfly (two faces meeting at one
// vertex with opposite normals and equal 90° angles) and a sheet folded flat
// onto itself along a shared edge (uniform weighting: the sums at both ends of
// the fold are exactly zero). SPEC §4: the sum falls back to the face normal;
// lit two-sided (cull none).
TEST(StressDegenerate, CancellingNormalsTwoSidedSheets) {
  const std::vector<glm::dvec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 1, 0}};
  const std::string butterfly = write_off("butterfly.off", v, {{0, 1, 2}, {0, 4, 3}});
  // A zero-thickness two-sided sheet: the same triangle in both windings.
  // OpenMesh refuses the second face (complex edges), so it is kept on copies
  // of the vertices; the two are coplanar with bitwise equal depths, so the
  // tie rule (lower face wins) decides, in both backends.
  const std::string pillow = write_off("pillow.off", v, {{0, 1, 2}, {0, 2, 1}});
  for (const char* weighting : {"angle", "uniform"})
    for (const std::string& mesh : {butterfly, pillow})
      for (const char* shading : kShadings) {
        const std::string extra = std::string(R"(, "cull": "none", "normals": {"weighting": ")") + weighting + "\"}";
        Scene s = parse(front_view_scene(mesh, extra, 48, shading), mesh);
        s.camera.eye = {0.3, 0.4, 3};  // slightly off-axis, the sheet seen at an angle
        run_case(mesh + ", " + weighting + ", " + shading, s);
      }
}

// ---------------------------------------------------------------------------
// Extreme scale
// ---------------------------------------------------------------------------

// A sphere over a plane, a directional light and an unattenuated spot without
// cone (attenuation and cones are the only lighting terms that are not
// scale-free): scaled by s with the camera, the image must not change.
std::string scaled_scene(double s, bool orthographic = false) {
  const std::string cam = orthographic
      ? R"("projection": "orthographic", "height": )" + num(3.2 * s)
      : R"("fovy": 45)";
  return R"({
    "image": {"width": 64, "height": 64, "background": [0.05, 0.05, 0.1]},
    "camera": {"eye": )" + vec(glm::dvec3(0.5, 1.5, 4) * s) + R"(, "target": [0, 0, 0], )" + cam +
         R"(, "near": )" + num(0.5 * s) + R"(, "far": )" + num(50 * s) + R"(},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [{"type": "directional", "direction": [-0.4, -1, -0.6], "intensity": [0.6, 0.6, 0.6]},
               {"type": "spot", "position": )" + vec(glm::dvec3(2, 3, 2) * s) + R"(, "direction": [-2, -3, -2],
                "exponent": 4, "intensity": [0.5, 0.4, 0.3]}],
    "materials": {"m": {"ka": 0.3, "kd": 0.6, "ks": 0.5, "n": 30, "Od": [0.8, 0.3, 0.2]},
                  "floor": {"ka": 0.3, "kd": 0.7, "Od": [0.5, 0.6, 0.7]}},
    "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 3}, "material": "m",
                 "transform": {"scale": )" + num(s) + R"(}},
                {"mesh": {"primitive": "plane", "size": 6}, "material": "floor",
                 "transform": {"translate": )" + vec(glm::dvec3(0, -1, 0) * s) + R"(, "scale": )" + num(s) + R"(}}]
  })";
}

TEST(StressScale, ScaledSceneGivesTheSameImage) {
  for (bool ortho : {false, true}) {
    const std::string kind = ortho ? "orthographic" : "perspective";
    Scene base = parse(scaled_scene(1, ortho), "scale_1");
    CheckResult r1 = run_case("scale 1, " + kind, base, 1, 0.001, kSpecialised);
    const auto b1 = bytes_of(r1.kernel.linear, base);
    for (double s : {1e-6, 1e6}) {
      Scene scene = parse(scaled_scene(s, ortho), "scaled");
      char label[64];
      std::snprintf(label, sizeof label, "scale %g, %s", s, kind.c_str());
      CheckResult r = run_case(label, scene, 1, 0.001, kSpecialised);
      // The invariant: kernel image at scale s equal to the unscaled one within
      // 1 8-bit level on at least 99.9 % of values.
      const auto [worst, share] = byte_diff(bytes_of(r.kernel.linear, scene), b1);
      std::printf("[stress %s] kernel image vs scale 1: largest 8-bit difference %d, %.4f%% off by >1 (limit 0.1%%)\n",
                  label, worst, 100 * share);
      EXPECT_LT(share, 0.001) << label;
    }
  }
}

// Coordinates near 1e30: the whole scene translated to 1e30 (float keeps no
// digit of the offset), and scaled by 1e30 (squares overflow float). Either
// the loader rejects the scene, or it renders with no NaN or Inf.
void expect_rejected_or_finite(int which) {
  {
    std::string json;
    if (which == 0) {
      const glm::dvec3 o(1e30, 0, 0);
      json = R"({
        "image": {"width": 48, "height": 48},
        "camera": {"eye": )" + vec(o + glm::dvec3(0, 0, 4)) + R"(, "target": )" + vec(o) + R"(},
        "lights": [{"type": "point", "position": )" + vec(o + glm::dvec3(2, 2, 4)) + R"(, "attenuation": [0, 0, 1]}],
        "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 2}, "transform": {"translate": )" + vec(o) + R"(}}]
      })";
    } else {
      json = scaled_scene(1e30);
    }
    const char* label = which == 0 ? "translated to 1e30" : "scaled by 1e30";
    Scene scene;
    try {
      scene = parse(json, "far_away");
    } catch (const InputError& e) {
      std::printf("[stress %s] rejected: %s\n", label, e.what());
      return;
    }
    SceneGeometry geometry;
    try {
      geometry = build_scene_geometry(scene);
    } catch (const InputError& e) {
      std::printf("[stress %s] rejected: %s\n", label, e.what());
      return;
    }
    CheckResult r;
    try {
      r = check_scene(clshade::testing::opencl_backend(), scene, geometry, generic());
    } catch (const InputError& e) {  // the float backend refuses what it cannot square
      std::printf("[stress %s] rejected by the kernels: %s\n", label, e.what());
      return;
    }
    std::printf("[stress %s] rendered: kernel %zu / reference %zu non-finite values (must be 0); max abs %.3g, %.4f%% "
                "of values off by >1 (reported, not held: float cannot resolve the scene)\n",
                label, non_finite(r.kernel.linear), non_finite(r.reference.frame.linear), r.comparison.all.max_abs,
                100 * r.comparison.all.share_8bit_off);
    EXPECT_EQ(non_finite(r.kernel.linear), 0u) << label;
    EXPECT_EQ(non_finite(r.reference.frame.linear), 0u) << label;
  }
}

TEST(StressScale, TranslatedTo1e30IsRejectedOrFinite) { expect_rejected_or_finite(0); }

TEST(StressScale, ScaledBy1e30IsRejectedOrFinite) {
  expect_rejected_or_finite(1);
}

// ---------------------------------------------------------------------------
// Lighting extremes
// ---------------------------------------------------------------------------

// A sphere and a plane with lights and material given by the caller.
std::string lit_scene(const std::string& lights, const std::string& material, const std::string& extra = "",
                      const std::string& camera = R"("eye": [0, 1.2, 4], "target": [0, 0, 0], "fovy": 40)") {
  return R"({
    "image": {"width": 64, "height": 64},
    "camera": {)" + camera + R"(},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [)" + lights + R"(],
    "materials": {"m": )" + material + R"(},
    "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 3}, "material": "m"},
                {"mesh": {"primitive": "plane", "size": 5}, "material": "m",
                 "transform": {"translate": [0, -1, 0]}, "cull": "none"}])" + extra + R"(
  })";
}

const char* kMat = R"({"ka": 0.3, "kd": 0.6, "ks": 0.5, "n": 20, "Od": [0.8, 0.5, 0.3]})";

TEST(StressLighting, GrazingLightAndView) {
  // N·L → 0: a directional light 1e-7 rad above the plane's surface (and
  // tangent to the sphere's equator band), both specular models.
  for (const char* spec : {"phong", "blinn"}) {
    const std::string mat = std::string(R"({"ka": 0.3, "kd": 0.6, "ks": 0.5, "n": 20, "specular": ")") + spec + "\"}";
    run_case(std::string("grazing light, ") + spec,
             parse(lit_scene(R"({"type": "directional", "direction": [1, -1e-7, 0]},
                                {"type": "point", "position": [-3, -0.9999999, 0.5]})", mat), "grazing_light"));
    // N·V → 0: the eye 1e-6 above the plane of a large floor.
    run_case(std::string("grazing view, ") + spec,
             parse(lit_scene(R"({"type": "directional", "direction": [0.2, -1, -0.3]})", mat, "",
                             R"("eye": [0, -0.999999, 4], "target": [0, -0.999999, 0], "fovy": 40)"),
                   "grazing_view"));
  }
}

// L = −V: a directional light travelling straight toward the orthographic
// eye (|L + V| = 0 for Blinn on every visible point); the lit side is away.
TEST(StressLighting, LightOppositeView) {
  for (const char* spec : {"phong", "blinn"}) {
    const std::string mat = std::string(R"({"ka": 0.3, "kd": 0.6, "ks": 0.8, "n": 5, "specular": ")") + spec + "\"}";
    Scene s = parse(lit_scene(R"({"type": "directional", "direction": [0, 0, 1]},
                                 {"type": "point", "position": [0, 0, -6]})", mat, "",
                              R"("eye": [0, 0, 4], "target": [0, 0, 0], "projection": "orthographic", "height": 3)"),
                    "l_minus_v");
    s.objects[1].transform.rotate_axis = {1, 0, 0};  // the plane faces the eye, two-sided
    s.objects[1].transform.rotate_degrees = 90;
    s.objects[1].transform.translate = {0, 0, -2};
    run_case(std::string("L = -V, ") + spec, s);
  }
}

// Specular exponent 0 (x^0 = 1 wherever N·L > 0) and 10^4 (a highlight a
// pixel or two wide). Tolerance: the kernel twin's bound for x^n is relative
// 4e-6 + 3e-7·|n·log2 x|; at n = 1e4 and ks·Ip ≤ 1 that is at most about 1e-3
// absolute near the highlight's edge (where x^n is small): within 1 level.
TEST(StressLighting, SpecularExponents0And1e4) {
  for (const char* spec : {"phong", "blinn"})
    for (double n : {0.0, 1e4}) {
      const std::string mat = std::string(R"({"ka": 0.2, "kd": 0.3, "ks": 0.7, "n": )") + num(n) +
                              R"(, "specular": ")" + spec + "\"}";
      char label[64];
      std::snprintf(label, sizeof label, "n = %g, %s", n, spec);
      run_case(label, parse(lit_scene(R"({"type": "point", "position": [1, 2, 4]},
                                         {"type": "directional", "direction": [0.3, -1, -0.2]})", mat),
                            "spec_exponent"));
    }
}

// A light on the surface (d = 0 at the plane's point under the centre pixel
// of an odd-sized image; every other plane point has N·L = 0) with 1/d²
// attenuation, and lights 10^9 away (with and without attenuation).
TEST(StressLighting, LightOnSurfaceAndVeryFar) {
  const std::string cam = R"("eye": [0, 3, 0.000001], "target": [0, -1, 0], "fovy": 40)";
  for (const char* att : {"[1, 0, 0]", "[0, 0, 1]", "[0, 1, 0]"}) {
    Scene s = parse(lit_scene(std::string(R"({"type": "point", "position": [0, -1, 0], "attenuation": )") + att +
                                  R"(}, {"type": "spot", "position": [0, -1, 0], "direction": [0, 1, 0], "exponent": 2})",
                              kMat, "", cam),
                    "light_on_surface");
    s.image.width = s.image.height = 63;
    s.objects.erase(s.objects.begin());  // the plane alone
    run_case(std::string("light on the surface, attenuation ") + att, s);
  }
  for (const char* att : {"[1, 0, 0]", "[0, 0, 1]", "[1, 1e-9, 0]"}) {
    Scene s = parse(lit_scene(std::string(R"({"type": "point", "position": [1e9, 2e9, 3e9], "attenuation": )") + att +
                                  R"(, "intensity": [1, 1, 1]}, {"type": "spot", "position": [0, 1e9, 0], "direction": [0, -1, 0],
                                  "exponent": 1000, "cutoff": 1})",
                              kMat),
                    "light_far");
    run_case(std::string("lights at 1e9, attenuation ") + att, s);
  }
}

// Spot exponents 0 and 1000 and cone boundaries: the cone edge crosses the
// sphere and the floor (the reference marks it a discontinuity); a cutoff of
// 0 (only the axis) and 180 (no cone), flaps cutting through.
TEST(StressLighting, SpotExponentsAndConeBoundaries) {
  for (const char* light : {
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -3, -1], "exponent": 0, "cutoff": 25})",
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -3, -1], "exponent": 1000})",
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -3, -1], "exponent": 1000, "cutoff": 2})",
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -3, -1], "exponent": 1, "cutoff": 0})",
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -3, -1], "exponent": 0, "cutoff": 180})",
           R"({"type": "spot", "position": [0, 3, 1], "direction": [0, -1, 0], "exponent": 3, "cutoff": 40,
               "flaps": {"x": [-0.5, 0.5], "z": [0, 0]}})",
       }) {
    Scene s = parse(lit_scene(light, kMat), "spot");
    run_case(std::string("spot ") + light, s);
  }
}

// Depth-cue planes equal (df = db: a step) — also placed exactly at the
// sphere's nearest point — and df = db = near.
TEST(StressLighting, DepthCuePlanesEqual) {
  for (double d : {4.0, 3.0, 1.0, 0.1}) {
    const std::string cue = R"(, "depth_cue": {"front": )" + num(d) + R"(, "back": )" + num(d) +
                            R"(, "s_front": 1, "s_back": 0.2, "color": [0.3, 0.3, 0.5]})";
    Scene s = parse(lit_scene(R"({"type": "point", "position": [2, 3, 4]})", kMat, cue,
                              R"("eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 40, "near": 0.1)"),
                    "depth_cue");
    for (const char* shading : kShadings) {
      s.objects[0].shading = s.objects[1].shading = shading == std::string("flat") ? Shading::Flat
                                                    : shading == std::string("gouraud") ? Shading::Gouraud
                                                                                        : Shading::Phong;
      run_case("depth cue df = db = " + num(d) + ", " + shading, s);
    }
  }
}

// count lights on a ring around the scene: every third an attenuated point
// light, a directional light, a spot with a 50° cone, with total intensity
// of about 3 whatever the count.
std::string mixed_lights(int count) {
  std::string lights;
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count, h = 0.5 + 2.5 * (i % 7) / 6.0;
    const glm::dvec3 p(3 * std::cos(a), h, 3 * std::sin(a));
    const glm::dvec3 c(0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(3 * a), 0.6);
    if (!lights.empty()) lights += ", ";
    if (i % 3 == 0)
      lights += R"({"type": "point", "position": )" + vec(p) + R"(, "intensity": )" + vec(c * (3.0 / count)) +
                R"(, "attenuation": [0.5, 0.1, 0.05]})";
    else if (i % 3 == 1)
      lights += R"({"type": "directional", "direction": )" + vec(-p) + R"(, "intensity": )" +
                vec(c * (2.0 / count)) + "}";
    else
      lights += R"({"type": "spot", "position": )" + vec(p) + R"(, "direction": )" + vec(-p) +
                R"(, "exponent": 5, "cutoff": 50, "intensity": )" + vec(c * (3.0 / count)) + "}";
  }
  return lights;
}

// 64 and 128 lights: the error of the sum must stay within the tolerance, and
// 64 coincident lights of intensity 1/64 must give the image of one light of
// intensity 1 (summation loses less than a level).
TEST(StressLighting, ManyLights) {
  for (int count : {64, 128}) {
    const std::string lights = mixed_lights(count);
    // 64 lights specialised (beyond 16 the lights are looped over at run time, everything else
    // specialised) and generic; 128 generic only.
    const Scene s = parse(lit_scene(lights, kMat), "many_lights");
    run_case(std::to_string(count) + " mixed lights", s);
    if (count == 64) run_case(std::to_string(count) + " mixed lights", s, 1, 0.001, kSpecialised);
  }
  // 64 coincident lights of 1/64 against one of 1.
  std::string many;
  for (int i = 0; i < 64; ++i)
    many += std::string(i ? ", " : "") + R"({"type": "point", "position": [1, 2, 3], "intensity": [0.015625, 0.015625, 0.015625]})";
  Scene s64 = parse(lit_scene(many, kMat), "coincident64");
  Scene s1 = parse(lit_scene(R"({"type": "point", "position": [1, 2, 3]})", kMat), "one_light");
  CheckResult r64 = run_case("64 coincident lights of 1/64", s64);
  CheckResult r1 = run_case("1 light of 1", s1);
  const auto [worst, share] = byte_diff(bytes_of(r64.kernel.linear, s64), bytes_of(r1.kernel.linear, s1));
  double max_abs = 0;
  for (size_t i = 0; i < r64.kernel.linear.rgb.size(); ++i)
    max_abs = std::max(max_abs, double(std::abs(r64.kernel.linear.rgb[i] - r1.kernel.linear.rgb[i])));
  std::printf("[stress 64 x 1/64 vs 1 x 1] kernel: max abs %.3g (tolerance 1e-4), largest 8-bit difference %d "
              "(tolerance 1)\n", max_abs, worst);
  // 64 float additions of values ≤ 1: error ≤ 64·2^-24 ≈ 4e-6 per term, well within 1e-4.
  EXPECT_LE(max_abs, 1e-4);
  EXPECT_LE(worst, 1);
}

// Double accumulation (KernelOptions::double_accumulation, docs/performance.md, "Skipping
// work") on 64 mixed lights: the check rule holds; the frame differs from the
// float one (the double sums are in use) by no more than float summation
// can, 64 terms · 2^-24 of the sum; both errors against the reference are
// printed. And the 64 coincident lights of 1/64: each term is exactly 1/64 of
// the one light's (a power of two), which double sums to the one light's
// value before rounding once to float, so the two images agree to the last
// bit, or within one float rounding.
TEST(StressLighting, ManyLightsDoubleAccumulation) {
  const Scene s = parse(lit_scene(mixed_lights(64), kMat), "many_lights");
  for (bool simd : {true, false}) {
    cl_runtime::KernelOptions f = kSpecialised, d = kSpecialised;
    f.simd = d.simd = simd;
    d.double_accumulation = true;
    const CheckResult rf = run_case("64 mixed lights, float sums", s, 1, 0.001, f);
    const CheckResult rd = run_case("64 mixed lights, double sums", s, 1, 0.001, d);
    const auto& a = rd.kernel.linear.rgb;
    const auto& b = rf.kernel.linear.rgb;
    ASSERT_EQ(a.size(), b.size());
    double worst = 0, worst_ratio = 0;
    size_t differ = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      const double diff = std::abs(double(a[i]) - double(b[i]));
      const double bound = 65 * 0x1p-24 * (1 + std::abs(double(a[i])));
      worst = std::max(worst, diff);
      worst_ratio = std::max(worst_ratio, diff / bound);
      differ += a[i] != b[i];
    }
    std::printf("[stress 64 lights %s] against the reference, smooth: float sums max %.3g RMSE %.3g, double sums max "
                "%.3g RMSE %.3g; double vs float: %zu of %zu values differ, largest %.3g (%.3f of 65·2^-24·(1+|I|))\n",
                simd ? "8-wide" : "one pixel per work-item", rf.comparison.smooth.max_abs, rf.comparison.smooth.rmse,
                rd.comparison.smooth.max_abs, rd.comparison.smooth.rmse, differ, a.size(), worst, worst_ratio);
    EXPECT_GT(differ, 0u) << "double sums gave the float frame: are they in use?";
    EXPECT_LE(worst_ratio, 1.0);
  }
  std::string many;
  for (int i = 0; i < 64; ++i)
    many += std::string(i ? ", " : "") + R"({"type": "point", "position": [1, 2, 3], "intensity": [0.015625, 0.015625, 0.015625]})";
  const Scene s64 = parse(lit_scene(many, kMat), "coincident64");
  const Scene s1 = parse(lit_scene(R"({"type": "point", "position": [1, 2, 3]})", kMat), "one_light");
  cl_runtime::KernelOptions d = kSpecialised;
  d.double_accumulation = true;
  const CheckResult r64 = run_case("64 coincident lights of 1/64, double sums", s64, 1, 0.001, d);
  const CheckResult r1 = run_case("1 light of 1, double sums", s1, 1, 0.001, d);
  double max_abs = 0;
  size_t differ = 0;
  for (size_t i = 0; i < r64.kernel.linear.rgb.size(); ++i) {
    const float x = r64.kernel.linear.rgb[i], y = r1.kernel.linear.rgb[i];
    max_abs = std::max(max_abs, double(std::abs(x - y)));
    differ += x != y;
    EXPECT_LE(std::abs(x - y), std::max(std::abs(x), std::abs(y)) * 0x1p-23f) << "value " << i;
  }
  std::printf("[stress 64 x 1/64 vs 1 x 1, double sums] %zu of %zu values differ, max abs %.3g (tolerance: one "
              "rounding)\n", differ, r64.kernel.linear.rgb.size(), max_abs);
}

// ---------------------------------------------------------------------------
// Camera
// ---------------------------------------------------------------------------

TEST(StressCamera, NearAndFarExtremes) {
  struct C { double near, far; };
  for (C c : {C{1e-6, 10}, C{1e-6, 1000}, C{1e-3, 1e6}}) {
    const std::string cam = R"("eye": [0, 1.2, 4], "target": [0, 0, 0], "fovy": 40, "near": )" + num(c.near) +
                            R"(, "far": )" + num(c.far);
    char label[64];
    std::snprintf(label, sizeof label, "near %g far %g (ratio %g)", c.near, c.far, c.far / c.near);
    run_case(label, parse(lit_scene(R"({"type": "point", "position": [2, 3, 4]})", kMat, "", cam), "near_far"));
  }
  // far/near = 1e9 with two surfaces 1e-4 apart at distance ~4: the nearer must win.
  Scene s = parse(lit_scene(R"({"type": "point", "position": [2, 3, 4]})", kMat, "",
                            R"("eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 40, "near": 1e-6, "far": 1000)"),
                  "close_surfaces");
  s.objects[1].transform.rotate_axis = {1, 0, 0};
  s.objects[1].transform.rotate_degrees = 90;
  s.objects[1].transform.translate = {0, 0, 1.0001};  // just in front of the sphere's pole at z = 1
  s.objects[1].transform.scale = glm::dvec3(0.3);
  s.materials.push_back(Material{"blue", 0.3, 0.6, 0, 1, {0.1, 0.2, 0.9}});
  s.objects[1].material = 1;
  run_case("far/near 1e9, surfaces 1e-4 apart", s);
}

// The eye inside a sphere (seen from inside with cull none; with cull back
// nothing of it is drawn), and a floor running from behind the eye through
// the near plane to the horizon.
TEST(StressCamera, EyeInsideMeshAndTrianglesBehindAndStraddling) {
  for (const char* cull : {"none", "back"}) {
    Scene s = parse(lit_scene(R"({"type": "point", "position": [0.2, 0.3, 0.1]})", kMat, "",
                              R"("eye": [0.1, 0.2, 0.3], "target": [0, 0, -1], "fovy": 70, "near": 0.01)"),
                    "eye_inside");
    s.objects[0].cull = cull == std::string("none") ? Cull::None : Cull::Back;
    s.objects[0].transform.scale = glm::dvec3(2);
    s.objects[1].transform.translate = {0, -0.5, 0};  // the floor cuts through the sphere
    run_case(std::string("eye inside a sphere, cull ") + cull, s);
  }
  for (double near : {0.1, 1e-6}) {
    Scene s = parse(lit_scene(R"({"type": "directional", "direction": [0.3, -1, -0.4]})", kMat, "",
                              R"("eye": [0, 0.3, 0], "target": [0, 0.2, -1], "fovy": 60, "near": )" + num(near)),
                    "straddling");
    s.objects[0].transform.translate = {0, 0.2, -3};
    s.objects[1].transform.scale = glm::dvec3(20);  // two triangles, from behind the eye to far ahead
    s.objects[1].transform.translate = {0, 0, 0};
    run_case("floor behind the eye and across the near plane, near " + num(near), s);
  }
}

TEST(StressCamera, Orthographic) {
  for (const char* spec : {"phong", "blinn"}) {
    const std::string mat = std::string(R"({"ka": 0.2, "kd": 0.6, "ks": 0.6, "n": 40, "specular": ")") + spec + "\"}";
    run_case(std::string("orthographic, ") + spec,
             parse(lit_scene(R"({"type": "point", "position": [2, 3, 4], "attenuation": [1, 0.1, 0.01]},
                                {"type": "spot", "position": [-1, 3, 1], "direction": [1, -3, -1], "exponent": 10, "cutoff": 30})",
                             mat, "",
                             R"("eye": [1, 2, 4], "target": [0, 0, 0], "projection": "orthographic", "height": 3.5, "near": 0.001, "far": 1e6)"),
                   "ortho"));
  }
}

// ---------------------------------------------------------------------------
// Image sizes
// ---------------------------------------------------------------------------

TEST(StressImage, OnePixelAndLongStrips) {
  struct Size { int w, h; };
  for (Size z : {Size{1, 1}, Size{1, 8192}, Size{8192, 1}})
    for (bool ortho : {false, true}) {
      // Orthographic: the view volume is 3 units along the long side; perspective: fovy 45 (an 8192:1 image
      // then spans almost 180° across: a stress for the projection too).
      const double height = z.h >= z.w ? 3.0 : 3.0 / z.w;
      const std::string cam =
          ortho ? R"("eye": [0, 0.5, 4], "target": [0, 0, 0], "projection": "orthographic", "height": )" + num(height)
                : std::string(R"("eye": [0, 0.5, 4], "target": [0, 0, 0], "fovy": )") + (z.h >= z.w ? "45" : "0.05");
      Scene s = parse(lit_scene(R"({"type": "point", "position": [2, 3, 4]})", kMat, "", cam), "strip");
      s.image.width = z.w;
      s.image.height = z.h;
      char label[64];
      std::snprintf(label, sizeof label, "%dx%d %s", z.w, z.h, ortho ? "orthographic" : "perspective");
      CheckResult r = run_case(label, s);
      EXPECT_EQ(r.kernel.linear.width, z.w);
      EXPECT_EQ(r.kernel.linear.height, z.h);
      EXPECT_GT(drawn_pixels(r.reference), 0u) << label;
    }
}
