// `clshade batch`: the manifest's validation and expansion, sharding, and the
// binary as a scheduler runs it — killed (kill -9) in the middle and rerun,
// split into shards whose union must equal one unsharded run byte for byte,
// with a failing render among good ones, and with a contact sheet.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "app/batch/manifest.h"
#include "support/cli_harness.h"
#include "app/batch/plan.h"
#include "app/batch/shard.h"
#include "app/batch/contact_sheet.h"
#include "base/errors.h"
#include "app/batch/geometry_cache.h"
#include "image/image_io.h"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

const std::string kBinary = CLSHADE_BINARY_DIR "/clshade";
const std::string kSource = CLSHADE_SOURCE_DIR;

// A folder of its own per test: ctest runs the tests of this file in parallel.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() /
               (std::string("clshade_batch_") + info->name() + "_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// The test's folder, removed at the end unless the test failed (to look at).
struct ScopedDir {
  fs::path path = test_dir();
  ~ScopedDir() {
    if (!::testing::Test::HasFailure()) fs::remove_all(path);
  }
};

fs::path write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

using clshade::testing::read_bytes;
using clshade::testing::RunResult;

RunResult run(const std::string& args, const std::string& env = "") { return clshade::testing::run_clshade(args, env); }

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_bytes(p)); }

// Visible files (not dot-files) under dir, relative, with their bytes.
std::map<std::string, std::string> visible_files(const fs::path& dir, const std::string& ext = ".png") {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.' && e.path().extension() == ext)
      out[fs::relative(e.path(), dir).string()] = read_bytes(e.path());
  return out;
}

std::vector<std::string> dot_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string()[0] == '.') out.push_back(e.path().string());
  return out;
}

// A small, fast scene (64×48).
const char* kScene = R"({
  "format": "clshade-scene/1",
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
  "ambient": [0.2, 0.2, 0.2],
  "lights": [{"type": "point", "position": [3, 3, 4]}],
  "materials": {"m": {"ka": 0.2, "kd": 0.7, "ks": 0.4, "n": 20, "Od": [0.9, 0.4, 0.2]}},
  "objects": [{"mesh": {"primitive": "sphere", "subdivisions": 2}, "material": "m",
               "transform": {"translate": [0.6, 0, 0]}}]
})";

// A manifest around scene.json in the same folder.
std::string manifest_with(const std::string& renders) {
  return R"({"format": "clshade-batch/1", "renders": [)" + renders + "]}";
}

Manifest parse(const fs::path& dir, const std::string& renders) {
  write_file(dir / "scene.json", kScene);
  return parse_manifest(manifest_with(renders), (dir / "m.json").string(), dir.string());
}

BatchPlan expand(const fs::path& dir, const std::string& renders, PlanOptions o = {}) {
  if (o.output_dir == ".") o.output_dir = (dir / "out").string();
  return expand_plan(parse(dir, renders), o);
}

