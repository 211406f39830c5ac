// The clshade binary as a user runs it: exit codes, messages that name file
// and place, no half-written output, reports, and bit-identical images across
// runs and thread counts.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <chrono>
#include <map>
#include <thread>
#include <OpenImageIO/imageio.h>

#include "support/cli_harness.h"

namespace fs = std::filesystem;

namespace {

const std::string kSource = CLSHADE_SOURCE_DIR;

using clshade::testing::read_bytes;
using clshade::testing::RunResult;

RunResult run(const std::string& args, const std::string& env = "") { return clshade::testing::run_clshade(args, env); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_cli_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& text) {
  fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}


const char* kGoodScene = R"({
  "format": "clshade-scene/1",
  "image": {"width": 96, "height": 64},
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
  "ambient": [0.2, 0.2, 0.2],
  "lights": [{"type": "point", "position": [3, 3, 4]}],
  "materials": {"m": {"ka": 0.2, "kd": 0.7, "ks": 0.4, "n": 20, "Od": [0.9, 0.4, 0.2]}},
  "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 3}, "material": "m"}]
})";

}  // namespace

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("check --help").code, 0);
  EXPECT_EQ(run("").code, 2);                   // no command
  EXPECT_EQ(run("render scene.json").code, 2);  // -o is required
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, RendersDefaultSceneWithReport) {
  const fs::path out = temp_dir() / "default.png", rep = temp_dir() / "default.json";
  RunResult r = run("render -o " + out.string() + " --repeat 3 --report " + rep.string());
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out));
  EXPECT_GT(fs::file_size(out), 1000u);
  auto j = nlohmann::json::parse(read_bytes(rep));
  for (const char* key : {"backend", "device", "width", "height", "triangles", "first_frame_ms", "frame_ms",
                          "passes", "variant"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["backend"], "opencl");
  EXPECT_EQ(j["triangles"], 15 * 20 * 256);  // 15 icospheres of level 4
  EXPECT_GT(j["frame_ms"].get<double>(), 0.0);
  EXPECT_TRUE(j["passes"].contains("raster"));
  EXPECT_TRUE(j["passes"].contains("shade"));
}

TEST(Cli, HostBackendAndFloatOutput) {
  const std::string scene = write_file("good.json", kGoodScene);
  for (const char* ext : {".exr", ".tif", ".jpg"}) {
    const fs::path out = temp_dir() / (std::string("host") + ext);
    RunResult r = run("render " + scene + " --backend host -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out)) << ext;
  }
}

TEST(Cli, CheckPassesOnAGoodScene) {
  RunResult r = run("check " + write_file("good.json", kGoodScene));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("PASS"), std::string::npos) << r.output;
}

