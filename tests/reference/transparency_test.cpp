// The reference's transparency (SPEC §8): the chapter's two formulas at
// chosen pixels against their closed forms, random layer stacks against a
// direct evaluation of the recursion, order independence, kt = 0 and 1,
// coplanar layers (SPEC §1's ties), max_layers overflow counts, the
// screen-door pattern, a layer through the near plane, shadows on a layer,
// the discontinuity mask at layer edges.
//
// Geometry is built here as SceneGeometry directly (no mesh loader). Most
// materials are lit by the ambient term alone (ka = 1, kd = 0, Ia = 1), so a
// surface's shaded colour is its Od exactly and the composite has a closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>

#include <nlohmann/json.hpp>

#include "app/report.h"
#include "backend/backend.h"
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "reference/compositing.h"
#include "reference/layer_lists.h"
#include "reference/renderer.h"
#include "reference/screen_door.h"
#include "support/triangle_objects.h"
#include "scene/camera.h"
#include "scene/loader.h"
#include "scene/scene.h"
#include "verify/compare.h"

using namespace clshade;
using glm::dvec3;

namespace {

using Tri = std::array<uint32_t, 3>;

Material ambient_material(const std::string& name, dvec3 Od, double kt = 0,
                          TransparencyMode mode = TransparencyMode::Interpolated, dvec3 Ot = dvec3(1)) {
  Material m;
  m.name = name;
  m.ka = 1;
  m.kd = 0;
  m.Od = Od;
  m.kt = kt;
  m.transparency = mode;
  m.Ot = Ot;
  return m;
}

// A scene and its geometry, built object by object; an orthographic camera
// looking down −z at the square [−2, 2]² (pixels of 4/size world units).
struct World {
  Scene scene;
  SceneGeometry g;

  explicit World(int size = 40) {
    scene.image.width = scene.image.height = size;
    scene.camera.eye = dvec3(0, 0, 10);
    scene.camera.target = dvec3(0, 0, 0);
    scene.camera.near = 1;
    scene.camera.far = 100;
    scene.camera.projection = Projection::Orthographic;
    scene.camera.height = 4;
    scene.ambient = dvec3(1);
    scene.image.background = dvec3(0.1, 0.2, 0.3);
  }

  int material(const Material& m) {
    scene.materials.push_back(m);
    return int(scene.materials.size() - 1);
  }

  uint32_t add(const std::vector<dvec3>& positions, const std::vector<Tri>& tris, int material,
               Shading shading = Shading::Phong) {
    Object o;
    o.material = material;
    o.shading = shading;
    return clshade::testing::append_triangle_object(scene, g, positions, tris, o);
  }

  // The rectangle [x0, x1] × [y0, y1] at height z, facing +z.
  uint32_t add_rect(double x0, double x1, double y0, double y1, double z, int material) {
    return add({{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}, {{0, 1, 2}, {0, 2, 3}}, material);
  }

  ReferenceFrame render() {
    apply_material_defaults(scene);
    return render_reference(scene, g);
  }

  // The world x, y of pixel (i, j)'s centre (orthographic camera above).
  dvec3 pixel_point(int i, int j) const {
    const double px = 4.0 / scene.image.width;
    return {-2 + (i + 0.5) * px, 2 - (j + 0.5) * px, 0};
  }
  // The pixel whose centre is nearest world (x, y).
  std::pair<int, int> pixel_at(double x, double y) const {
    const double px = 4.0 / scene.image.width;
    return {int(std::floor((x + 2) / px)), int(std::floor((2 - y) / px))};
  }
};

dvec3 pixel(const ReferenceFrame& f, int i, int j) {
  const float* rgb = f.frame.linear.at(i, j);
  return dvec3(rgb[0], rgb[1], rgb[2]);
}

void expect_colour(const dvec3& got, const dvec3& want, double tol, const std::string& where) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol) << where << " channel " << c;
}

// The chapter's recursion written directly: layer k over the composite of
// everything behind it (k + 1 …), ending with `behind`.
dvec3 recursion(const std::vector<ref::Layer>& layers, size_t k, const dvec3& behind) {
  if (k == layers.size()) return behind;
  const ref::Layer& l = layers[k];
  const dvec3 I2 = recursion(layers, k + 1, behind);
  if (l.mode == TransparencyMode::Filtered) return l.I + l.kt * l.Ot * I2;
  return (1 - l.kt) * l.I + l.kt * I2;
}

// Float storage of the image: a relative error of 2^-24 per value.
constexpr double kFloat = 1e-6;

// ---------------------------------------------------------------- the chapter --

