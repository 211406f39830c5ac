// Transparency on the kernels (SPEC §8; kernels/layers.cl, layer_capture.h,
// the screen door in raster.cl): compositing against the reference's
// recursion (host/reference/compositing.h), the order the layers arrive in,
// the overflow counts, the Bayer pattern, per-layer shadows and the memory
// budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "backend/backend.h"
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "opencl/layer_records.h"
#include "opencl/renderer.h"
#include "reference/compositing.h"
#include "reference/renderer.h"
#include "reference/screen_door.h"
#include "scene/loader.h"
#include "support/backend_harness.h"
#include "support/kernel_harness.h"
#include "support/triangle_objects.h"
#include "verify/check.h"

using namespace clshade;
using glm::dvec3;

namespace {

// An orthographic camera looking down −z over [−w/2, w/2] × [−2, 2] (4
// world units over `height` pixels), lit by the ambient term alone (Ia = 1):
// a material with ka = 1, kd = 0 shows exactly its Od.
struct World {
  Scene scene;
  SceneGeometry g;

  World(int width, int height) {
    scene.path = "layers_test";
    scene.image.width = width;
    scene.image.height = height;
    scene.camera.eye = dvec3(0, 0, 10);
    scene.camera.target = dvec3(0, 0, 0);
    scene.camera.near = 1;
    scene.camera.far = 100;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.height = 4;
    scene.ambient = dvec3(1);
    scene.image.background = dvec3(0.1, 0.2, 0.3);
  }
  double pixel_size() const { return 4.0 / scene.image.height; }
  double left() const { return -0.5 * pixel_size() * scene.image.width; }

  int material(const Material& m) {
    scene.materials.push_back(m);
    scene.materials.back().name = "m" + std::to_string(scene.materials.size() - 1);
    return int(scene.materials.size() - 1);
  }
  // The rectangle [x0, x1] × [y0, y1] at height z, facing +z.
  uint32_t add_rect(double x0, double x1, double y0, double y1, double z, int material) {
    Object o;
    o.material = material;
    return clshade::testing::append_triangle_object(scene, g, {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}},
                                                    {{{0, 1, 2}}, {{0, 2, 3}}}, o);
  }
  Frame render(FrameOutput out = FrameOutput::Linear, const KernelOptions& options = {}) {
    apply_material_defaults(scene);
    OpenCLRenderer r(clshade::testing::runtime(), scene, g, options);
    return r.render(out);
  }
};

Material ambient(dvec3 Od, double kt = 0, TransparencyMode mode = TransparencyMode::Interpolated,
                 dvec3 Ot = dvec3(1)) {
  Material m;
  m.ka = 1;
  m.kd = 0;
  m.Od = Od;
  m.kt = kt;
  m.transparency = mode;
  m.Ot = Ot;
  return m;
}

dvec3 at(const Frame& f, int i, int j) {
  const float* p = f.linear.at(i, j);
  return dvec3(p[0], p[1], p[2]);
}

// What the kernels composite with: the material's values in float.
ref::Layer float_layer(const Material& m) {
  auto fl = [](dvec3 v) { return dvec3(float(v.x), float(v.y), float(v.z)); };
  return ref::Layer{fl(m.Od), double(float(m.kt)), fl(m.Ot), m.transparency};
}

}  // namespace

