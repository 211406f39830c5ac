// Transparency on the kernels at its edges (SPEC §8): coplanar layers (ties
// by triangle order, SPEC §1), kt = 0 and kt = 1 exactly, 64 layers, a
// transparent mesh through itself, a transparent object through the near
// plane — each against the reference under check's rule, and the exact
// cases bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <fmt/format.h>

#include "geometry/scene_geometry.h"
#include "opencl/renderer.h"
#include "reference/compositing.h"
#include "scene/loader.h"
#include "support/backend_harness.h"
#include "support/kernel_harness.h"
#include "verify/check.h"

using namespace clshade;
using glm::dvec3;

namespace {

// A perspective view of an opaque floor and wall, lit by a point light, and
// `objects` (JSON) over materials "a" … "d" (transparent unless changed).
std::string scene_text(const std::string& objects, const std::string& materials_extra = "", int max_layers = 16,
                       double near = 0.5) {
  return fmt::format(R"({{ "format": "clshade-scene/1",
    "image": {{ "width": 160, "height": 120, "background": [0.1, 0.1, 0.15], "max_layers": {} }},
    "camera": {{ "eye": [0, 1.5, 6], "target": [0, 0.5, 0], "fovy": 45, "near": {}, "far": 60 }},
    "ambient": [0.25, 0.25, 0.25],
    "lights": [ {{ "type": "point", "position": [3, 6, 6], "intensity": [0.9, 0.9, 0.85] }} ],
    "materials": {{
      "floor": {{ "ka": 0.3, "kd": 0.7, "Od": [0.8, 0.8, 0.75] }},
      "a": {{ "ka": 0.3, "kd": 0.6, "ks": 0.4, "n": 20, "Od": [0.9, 0.2, 0.1], "kt": 0.5 }},
      "b": {{ "ka": 0.3, "kd": 0.6, "ks": 0.4, "n": 20, "Od": [0.1, 0.3, 0.9], "kt": 0.6, "transparency": "filtered",
              "Ot": [0.3, 0.8, 1] }},
      "c": {{ "ka": 0.3, "kd": 0.6, "Od": [0.2, 0.9, 0.3], "kt": 0.4 }}{}
    }},
    "objects": [
      {{ "mesh": {{ "primitive": "plane", "size": 12 }}, "material": "floor", "transform": {{ "translate": [0, -1, 0] }} }},
      {}
    ] }})",
                     max_layers, near, materials_extra, objects);
}

CheckResult check_text(const std::string& text, const std::string& name, const KernelOptions& options = {}) {
  Scene scene = parse_scene(text, name, CLSHADE_SOURCE_DIR);
  SceneGeometry geometry = build_scene_geometry(scene);
  CheckResult r = check_scene(clshade::testing::opencl_backend(), scene, geometry, options);
  std::printf("[%s] worst smooth 8-bit difference %d, %.4f%% of values off by >1, %zu layers\n", name.c_str(),
              r.worst_smooth_8bit, 100 * r.comparison.all.share_8bit_off,
              r.kernel.layers ? r.kernel.layers->layers : size_t(0));
  return r;
}

std::vector<float> render_linear(const std::string& text) {
  Scene scene = parse_scene(text, "exact", CLSHADE_SOURCE_DIR);
  SceneGeometry geometry = build_scene_geometry(scene);
  OpenCLRenderer r(clshade::testing::runtime(), scene, geometry);
  return r.render(FrameOutput::Linear).linear.rgb;
}

const char* kPane = R"({{ "mesh": {{ "primitive": "plane", "size": {} }}, "material": "{}",
      "transform": {{ "translate": [{}, {}, {}], "rotate": [1, 0, 0, 90] }} }})";

}  // namespace

// Coplanar layers (SPEC §1's tie order): the same pane twice with two
// materials, in both orders, and a transparent pane coincident with an
// opaque one — identical fragments, an exact tie in float as in double:
// the lower object is nearer, as in the reference, and swapping the order
// changes the image. (Coplanar triangles of different shapes get depths
// from their own planes, which float may round an ulp apart: like opaque
// surfaces, their order there is float's; docs/accuracy.md.)
TEST(LayerStress, CoplanarLayersTieByTriangleOrder) {
  const std::string ab = fmt::format(kPane, 3, "a", 0, 0.5, 0) + ",\n" + fmt::format(kPane, 3, "b", 0, 0.5, 0);
  const std::string ba = fmt::format(kPane, 3, "b", 0, 0.5, 0) + ",\n" + fmt::format(kPane, 3, "a", 0, 0.5, 0);
  EXPECT_TRUE(check_text(scene_text(ab), "coplanar a, b").passes(1, 0.001));
  EXPECT_TRUE(check_text(scene_text(ba), "coplanar b, a").passes(1, 0.001));
  EXPECT_FALSE(render_linear(scene_text(ab)) == render_linear(scene_text(ba)));
  const std::string wall = R"(, "wall": { "ka": 0.3, "kd": 0.7, "Od": [0.7, 0.7, 0.2] })";
  const std::string glass_first = fmt::format(kPane, 3, "c", 0, 0.5, 0) + ",\n" + fmt::format(kPane, 3, "wall", 0, 0.5, 0);
  const std::string wall_first = fmt::format(kPane, 3, "wall", 0, 0.5, 0) + ",\n" + fmt::format(kPane, 3, "c", 0, 0.5, 0);
  EXPECT_TRUE(check_text(scene_text(glass_first, wall), "glass on the wall, glass first").passes(1, 0.001));
  EXPECT_TRUE(check_text(scene_text(wall_first, wall), "glass on the wall, wall first").passes(1, 0.001));
  EXPECT_FALSE(render_linear(scene_text(glass_first, wall)) == render_linear(scene_text(wall_first, wall)));
}