// Two overlapping transparent polygons over an opaque floor, interpolated on
// the left and filtered on the right (scenes/transparency/two_polygons.json).
TEST(Transparency, ChaptersTwoPolygonsInterpolatedAndFiltered) {
  World w;
  const dvec3 floor_colour(0.2, 0.7, 0.3);
  const int floor = w.material(ambient_material("floor", floor_colour));
  const dvec3 A(0.9, 0.1, 0.1), B(0.1, 0.2, 0.9), OtA(1, 0.5, 0.25), OtB(0.5, 1, 1);
  const double ktA = 0.6, ktB = 0.3;
  const int ia = w.material(ambient_material("ia", A, ktA));
  const int ib = w.material(ambient_material("ib", B, ktB));
  const int fa = w.material(ambient_material("fa", A, ktA, TransparencyMode::Filtered, OtA));
  const int fb = w.material(ambient_material("fb", B, ktB, TransparencyMode::Filtered, OtB));
  w.add_rect(-2, 2, -2, 0, 0, floor);  // the lower half of the view
  // Left: A at z = 2 over x ∈ [−1.9, −0.6], B at z = 1 over x ∈ [−1.4, −0.1].
  w.add_rect(-1.9, -0.6, -1.5, 1.5, 2, ia);
  w.add_rect(-1.4, -0.1, -1.5, 1.5, 1, ib);
  w.add_rect(0.1, 1.4, -1.5, 1.5, 2, fa);
  w.add_rect(0.6, 1.9, -1.5, 1.5, 1, fb);
  const ReferenceFrame f = w.render();
  const dvec3 bg = w.scene.image.background;

  struct Probe {
    double x, y;
    dvec3 want;
    int layers;
  };
  const std::vector<Probe> probes = {
      // interpolated: I = (1 − kt1)·I1 + kt1·I2
      {-1.0, 0.5, (1 - ktA) * A + ktA * ((1 - ktB) * B + ktB * bg), 2},
      {-1.0, -0.5, (1 - ktA) * A + ktA * ((1 - ktB) * B + ktB * floor_colour), 2},
      {-1.7, 0.5, (1 - ktA) * A + ktA * bg, 1},
      {-0.3, -0.5, (1 - ktB) * B + ktB * floor_colour, 1},
      // filtered: I = I1 + kt1·Ot⊙I2
      {1.0, 0.5, A + ktA * OtA * (B + ktB * OtB * bg), 2},
      {1.0, -0.5, A + ktA * OtA * (B + ktB * OtB * floor_colour), 2},
      {0.3, 0.5, A + ktA * OtA * bg, 1},
      {1.7, -0.5, B + ktB * OtB * floor_colour, 1},
      {0, 0.5, bg, 0},
      {0, -0.5, floor_colour, 0},
  };
  for (const Probe& p : probes) {
    const auto [i, j] = w.pixel_at(p.x, p.y);
    const std::string where = "at (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")";
    expect_colour(pixel(f, i, j), p.want, kFloat, where);
    EXPECT_EQ(int(f.layers[size_t(j) * 40 + i]), p.layers) << where;
  }
  ASSERT_TRUE(f.frame.layers.has_value());
  EXPECT_EQ(f.frame.layers->overflow_pixels, 0u);
  EXPECT_EQ(f.frame.layers->overflow_fragments, 0u);
}

// ------------------------------------------------------------ random stacks --

// LayerLists sorts whatever order fragments arrive in, and composite() is
// the recursion: 1–64 layers, random kt, Ot, modes, arrival order.
TEST(Transparency, RandomStacksMatchTheRecursion) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const size_t n = 1 + size_t(trial % 64);
    std::vector<ref::Layer> layers(n);
    std::vector<double> depth(n);
    for (size_t k = 0; k < n; ++k) {
      layers[k] = {dvec3(u(rng), u(rng), u(rng)) * 2.0, u(rng), dvec3(u(rng), u(rng), u(rng)),
                   u(rng) < 0.5 ? TransparencyMode::Interpolated : TransparencyMode::Filtered};
      if (trial % 7 == 0) layers[k].kt = u(rng) < 0.5 ? 0.0 : 1.0;  // the exact ends
      depth[k] = 1 + 10 * u(rng);
    }
    std::vector<size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    // One pixel (p = 1 of 3) receives the stack in shuffled order.
    ref::LayerLists lists(3);
    for (size_t k : order) lists.count(1);
    lists.allocate();
    for (size_t k : order) lists.add(1, depth[k], uint32_t(k));
    lists.finish(64);
    ASSERT_EQ(lists.kept(1), n);
    EXPECT_EQ(lists.kept(0) + lists.kept(2), 0u);
    std::vector<ref::Layer> sorted;
    for (size_t k = 0; k < n; ++k) {
      if (k > 0) ASSERT_LE(lists.layers(1)[k - 1].depth, lists.layers(1)[k].depth);
      sorted.push_back(layers[lists.layers(1)[k].triangle]);
    }
    const dvec3 behind(u(rng), u(rng), u(rng));
    const dvec3 got = ref::composite(sorted.data(), n, behind);
    // The direct recursion over the layers sorted independently.
    std::vector<size_t> by_depth(n);
    std::iota(by_depth.begin(), by_depth.end(), 0);
    std::sort(by_depth.begin(), by_depth.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
    std::vector<ref::Layer> direct;
    for (size_t k : by_depth) direct.push_back(layers[k]);
    const dvec3 want = recursion(direct, 0, behind);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(got[c] - want[c]) / std::max(1.0, std::abs(want[c])));
  }
  std::printf("random stacks: worst relative error %.3g (tolerance 1e-12)\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// The same through whole frames: up to 64 squares at random heights, listed
// in random order, composited at the centre pixel.
TEST(Transparency, RandomFramesMatchTheRecursion) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t n : {1u, 2u, 7u, 33u, 64u}) {
    World w(8);
    w.scene.image.max_layers = 64;
    const dvec3 floor_colour(0.5, 0.4, 0.3);
    w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", floor_colour)));
    std::vector<ref::Layer> layers;
    std::vector<double> z;
    for (size_t k = 0; k < n; ++k) {
      const ref::Layer l{dvec3(u(rng), u(rng), u(rng)), u(rng), dvec3(u(rng), u(rng), u(rng)),
                         u(rng) < 0.5 ? TransparencyMode::Interpolated : TransparencyMode::Filtered};
      layers.push_back(l);
      z.push_back(0.5 + 8 * u(rng));
      w.add_rect(-1, 1, -1, 1, z.back(), w.material(ambient_material("m" + std::to_string(k), l.I, l.kt, l.mode, l.Ot)));
    }
    const ReferenceFrame f = w.render();
    std::vector<size_t> near_first(n);
    std::iota(near_first.begin(), near_first.end(), 0);
    std::sort(near_first.begin(), near_first.end(), [&](size_t a, size_t b) { return z[a] > z[b]; });
    std::vector<ref::Layer> sorted;
    for (size_t k : near_first) sorted.push_back(layers[k]);
    const dvec3 want = recursion(sorted, 0, floor_colour);
    for (int j = 3; j <= 4; ++j)
      for (int i = 3; i <= 4; ++i) {
        expect_colour(pixel(f, i, j), want, kFloat * std::max(1.0, want.x + want.y + want.z), "n " + std::to_string(n));
        EXPECT_EQ(size_t(f.layers[size_t(j) * 8 + i]), n);
      }
  }
}