// Random stacks of 1 to 64 full-view panes (random Od, kt, Ot and mode,
// listed in the scene in random order, so they arrive in no particular
// order): every pixel against ref::composite of the panes sorted nearest
// first, over the background. The error is float's, growing with the layers.
TEST(LayerCompositing, RandomStacksMatchTheReferenceRecursion) {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  int worst_layers = 0;
  const double tolerance = 2e-6;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = trial < 3 ? std::array<int, 3>{1, 2, 64}[trial] : 1 + int(u(rng) * 64);
    World w(8, 8);
    w.scene.image.max_layers = 64;
    std::vector<double> depth(n);
    for (int k = 0; k < n; ++k) depth[k] = -3 + 6 * (k + u(rng) * 0.5) / n;  // distinct
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<ref::Layer> by_depth(n);
    for (int k : order) {
      const double kt = k % 7 == 0 ? 1.0 : 0.02 + 0.98 * u(rng);
      const TransparencyMode mode = u(rng) < 0.5 ? TransparencyMode::Interpolated : TransparencyMode::Filtered;
      const Material m = ambient(dvec3(u(rng), u(rng), u(rng)), kt, mode, dvec3(u(rng), u(rng), u(rng)));
      w.add_rect(-5, 5, -5, 5, depth[k], w.material(m));
      by_depth[n - 1 - k] = float_layer(m);  // the eye is at +z: the highest pane is nearest
    }
    const dvec3 want = ref::composite(by_depth.data(), by_depth.size(), w.scene.image.background);
    const Frame f = w.render();
    ASSERT_TRUE(f.layers.has_value());
    EXPECT_EQ(f.layers->layered_pixels, 64u);
    EXPECT_EQ(f.layers->layers, size_t(64 * n));
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const dvec3 got = at(f, i, j);
        for (int c = 0; c < 3; ++c) {
          const double e = std::abs(got[c] - want[c]);
          if (e > worst) worst = e, worst_layers = n;
        }
      }
  }
  std::printf("compositing twins: worst error %.3g (a stack of %d layers), tolerance %.1g\n", worst, worst_layers,
              tolerance);
  EXPECT_LT(worst, tolerance);
}

// Each pixel's layers are sorted by (depth, triangle) whatever order they
// arrive in: the nested spheres with their objects listed in every order,
// and with each object's triangles shuffled, give the same bytes.
TEST(LayerCapture, ImageDoesNotDependOnObjectOrTriangleOrder) {
  const Scene base = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/nested_spheres.json");
  const SceneGeometry base_geometry = build_scene_geometry(base);
  auto render = [](const Scene& s, const SceneGeometry& g) {
    OpenCLRenderer r(clshade::testing::runtime(), s, g);
    Frame f = r.render(FrameOutput::Rgba8);
    Frame lin = r.render(FrameOutput::Linear);
    return std::make_pair(f.rgba8, lin.linear.rgb);
  };
  const auto want = render(base, base_geometry);
  std::vector<size_t> perm(base.objects.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(7);
  int orders = 0;
  do {
    Scene s = base;
    s.objects.clear();
    for (size_t k : perm) s.objects.push_back(base.objects[k]);
    SceneGeometry g = build_scene_geometry(s);
    for (const ObjectRange& r : g.objects)  // shuffle within each object's range
      std::shuffle(g.triangles.begin() + r.first_triangle, g.triangles.begin() + r.first_triangle + r.triangle_count,
                   rng);
    const auto got = render(s, g);
    EXPECT_TRUE(got.first == want.first) << "8-bit image differs, order " << orders;
    EXPECT_TRUE(got.second == want.second) << "linear image differs, order " << orders;
    ++orders;
  } while (std::next_permutation(perm.begin(), perm.end()));
  std::printf("%d object orders (triangles shuffled) gave the same bytes\n", orders);
  EXPECT_GE(orders, 6);
}

// Twelve panes staggered by two pixel columns in front of nothing (the
// background): column i has depth complexity i/2 + 1. With max_layers 4,
// the report's counts follow exactly, and the colour is the nearest four
// composited over the background.
TEST(LayerCapture, OverflowCountsAreExactAndTheNearestAreKept) {
  World w(24, 8);  // 0.5 world units per pixel, x from −6
  w.scene.image.max_layers = 4;
  std::vector<Material> pane(12);
  for (int k = 0; k < 12; ++k) {
    pane[k] = ambient(dvec3(0.08 * k, 1 - 0.08 * k, 0.5), 0.3 + 0.05 * k);
    // pane k (higher k nearer) covers the columns i ≥ 2k
    w.add_rect(w.left() + 2 * k * w.pixel_size(), 7, -3, 3, -2 + 0.3 * k, w.material(pane[k]));
  }
  const Frame f = w.render();
  ASSERT_TRUE(f.layers.has_value());
  const LayerStats& s = *f.layers;
  size_t layers = 0, overflow_pixels = 0, overflow_fragments = 0;
  std::vector<size_t> histogram(5, 0);
  for (int i = 0; i < 24; ++i) {
    const int c = i / 2 + 1, kept = std::min(c, 4);
    layers += 8 * kept;
    histogram[kept] += 8;
    if (c > 4) overflow_pixels += 8, overflow_fragments += 8 * (c - 4);
    std::vector<ref::Layer> nearest;  // panes c−1, c−2, … cover column i; the highest is nearest
    for (int k = c - 1; k >= c - kept; --k) nearest.push_back(float_layer(pane[k]));
    const dvec3 want = ref::composite(nearest.data(), nearest.size(), w.scene.image.background);
    for (int j = 0; j < 8; ++j)
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(at(f, i, j)[ch], want[ch], 1e-6) << "column " << i;
  }
  EXPECT_EQ(s.max_layers, 4);
  EXPECT_EQ(s.layered_pixels, size_t(24 * 8));
  EXPECT_EQ(s.layers, layers);
  EXPECT_EQ(s.overflow_pixels, overflow_pixels);
  EXPECT_EQ(s.overflow_fragments, overflow_fragments);
  EXPECT_EQ(s.histogram, histogram);
  std::printf("overflow: %zu layers, %zu pixels and %zu fragments beyond max_layers 4\n", s.layers, s.overflow_pixels,
              s.overflow_fragments);
}

// SPEC §8's screen door over a 64×64 view for every kt step: the covered
// pixels are exactly those whose Bayer threshold (b + ½)/16 lies below
// 1 − kt, and their share is 1 − kt within 1/16.
TEST(ScreenDoor, PatternIsTheBayerMatrixAndCoverageIsOneMinusKt) {
  for (int step = 0; step <= 16; ++step) {
    const double kt = std::min(1.0, std::max(1e-3, step / 16.0 - 0.01));
    World w(64, 64);
    const dvec3 door(0.9, 0.6, 0.1);
    w.add_rect(-3, 3, -3, 3, 0, w.material(ambient(door, kt, TransparencyMode::ScreenDoor)));
    const Frame f = w.render();
    EXPECT_FALSE(f.layers.has_value()) << "a screen door makes no layers";
    size_t covered = 0, wrong = 0;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const bool drawn = std::abs(at(f, i, j).x - float(door.x)) < 1e-6;
        covered += drawn;
        wrong += drawn != ref::screen_door_covers(i, j, kt);
      }
    const double share = covered / 4096.0;
    EXPECT_EQ(wrong, 0u) << "kt " << kt;
    EXPECT_LE(std::abs(share - (1 - kt)), 1.0 / 16) << "kt " << kt;
    EXPECT_EQ(cl_runtime::screen_door_cover(kt) * 256u, covered) << "kt " << kt;
  }
  // the matrix itself, at the pixel (i, j) = column, row
  const int B[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  World w(4, 4);
  w.add_rect(-3, 3, -3, 3, 0, w.material(ambient(dvec3(1), 0.5, TransparencyMode::ScreenDoor)));
  const Frame f = w.render();
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) EXPECT_EQ(at(f, i, j).x > 0.5, B[j][i] < 8) << i << ", " << j;
}

