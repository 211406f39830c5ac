// `clshade bench` end to end on a small suite: the rows it measures, the
// variants it leaves out, its error figures against `clshade check`'s, and
// its outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "support/cli_harness.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;
using testing::read_bytes;
using testing::run_clshade;

class BenchCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("clshade_bench_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "scene.json") << R"({
      "format": "clshade-scene/1",
      "image": { "width": 96, "height": 64, "background": [0.1, 0.1, 0.1] },
      "camera": { "eye": [0, 0.5, 4], "target": [0, 0, 0], "fovy": 40 },
      "ambient": [0.1, 0.1, 0.1],
      "lights": [ { "type": "point", "position": [2, 2, 3], "intensity": [0.8, 0.8, 0.8] },
                  { "type": "spot", "position": [0, 3, 1], "direction": [0, -0.948683, -0.316228],
                    "intensity": [0.6, 0.6, 0.5], "exponent": 4, "cutoff": 25 } ],
      "materials": { "m": { "ka": 0.2, "kd": 0.6, "ks": 0.4, "n": 30, "Od": [0.8, 0.5, 0.3] } },
      "objects": [ { "mesh": { "primitive": "sphere", "subdivisions": 3 }, "material": "m" } ]
    })";
    std::ofstream(dir_ / "suite.json") << R"({
      "format": "clshade-bench/1", "runs": 3,
      "variants": {
        "exp2": { "pow": "exp2_log2", "description": "OpenCL exp2/log2" },
        "scalar": { "simd": false },
        "same": { "tile": 16 },
        "gouraud": { "shading": "gouraud" }
      },
      "cases": [ { "name": "ball", "scene": "scene.json", "shading": ["phong", "gouraud"],
                   "variants": ["exp2", "scalar", "same", "gouraud"] } ]
    })";
    out_ = dir_ / "out";
    result_ = run_clshade("bench " + (dir_ / "suite.json").string() + " -o " + out_.string() + " --peer none");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static nlohmann::json results() { return nlohmann::json::parse(read_bytes(out_ / "results.json")); }
  static const nlohmann::json* find(const nlohmann::json& res, const std::string& c, const std::string& v) {
    for (const auto& r : res["rows"])
      if (r["case"] == c && r["variant"] == v) return &r;
    return nullptr;
  }

  static inline fs::path dir_, out_;
  static inline testing::RunResult result_;
};

TEST_F(BenchCommand, MeasuresEveryVariantThatChangesSomething) {
  ASSERT_EQ(result_.code, 0) << result_.output;
  const auto res = results();
  EXPECT_EQ(res["runs"], 3);
  ASSERT_EQ(res["cases"].size(), 2u);
  for (const char* v : {"default", "exp2", "scalar", "gouraud"}) EXPECT_TRUE(find(res, "ball/phong", v)) << v;
  // "same" asks for the default tile: the very kernel of the default, not
  // measured; "gouraud" on the Gouraud case is the scene itself.
  EXPECT_FALSE(find(res, "ball/phong", "same"));
  EXPECT_TRUE(find(res, "ball/gouraud", "default"));
  EXPECT_TRUE(find(res, "ball/gouraud", "exp2"));
  EXPECT_TRUE(find(res, "ball/gouraud", "scalar"));
  EXPECT_FALSE(find(res, "ball/gouraud", "same"));
  EXPECT_FALSE(find(res, "ball/gouraud", "gouraud"));
  EXPECT_NE(result_.output.find("scalar"), std::string::npos);
  EXPECT_NE(result_.output.find("same kernel as default here: not measured"), std::string::npos) << result_.output;
  for (const auto& r : res["rows"]) {
    SCOPED_TRACE(r.dump());
    ASSERT_FALSE(r.contains("failure"));
    EXPECT_EQ(r["runs"], 3);
    EXPECT_GT(r["frame_ms"].get<double>(), 0);
    EXPECT_LE(r["frame_min_ms"].get<double>(), r["frame_ms"].get<double>());
    EXPECT_GE(r["frame_max_ms"].get<double>(), r["frame_ms"].get<double>());
    EXPECT_TRUE(r["passes"].contains("shade"));
    EXPECT_TRUE(r["passes"].contains("raster"));
  }
  // Every kernel variant renders the scene as check's rule wants; Gouraud on a
  // Phong scene is the accuracy it trades away (its highlights are off).
  for (const char* v : {"default", "exp2", "scalar"})
    for (const char* c : {"ball/phong", "ball/gouraud"})
      EXPECT_LE((*find(res, c, v))["error"]["worst_smooth_8bit"].get<int>(), 1) << c << " " << v;
  const auto& g = (*find(res, "ball/phong", "gouraud"))["error"];
  EXPECT_GT(g["all"]["rmse"].get<double>(), 10 * (*find(res, "ball/phong", "default"))["error"]["all"]["rmse"].get<double>());
  EXPECT_GT(g["worst_smooth_8bit"].get<int>(), 1);
}