// ------------------------------------------------------- order independence --

// Overlapping transparent Phong spheres at distinct depths (no exact ties),
// lit by a point light: the same pixels whatever order the objects are
// listed in and however each object's triangles are shuffled.
struct SphereSpec {
  dvec3 centre;
  double radius;
  Material material;
};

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

std::vector<float> render_spheres(const std::vector<SphereSpec>& spheres, const std::vector<size_t>& order,
                                  uint32_t shuffle_seed, size_t* layered = nullptr) {
  World w(48);
  w.scene.camera.eye = dvec3(0, 0, 6);
  w.scene.camera.projection = Projection::Perspective;
  w.scene.camera.fovy = 40;
  w.scene.ambient = dvec3(0.3);
  Light light;
  light.position = dvec3(3, 4, 8);
  w.scene.lights.push_back(light);
  std::mt19937 rng(shuffle_seed);
  for (size_t k : order) {
    std::vector<dvec3> v;
    std::vector<Tri> t;
    icosphere(2, spheres[k].radius, spheres[k].centre, v, t);
    if (shuffle_seed) std::shuffle(t.begin(), t.end(), rng);
    w.add(v, t, w.material(spheres[k].material));
  }
  const ReferenceFrame f = w.render();
  if (layered) *layered = f.frame.layers->layered_pixels;
  return f.frame.linear.rgb;
}

TEST(Transparency, OrderIndependence) {
  auto mat = [](dvec3 Od, double kt, TransparencyMode mode) {
    Material m;
    m.name = "s";
    m.ka = 0.3;
    m.kd = 0.6;
    m.ks = 0.4;
    m.n = 20;
    m.Od = Od;
    m.kt = kt;
    m.transparency = mode;
    m.Ot = dvec3(0.9, 0.6, 0.3);
    return m;
  };
  const std::vector<SphereSpec> spheres = {
      {{-0.6, 0.1, 0.3}, 1.0, mat({0.9, 0.2, 0.2}, 0.5, TransparencyMode::Interpolated)},
      {{0.5, -0.2, -0.4}, 1.1, mat({0.2, 0.9, 0.3}, 0.7, TransparencyMode::Filtered)},
      {{0.1, 0.6, 0.9}, 0.6, mat({0.2, 0.3, 0.9}, 0.35, TransparencyMode::Interpolated)},
      {{0.0, 0.0, -1.5}, 1.3, mat({0.8, 0.8, 0.8}, 0, TransparencyMode::Interpolated)},  // opaque
  };
  size_t layered = 0;
  const std::vector<float> base = render_spheres(spheres, {0, 1, 2, 3}, 0, &layered);
  EXPECT_GT(layered, 500u);  // the test looks at layers at all
  const std::vector<std::vector<size_t>> orders = {{3, 2, 1, 0}, {1, 3, 0, 2}, {2, 0, 3, 1}};
  for (const auto& order : orders) EXPECT_EQ(render_spheres(spheres, order, 0), base) << "object order";
  for (uint32_t seed : {1u, 2u}) EXPECT_EQ(render_spheres(spheres, {0, 1, 2, 3}, seed), base) << "shuffled " << seed;
  EXPECT_EQ(render_spheres(spheres, {2, 3, 0, 1}, 3), base) << "both";
}

// ------------------------------------------------------------ kt = 0 and 1 --