// kt = 1 (interpolated): the layer adds nothing, the image is the one
// without it, bit for bit; kt = 0: the material is opaque, the scene takes
// the opaque path and is the same as the pane drawn opaque.
TEST(LayerStress, KtZeroAndOneAreExact) {
  const std::string none = "";
  const std::string clear = R"(, "clear": { "ka": 0.3, "kd": 0.6, "Od": [0.9, 0.9, 0.2], "kt": 1 })";
  const std::string opaque = R"(, "clear": { "ka": 0.3, "kd": 0.6, "Od": [0.9, 0.9, 0.2], "kt": 0 })";
  const std::string with_pane =
      fmt::format(kPane, 3, "c", 1.5, 0.5, -1) + ",\n" + fmt::format(kPane, 3, "clear", 0, 0.5, 0);
  const std::string without = fmt::format(kPane, 3, "c", 1.5, 0.5, -1);
  EXPECT_TRUE(render_linear(scene_text(with_pane, clear)) == render_linear(scene_text(without)))
      << "kt = 1 must leave the image as it is without the pane";
  const std::string as_opaque = R"(, "clear": { "ka": 0.3, "kd": 0.6, "Od": [0.9, 0.9, 0.2] })";
  const std::string opaque_pane = fmt::format(kPane, 3, "c", 1.5, 0.5, -1) + ",\n" +
                                  R"({ "mesh": { "primitive": "plane", "size": 3 }, "material": "clear", "cull": "none",
      "transform": { "translate": [0, 0.5, 0], "rotate": [1, 0, 0, 90] } })";
  EXPECT_TRUE(render_linear(scene_text(opaque_pane, opaque)) == render_linear(scene_text(opaque_pane, as_opaque)));
  EXPECT_TRUE(check_text(scene_text(with_pane, clear), "kt = 1").passes(1, 0.001));
}

// 64 panes one behind another, max_layers 64: every one composited.
TEST(LayerStress, SixtyFourLayers) {
  std::string objects;
  for (int k = 0; k < 64; ++k) {
    if (k) objects += ",\n";
    objects += fmt::format(kPane, 4, k % 3 == 0 ? "a" : k % 3 == 1 ? "b" : "c", 0.01 * k, 0.5, -0.05 * k);
  }
  CheckResult r = check_text(scene_text(objects, "", 64), "64 layers");
  EXPECT_TRUE(r.passes(1, 0.001));
  ASSERT_TRUE(r.kernel.layers.has_value());
  EXPECT_GT(r.kernel.layers->histogram.at(64), 0u);
  EXPECT_EQ(r.kernel.layers->overflow_pixels, 0u);
}

// One transparent mesh through itself (an OFF file of two quads crossing
// along a line, and a second object crossing both): every layer sorted
// per pixel wherever the surfaces change order along the crossing.
TEST(LayerStress, SelfIntersectingTransparentMesh) {
  const std::string path = CLSHADE_BINARY_DIR "/tests/layers_stress_crossing.off";
  {
    std::ofstream off(path);
    off << "OFF\n8 2 0\n"
           "-1.5 -0.5 -1\n1.5 -0.5 -1\n1.5 1.5 1\n-1.5 1.5 1\n"
           "-1.5 -0.5 1\n1.5 -0.5 1\n1.5 1.5 -1\n-1.5 1.5 -1\n"
           "4 0 1 2 3\n4 4 5 6 7\n";
  }
  const std::string objects = fmt::format(R"(
      {{ "mesh": "{}", "material": "a" }},
      {{ "mesh": {{ "primitive": "sphere", "subdivisions": 3 }}, "material": "b",
        "transform": {{ "translate": [0.3, 0.5, 0], "scale": [0.6, 1.2, 0.8] }} }})",
                                          path);
  EXPECT_TRUE(check_text(scene_text(objects), "crossing").passes(1, 0.001));
}

// A transparent sphere around the near plane: its fragments closer than
// near are clipped away, the rest composited.
TEST(LayerStress, TransparentObjectThroughTheNearPlane) {
  const std::string objects = R"(
      { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "a",
        "transform": { "translate": [0, 1.5, 5.2], "scale": 1.2 } },
      { "mesh": { "primitive": "sphere", "subdivisions": 3 }, "material": "c",
        "transform": { "translate": [0, 0.3, 0] } })";
  CheckResult r = check_text(scene_text(objects, "", 16, 1.0), "near plane");
  EXPECT_TRUE(r.passes(1, 0.001));
  KernelOptions scalar;
  scalar.simd = false;
  EXPECT_TRUE(check_text(scene_text(objects, "", 16, 1.0), "near plane, scalar", scalar).passes(1, 0.001));
}
