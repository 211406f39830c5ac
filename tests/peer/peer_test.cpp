// The llvmpipe peer (tools/peer/, tools/peer/README.md) as `clshade
// bench` runs it: the binary on shipped scenes, its JSON report, and its
// image against the double-precision reference by `clshade check`'s rule —
// away from discontinuities no 8-bit value differs by more than 1, and
// fewer than 0.1 % of all values differ by more than 1. GL's pow() and its
// attribute interpolation need no wider tolerance (measured: the largest
// smooth difference is 1 on every shipped scene, RMSE ~1e-7). A reference of
// a slightly different scene must fail the same rule, so it can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "support/cli_harness.h"
#include "geometry/scene_geometry.h"
#include "image/image_io.h"
#include "reference/renderer.h"
#include "scene/loader.h"

namespace fs = std::filesystem;
using clshade::testing::read_bytes;
using clshade::testing::RunResult;
using nlohmann::json;

namespace {

const std::string kSource = CLSHADE_SOURCE_DIR;
constexpr int kTolerance = 1;          // 8-bit levels away from discontinuities, as clshade check
constexpr double kMaxShare = 0.001;    // of all values off by more than 1
constexpr int kShadowTolerance = 8;    // with stencil shadows (see PeerScene.MatchesReference)

// tests/support/cli_harness.h runs the clshade binary; this is the same for the peer's.
RunResult run_peer(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " CLSHADE_BINARY_DIR "/llvmpipe_peer " + args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_peer_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string scene_arg(const std::string& name) { return name == "builtin" ? "" : kSource + "/scenes/" + name + ".json"; }

clshade::Scene load(const std::string& name) {
  return name == "builtin" ? clshade::default_scene() : clshade::load_scene_file(scene_arg(name));
}

// Runs the peer with a report and returns the report.
json run_with_report(const std::string& args, const std::string& tag, const std::string& env = "") {
  const fs::path report = temp_dir() / (tag + ".json");
  fs::remove(report);
  RunResult r = run_peer(args + " --report " + report.string(), env);
  EXPECT_EQ(r.code, 0) << r.output;
  if (r.code != 0 || !fs::exists(report)) return json();
  return json::parse(read_bytes(report));
}

bool passes_rule(const json& error) {
  return error["worst_smooth_8bit"].get<int>() <= kTolerance &&
         error["all"]["share_8bit_off"].get<double>() < kMaxShare;
}

void write_reference_exr(const clshade::Scene& scene, const fs::path& path) {
  const clshade::SceneGeometry g = clshade::build_scene_geometry(scene);
  clshade::write_image(path.string(), clshade::render_reference(scene, g).frame.linear, scene.image);
}

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kSource + "/scenes"))
    // a *_fails scene is wrong by design (z-pass with the eye in a volume: PeerShadows.ZPassFailsWithTheEyeInsideAVolume covers it)
    if (e.path().extension() == ".json" && e.path().stem().string().find("_fails") == std::string::npos) {
      // detail polygons are not drawn by the peer (PeerSurfaceDetail.DetailsAreRefused)
      const clshade::Scene s = clshade::load_scene_file(e.path().string());
      bool details = false;
      for (const clshade::Object& o : s.objects) details |= !o.details.empty();
      if (!details) out.push_back(e.path().stem().string());
    }
  std::sort(out.begin(), out.end());
  out.insert(out.begin(), "builtin");  // no scene argument: the built-in default scene
  return out;
}

class PeerScene : public ::testing::TestWithParam<std::string> {};

}  // namespace