TEST_F(BenchCommand, ErrorAgreesWithCheck) {
  ASSERT_EQ(result_.code, 0) << result_.output;
  const auto res = results();
  // The same scene through `clshade check --pow exp2_log2`: the same RMSE.
  const auto chk = run_clshade("check " + (dir_ / "scene.json").string() + " --pow exp2_log2");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(chk.output, m, std::regex(R"(all pixels .*RMSE (\S+))"))) << chk.output;
  const double check_rmse = std::stod(m[1]);
  const double bench_rmse = (*find(res, "ball/phong", "exp2"))["error"]["all"]["rmse"].get<double>();
  EXPECT_NEAR(bench_rmse, check_rmse, 1e-3 * check_rmse + 1e-12);
}

TEST_F(BenchCommand, WritesTablesAndCsv) {
  ASSERT_EQ(result_.code, 0) << result_.output;
  const std::string md = read_bytes(out_ / "results.md");
  EXPECT_NE(md.find("### ball/phong"), std::string::npos);
  EXPECT_NE(md.find("| exp2 |"), std::string::npos);
  EXPECT_NE(md.find("| exp2 | OpenCL exp2/log2 |"), std::string::npos);  // the legend
  EXPECT_NE(md.find("## Passes"), std::string::npos);
  EXPECT_NE(md.find("depth complexity"), std::string::npos);
  const std::string csv = read_bytes(out_ / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7);  // header + 4 phong + 3 gouraud rows
  // At least one row per case is on its Pareto front.
  const auto res = results();
  for (const char* c : {"ball/phong", "ball/gouraud"}) {
    bool any = false;
    for (const auto& r : res["rows"]) any |= r["case"] == c && r["pareto"].get<bool>();
    EXPECT_TRUE(any) << c;
  }
}

TEST_F(BenchCommand, BadSuiteIsAnInputError) {
  std::ofstream(dir_ / "bad.json") << R"({ "format": "clshade-bench/1", "cases": [ { "name": "x" } ] })";
  const auto r = run_clshade("bench " + (dir_ / "bad.json").string() + " -o " + (dir_ / "bad_out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/cases/0/scene: missing required key \"scene\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad_out" / "results.json"));
  const auto none = run_clshade("bench " + (dir_ / "suite.json").string() + " --filter nothing -o " +
                                (dir_ / "bad_out").string());
  EXPECT_EQ(none.code, 2) << none.output;
  const auto unknown = run_clshade("bench " + (dir_ / "suite.json").string() + " --variants exp2,fast --list");
  EXPECT_EQ(unknown.code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("no variant is named \"fast\""), std::string::npos) << unknown.output;
  // --variants keeps default and the named ones; --list measures nothing.
  const auto listed = run_clshade("bench " + (dir_ / "suite.json").string() + " --variants exp2 --list");
  EXPECT_EQ(listed.code, 0) << listed.output;
  EXPECT_NE(listed.output.find("ball/phong\t96x64\tdefault,exp2\n"), std::string::npos) << listed.output;
}

}  // namespace
}  // namespace clshade