TEST(Transparency, KtZeroIsOpaqueAndKtOneIsInvisibleWhenInterpolated) {
  const dvec3 under(0.3, 0.6, 0.9), over(0.9, 0.5, 0.1);
  auto frame = [&](double kt, TransparencyMode mode, bool with_over) {
    World w;
    w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", under)));
    if (with_over) w.add_rect(-1, 1, -1, 1, 1, w.material(ambient_material("over", over, kt, mode, dvec3(0.5, 1, 0.25))));
    return w.render();
  };
  const ReferenceFrame opaque = frame(0, TransparencyMode::Interpolated, true);
  EXPECT_TRUE(opaque.layers.empty());  // kt = 0: not transparent at all, today's path
  expect_colour(pixel(opaque, 20, 20), over, kFloat, "kt 0");
  // kt = 1, interpolated: (1 − 1)·I1 + 1·I2 is I2 exactly.
  const ReferenceFrame clear = frame(1, TransparencyMode::Interpolated, true);
  const ReferenceFrame none = frame(0, TransparencyMode::Interpolated, false);
  EXPECT_EQ(clear.frame.linear.rgb, none.frame.linear.rgb);
  EXPECT_EQ(int(clear.layers[20 * 40 + 20]), 1);  // still a layer
  // kt = 1, filtered: I1 + Ot⊙I2.
  const ReferenceFrame filtered = frame(1, TransparencyMode::Filtered, true);
  expect_colour(pixel(filtered, 20, 20), over + dvec3(0.5, 1, 0.25) * under, kFloat, "kt 1 filtered");
}

// --------------------------------------------------------- coplanar layers --

// SPEC §1's tie: the lower object is nearer. Two transparent squares in one
// plane, then a transparent square coplanar with an opaque floor.
TEST(Transparency, CoplanarLayersFollowObjectOrder) {
  const dvec3 A(0.9, 0.1, 0.1), B(0.1, 0.1, 0.9), F(0.2, 0.8, 0.2);
  for (bool a_first : {true, false}) {
    World w;
    const int ma = w.material(ambient_material("a", A, 0.25));
    const int mb = w.material(ambient_material("b", B, 0.75));
    if (a_first) {
      w.add_rect(-1, 1, -1, 1, 1, ma);
      w.add_rect(-1, 1, -1, 1, 1, mb);
    } else {
      w.add_rect(-1, 1, -1, 1, 1, mb);
      w.add_rect(-1, 1, -1, 1, 1, ma);
    }
    w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", F)));
    const ReferenceFrame f = w.render();
    const dvec3 want = a_first ? 0.75 * A + 0.25 * (0.25 * B + 0.75 * F) : 0.25 * B + 0.75 * (0.75 * A + 0.25 * F);
    expect_colour(pixel(f, 20, 20), want, kFloat, a_first ? "a first" : "b first");
  }
  for (bool layer_first : {true, false}) {
    World w;
    const int glass = w.material(ambient_material("glass", A, 0.5));
    const int floor = w.material(ambient_material("floor", F));
    // The same rectangle twice: identical fragments, an exact tie.
    if (layer_first) w.add_rect(-2, 2, -2, 2, 0, glass);
    w.add_rect(-2, 2, -2, 2, 0, floor);
    if (!layer_first) w.add_rect(-2, 2, -2, 2, 0, glass);
    const ReferenceFrame f = w.render();
    // Listed first, the layer is in front of the floor; listed after, hidden by it.
    expect_colour(pixel(f, 20, 20), layer_first ? 0.5 * A + 0.5 * F : F, kFloat, layer_first ? "layer first" : "floor first");
    EXPECT_EQ(int(f.layers[20 * 40 + 20]), layer_first ? 1 : 0);
  }
}

// ---------------------------------------------------------------- overflow --

// Nested squares: square k is [−0.2(k+1), 0.2(k+1)]², at height 8.5 − 0.9k
// (smaller ones nearer), so a pixel's depth complexity is the number of
// squares containing its centre (centres never lie on an edge). With
// max_layers = 3 the nearest three are kept over the floor.
TEST(Transparency, MaxLayersOverflowCountsAndKeepsTheNearest) {
  const int squares = 9, max_layers = 3;
  World w;
  w.scene.image.max_layers = max_layers;
  const dvec3 F(0.3, 0.3, 0.3);
  w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", F)));
  std::vector<ref::Layer> layers;
  for (int k = 0; k < squares; ++k) {
    const double h = 0.2 * (k + 1);
    const ref::Layer l{dvec3(0.1 * k, 1 - 0.1 * k, 0.5), 0.3 + 0.05 * k, dvec3(1),
                       k % 2 ? TransparencyMode::Filtered : TransparencyMode::Interpolated};
    layers.push_back(l);
    w.add_rect(-h, h, -h, h, 8.5 - 0.9 * k, w.material(ambient_material("m" + std::to_string(k), l.I, l.kt, l.mode)));
  }
  const ReferenceFrame f = w.render();
  size_t overflow_pixels = 0, overflow_fragments = 0, layered = 0;
  std::vector<size_t> histogram(max_layers + 1, 0);
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const dvec3 c = w.pixel_point(i, j);
      int depth = 0, smallest = squares;
      for (int k = squares - 1; k >= 0; --k)
        if (std::abs(c.x) < 0.2 * (k + 1) && std::abs(c.y) < 0.2 * (k + 1)) ++depth, smallest = k;
      if (depth > max_layers) ++overflow_pixels, overflow_fragments += size_t(depth - max_layers);
      if (depth > 0) ++layered;
      const int kept = std::min(depth, max_layers);
      ++histogram[size_t(kept)];
      ASSERT_EQ(int(f.layers[size_t(j) * 40 + i]), kept) << i << "," << j;
      // The nearest `kept` are squares smallest … smallest + kept − 1.
      std::vector<ref::Layer> nearest(layers.begin() + smallest, layers.begin() + smallest + kept);
      expect_colour(pixel(f, i, j), recursion(nearest, 0, F), kFloat, std::to_string(i) + "," + std::to_string(j));
    }
  ASSERT_TRUE(f.frame.layers.has_value());
  EXPECT_GT(overflow_pixels, 0u);
  EXPECT_EQ(f.frame.layers->overflow_pixels, overflow_pixels);
  EXPECT_EQ(f.frame.layers->overflow_fragments, overflow_fragments);
  EXPECT_EQ(f.frame.layers->layered_pixels, layered);
  EXPECT_EQ(f.frame.layers->histogram, histogram);
  EXPECT_EQ(f.frame.layers->max_layers, max_layers);
}