// Bad input: exit code 2, a message naming the file and the place, and no
// output file left behind.
TEST(Cli, BadInputIsReportedAndLeavesNoOutput) {
  struct Case {
    std::string name, text, expect;  // expect: a piece of the message
  };
  std::string good = kGoodScene;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<Case> cases = {
      {"malformed.json", "{\n  \"image\": {\"width\": 96,,\n}", "line 2"},
      {"unknown_key.json", replace("\"ambient\"", "\"ambiant\""), "ambiant"},
      {"nan.json", replace("[0.2, 0.2, 0.2]", "[NaN, 0.2, 0.2]"), "line"},
      {"range.json", replace("\"width\": 96", "\"width\": -4"), "/image/width"},
      {"missing_mesh.json", replace("{\"primitive\": \"sphere\", \"subdivisions\": 3}", "\"no/such/mesh.obj\""),
       "mesh.obj"},
      {"empty_mesh.json", replace("{\"primitive\": \"sphere\", \"subdivisions\": 3}", "\"empty.off\""), "empty.off"},
      {"bad_obj.json", replace("{\"primitive\": \"sphere\", \"subdivisions\": 3}", "\"bad.obj\""), "bad.obj"},
      {"bad_off.json", replace("{\"primitive\": \"sphere\", \"subdivisions\": 3}", "\"bad.off\""), "bad.off"},
      {"bad_ply.json", replace("{\"primitive\": \"sphere\", \"subdivisions\": 3}", "\"bad.ply\""), "bad.ply"},
  };
  write_file("empty.off", "OFF\n0 0 0\n");
  write_file("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  write_file("bad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n");
  write_file("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n");
  for (const auto& c : cases) {
    const std::string scene = write_file(c.name, c.text);
    const fs::path out = temp_dir() / (c.name + ".png");
    fs::remove(out);
    RunResult r = run("render " + scene + " -o " + out.string());
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  RunResult missing = run("render /no/such/scene.json -o " + (temp_dir() / "x.png").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("/no/such/scene.json"), std::string::npos) << missing.output;
  RunResult ext = run("render " + write_file("good.json", kGoodScene) + " -o " + (temp_dir() / "x.bmpx").string());
  EXPECT_EQ(ext.code, 2) << ext.output;
}

// The same image bit for bit across runs and with one or two PoCL threads:
// visibility is decided by 64-bit atomic minima, independent of order.
TEST(Cli, SameImageAcrossRunsAndThreadCounts) {
  const std::string scene = kSource + "/scenes/shading_models.json";
  std::string first;
  int k = 0;
  for (const char* env : {"POCL_MAX_PTHREAD_COUNT=1", "POCL_MAX_PTHREAD_COUNT=2", "", ""}) {
    const fs::path out = temp_dir() / ("det" + std::to_string(k++) + ".png");
    RunResult r = run("render " + scene + " -o " + out.string(), env);
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string bytes = read_bytes(out);
    if (first.empty()) first = bytes;
    EXPECT_EQ(bytes, first) << env;
  }
}

// Issue 13: every image format `render` writes is the same bytes across runs,
// seconds and thread counts: OpenImageIO's TIFF and OpenEXR writers stamp the
// current time unless told a DateTime, so none is written — or
// SOURCE_DATE_EPOCH's, when that is set (the reproducible-builds convention).
TEST(Cli, EveryFormatByteIdenticalAcrossSecondsAndThreads) {
  const std::string scene = write_file("repro.json", kGoodScene);
  const std::vector<std::string> formats = {"png", "jpg", "tif", "exr", "hdr"};
  auto render_all = [&](const std::string& tag, const std::string& env) {
    std::map<std::string, std::string> bytes;
    for (const std::string& ext : formats) {
      const fs::path out = temp_dir() / ("repro_" + tag + "." + ext);
      const RunResult r = run("render " + scene + " -o " + out.string(), env);
      EXPECT_EQ(r.code, 0) << r.output;
      bytes[ext] = read_bytes(out);
    }
    return bytes;
  };
  const auto a = render_all("a", "POCL_MAX_PTHREAD_COUNT=1");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // another second
  const auto b = render_all("b", "POCL_MAX_PTHREAD_COUNT=2");
  for (const std::string& ext : formats) EXPECT_TRUE(a.at(ext) == b.at(ext)) << ext << " differs between the runs";
  for (const std::string& ext : {"tif", "exr"})
    EXPECT_FALSE(OIIO::ImageInput::open((temp_dir() / ("repro_a." + ext)).string())->spec().find_attribute("DateTime"))
        << ext << " has a DateTime";
  // With SOURCE_DATE_EPOCH: that time, in UTC, and still the same bytes run to run.
  const auto c = render_all("c", "SOURCE_DATE_EPOCH=1700000000");
  for (const std::string& ext : {"tif", "exr"}) {
    auto in = OIIO::ImageInput::open((temp_dir() / ("repro_c." + ext)).string());
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("DateTime"), "2023:11:14 22:13:20") << ext;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const auto d = render_all("d", "SOURCE_DATE_EPOCH=1700000000");
  for (const std::string& ext : formats) EXPECT_TRUE(c.at(ext) == d.at(ext)) << ext;
  // A SOURCE_DATE_EPOCH that is not a number of seconds is an input error, not a silent default.
  const RunResult bad = run("render " + scene + " -o " + (temp_dir() / "repro_bad.tif").string(),
                            "SOURCE_DATE_EPOCH=yesterday");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("SOURCE_DATE_EPOCH=\"yesterday\" is not a number of seconds"), std::string::npos)
      << bad.output;
  EXPECT_FALSE(fs::exists(temp_dir() / "repro_bad.tif"));
}

// Faces OpenMesh refuses are kept on split vertices, and degenerate ones
// dropped — never silently: the render says so and its report counts them.
TEST(Cli, ChangedMeshFacesAreReported) {
  const std::string scene = write_file("nonmanifold.json", R"({
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
    "lights": [{"type": "directional", "direction": [0, 0, -1]}],
    "objects": [{"mesh": ")" + kSource + R"(/tests/data/nonmanifold_edge.off"},
                {"mesh": ")" + kSource + R"(/tests/data/degenerate.off"}]})");
  const fs::path rep = temp_dir() / "nonmanifold_report.json";
  RunResult r = run("render " + scene + " -o " + (temp_dir() / "nm.png").string() + " --report " + rep.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 non-manifold faces kept on split vertices"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 dropped"), std::string::npos) << r.output;
  auto j = nlohmann::json::parse(read_bytes(rep));
  ASSERT_EQ(j["meshes"].size(), 2u);
  EXPECT_EQ(j["meshes"][0]["faces_split"], 1);
  EXPECT_EQ(j["meshes"][1]["faces_dropped"], 1);
}