// The InputError's message, or "" when there is none.
std::string error_of(const fs::path& dir, const std::string& renders) {
  try {
    expand(dir, renders);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---------------------------------------------------------------------------
// The manifest: every error names the manifest, the JSON path and the problem.

TEST(BatchManifest, ErrorsNameThePlace) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  struct Case {
    std::string renders, expect;
  };
  const std::vector<Case> cases = {
      {R"({"scene": "scene.json", "outptu": "a.png"})", "/renders/0/outptu: unknown key \"outptu\""},
      {R"({"scene": "scene.json"})", "/renders/0/output: missing required key \"output\""},
      {R"({"scene": "scene.json", "output": "a.png", "output": "b.png"})", "/renders/0/output: duplicate key"},
      {R"({"scene": "scene.json", "output": "a.png", "orbit": {"frames": 0}})",
       "/renders/0/orbit/frames: 0 is out of range"},
      {R"({"scene": "scene.json", "output": "a{n}.png", "sweep": [{"name": "n", "set": "/materials/m/n"}]})",
       "/renders/0/sweep/0: give either \"values\" or \"range\""},
      {R"({"scene": "scene.json", "output": "a.png", "sweep": [{"name": "2n", "set": "/x", "values": [1]}]})",
       "/renders/0/sweep/0/name: a sweep name is a placeholder"},
      {R"({"scene": "scene.json", "output": "{n}.png",
           "sweep": [{"name": "n", "set": "/materials/m/n", "range": {"from": 0, "to": 9, "count": 3, "spacing": "geometric"}}]})",
       "/renders/0/sweep/0/range: a geometric range needs from > 0"},
      {R"({"scene": "scene.json", "output": "{n}.png", "sweep": [{"name": "n", "set": "materials/m/n", "values": [1]}]})",
       "/renders/0/sweep/0/set: expected a JSON pointer"},
      {R"({"scene": "scene.json", "output": "{n}.png", "sweep": [{"name": "n", "set": "/materials/shiny/n", "values": [1]}]})",
       "/renders/0/sweep/0/set: the scene has no \"/materials/shiny\""},
      {R"({"scene": "scene.json", "output": "{fram}.png", "orbit": {"frames": 2}})",
       "/renders/0/output: cannot fill in \"{fram}.png\""},
      {R"({"scene": "scene.json", "output": "same.png", "orbit": {"frames": 2}})",
       "is also written by /renders/0 (frame = 0"},
      {R"({"scene": "scene.json", "output": "a.gif"})", "/renders/0/output: unknown image format '.gif'"},
      {R"({"scene": "missing.json", "output": "a.png"})", "/renders/0/scene: scene file not found"},
      {R"({"scene": "scene.json", "output": "a.png", "overrides": {"camra": {}}})",
       "/renders/0/overrides/camra: unknown key \"camra\""},
      {R"({"scene": "scene.json", "output": "{n}.png", "sweep": [{"name": "n", "set": "/materials/m/n", "values": [5, -1]}]})",
       "/renders/0: scene " },
      {R"({"scene": "scene.json", "output": "a.png", "set": {"/materials/m/q": 1}})",
       "/materials/m/q: unknown key \"q\""},
      {R"({"scene": "scene.json", "output": "a.png", "contact_sheet": {"output": "s.exr"}})",
       "/renders/0/contact_sheet/output: a contact sheet is an 8-bit image"},
      {R"({"scene": "scene.json", "output": "a.png", "contact_sheet": {"output": "s.png", "label": "x", "font": "nofont.ttf"}})",
       "/renders/0/contact_sheet/font: font file not found"},
      {R"({"scene": "scene.json", "output": "a.png", "contact_sheet": {"output": "a.png"}})", "is also written by"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(dir, c.renders);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "renders: " << c.renders << "\nmessage: " << msg;
    EXPECT_EQ(msg.rfind((dir / "m.json").string(), 0), 0u) << "the message names the manifest: " << msg;
  }
  if (!sheet_text_supports_unicode()) {
    const std::string m = error_of(dir, R"({"scene": "scene.json", "output": "{frame}.png", "orbit": {"frames": 2},
        "contact_sheet": {"output": "s.png", "label": "{angle}°"}})");
    EXPECT_NE(m.find("/renders/0/contact_sheet/label: \"0°\" is not ASCII"), std::string::npos) << m;
  }
  // A sweep value the scene loader refuses: the message has the scene's place and problem.
  const std::string msg = error_of(dir, cases[14].renders);
  EXPECT_NE(msg.find("n = -1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/materials/m/n"), std::string::npos) << msg;
}

// Issue 13: the manifest goes through the one JSON reader, nesting limit included.
TEST(BatchManifest, DeepNestingIsRefusedWithLineAndColumn) {
  std::string text = "{\"renders\": [{\"output\": \"a.png\", \"overrides\": ";
  text += std::string(100000, '[');
  try {
    parse_manifest(text, "m.json", "");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("m.json: line 1, column 108: nesting deeper than 64", 0), 0u) << e.what();
  }
}

// A sweep whose axes multiply past kMaxBatchJobs is refused before it is
// expanded (10^12 combinations would otherwise be built one by one).
TEST(BatchPlan, JobCountIsBoundedBeforeExpanding) {
  const ScopedDir scoped;
  const std::string axis = R"({"name": "a", "set": "/materials/m/n", "range": {"from": 1, "to": 2, "count": 1000000}})";
  std::string renders = R"({"scene": "scene.json", "output": "{index}.png", "sweep": [)";
  renders += axis + "," + std::string(axis).replace(10, 1, "b") + "]}";
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = error_of(scoped.path, renders);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_NE(msg.find("/renders/0: the manifest makes 1000000000000 renders, more than the 100000"), std::string::npos)
      << msg;
  // The bound counts every entry's jobs: 2 × 60 000 is too many, 60 000 alone is not refused for it.
  const std::string frames = R"({"scene": "scene.json", "output": "o{index}.png", "orbit": {"frames": 60000}})";
  const std::string two = error_of(scoped.path, frames + "," + frames);
  EXPECT_NE(two.find("/renders/1: the manifest makes 120000 renders up to this entry"), std::string::npos) << two;
}