// Every shipped scene (lights_spot, specular_models, shading_models,
// depth_cue, camera_orthographic, mapping_scale_image among them) and the
// built-in default: the peer's image passes the check rule; its timed 8-bit
// frame (mapping in GLSL, scale_image reduced on the GPU) is the host's
// mapping of its own linear frame; the report holds what bench reads.
TEST_P(PeerScene, MatchesReference) {
  const std::string name = GetParam();
  const clshade::Scene scene = load(name);
  const fs::path png = temp_dir() / (name + ".png");
  fs::remove(png);
  const json j = run_with_report(scene_arg(name) + " --repeat 3 -o " + png.string(), name, "LP_NUM_THREADS=2");
  ASSERT_FALSE(j.is_null());
  const json& e = j["error"];
  std::printf("[peer %s] all: max %.3g RMSE %.3g, %d values off by >1 (%.4f%%); smooth: max %.3g RMSE %.3g, worst "
              "8-bit difference %d (tolerance %d); frame %.2f ms\n",
              name.c_str(), e["all"]["max_abs"].get<double>(), e["all"]["rmse"].get<double>(),
              e["all"]["count_8bit_off"].get<int>(), 100 * e["all"]["share_8bit_off"].get<double>(),
              e["smooth"]["max_abs"].get<double>(), e["smooth"]["rmse"].get<double>(),
              e["worst_smooth_8bit"].get<int>(), kTolerance, j["frame_ms"].get<double>());
  // Stencil shadow volumes are rasterized with llvmpipe's fixed-point edges,
  // so a volume's side can miss a pixel centre near a silhouette by its
  // snapping (tools/peer/README.md, shadows): a few values beyond 1 level are
  // the method's, the share rule still holds.
  const bool shadows = clshade::shadowed_light_count(scene) > 0;
  EXPECT_LE(e["worst_smooth_8bit"].get<int>(), shadows ? kShadowTolerance : kTolerance) << name;
  EXPECT_LT(e["all"]["share_8bit_off"].get<double>(), kMaxShare) << name;
  EXPECT_GT(e["smooth"]["values"].get<size_t>(), e["all"]["values"].get<size_t>() / 2)
      << name << ": most pixels should be away from discontinuities";
  EXPECT_EQ(e["all"]["values"].get<size_t>(), size_t(scene.image.width) * scene.image.height * 3);

  // The timed frame's bytes: float rounding at .5 may move a value by one level.
  EXPECT_LE(j["frame_vs_linear_8bit"]["worst"].get<int>(), 1) << name;
  EXPECT_LE(j["frame_vs_linear_8bit"]["count_off"].get<size_t>(), e["all"]["values"].get<size_t>() / 10000 + 2) << name;
  const clshade::Image written = clshade::read_image(png.string());
  EXPECT_EQ(written.width, scene.image.width);
  EXPECT_EQ(written.height, scene.image.height);

  EXPECT_EQ(j["peer"], "llvmpipe");
  EXPECT_NE(j["renderer"].get<std::string>().find("llvmpipe"), std::string::npos) << j["renderer"];
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["width"], scene.image.width);
  EXPECT_EQ(j["height"], scene.image.height);
  EXPECT_EQ(j["triangles"].get<size_t>(), clshade::build_scene_geometry(scene).triangles.size());
  EXPECT_EQ(j["frame_times_ms"].size(), 3u);
  EXPECT_GT(j["frame_ms"].get<double>(), 0.0);
  EXPECT_GE(j["first_frame_ms"].get<double>(), j["setup_ms"].get<double>());
  EXPECT_GT(j["reference_ms"].get<double>(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, PeerScene, ::testing::ValuesIn(shipped_scenes()));

// --reference: a reference read from a float file gives the error of the
// rendered one (the discontinuity mask rebuilt from the peer's visibility),
// and a reference of another scene — the spot light 10 % brighter — fails
// the rule: the comparison can fail.
TEST(Peer, ReferenceFromFile) {
  const std::string name = "lights_spot";
  clshade::Scene scene = load(name);
  const fs::path same = temp_dir() / "same.exr", other = temp_dir() / "other.exr";
  write_reference_exr(scene, same);
  for (auto& light : scene.lights)
    if (light.type == clshade::LightType::Spot) light.intensity *= 1.1;
  write_reference_exr(scene, other);

  const json rendered = run_with_report(scene_arg(name) + " --repeat 1", "rendered");
  const json from_file = run_with_report(scene_arg(name) + " --repeat 1 --reference " + same.string(), "from_file");
  const json wrong = run_with_report(scene_arg(name) + " --repeat 1 --reference " + other.string(), "wrong");
  ASSERT_FALSE(rendered.is_null() || from_file.is_null() || wrong.is_null());
  EXPECT_TRUE(passes_rule(rendered["error"]));
  EXPECT_TRUE(passes_rule(from_file["error"]));
  EXPECT_EQ(from_file["reference"], same.string());
  EXPECT_TRUE(from_file["reference_ms"].is_null());
  EXPECT_DOUBLE_EQ(from_file["error"]["all"]["rmse"].get<double>(), rendered["error"]["all"]["rmse"].get<double>());
  EXPECT_NEAR(from_file["error"]["smooth"]["values"].get<double>(), rendered["error"]["smooth"]["values"].get<double>(),
              0.01 * rendered["error"]["smooth"]["values"].get<double>());
  EXPECT_FALSE(passes_rule(wrong["error"])) << wrong["error"].dump();
  EXPECT_GT(wrong["error"]["worst_smooth_8bit"].get<int>(), kTolerance);
}

// --no-check, LP_NUM_THREADS unset, float output, --repeat 1.
TEST(Peer, ReportWithoutCheck) {
  const fs::path exr = temp_dir() / "linear.exr";
  fs::remove(exr);
  const json j = run_with_report(scene_arg("mapping_clamp") + " --no-check --repeat 1 --width 64 --height 48 -o " +
                                     exr.string(),
                                 "no_check", "env -u LP_NUM_THREADS");
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_TRUE(j["reference_ms"].is_null());
  EXPECT_TRUE(j["threads"].is_null());
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["height"], 48);
  ASSERT_EQ(j["frame_times_ms"].size(), 1u);
  EXPECT_EQ(j["frame_ms"].get<double>(), j["frame_times_ms"][0].get<double>());
  const clshade::Image linear = clshade::read_image(exr.string());
  EXPECT_EQ(linear.width, 64);
  EXPECT_GT(*std::max_element(linear.rgb.begin(), linear.rgb.end()), 1.0f)
      << "mapping_clamp has values above 1; a float output keeps them";
}