// The report says, per shadowed light, what counted its shadows (SPEC §7):
// auto chose z-fail where the eye lies in a volume, z-pass elsewhere; the
// volume's polygons and the tile pairs culled by depth bounds; the ray-cast
// BVH's build; the reference's scan-line method.
TEST(Cli, ShadowsAreReportedPerLight) {
  const auto report = [&](const std::string& scene, const std::string& flags) {
    const fs::path rep = temp_dir() / "shadow_report.json";
    RunResult r = run("render " + kSource + "/scenes/" + scene + " " + flags + " -q -o " +
                      (temp_dir() / "shadows.png").string() + " --report " + rep.string());
    EXPECT_EQ(r.code, 0) << r.output;
    return nlohmann::json::parse(read_bytes(rep));
  };
  auto j = report("shadows_eye_inside.json", "");
  ASSERT_EQ(j["shadows"].size(), 1u);
  EXPECT_EQ(j["shadows"][0]["method"], "zfail");
  j = report("shadows_lights.json", "");
  ASSERT_EQ(j["shadows"].size(), 2u);
  for (int l = 0; l < 2; ++l) {
    const auto& s = j["shadows"][l];
    EXPECT_EQ(s["light"], l);
    EXPECT_EQ(s["method"], "zpass");
    EXPECT_GT(s["polygons"].get<int>(), 100);
    EXPECT_GT(s["tile_pairs_culled"].get<int>(), 0) << "depth bounds cull pairs behind the floor";
    EXPECT_EQ(s["tile_pairs_culled"].get<int>() + s["tile_pairs_kept"].get<int>(), s["tile_pairs_met"].get<int>());
  }
  j = report("shadows_chapter.json", "--backend host");
  ASSERT_EQ(j["shadows"].size(), 1u);
  EXPECT_EQ(j["shadows"][0]["method"], "scanline");
  EXPECT_FALSE(report("lights_point.json", "").contains("shadows")) << "unshadowed reports are unchanged";
}

// `check` fails (exit 1) beyond its tolerance: the default scene has values
// 1 level apart away from discontinuities, so a tolerance of 0 fails.
TEST(Cli, CheckFailsBeyondTolerance) {
  RunResult r = run("check --tolerance 0");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL"), std::string::npos) << r.output;
}

// A second process finds the program in the disk cache instead of building
// (with PoCL's own cache off: clshade's is for drivers without one).
TEST(Cli, WarmRunUsesTheProgramCache) {
  const fs::path cache = temp_dir() / "program_cache";
  fs::remove_all(cache);
  const std::string env = "POCL_KERNEL_CACHE=0 CLSHADE_CACHE_DIR=" + cache.string();
  const std::string scene = write_file("cache.json", kGoodScene);
  std::string kinds[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path rep = temp_dir() / ("cache" + std::to_string(k) + ".json");
    RunResult r = run("render " + scene + " -o " + (temp_dir() / "cache.png").string() + " --report " + rep.string(), env);
    ASSERT_EQ(r.code, 0) << r.output;
    kinds[k] = nlohmann::json::parse(read_bytes(rep))["program_cache"];
  }
  EXPECT_EQ(kinds[0], "built");
  EXPECT_EQ(kinds[1], "disk");
}

// With PoCL's cache on, clshade leaves programs to it: no binary is written to
// clshade's folder (asking PoCL for the binary would compile every kernel
// once more), and PoCL's folder holds the program after the first run.
TEST(Cli, PoclKeepsItsOwnProgramCache) {
  const fs::path cache = temp_dir() / "program_cache_skipped", pocl = temp_dir() / "pocl_cache";
  fs::remove_all(cache);
  fs::remove_all(pocl);
  const std::string env = "POCL_CACHE_DIR=" + pocl.string() + " CLSHADE_CACHE_DIR=" + cache.string();
  const std::string scene = write_file("pocl_cache.json", kGoodScene);
  const fs::path rep = temp_dir() / "pocl_cache.json.report";
  RunResult r = run("render " + scene + " -o " + (temp_dir() / "pocl_cache.png").string() + " --report " + rep.string(), env);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json report = nlohmann::json::parse(read_bytes(rep));
  if (report["device"].get<std::string>().find("Portable Computing Language") == std::string::npos)
    GTEST_SKIP() << "not PoCL: " << report["device"];
  EXPECT_EQ(report["program_cache"], "driver");
  bool has_binary = false;  // (a cold start's marker, compiled/…, may be there)
  if (fs::exists(cache))
    for (const auto& e : fs::recursive_directory_iterator(cache)) has_binary |= e.path().extension() == ".bin";
  EXPECT_FALSE(has_binary);
  bool has_program = false;
  for (const auto& e : fs::recursive_directory_iterator(pocl)) has_program |= e.path().filename() == "program.bc";
  EXPECT_TRUE(has_program);
}