// -------------------------------------------------------------- screen door --

TEST(Transparency, ScreenDoorCoversOneMinusKtWithSpecsBayerMatrix) {
  const int B[4][4] = {{0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) EXPECT_EQ(ref::bayer_index(i, j), B[j % 4][i % 4]);
  for (int step = 0; step <= 32; ++step) {
    const double kt = step / 32.0;
    World w(64);
    const dvec3 D(0.9, 0.9, 0.1), F(0.1, 0.1, 0.4);
    w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", F)));
    w.add_rect(-2.5, 2.5, -2.5, 2.5, 1, w.material(ambient_material("door", D, kt, TransparencyMode::ScreenDoor)));
    const ReferenceFrame f = w.render();
    size_t covered = 0;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const size_t p = size_t(j) * 64 + i;
        const bool on = f.triangle[p] >= 0 && w.g.triangles[size_t(f.triangle[p])].object == 1;
        const bool want = (B[j % 4][i % 4] + 0.5) / 16 < 1 - kt;
        ASSERT_EQ(on, want) << "kt " << kt << " at " << i << "," << j;
        covered += on;
        expect_colour(pixel(f, i, j), on ? D : F, kFloat, "screen door");  // opaque where it draws
        if (!f.layers.empty()) EXPECT_EQ(f.layers[p], 0);                // never a layer
      }
    const double fraction = double(covered) / (64.0 * 64.0);
    EXPECT_LE(std::abs(fraction - (1 - kt)), 1.0 / 16) << "kt " << kt;
  }
}

// The screen-door object keeps a transparent material's defaults.
TEST(Transparency, ScreenDoorKeepsTransparentDefaults) {
  World w;
  w.add_rect(-1, 1, -1, 1, 1, w.material(ambient_material("door", dvec3(1), 0.5, TransparencyMode::ScreenDoor)));
  apply_material_defaults(w.scene);
  EXPECT_EQ(w.scene.objects[0].cull, Cull::None);
  EXPECT_FALSE(w.scene.objects[0].casts_shadows);
}

// ---------------------------------------------------------- the near plane --

// A transparent plane tilted through the near plane (perspective camera):
// a layer where its point along the pixel's ray is at dist ≥ near, none in
// front of it; the colour there is the closed form.
TEST(Transparency, ThroughTheNearPlane) {
  World w(40);
  w.scene.camera.projection = Projection::Perspective;
  w.scene.camera.fovy = 60;
  w.scene.camera.eye = dvec3(0, 0, 0);
  w.scene.camera.target = dvec3(0, 0, -1);
  w.scene.camera.near = 1;
  const dvec3 F(0.2, 0.4, 0.6), G(0.9, 0.8, 0.1);
  w.add_rect(-20, 20, -20, 20, -10, w.material(ambient_material("back", F)));
  // The plane y = a + b·z through y(−0.3) = −0.1 and y(−3) = −0.9, drawn from
  // z = −0.2 (in front of near) to z = −4.
  const double b = 0.8 / 2.7, a = -0.1 + 0.3 * b;
  const int glass = w.material(ambient_material("glass", G, 0.4));
  auto plane_y = [&](double z) { return a + b * z; };
  w.add({{-5, plane_y(-0.2), -0.2}, {5, plane_y(-0.2), -0.2}, {5, plane_y(-4), -4}, {-5, plane_y(-4), -4}},
        {{0, 1, 2}, {0, 2, 3}}, glass);
  const ReferenceFrame f = w.render();
  const CameraMatrices m = camera_matrices(w.scene.camera, 40, 40);
  size_t in_front = 0, behind = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const glm::dvec2 ndc = pixel_ndc(i, j, 40, 40);
      const glm::dvec4 far4 = m.inverse_view_projection * glm::dvec4(ndc.x, ndc.y, 1, 1);
      const dvec3 dir = glm::normalize(dvec3(far4) / far4.w);  // from the eye at the origin
      // The ray t·dir meets the plane where t·dir.y = a + b·t·dir.z.
      const double denom = dir.y - b * dir.z;
      if (denom == 0) continue;
      const double t = a / denom;
      if (t <= 0) continue;
      const dvec3 P = t * dir;
      if (P.z > -0.2 || P.z < -4 || std::abs(P.x) > 5) continue;
      const double dist = -P.z;
      if (std::abs(dist - 1) < 0.05 || std::abs(P.z + 4) < 0.1 || std::abs(P.z + 0.2) < 0.05) continue;
      const size_t p = size_t(j) * 40 + i;
      if (dist < 1) {
        ++in_front;
        EXPECT_EQ(int(f.layers[p]), 0) << i << "," << j;
        expect_colour(pixel(f, i, j), F, kFloat, "in front of near");
      } else {
        ++behind;
        EXPECT_EQ(int(f.layers[p]), 1) << i << "," << j;
        expect_colour(pixel(f, i, j), 0.6 * G + 0.4 * F, kFloat, "behind near");
      }
    }
  EXPECT_GT(in_front, 10u);
  EXPECT_GT(behind, 10u);
}