// Issue 13: an output pattern that is absolute or leaves -o OUTPUT_DIR is
// refused before anything renders, naming the manifest's JSON path.
TEST(BatchPlan, OutputsMustStayInsideTheOutputFolder) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "out" / "link_out");
  fs::create_directory_symlink(dir / "out" / "inner", dir / "out" / "link_in");
  struct Case {
    std::string renders, expect;
  };
  const std::vector<Case> refused = {
      {R"({"scene": "scene.json", "output": "../escaped_{index}.png"})",
       "/renders/0/output: output \"../escaped_0.png\" leaves the output folder"},
      {R"({"scene": "scene.json", "output": "a/../../b.png"})", "/renders/0/output: output \"a/../../b.png\" leaves"},
      {R"({"scene": "scene.json", "output": "/some/where/abs_{index}.png"})",
       "/renders/0/output: output \"/some/where/abs_0.png\" is an absolute path"},
      {R"({"scene": "scene.json", "output": "link_out/x.png"})", "through a symbolic link"},
      {R"({"scene": "scene.json", "name": "../n", "output": "{name}.png"})", "leaves the output folder"},
      {R"({"scene": "scene.json", "output": "a.png", "contact_sheet": {"output": "../sheet.png"}})",
       "/renders/0/contact_sheet/output: output \"../sheet.png\" leaves"},
      {R"({"scene": "scene.json", "output": "a.png", "contact_sheet": {"output": "/tmp/sheet.png"}})",
       "/renders/0/contact_sheet/output: output \"/tmp/sheet.png\" is an absolute path"},
  };
  for (const Case& c : refused) {
    const std::string msg = error_of(dir, c.renders);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.renders << "\n" << msg;
    EXPECT_NE(msg.find("--allow-outside-output"), std::string::npos) << msg;
  }
  // Inside: "..", symlinks and subfolders that stay in are fine.
  for (const char* ok : {R"({"scene": "scene.json", "output": "a/../b.png"})",
                         R"({"scene": "scene.json", "output": "link_in/c.png"})",
                         R"({"scene": "scene.json", "output": "./d/e/f.png"})"})
    EXPECT_EQ(error_of(dir, ok), "") << ok;
  // Allowed outright by the option.
  PlanOptions allow;
  allow.allow_outside_output = true;
  const BatchPlan plan = expand(dir, refused[0].renders, allow);
  ASSERT_EQ(plan.jobs.size(), 1u);
  EXPECT_EQ(plan.jobs[0].output, (dir / "escaped_0.png").string());
}

TEST(BatchManifest, TopLevelAndSyntax) {
  auto message = [](const std::string& text) {
    try {
      parse_manifest(text, "m.json", "");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(R"({"renders": []})").find("/renders: the array is empty"), std::string::npos);
  EXPECT_NE(message(R"({"format": "clshade-batch/2", "renders": [{"output": "a.png"}]})").find("unknown format"),
            std::string::npos);
  EXPECT_NE(message(R"({"render": []})").find("m.json: /render: unknown key"), std::string::npos);
  EXPECT_NE(message("{\"renders\": [\n  {\"output\": \"a.png\",}]}").find("m.json: line 2, column"),
            std::string::npos)
      << message("{\"renders\": [\n  {\"output\": \"a.png\",}]}");
  EXPECT_NE(message(R"({"renders": [{"output": "a.png"}], "renders": []})").find("/renders: duplicate key"),
            std::string::npos);
  EXPECT_EQ(message(R"({"renders": [{"output": "a.png"}]})"), "");  // the built-in default scene
}

// ---------------------------------------------------------------------------
// Expansion: order, values, outputs, orbit cameras, ranges, overrides.

TEST(BatchPlan, SweepsAndOrbitExpandInOrder) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  const BatchPlan plan = expand(dir, R"({"name": "g", "scene": "scene.json",
      "overrides": {"image": {"width": 32}},
      "sweep": [{"name": "ks", "set": "/materials/m/ks", "values": [0.1, 0.5]},
                {"name": "n", "set": ["/materials/m/n"], "values": [3, 27, 200]}],
      "orbit": {"frames": 4},
      "output": "{name}/ks{ks}_n{n}_f{frame:02}.png"})");
  ASSERT_EQ(plan.jobs.size(), 2u * 3u * 4u);
  const BatchJob& j = plan.jobs[4 * 4 + 2];  // ks = 0.5, n = 27, frame 2
  EXPECT_EQ(j.index, 18u);
  EXPECT_EQ(fs::path(j.output).filename().string(), "ks0.5_n27_f02.png");
  EXPECT_EQ(fs::path(j.output).parent_path(), dir / "out" / "g");
  EXPECT_EQ(j.values["ks"], 0.5);
  EXPECT_EQ(j.values["n"], 27);
  EXPECT_EQ(j.values["n_index"], 1);
  EXPECT_EQ(j.values["frame"], 2);
  EXPECT_DOUBLE_EQ(j.values["angle"].get<double>(), 180.0);
  ASSERT_EQ(j.scene.materials.size(), 1u);
  EXPECT_EQ(j.scene.materials[0].ks, 0.5);
  EXPECT_EQ(j.scene.materials[0].n, 27);
  EXPECT_EQ(j.scene.image.width, 32);  // the override
  EXPECT_EQ(j.scene.image.height, 48);  // the scene's own
  // Frame k turns the eye (0, 0, 4) by k·90° about up (+y) through the target: +z → +x → −z → −x.
  const glm::dvec3 expected[4] = {{0, 0, 4}, {4, 0, 0}, {0, 0, -4}, {-4, 0, 0}};
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(plan.jobs[f].scene.camera.eye[c], expected[f][c], 1e-12) << f;
  // Orbit frames share their geometry; a different transform does not.
  EXPECT_EQ(geometry_key(plan.jobs[0].scene), geometry_key(plan.jobs[23].scene));
  Scene moved = plan.jobs[0].scene;
  moved.objects[0].transform.translate.x += 1e-12;
  EXPECT_NE(geometry_key(plan.jobs[0].scene), geometry_key(moved));
  // Nor does a displacement (SPEC §6), or the same one at another scale.
  Scene displaced = plan.jobs[0].scene;
  displaced.objects[0].displacement = Displacement{"h.png"};
  EXPECT_NE(geometry_key(plan.jobs[0].scene), geometry_key(displaced));
  Scene rescaled = displaced;
  rescaled.objects[0].displacement->scale = 0.5;
  EXPECT_NE(geometry_key(displaced), geometry_key(rescaled));
}