// Each layer's S_L at its own point (SPEC §7, §8): the shadowed pane, with
// every kernel method, with the pane casting too, against the reference
// under check's rule.
TEST(LayerShadows, EveryMethodMatchesTheReference) {
  for (bool pane_casts : {false, true})
    for (ShadowMethod method : {ShadowMethod::Auto, ShadowMethod::ZPass, ShadowMethod::ZFail, ShadowMethod::Raycast}) {
      Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/shadowed_layer.json");
      for (Light& l : scene.lights) l.shadow_method = method;
      for (Object& o : scene.objects)
        if (scene.materials[size_t(o.material)].name == "pane") o.casts_shadows = pane_casts;
      SceneGeometry geometry = build_scene_geometry(scene);
      CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
      std::printf("[shadowed_layer, method %d, pane casts %d] worst smooth 8-bit difference %d, %.4f%% off by >1\n",
                  int(method), int(pane_casts), r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
      EXPECT_TRUE(r.passes(1, 0.001)) << int(method) << " " << pane_casts;
    }
}

// A screen-door caster (casts_shadows: true) leaves holes through which
// points behind its near cap are seen: z-pass must still count that cap.
TEST(LayerShadows, ScreenDoorCasterMatchesTheReference) {
  for (ShadowMethod method : {ShadowMethod::ZPass, ShadowMethod::ZFail, ShadowMethod::Raycast}) {
    Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/screen_door.json");
    ASSERT_FALSE(scene.lights.empty());
    scene.lights[0].shadows = true;
    scene.lights[0].shadow_method = method;
    scene.lights[0].position = dvec3(1, 2, 8);
    for (Object& o : scene.objects)
      if (is_transparent(scene.materials[size_t(o.material)])) o.casts_shadows = true, o.casts_shadows_given = true;
    SceneGeometry geometry = build_scene_geometry(scene);
    CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry);
    std::printf("[screen_door shadowed, method %d] worst smooth 8-bit difference %d, %.4f%% off by >1\n", int(method),
                r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off);
    EXPECT_TRUE(r.passes(1, 0.001)) << int(method);
  }
}