// ----------------------------------------------------------------- shadows --

// A directional light straight down with shadows, an opaque occluder
// [−1.5, 1.5] × [−0.5, 0.5] at z = 3, a transparent plane at z = 1 and a
// floor at z = 0; the camera looks down obliquely along (1, 0, −1), so a
// pixel sees the plane and the floor at points 1 apart in x. Each is lit
// (ka + kd)·Od or shadowed ka·Od; the composite is (1 − kt)·I_plane + kt·I_floor.
TEST(Transparency, ShadowsOnALayerAndOnTheFloorBehindIt) {
  World w(80);
  w.scene.camera.eye = dvec3(-6, 0, 7);
  w.scene.camera.target = dvec3(0, 0, 1);
  w.scene.camera.height = 6;
  w.scene.camera.near = 0.1;
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = dvec3(0, 0, -1);
  sun.shadows = true;
  w.scene.lights.push_back(sun);
  auto lit_material = [](const std::string& name, dvec3 Od, double kt) {
    Material m;
    m.name = name;
    m.ka = 0.2;
    m.kd = 0.7;
    m.Od = Od;
    m.kt = kt;
    return m;
  };
  const dvec3 P(0.9, 0.6, 0.3), Fl(0.3, 0.5, 0.9);
  const double kt = 0.45;
  w.add_rect(-6, 6, -4, 4, 0, w.material(lit_material("floor", Fl, 0)));
  w.add_rect(-4, 4, -3, 3, 1, w.material(lit_material("glass", P, kt)));
  w.add_rect(-1.5, 1.5, -0.5, 0.5, 3, w.material(lit_material("roof", dvec3(1), 0)));
  const ReferenceFrame f = w.render();
  ASSERT_EQ(f.shadow_method, "scanline");
  const CameraMatrices m = camera_matrices(w.scene.camera, 80, 80);
  auto shade = [](dvec3 Od, bool dark) { return Od * (dark ? 0.2 : 0.9); };
  std::map<std::pair<bool, bool>, size_t> seen;
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i) {
      const glm::dvec2 ndc = pixel_ndc(i, j, 80, 80);
      const glm::dvec4 a4 = m.inverse_view_projection * glm::dvec4(ndc.x, ndc.y, -1, 1);
      const glm::dvec4 b4 = m.inverse_view_projection * glm::dvec4(ndc.x, ndc.y, 1, 1);
      const dvec3 a = dvec3(a4) / a4.w, b = dvec3(b4) / b4.w;
      auto at_z = [&](double z) { return a + (b - a) * ((z - a.z) / (b.z - a.z)); };
      const dvec3 on_plane = at_z(1), on_floor = at_z(0), on_roof = at_z(3);
      auto inside = [](const dvec3& q, double x0, double x1, double y0, double y1, double margin) {
        return q.x > x0 + margin && q.x < x1 - margin && q.y > y0 + margin && q.y < y1 - margin;
      };
      auto outside = [](const dvec3& q, double x0, double x1, double y0, double y1, double margin) {
        return q.x < x0 - margin || q.x > x1 + margin || q.y < y0 - margin || q.y > y1 + margin;
      };
      const double e = 0.1;  // away from every edge
      if (!inside(on_plane, -4, 4, -3, 3, e) || !outside(on_roof, -1.5, 1.5, -0.5, 0.5, e)) continue;
      const bool plane_in = inside(on_plane, -1.5, 1.5, -0.5, 0.5, e), plane_out = outside(on_plane, -1.5, 1.5, -0.5, 0.5, e);
      const bool floor_in = inside(on_floor, -1.5, 1.5, -0.5, 0.5, e), floor_out = outside(on_floor, -1.5, 1.5, -0.5, 0.5, e);
      if (!(plane_in || plane_out) || !(floor_in || floor_out)) continue;
      const dvec3 want = (1 - kt) * shade(P, plane_in) + kt * shade(Fl, floor_in);
      expect_colour(pixel(f, i, j), want, kFloat, "shadows at " + std::to_string(i) + "," + std::to_string(j));
      EXPECT_EQ(f.shadow[size_t(j) * 80 + i], plane_in ? 1u : 0u);  // the nearest layer's bit
      ++seen[{plane_in, floor_in}];
    }
  // Neither, the floor alone, and both shadowed occur (the plane alone cannot:
  // the roof hides the plane's shadow where the floor behind it is lit).
  EXPECT_GT(seen[std::make_pair(false, false)], 5u);
  EXPECT_GT(seen[std::make_pair(false, true)], 5u);
  EXPECT_GT(seen[std::make_pair(true, true)], 5u);
}