// frame_ms is the median of frames 2..N.
TEST(Peer, FrameTimeIsTheMedianOfTheWarmFrames) {
  const json j = run_with_report(scene_arg("lights_point") + " --no-check --repeat 6 --width 80 --height 60", "median");
  ASSERT_FALSE(j.is_null());
  std::vector<double> warm(j["frame_times_ms"].begin() + 1, j["frame_times_ms"].end());
  ASSERT_EQ(warm.size(), 5u);
  std::sort(warm.begin(), warm.end());
  EXPECT_DOUBLE_EQ(j["frame_ms"].get<double>(), warm[2]);
}

// Bad input: exit code 2, a message naming the file, nothing written.
TEST(Peer, BadInput) {
  const fs::path out = temp_dir() / "bad.png";
  const fs::path malformed = temp_dir() / "malformed.json";
  std::ofstream(malformed) << "{\n  \"image\": {,\n}";
  const fs::path small = temp_dir() / "small.exr";
  clshade::write_image(small.string(), clshade::Image(4, 4), clshade::ImageSettings{});
  const std::string spot = scene_arg("lights_spot");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/no/such/scene.json -o " + out.string(), "/no/such/scene.json"},
      {malformed.string() + " -o " + out.string(), "line 2"},
      {spot + " -o " + (temp_dir() / "x.bmpx").string(), "x.bmpx"},
      {spot + " -o /no/such/folder/x.png", "/no/such/folder"},
      {spot + " --width 0 -o " + out.string(), "--width"},
      {spot + " --repeat 0 -o " + out.string(), "--repeat"},
      {spot + " --reference " + small.string() + " -o " + out.string(), "small.exr"},
      {spot + " --reference " + (temp_dir() / "none.exr").string() + " -o " + out.string(), "none.exr"},
      {spot + " --frobnicate", "frobnicate"},
  };
  for (const auto& [args, expect] : cases) {
    fs::remove(out);
    const RunResult r = run_peer(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

// Shadows (SPEC §7) as GL programs draw them: stencil shadow volumes, z-fail
// with caps (tools/peer/README.md). tools/peer/scenes/shadow_sphere.json is a
// sphere over a floor under one shadowed point light (and an unshadowed
// directional fill light). The peer's self-check reads back each shadowed
// light's stencil and compares it, pixel by pixel at its visible points,
// with a ray test of the exact definition (ε = 1e-6·D); away from shadow
// boundaries (where a neighbour's ray-test answer differs) at most
// kShadowPixels pixels may disagree (measured: 0 of ~44 000 per light in
// every variant; on the 1080p armadillo ~50 of 1.2 million, tools/peer/README.md). The image also passes the check rule against
// the reference recombined with the ray test's S_L. Variants: Gouraud and
// flat shading, Gouraud "screen" (drawn through a geometry stage), the eye inside the shadow volume (what z-fail is for), an
// orthographic camera with a shadowed directional light (finite extrusion), an
// open mesh (a single plane) casting, --closed-volumes (the closed sphere's
// volume halved as GL programs draw closed meshes, the open floor's full),
// and four shadowed lights.
namespace {

constexpr size_t kShadowPixels = 10;

void write_scene(const fs::path& path, const json& scene) {
  std::ofstream out(path);
  out << scene.dump(1);
  ASSERT_TRUE(out.good()) << path;
}

json shadow_scene() {
  return json::parse(read_bytes(kSource + "/tools/peer/scenes/shadow_sphere.json"));
}

struct ShadowVariant {
  std::string name;
  void (*edit)(json&);
  size_t min_in_shadow;  // compared pixels the ray test puts in shadow, per light: the shadow is really there
  std::string args = "";
};

const ShadowVariant kShadowVariants[] = {
    {"sphere", [](json&) {}, 1000},
    {"gouraud_flat", [](json& s) {
       s["objects"][0]["shading"] = "flat";
       s["objects"][1]["shading"] = "gouraud";
     }, 1000},
    {"gouraud_screen", [](json& s) {  // the sphere's surfaces and near caps go through a geometry stage
       s["objects"][1]["shading"] = "gouraud";
       s["objects"][1]["interpolation"] = "screen";
     }, 1000},
    {"eye_inside_volume", [](json& s) {
       s["camera"] = {{"eye", {-0.6, -0.7, -0.6}}, {"target", {-2, -1, -2}}, {"fovy", 70}, {"near", 0.05}, {"far", 50}};
     }, 20000},
    {"orthographic_directional", [](json& s) {
       s["camera"] = {{"eye", {0, 4, 9}}, {"target", {0, 0, 0}}, {"projection", "orthographic"}, {"height", 8},
                      {"near", 0.5}, {"far", 50}};
       s["lights"][1]["shadows"] = true;
     }, 200},
    {"open_mesh", [](json& s) {
       s["objects"][1] = {{"mesh", {{"primitive", "plane"}, {"size", 2}}}, {"material", "ball"}, {"cull", "none"},
                          {"transform", {{"translate", {0, 0.5, 0}}, {"rotate", {1, 0, 0, 20}}}}};
     }, 1000},
    {"closed_volumes", [](json&) {}, 1000, "--closed-volumes"},  // the sphere closed, the floor open
    {"four_lights", [](json& s) {
       s["lights"] = json::array();
       for (double x : {-3.0, -1.0, 1.0, 3.0})
         s["lights"].push_back({{"type", "point"}, {"position", {x, 5, 2}}, {"intensity", {0.3, 0.3, 0.3}},
                                {"shadows", true}});
     }, 1000},
};

class PeerShadows : public ::testing::TestWithParam<ShadowVariant> {};

}  // namespace

TEST_P(PeerShadows, StencilMatchesTheRayTest) {
  const ShadowVariant& v = GetParam();
  json scene = shadow_scene();
  v.edit(scene);
  const fs::path path = temp_dir() / ("scene_shadow_" + v.name + ".json");
  write_scene(path, scene);
  const json j = run_with_report(path.string() + " --repeat 3 " + v.args, "shadow_" + v.name, "LP_NUM_THREADS=2");
  ASSERT_FALSE(j.is_null());
  ASSERT_TRUE(j["shadows"].is_object()) << j.dump();
  size_t shadowed = 0;
  for (const auto& l : scene["lights"]) shadowed += l.value("shadows", false);
  ASSERT_EQ(j["shadows"]["lights"].size(), shadowed);
  for (const json& l : j["shadows"]["lights"]) {
    const json& c = l["self_check"];
    std::printf("[peer shadows %s] light %d: %zu of %zu compared pixels disagree (%zu in shadow, %zu at boundaries "
                "not compared, %zu compared seen from the unlit side); %zu near caps, %zu silhouette quads\n",
                v.name.c_str(), l["light"].get<int>(), c["disagree"].get<size_t>(), c["compared"].get<size_t>(),
                c["in_shadow"].get<size_t>(), c["boundary"].get<size_t>(), c["unlit_side"].get<size_t>(),
                l["near_caps"].get<size_t>(), l["silhouette_quads"].get<size_t>());
    EXPECT_LE(c["disagree"].get<size_t>(), kShadowPixels) << v.name << " light " << l["light"];
    EXPECT_GE(c["in_shadow"].get<size_t>(), v.min_in_shadow) << v.name << " light " << l["light"];
    EXPECT_GT(c["compared"].get<size_t>(), c["visible"].get<size_t>() / 2) << v.name;
    EXPECT_GT(l["silhouette_quads"].get<size_t>(), 0u);
    EXPECT_EQ(l["volume_closed"], true) << v.name << ": each directed edge as often one way as the other";
  }
  EXPECT_EQ(j["shadows"]["closed_objects"].get<size_t>(), v.args.empty() ? 0u : 1u);
  const json& e = j["error"];
  EXPECT_TRUE(passes_rule(e)) << v.name << ": " << e.dump();
  EXPECT_GE(j["shadow_volumes_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["shadows"]["volume_times_ms"].size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(Shadows, PeerShadows, ::testing::ValuesIn(kShadowVariants),
                         [](const ::testing::TestParamInfo<ShadowVariant>& i) { return i.param.name; });

// The self-check can fail, and z-fail is there for a reason: with the eye
// inside the shadow volume, z-pass ("shadow_method": "zpass", the chapter's
// counting) misses the volume faces behind the eye and gets most shadowed
// pixels wrong, which the self-check counts; with the eye outside every
// volume z-pass is right too.
TEST(PeerShadows, ZPassFailsWithTheEyeInsideAVolume) {
  for (const bool inside : {true, false}) {
    json scene = shadow_scene();
    if (inside) kShadowVariants[3].edit(scene);
    scene["lights"][0]["shadow_method"] = "zpass";
    const std::string tag = inside ? "zpass_inside" : "zpass_outside";
    const fs::path path = temp_dir() / ("scene_" + tag + ".json");  // the report takes tag.json
    write_scene(path, scene);
    const json j = run_with_report(path.string() + " --repeat 1 --no-reference", tag);
    ASSERT_FALSE(j.is_null());
    const json& l = j["shadows"]["lights"][0];
    EXPECT_EQ(l["counting"], "zpass");
    const json& c = l["self_check"];
    std::printf("[peer shadows %s] %zu of %zu compared pixels disagree (%zu in shadow)\n", tag.c_str(),
                c["disagree"].get<size_t>(), c["compared"].get<size_t>(), c["in_shadow"].get<size_t>());
    if (inside)
      EXPECT_GT(c["disagree"].get<size_t>(), c["in_shadow"].get<size_t>() / 2);
    else
      EXPECT_LE(c["disagree"].get<size_t>(), kShadowPixels);
    EXPECT_TRUE(j["error"].is_null());
  }
}

// Surface detail (tools/peer/gl_surface_detail.h, shaders/surface_detail.glsl):
// the texture scenes of scenes/texturing/ that the peer can draw. Solid
// textures and bump maps are computed per fragment as the reference does and
// pass the check rule; textures are filtered by GL with its own implicit LOD
// (screen-space differences per 2×2 quad, not the analytic derivatives of
// SPEC §5), so the perspective scene's error is bounded, not exact — these
// are the numbers the bench reports beside its time.
TEST(PeerSurfaceDetail, SolidAndBumpPassTexturesAreBounded) {
  struct Case {
    const char* scene;
    bool exact;         // passes the check rule
    double smooth_max;  // else: the largest difference away from discontinuities
  };
  for (const Case& c : {Case{"solid", true, 0}, Case{"bump", true, 0}, Case{"perspective", false, 0.05}}) {
    SCOPED_TRACE(c.scene);
    const std::string scene = kSource + "/scenes/texturing/" + c.scene + ".json";
    const fs::path png = temp_dir() / (std::string("detail_") + c.scene + ".png");
    const json j = run_with_report(scene + " --repeat 2 -o " + png.string(), std::string("detail_") + c.scene);
    ASSERT_FALSE(j.is_null());
    const json& e = j["error"];
    std::printf("[peer texturing/%s] smooth: max %.3g RMSE %.3g, worst 8-bit difference %d\n", c.scene,
                e["smooth"]["max_abs"].get<double>(), e["smooth"]["rmse"].get<double>(),
                e["worst_smooth_8bit"].get<int>());
    if (c.exact) {
      EXPECT_TRUE(passes_rule(e)) << e.dump();
    } else {
      EXPECT_LT(e["smooth"]["max_abs"].get<double>(), c.smooth_max) << e.dump();
      EXPECT_GT(e["smooth"]["max_abs"].get<double>(), 1e-4) << "GL's LOD is not SPEC's: expected a visible difference";
    }
  }
}

// What OpenGL has no equivalent of is refused, naming the material: the
// chapter's area filter.
TEST(PeerSurfaceDetail, AreaFilterIsRefused) {
  const fs::path out = temp_dir() / "area.png";
  fs::remove(out);
  const RunResult r = run_peer(kSource + "/scenes/texturing/minification.json -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("area"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Transparency by depth peeling (tools/peer/gl_transparency.h): every
// scene of scenes/transparency/ without shadowed lights passes the check
// rule against the reference — the chapter's two polygons, nested spheres,
// the overflow scene (max_layers peels, the nearest kept) and screen door;
// shadows on layers and kt textures are refused, naming the scene.
TEST(PeerTransparency, DepthPeelingMatchesTheReference) {
  size_t drawn = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/scenes/transparency")) {
    if (e.path().extension() != ".json") continue;
    const std::string name = e.path().stem().string();
    SCOPED_TRACE(name);
    const clshade::Scene scene = clshade::load_scene_file(e.path().string());
    const fs::path png = temp_dir() / ("transparency_" + name + ".png");
    fs::remove(png);
    const bool kt_texture = std::any_of(scene.materials.begin(), scene.materials.end(), [](const auto& m) {
      return m.texture_for(clshade::TextureTarget::kt) != nullptr;
    });
    if (kt_texture) {  // the peer's shaders sample no kt textures
      const RunResult r = run_peer(e.path().string() + " -o " + png.string());
      EXPECT_EQ(r.code, 2) << r.output;
      EXPECT_NE(r.output.find("draws no kt textures"), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(png));
      continue;
    }
    if (clshade::has_layers(scene) && clshade::shadowed_light_count(scene) > 0) {
      const RunResult r = run_peer(e.path().string() + " -o " + png.string());
      EXPECT_EQ(r.code, 2) << r.output;
      EXPECT_NE(r.output.find("shadows on transparent layers"), std::string::npos) << r.output;
      EXPECT_FALSE(fs::exists(png));
      continue;
    }
    const json j = run_with_report(e.path().string() + " --repeat 2 -o " + png.string(), "transparency_" + name);
    ASSERT_FALSE(j.is_null());
    const json& err = j["error"];
    std::printf("[peer transparency/%s] all: max %.3g, %d values off by >1; smooth: worst 8-bit %d; frame %.2f ms\n",
                name.c_str(), err["all"]["max_abs"].get<double>(), err["all"]["count_8bit_off"].get<int>(),
                err["worst_smooth_8bit"].get<int>(), j["frame_ms"].get<double>());
    // Away from discontinuities the rule holds exactly. At edges GL's coverage
    // differs from ours as on every scene, but here a pixel is on an edge if
    // any of its layers' silhouettes crosses it: the overflow scene's stack
    // of 6 quads puts 0.13 % of values there, so the share allowed is 0.5 %.
    EXPECT_LE(err["worst_smooth_8bit"].get<int>(), kTolerance) << err.dump();
    EXPECT_LT(err["all"]["share_8bit_off"].get<double>(), 0.005) << err.dump();
    ++drawn;
  }
  EXPECT_GE(drawn, 4u);
}

// Detail polygons are refused (exit 2, naming the object), not drawn wrongly.
TEST(PeerSurfaceDetail, DetailsAreRefused) {
  const fs::path out = temp_dir() / "house.png";
  fs::remove(out);
  const RunResult r = run_peer(kSource + "/scenes/details_house.json -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/details"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}
