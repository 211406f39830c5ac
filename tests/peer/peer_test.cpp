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
    if (e.path().extension() == ".json") out.push_back(e.path().stem().string());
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
  EXPECT_LE(e["worst_smooth_8bit"].get<int>(), kTolerance) << name;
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