// ------------------------------------------- two-sided lighting, depth cue --

// A transparent square seen from its back (wound clockwise on screen) is
// drawn (cull none) and lit with its normal negated, in every shading model:
// I = ka·Od + kd·Od·(−N·L) with the light on the eye's side.
TEST(Transparency, BackFacesOfLayersAreLitTwoSided) {
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    World w;
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(dvec3(0.3, 0, -1));  // toward −z: lights faces turned to +z
    w.scene.lights.push_back(sun);
    Material m;
    m.name = "glass";
    m.ka = 0.25;
    m.kd = 0.5;
    m.Od = dvec3(0.8, 0.4, 0.2);
    m.kt = 0.5;
    const int glass = w.material(m);
    // Wound to face −z, away from the eye above.
    w.add({{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, {{0, 2, 1}, {0, 3, 2}}, glass, shading);
    const ReferenceFrame f = w.render();
    const double NL = glm::dot(dvec3(0, 0, 1), -sun.direction);  // the negated normal is +z
    const dvec3 I = m.Od * (0.25 + 0.5 * NL);
    const dvec3 want = 0.5 * I + 0.5 * w.scene.image.background;
    expect_colour(pixel(f, 20, 20), want, kFloat, "shading " + std::to_string(int(shading)));
    EXPECT_EQ(int(f.layers[20 * 40 + 20]), 1);
  }
}

// Each layer is cued at its own distance, the opaque surface at its own,
// the background never (SPEC §2).
TEST(Transparency, DepthCuePerLayer) {
  World w;
  DepthCue dc;
  dc.front = 2;
  dc.back = 10;
  dc.s_front = 1;
  dc.s_back = 0.2;
  dc.color = dvec3(0.5, 0.5, 1);
  w.scene.depth_cue = dc;
  const dvec3 A(1, 0, 0), B(0, 1, 0), F(0.2, 0.2, 0.2);
  w.add_rect(-2, 2, -2, 0, 1, w.material(ambient_material("floor", F)));  // dist 9, lower half
  w.add_rect(-1, 1, -1, 1, 6, w.material(ambient_material("a", A, 0.3)));  // dist 4
  w.add_rect(-1, 1, -1, 1, 4, w.material(ambient_material("b", B, 0.6, TransparencyMode::Filtered, dvec3(0.5, 1, 1))));  // dist 6
  const ReferenceFrame f = w.render();
  auto cue = [&](const dvec3& I, double dist) {
    const double s = depth_cue_factor(dc, dist);
    return s * I + (1 - s) * dc.color;
  };
  const dvec3 bg = w.scene.image.background;
  // Upper half: the two layers over the background; lower half: over the floor.
  const dvec3 upper = 0.7 * cue(A, 4) + 0.3 * (cue(B, 6) + 0.6 * dvec3(0.5, 1, 1) * bg);
  const dvec3 lower = 0.7 * cue(A, 4) + 0.3 * (cue(B, 6) + 0.6 * dvec3(0.5, 1, 1) * cue(F, 9));
  expect_colour(pixel(f, 20, 15), upper, kFloat, "upper");
  expect_colour(pixel(f, 20, 25), lower, kFloat, "lower");
}

// --------------------------------------------------------- shipped scenes --

// scenes/transparency/: each renders with the reference; the two polygons
// give the values their description states, the nested spheres reach depth
// complexity 6, the overflow scene overflows.
TEST(Transparency, ShippedScenesRender) {
  const std::string dir = std::string(CLSHADE_SOURCE_DIR) + "/scenes/transparency/";
  {
    const Scene s = load_scene_file(dir + "two_polygons.json");
    const ReferenceFrame f = render_reference(s, build_scene_geometry(s));
    size_t checked = 0;
    for (int j = 125; j < s.image.height; ++j)
      for (int i = 0; i < s.image.width; ++i) {
        if (f.layers[size_t(j) * s.image.width + i] != 2) continue;
        const dvec3 want = i < s.image.width / 2 ? dvec3(0.7, 0.4, 0.5) : dvec3(0.6052, 0.28624, 0.2372);
        expect_colour(pixel(f, i, j), want, 1e-6, "two polygons " + std::to_string(i) + "," + std::to_string(j));
        ++checked;
      }
    EXPECT_GT(checked, 1000u);
  }
  {
    const Scene s = load_scene_file(dir + "nested_spheres.json");
    const ReferenceFrame f = render_reference(s, build_scene_geometry(s));
    EXPECT_EQ(f.frame.layers->histogram.size(), 17u);
    EXPECT_GT(f.frame.layers->histogram[6], 1000u);
    for (size_t k = 7; k < f.frame.layers->histogram.size(); ++k) EXPECT_EQ(f.frame.layers->histogram[k], 0u);
  }
  {
    const Scene s = load_scene_file(dir + "overflow.json");
    const ReferenceFrame f = render_reference(s, build_scene_geometry(s));
    EXPECT_EQ(f.frame.layers->max_layers, 4);
    EXPECT_GT(f.frame.layers->overflow_pixels, 1000u);
    EXPECT_GT(f.frame.layers->overflow_fragments, f.frame.layers->overflow_pixels);
  }
  for (const char* name : {"screen_door.json", "shadowed_layer.json"}) {
    const Scene s = load_scene_file(dir + name);
    const ReferenceFrame f = render_reference(s, build_scene_geometry(s));
    EXPECT_EQ(f.frame.linear.width, s.image.width) << name;
  }
}

// The host backend hands the counts on in its frames, and the render report
// writes them under "layers"; a report of an opaque scene has none.
TEST(Transparency, HostBackendReportsTheLayerCounts) {
  const Scene s = load_scene_file(std::string(CLSHADE_SOURCE_DIR) + "/scenes/transparency/overflow.json");
  const SceneGeometry g = build_scene_geometry(s);
  const ReferenceFrame ref = render_reference(s, g);
  const auto backend = open_backend("host");
  const auto renderer = backend->load(s, g);
  const Frame f = renderer->render(FrameOutput::Linear);
  ASSERT_TRUE(f.layers.has_value());
  EXPECT_EQ(f.layers->overflow_pixels, ref.frame.layers->overflow_pixels);
  EXPECT_EQ(f.layers->overflow_fragments, ref.frame.layers->overflow_fragments);
  EXPECT_EQ(f.linear.rgb, ref.frame.linear.rgb);
  RenderReport r;
  r.layers = f.layers;
  const auto j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["layers"]["max_layers"], 4);
  EXPECT_EQ(j["layers"]["overflow_pixels"], ref.frame.layers->overflow_pixels);
  EXPECT_EQ(j["layers"]["overflow_fragments"], ref.frame.layers->overflow_fragments);
  EXPECT_EQ(j["layers"]["layered_pixels"], ref.frame.layers->layered_pixels);
  EXPECT_EQ(j["layers"]["histogram"].size(), 5u);
  EXPECT_FALSE(nlohmann::json::parse(report_json(RenderReport{})).contains("layers"));
}