TEST(BatchPlan, RangesSetAndSizeOverride) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  PlanOptions o;
  o.width = 20;
  o.height = 10;
  const BatchPlan plan = expand(dir, R"({"scene": "scene.json",
      "set": {"/lights/0/position": [0, 5, 0]},
      "sweep": [{"name": "n", "set": "/materials/m/n", "range": {"from": 1, "to": 1000, "count": 4, "spacing": "geometric"}},
                {"name": "kd", "set": "/materials/m/kd", "range": {"from": 0, "to": 1, "count": 3}}],
      "output": "n{n_index}_kd{kd}.png"})", o);
  ASSERT_EQ(plan.jobs.size(), 12u);
  const double n[4] = {1, 10, 100, 1000};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(plan.jobs[3 * i].scene.materials[0].n, n[i], 1e-9 * n[i]);
  EXPECT_EQ(plan.jobs[11].scene.materials[0].n, 1000.0);  // the end exactly
  EXPECT_EQ(plan.jobs[1].scene.materials[0].kd, 0.5);
  EXPECT_EQ(fs::path(plan.jobs[2].output).filename().string(), "n0_kd1.png");
  EXPECT_EQ(plan.jobs[5].scene.lights[0].position, glm::dvec3(0, 5, 0));
  EXPECT_EQ(plan.jobs[5].scene.image.width, 20);
  EXPECT_EQ(plan.jobs[5].scene.image.height, 10);
}

TEST(BatchPlan, PatternsAndContactSheetColumns) {
  EXPECT_EQ(format_pattern("f{frame:03}_{n}_{ks}_{s}", ojson{{"frame", 7}, {"n", 27}, {"ks", 0.25}, {"s", "blinn"}}),
            "f007_27_0.25_blinn");
  EXPECT_THROW(format_pattern("{nope}", ojson{{"n", 1}}), fmt::format_error);
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  const BatchPlan plan = expand(dir, R"({"scene": "scene.json", "output": "{ks}_{n}.png",
      "sweep": [{"name": "ks", "set": "/materials/m/ks", "values": [0.1, 0.5]},
                {"name": "n", "set": "/materials/m/n", "values": [3, 5, 10]}],
      "contact_sheet": {"output": "sheet_{name}.png"}})");
  ASSERT_EQ(plan.sheets.size(), 1u);
  EXPECT_EQ(plan.sheets[0].spec.columns, 3);  // the last axis across
  EXPECT_EQ(plan.sheets[0].jobs.size(), 6u);
  EXPECT_EQ(fs::path(plan.sheets[0].output).filename().string(), "sheet_render0.png");
}

// ---------------------------------------------------------------------------
// Sharding.