// kt textures (SPEC §5, §8) on both kinds of transparency, both widths:
// scenes/transparency/kt_textures.json (a checker kt on an interpolated
// pane, a ramp kt on a screen door) against the reference under check's
// rule; and the frame must differ from the same scene with each pane's
// constant kt, so a kernel that ignored the texture would fail.
TEST(KtTextures, LayersAndScreenDoorsMatchTheReference) {
  const Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/kt_textures.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  for (bool simd : {true, false}) {
    KernelOptions o;
    o.simd = simd;
    CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, o);
    std::printf("[kt_textures, %s] worst smooth 8-bit difference %d, %.4f%% off by >1, max %.3g\n", r.variant.c_str(),
                r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off, r.comparison.all.max_abs);
    EXPECT_TRUE(r.passes(1, 0.001)) << r.variant;
    EXPECT_GT(r.comparison.smooth.values, r.comparison.all.values / 2) << r.variant;
  }
  Scene constant = scene;
  for (Material& m : constant.materials)
    if (m.texture_for(TextureTarget::kt)) m.textures.clear(), m.kt = 0.5;
  const SceneGeometry constant_geometry = build_scene_geometry(constant);
  OpenCLRenderer textured(clshade::testing::runtime(), scene, geometry),
      flat(clshade::testing::runtime(), constant, constant_geometry);
  const Frame a = textured.render(FrameOutput::Rgba8), b = flat.render(FrameOutput::Rgba8);
  size_t differ = 0;
  for (size_t k = 0; k < a.rgba8.size(); ++k) differ += a.rgba8[k] != b.rgba8[k];
  EXPECT_GT(differ, a.rgba8.size() / 20) << "the kt textures change a twentieth of the values at least";
}

// A screen door's kt texture decides visibility (raster samples it per
// centre, kernels/screen_door.cl): the pixels that show the door are the
// reference's (a pixel whose threshold lies within float's rounding of its
// kt may go either way: at most 1 in 1000).
TEST(KtTextures, ScreenDoorCoverageIsTheReferences) {
  const Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/kt_textures.json");
  const SceneGeometry geometry = build_scene_geometry(scene);
  const ReferenceFrame ref = render_reference(scene, geometry);
  KernelOptions keep;
  keep.keep_visibility = true;
  for (bool simd : {true, false}) {
    keep.simd = simd;
    OpenCLRenderer r(clshade::testing::runtime(), scene, geometry, keep);
    r.render(FrameOutput::Linear);
    const std::vector<uint64_t> vis = r.visibility();
    ASSERT_EQ(vis.size(), ref.triangle.size());
    const ObjectRange& door = geometry.objects.back();  // the last object: the screen door
    size_t door_pixels = 0, wrong = 0;
    auto is_door = [&](int64_t t) {
      return t >= int64_t(door.first_triangle) && t < int64_t(door.first_triangle + door.triangle_count);
    };
    for (size_t p = 0; p < vis.size(); ++p) {
      const int64_t got = vis[p] == CLS_BACKGROUND_KEY ? -1 : int64_t(uint32_t(vis[p]));
      door_pixels += is_door(ref.triangle[p]);
      wrong += is_door(got) != is_door(ref.triangle[p]);
    }
    std::printf("[kt_textures screen door, simd %d] %zu pixels show the door, %zu disagree with the reference\n",
                simd, door_pixels, wrong);
    EXPECT_GT(door_pixels, 2000u);
    EXPECT_LE(wrong, door_pixels / 1000) << "simd " << simd;
  }
}