// ------------------------------------------------------- discontinuity mask --

// Where a pixel's layer count changes the mask is set; inside a layer it is not.
TEST(Transparency, MaskMarksLayerEdges) {
  World w;
  w.add_rect(-2, 2, -2, 2, 0, w.material(ambient_material("floor", dvec3(0.5))));
  w.add_rect(-1, 1, -1, 1, 1, w.material(ambient_material("glass", dvec3(1, 0, 0), 0.5)));
  const ReferenceFrame f = w.render();
  DiscontinuityInputs in;
  in.width = in.height = 40;
  in.triangle = &f.triangle;
  in.region = &f.region;
  in.layers = &f.layers;
  in.layer_key = &f.layer_key;
  for (const auto& t : w.g.triangles) {
    in.triangle_object.push_back(t.object);
    in.triangle_polygon.push_back(t.polygon);
    in.triangle_vertices.push_back(t.v);
  }
  for (size_t k = 0; k < w.scene.objects.size(); ++k) in.object_flat.push_back(false);
  const std::vector<uint8_t> mask = discontinuity_mask(in);
  // The square covers pixel columns and rows 10 … 29.
  EXPECT_EQ(mask[size_t(20) * 40 + 20], 0);
  EXPECT_EQ(mask[size_t(20) * 40 + 3], 0);
  for (int k : {9, 10, 29, 30}) {
    EXPECT_EQ(mask[size_t(20) * 40 + k], 1) << k;
    EXPECT_EQ(mask[size_t(k) * 40 + 20], 1) << k;
  }
  // A second square of the same object behind the first: the nearest surface
  // does not change at its edge, only the layer count does.
  World v;
  v.add_rect(-2, 2, -2, 2, 0, v.material(ambient_material("floor", dvec3(0.5))));
  const int glass = v.material(ambient_material("glass", dvec3(1, 0, 0), 0.5));
  v.add({{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}, {-0.5, -0.5, 0.5}, {0.5, -0.5, 0.5}, {0.5, 0.5, 0.5},
         {-0.5, 0.5, 0.5}},
        {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}}, glass);
  const ReferenceFrame g = v.render();
  in.triangle = &g.triangle;
  in.region = &g.region;
  in.layers = &g.layers;
  in.layer_key = &g.layer_key;
  in.triangle_object.clear();
  in.triangle_polygon.clear();
  in.triangle_vertices.clear();
  for (const auto& t : v.g.triangles) {
    in.triangle_object.push_back(t.object);
    in.triangle_polygon.push_back(t.polygon);
    in.triangle_vertices.push_back(t.v);
  }
  const std::vector<uint8_t> inner = discontinuity_mask(in);
  // The inner square covers columns 15 … 24: its edge at column 15 is marked.
  EXPECT_EQ(int(g.layers[size_t(20) * 40 + 15]), 2);
  EXPECT_EQ(int(g.layers[size_t(20) * 40 + 14]), 1);
  EXPECT_EQ(inner[size_t(20) * 40 + 15], 1);
  EXPECT_EQ(inner[size_t(20) * 40 + 14], 1);
  EXPECT_EQ(inner[size_t(20) * 40 + 12], 0);
  in.layers = nullptr;
  in.layer_key = nullptr;
  EXPECT_EQ(discontinuity_mask(in)[size_t(20) * 40 + 15], 0);  // what the layer buffers add
}

}  // namespace