TEST(BatchShard, FlagsAndSchedulerEnvironments) {
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  const auto none = env({});
  Shard s = resolve_shard("", 0, none);
  EXPECT_EQ(s.index, 0);
  EXPECT_EQ(s.count, 1);
  s = resolve_shard("2/5", 0, none);
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  s = resolve_shard("", 0, env({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_MIN", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}));
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  EXPECT_EQ(s.source, "slurm");
  s = resolve_shard("", 0, env({{"JOB_COMPLETION_INDEX", "3"}, {"CLSHADE_SHARD_COUNT", "4"}}));
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.source, "kubernetes");
  s = resolve_shard("", 6, env({{"JOB_COMPLETION_INDEX", "5"}}));
  EXPECT_EQ(s.count, 6);
  s = resolve_shard("0/1", 0, env({{"JOB_COMPLETION_INDEX", "5"}}));  // the flag wins
  EXPECT_EQ(s.count, 1);

  EXPECT_THROW(resolve_shard("3/3", 0, none), InputError);
  EXPECT_THROW(resolve_shard("1", 0, none), InputError);
  EXPECT_THROW(resolve_shard("a/b", 0, none), InputError);
  EXPECT_THROW(resolve_shard("0/0", 0, none), InputError);
  EXPECT_THROW(resolve_shard("", 2, none), InputError);
  EXPECT_THROW(resolve_shard("", 0, env({{"JOB_COMPLETION_INDEX", "1"}})), InputError);  // no count
  EXPECT_THROW(resolve_shard("", 0, env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}})), InputError);
  EXPECT_THROW(resolve_shard("", 0, env({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "2"},
                                         {"SLURM_ARRAY_TASK_STEP", "2"}})),
               InputError);
  try {
    resolve_shard("", 0, env({{"JOB_COMPLETION_INDEX", "1"}}));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("CLSHADE_SHARD_COUNT"), std::string::npos) << e.what();
  }
  // Every job in exactly one shard.
  for (int n = 1; n <= 5; ++n)
    for (std::size_t job = 0; job < 23; ++job) {
      int owners = 0;
      for (int k = 0; k < n; ++k) owners += Shard{k, n, ""}.owns(job);
      EXPECT_EQ(owners, 1);
    }
}

// ---------------------------------------------------------------------------
// The binary.