// max_layers × pixels beyond the budget is refused (exit 2: InputError)
// naming the key, before anything is allocated; an opaque scene of the same
// size is not.
TEST(LayerMemory, OverBudgetIsRefusedNamingMaxLayers) {
  World w(16384, 16384);
  w.scene.image.max_layers = 64;
  w.add_rect(-1, 1, -1, 1, 0, w.material(ambient(dvec3(1), 0.5)));
  apply_material_defaults(w.scene);
  EXPECT_GT(cl_runtime::layer_buffer_bytes(w.scene), cl_runtime::kLayerMemoryBudget);
  try {
    OpenCLRenderer r(clshade::testing::runtime(), w.scene, w.g);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const char* piece : {"layers_test", "/image/max_layers", "MiB"})
      EXPECT_NE(msg.find(piece), std::string::npos) << piece << " in " << msg;
  }
  w.scene.materials[0].kt = 0;  // opaque: no layer buffers
  EXPECT_NO_THROW(cl_runtime::check_layer_memory(w.scene));
  World hd(1920, 1080);
  hd.scene.image.max_layers = 64;
  hd.add_rect(-1, 1, -1, 1, 0, hd.material(ambient(dvec3(1), 0.5)));
  EXPECT_NO_THROW(cl_runtime::check_layer_memory(hd.scene));
}

// Opaque scenes build none of it: no layer passes, no layer report.
TEST(LayerCapture, OpaqueScenesRunNoLayerPass) {
  World w(16, 16);
  w.add_rect(-1, 1, -1, 1, 0, w.material(ambient(dvec3(0.5))));
  const Frame f = w.render(FrameOutput::Rgba8);
  EXPECT_FALSE(f.layers.has_value());
  for (const PassTime& p : f.passes) EXPECT_EQ(p.name.find("layer"), std::string::npos) << p.name;
}

// The bench's overdraw frame (KernelOptions::coverage_count) builds no layer
// passes: raster counts every triangle over each centre, the transparent
// ones included (two panes over one: three at every centre they share).
TEST(LayerCapture, CoverageCountFramesCountTheTransparentTrianglesToo) {
  World w(16, 16);
  w.add_rect(-5, 5, -5, 5, 0, w.material(ambient(dvec3(0.5))));
  w.add_rect(-5, 5, -5, 5, 1, w.material(ambient(dvec3(0.5), 0.5)));
  w.add_rect(-5, 5, -5, 5, 2, w.material(ambient(dvec3(0.5), 0.5, TransparencyMode::Filtered)));
  apply_material_defaults(w.scene);
  KernelOptions o;
  o.coverage_count = true;
  OpenCLRenderer r(clshade::testing::runtime(), w.scene, w.g, o);
  const Frame f = r.render(FrameOutput::Linear);
  EXPECT_FALSE(f.layers.has_value());
  for (uint64_t n : r.visibility()) ASSERT_EQ(n, 3u);
}

// Frames after the first: composite reset every count and slot it used,
// shade left vis clear, so a renderer's later frames (and its other
// output's program) give the first frame's layers and bytes.
TEST(LayerCapture, LaterFramesRepeatTheFirst) {
  const Scene scene = load_scene_file(CLSHADE_SOURCE_DIR "/scenes/transparency/nested_spheres.json");
  const SceneGeometry g = build_scene_geometry(scene);
  OpenCLRenderer r(clshade::testing::runtime(), scene, g);
  r.prepare(FrameOutput::Rgba8);
  const Frame first = r.render(FrameOutput::Rgba8);
  ASSERT_TRUE(first.layers.has_value());
  EXPECT_GT(first.layers->layered_pixels, 1000u);
  for (int k = 0; k < 3; ++k) {
    const Frame again = r.render(FrameOutput::Rgba8);
    ASSERT_TRUE(again.layers.has_value());
    EXPECT_EQ(again.layers->layers, first.layers->layers) << "frame " << k + 2;
    EXPECT_EQ(again.layers->histogram, first.layers->histogram) << "frame " << k + 2;
    EXPECT_TRUE(again.rgba8 == first.rgba8) << "frame " << k + 2;
  }
  const Frame linear = r.render(FrameOutput::Linear), linear2 = r.render(FrameOutput::Linear);
  EXPECT_EQ(linear.layers->layers, first.layers->layers);
  EXPECT_TRUE(linear.linear.rgb == linear2.linear.rgb);
}