namespace {

// An orbit of `frames` of the small scene, in dir/m.json.
fs::path orbit_manifest(const fs::path& dir, int frames, const std::string& extra = "") {
  write_file(dir / "scene.json", kScene);
  return write_file(dir / "m.json",
                    manifest_with(R"({"name": "orbit", "scene": "scene.json", "orbit": {"frames": )" +
                                  std::to_string(frames) + R"(}, "output": "orbit/f{frame:03}.png"})" + extra));
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kBinary.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kBinary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

void expect_decodes(const fs::path& p, int w, int h) {
  try {
    const Image im = read_image(p.string());
    EXPECT_EQ(im.width, w) << p;
    EXPECT_EQ(im.height, h) << p;
  } catch (const std::exception& e) {
    ADD_FAILURE() << p << " does not decode: " << e.what();
  }
}

}  // namespace

TEST(BatchCli, BadManifestRendersNothing) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  const fs::path m = write_file(dir / "bad.json", manifest_with(R"({"output": "a.png", "sweep": 3})"));
  RunResult r = run("batch " + m.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json: /renders/0/sweep: expected an array"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(BatchCli, OutsideOutputRefusedUnlessAllowedAndTemporariesCleanedThere) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, out = dir / "out";
  write_file(dir / "scene.json", kScene);
  const fs::path m = write_file(dir / "m.json", manifest_with(R"(
      {"scene": "scene.json", "output": "../escaped_{index}.png", "orbit": {"frames": 2}},
      {"scene": "scene.json", "output": "inside.png"})"));
  RunResult r = run("batch " + m.string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("m.json: /renders/0/output: output \"../escaped_0.png\" leaves the output folder"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing rendered, not even the entry inside";
  EXPECT_FALSE(fs::exists(dir / "escaped_0.png"));
  // Allowed: written there, and a stale temporary of that output removed there too.
  write_file(dir / ".escaped_1.png.tmp-999999", "half an image");
  r = run("batch " + m.string() + " -o " + out.string() + " --allow-outside-output");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_decodes(dir / "escaped_0.png", 64, 48);
  expect_decodes(dir / "escaped_1.png", 64, 48);
  expect_decodes(out / "inside.png", 64, 48);
  EXPECT_FALSE(fs::exists(dir / ".escaped_1.png.tmp-999999"));
  EXPECT_TRUE(dot_files(dir).empty()) << dot_files(dir).front();
}

// Issue 13: every output is the same bytes in a rerun, in another second, with
// another thread count: images, 8-bit and float, and contact sheets. (The
// summary holds timings; it is the one file that differs.)
TEST(BatchCli, OutputsAreByteIdenticalAcrossRunsSecondsAndThreads) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  write_file(dir / "scene.json", kScene);
  std::string renders;
  for (const char* ext : {"png", "jpg", "tif", "exr", "hdr"})
    renders += fmt::format(R"({}{{"scene": "scene.json", "name": "{}", "output": "{{name}}_{{n}}.{}",
        "sweep": [{{"name": "n", "set": "/materials/m/n", "values": [5, 50]}}]{}}})",
                           renders.empty() ? "" : ",", ext, ext,
                           std::string(ext) == "png" ? R"(, "contact_sheet": {"output": "sheet.png", "label": "n = {n}", "title": "t"})"
                                                     : "");
  write_file(dir / "m.json", manifest_with(renders));
  ASSERT_EQ(run("batch " + (dir / "m.json").string() + " -o " + (dir / "a").string(), "POCL_MAX_PTHREAD_COUNT=1").code, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // another second
  ASSERT_EQ(run("batch " + (dir / "m.json").string() + " -o " + (dir / "b").string(), "POCL_MAX_PTHREAD_COUNT=2").code, 0);
  std::size_t compared = 0;
  for (const char* ext : {".png", ".jpg", ".tif", ".exr", ".hdr"}) {
    const auto a = visible_files(dir / "a", ext), b = visible_files(dir / "b", ext);
    EXPECT_EQ(a.size(), std::string(ext) == ".png" ? 3u : 2u) << ext;
    for (const auto& [name, bytes] : a) {
      EXPECT_TRUE(b.count(name) && b.at(name) == bytes) << name << " differs between the runs";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 11u);
}

TEST(BatchCli, KilledInTheMiddleResumes) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, out = dir / "out", ref = dir / "ref";
  const int frames = 60;
  const fs::path m = orbit_manifest(dir, frames);
  const pid_t pid = spawn({"batch", m.string(), "-o", out.string()});
  // Kill it once a few renders are out, while the others are still to come.
  auto count = [&] {
    std::error_code ec;
    if (!fs::exists(out / "orbit", ec)) return std::size_t(0);
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(out / "orbit", ec))
      n += e.path().extension() == ".png" && e.path().filename().string()[0] != '.';
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count() < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch ended before it was killed: make it longer";
  const auto before = visible_files(out);
  ASSERT_GE(before.size(), 3u);
  ASSERT_LT(before.size(), std::size_t(frames)) << "killed too late to test a resume";
  std::printf("[killed with %zu of %d outputs written; temporaries left: %zu]\n", before.size(), frames,
              dot_files(out).size());
  for (const auto& [name, bytes] : before) expect_decodes(out / name, 64, 48);  // nothing partial
  EXPECT_FALSE(fs::exists(out / "batch_summary.json"));
  // A temporary as a kill during a write leaves it (the kill above may or may not have).
  write_file(out / "orbit" / ".f059.png.tmp-999999", "half an image");

  RunResult r = run("batch " + m.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = read_json(out / "batch_summary.json");
  EXPECT_EQ(summary["counts"]["skipped"], before.size());
  EXPECT_EQ(summary["counts"]["rendered"], frames - before.size());
  EXPECT_EQ(summary["counts"]["failed"], 0);
  EXPECT_GE(summary["temporaries_removed"].get<int>(), 1);
  std::set<std::string> outputs;
  for (const auto& item : summary["renders"]) outputs.insert(item["output"].get<std::string>());
  EXPECT_EQ(outputs.size(), std::size_t(frames)) << "every render once";
  EXPECT_TRUE(dot_files(out).empty()) << dot_files(out).front();
  const auto after = visible_files(out);
  ASSERT_EQ(after.size(), std::size_t(frames));
  for (const auto& [name, bytes] : before) EXPECT_EQ(after.at(name), bytes) << name << " was rendered again";
  for (const auto& [name, bytes] : after) expect_decodes(out / name, 64, 48);
  // And the same bytes as a run that was never interrupted.
  ASSERT_EQ(run("batch " + m.string() + " -o " + ref.string()).code, 0);
  EXPECT_EQ(visible_files(ref), after);
  // A third run has nothing to do and needs no device.
  r = run("batch " + m.string() + " -o " + out.string(), "CLSHADE_DEVICE=no-such-platform");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read_json(out / "batch_summary.json")["counts"]["skipped"], frames);
}

TEST(BatchCli, ShardUnionEqualsUnshardedRun) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, whole = dir / "whole", sharded = dir / "sharded";
  write_file(dir / "scene.json", kScene);
  const fs::path m = write_file(dir / "m.json", manifest_with(R"(
      {"name": "sweep", "scene": "scene.json", "output": "sweep/n{n}_ks{ks}.png",
       "sweep": [{"name": "ks", "set": "/materials/m/ks", "values": [0.2, 0.6]},
                 {"name": "n", "set": "/materials/m/n", "values": [3, 10, 50, 200]}],
       "contact_sheet": {"output": "sweep/sheet.png", "label": "n = {n} ks = {ks}", "font_size": 9}},
      {"name": "orbit", "scene": "scene.json", "orbit": {"frames": 5, "degrees": 90}, "output": "orbit/{frame}.png"})"));
  RunResult r = run("batch " + m.string() + " -o " + whole.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Three shards, chosen the three ways a scheduler does it.
  const std::string base = "batch " + m.string() + " -o " + sharded.string();
  r = run(base + " --shard 0/3");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(base, "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=3");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run(base, "JOB_COMPLETION_INDEX=2 CLSHADE_SHARD_COUNT=3");
  ASSERT_EQ(r.code, 0) << r.output;
  // The shards' outputs are disjoint and together every render.
  std::multiset<std::string> rendered;
  for (int k = 0; k < 3; ++k) {
    const auto s = read_json(sharded / ("batch_summary.shard-" + std::to_string(k) + "-of-3.json"));
    EXPECT_EQ(s["shard"]["index"], k);
    for (const auto& item : s["renders"]) {
      EXPECT_EQ(item["index"].get<int>() % 3, k);
      EXPECT_EQ(item["status"], "rendered");
      rendered.insert(item["output"].get<std::string>());
    }
    EXPECT_EQ(s["contact_sheets"][0]["status"], "left_to_an_unsharded_run");
  }
  EXPECT_EQ(rendered.size(), 13u);
  EXPECT_EQ(std::set<std::string>(rendered.begin(), rendered.end()).size(), 13u);
  auto images = visible_files(whole);
  ASSERT_TRUE(images.count("sweep/sheet.png"));
  images.erase("sweep/sheet.png");
  EXPECT_EQ(visible_files(sharded), images);
  // An unsharded run afterwards renders nothing and makes the same sheet.
  r = run(base);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = read_json(sharded / "batch_summary.json");
  EXPECT_EQ(s["counts"]["skipped"], 13);
  EXPECT_EQ(s["contact_sheets"][0]["status"], "written");
  EXPECT_EQ(visible_files(sharded), visible_files(whole));
}

TEST(BatchCli, AFailingRenderIsReportedAndTheOthersAreDone) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, out = dir / "out";
  write_file(dir / "scene.json", kScene);
  const fs::path m = write_file(dir / "m.json", manifest_with(R"(
      {"scene": "scene.json", "output": "a.png"},
      {"scene": "scene.json", "output": "b.png", "overrides": {"objects": [{"mesh": "missing.obj", "material": "m"}]}},
      {"scene": "scene.json", "output": "c.png", "set": {"/materials/m/n": 5}})"));
  for (int pass = 0; pass < 2; ++pass) {
    RunResult r = run("batch " + m.string() + " -o " + out.string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("FAILED " + (out / "b.png").string()), std::string::npos) << r.output;
    const auto s = read_json(out / "batch_summary.json");
    EXPECT_EQ(s["ok"], false);
    EXPECT_EQ(s["counts"]["failed"], 1);
    const auto& renders = s["renders"];
    EXPECT_EQ(renders[0]["status"], pass == 0 ? "rendered" : "skipped");
    EXPECT_EQ(renders[1]["status"], "failed");
    EXPECT_NE(renders[1]["error"].get<std::string>().find("missing.obj"), std::string::npos) << renders[1];
    EXPECT_EQ(renders[2]["status"], pass == 0 ? "rendered" : "skipped");
    expect_decodes(out / "a.png", 64, 48);
    expect_decodes(out / "c.png", 64, 48);
    EXPECT_FALSE(fs::exists(out / "b.png"));
    EXPECT_TRUE(dot_files(out).empty());
  }
}

TEST(BatchCli, ContactSheetHasTheLayoutsSize) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, out = dir / "out";
  write_file(dir / "scene.json", kScene);
  const fs::path m = write_file(dir / "m.json", manifest_with(R"(
      {"scene": "scene.json", "output": "t/{ks}_{n}.png",
       "sweep": [{"name": "ks", "set": "/materials/m/ks", "values": [0.1, 0.25, 0.5]},
                 {"name": "n", "set": "/materials/m/n", "values": [3, 5, 10, 27, 200]}],
       "contact_sheet": {"output": "sheet.png", "title": "Phong", "label": "n = {n}\nks = {ks}",
                         "font_size": 10, "padding": 4, "background": [1, 1, 1]}})"));
  RunResult r = run("batch " + m.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // width = 5·64 + 6·4; label 2 lines of ceil(13); title ceil(1.3·13) + 4; 3 rows.
  const Image sheet = read_image((out / "sheet.png").string());
  EXPECT_EQ(sheet.width, 5 * 64 + 6 * 4);
  EXPECT_EQ(sheet.height, (17 + 4) + 3 * (48 + 2 * 13) + 4 * 4);
  // The first tile is pasted where the layout says, pixel for pixel.
  const Image tile = read_image((out / "t" / "0.1_3.png").string());
  const int x0 = 4, y0 = 21 + 4;
  for (int y = 0; y < 48; y += 7)
    for (int x = 0; x < 64; x += 5)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(sheet.rgb[3 * ((y0 + y) * sheet.width + x0 + x) + c], tile.rgb[3 * (y * 64 + x) + c]) << x << "," << y;
  // Text is drawn under the tile: the label row is not all background.
  bool ink = false;
  for (int y = y0 + 48; y < y0 + 48 + 26; ++y)
    for (int x = x0; x < x0 + 64; ++x) ink |= sheet.rgb[3 * (y * sheet.width + x)] < 0.5f;
  EXPECT_TRUE(ink);
  // The same layout from the library function.
  ContactSheetSpec spec;
  spec.columns = 5;
  spec.title = "Phong";
  const SheetLayout l = sheet_layout(spec, 15, 64, 48, 2, 10);
  EXPECT_EQ(l.width, sheet.width);
  EXPECT_EQ(l.height, sheet.height);
}

TEST(BatchCli, ShippedChapterGridAndOrbit) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path;
  RunResult r = run("batch " + kSource + "/scenes/batch/chapter_grid_sweep.json --width 64 --height 48 -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = read_json(dir / "batch_summary.json");
  EXPECT_EQ(s["counts"]["rendered"], 15);
  EXPECT_EQ(s["geometry_builds"], 1) << "15 renders of one sphere build its geometry once";
  EXPECT_EQ(s["contact_sheets"][0]["status"], "written");
  const Image sheet = read_image((dir / "chapter_grid" / "sheet.png").string());
  EXPECT_EQ(sheet.width, 5 * 64 + 6 * 4);
  EXPECT_GT(sheet.height, 3 * 48 + 4 * 4);
  r = run("batch " + kSource + "/scenes/batch/orbit.json --list");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("23\torbit/frame_23.png"), std::string::npos) << r.output;
  r = run("batch " + kSource + "/scenes/batch/orbit.json --list --shard 1/4");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("21\torbit/frame_21.png"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("20\torbit/frame_20.png"), std::string::npos) << r.output;
}

// Issue 9: a batch builds each device pyramid once (the summary's
// texture_stores counts them), and sharing changes no pixel: every image
// equals the one a shard of its own renders (one job per process, nothing
// shared), and the jobs of two textures are not confused (their images
// differ, each equal to its own process's).
TEST(BatchCli, TexturedSweepBuildsEachPyramidOnce) {
  const ScopedDir scoped;
  const fs::path dir = scoped.path, whole = dir / "whole", alone = dir / "alone";
  const std::string textures = kSource + "/scenes/textures/";
  write_file(dir / "scene.json", fmt::format(R"({{
    "format": "clshade-scene/1",
    "image": {{"width": 64, "height": 48}},
    "camera": {{"eye": [0, 0, 4], "target": [0, 0, 0]}},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [{{"type": "point", "position": [3, 3, 4]}}],
    "materials": {{"m": {{"ka": 0.3, "kd": 0.7, "ks": 0.3, "n": 20,
                         "texture": {{"file": "{}checker.png", "filter": "trilinear", "scale_uv": [4, 2]}}}}}},
    "objects": [{{"mesh": {{"primitive": "uv_sphere", "segments": 32, "rings": 16}}, "material": "m"}}]
  }})", textures));
  const fs::path m = write_file(dir / "m.json", manifest_with(fmt::format(R"(
      {{"name": "checker", "scene": "scene.json", "output": "{{name}}_{{x}}.png",
       "sweep": [{{"name": "x", "set": "/lights/0/position/0", "values": [-3, -1, 1, 3]}}]}},
      {{"name": "world", "scene": "scene.json", "output": "{{name}}_{{x}}.png",
       "set": {{"/materials/m/texture/file": "{}world.png"}},
       "sweep": [{{"name": "x", "set": "/lights/0/position/0", "values": [-3, 3]}}]}})", textures)));
  RunResult r = run("batch " + m.string() + " -o " + whole.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto s = read_json(whole / "batch_summary.json");
  EXPECT_EQ(s["texture_stores"]["builds"], 2) << s["texture_stores"];  // checker once, world once
  EXPECT_EQ(s["texture_stores"]["reuses"], 4) << s["texture_stores"];
  // the checker's store: its 256×256 pyramid in half (8 bytes a texel), its level records and srgb8's table
  const std::size_t uploaded = s["texture_stores"]["bytes_uploaded"], reused = s["texture_stores"]["bytes_reused"];
  EXPECT_GT(uploaded, 256 * 256 * 8u + 256 * 128 * 8u);
  EXPECT_GT(reused, 3 * 256 * 256 * 8u + 256 * 128 * 8u);
  // One process per job: nothing shared.
  for (int k = 0; k < 6; ++k) {
    r = run("batch " + m.string() + " -o " + alone.string() + " --shard " + std::to_string(k) + "/6");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto one = read_json(alone / ("batch_summary.shard-" + std::to_string(k) + "-of-6.json"));
    EXPECT_EQ(one["texture_stores"]["builds"], 1);
    EXPECT_EQ(one["texture_stores"]["reuses"], 0);
  }
  const auto images = visible_files(whole);
  EXPECT_EQ(images.size(), 6u);
  EXPECT_EQ(visible_files(alone), images);
  EXPECT_NE(images.at("checker_-3.png"), images.at("world_-3.png"));
  EXPECT_NE(images.at("checker_-3.png"), images.at("checker_3.png"));
}
