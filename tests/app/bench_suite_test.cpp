// The bench suite reader, the Pareto marking and the cost fits (no device).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/bench/results.h"
#include "app/bench/runner.h"
#include "app/bench/suite.h"
#include "base/errors.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

// A suite in a temporary folder beside a small scene file.
class Suite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("clshade_bench_suite_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "scene.json") << R"({
      "format": "clshade-scene/1",
      "image": { "width": 64, "height": 48 },
      "camera": { "eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 40 },
      "ambient": [0.1, 0.1, 0.1],
      "lights": [ { "type": "point", "position": [2, 2, 3], "intensity": [1, 1, 1] } ],
      "materials": { "m": { "ka": 0.2, "kd": 0.7, "ks": 0.3, "n": 20, "Od": [0.8, 0.5, 0.3] } },
      "objects": [ { "mesh": { "primitive": "sphere", "subdivisions": 2 }, "material": "m" } ]
    })";
  }
  void TearDown() override { fs::remove_all(dir_); }

  BenchSuite parse(const std::string& text) { return parse_bench_suite(text, "suite.json", dir_.string()); }

  // The InputError's "place: problem", or "" when it parses.
  std::string error_of(const std::string& text) {
    try {
      parse(text);
    } catch (const InputError& e) {
      return e.place() + ": " + e.problem();
    }
    return "";
  }

  fs::path dir_;
};

const char* kLights = R"("light_sets": {
    "one": [ { "type": "point", "position": [2, 2, 3], "intensity": [1, 1, 1] } ],
    "two": [ { "type": "point", "position": [2, 2, 3], "intensity": [0.5, 0.5, 0.5] },
             { "type": "directional", "direction": [0, 0, -1], "intensity": [0.3, 0.3, 0.3] } ] })";

TEST_F(Suite, ExpandsAxesIntoNamedCases) {
  const BenchSuite s = parse(std::string(R"({ "format": "clshade-bench/1", "runs": 3, )") + kLights + R"(,
    "variants": { "g": { "shading": "gouraud" }, "p": { "pow": "exp2_log2", "simd": false } },
    "cases": [ { "name": "ball", "scene": "scene.json", "shading": ["phong", "gouraud"], "lights": ["one", "two"],
                 "size": [32, 16], "variants": ["g", "p"] } ] })");
  EXPECT_EQ(s.runs, 3);
  ASSERT_EQ(s.cases.size(), 4u);
  // Axes that vary name the case; the single size does not.
  EXPECT_EQ(s.cases[0].name, "ball/phong/one");
  EXPECT_EQ(s.cases[3].name, "ball/gouraud/two");
  EXPECT_EQ(s.cases[3].scene.lights.size(), 2u);
  EXPECT_EQ(s.cases[3].scene.objects[0].shading, Shading::Gouraud);
  EXPECT_EQ(s.cases[0].scene.image.width, 32);
  EXPECT_EQ(s.cases[0].scene.image.height, 16);
  // "default" comes first; the Gouraud variant is dropped where the scene already is Gouraud.
  EXPECT_EQ(s.cases[0].variants, (std::vector<std::string>{"default", "g", "p"}));
  EXPECT_EQ(s.cases[2].variants, (std::vector<std::string>{"default", "p"}));
  EXPECT_EQ(*s.variant("p").pow, "exp2_log2");
  EXPECT_FALSE(*s.variant("p").simd);
  EXPECT_EQ(select_cases(s, "gouraud").size(), 2u);
}

TEST_F(Suite, MeshAxisReplacesMeshesWithAbsolutePaths) {
  std::ofstream(dir_ / "tri.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::ofstream(dir_ / "mesh_scene.json") << R"({
      "format": "clshade-scene/1", "image": { "width": 8, "height": 8 },
      "camera": { "eye": [0, 0, 4], "target": [0, 0, 0] }, "lights": [],
      "materials": { "m": { "Od": [1, 1, 1] } },
      "objects": [ { "mesh": "missing.off", "material": "m" } ] })";
  const BenchSuite s = parse(R"({ "format": "clshade-bench/1",
    "cases": [ { "name": "m", "scene": "mesh_scene.json", "mesh": ["tri.off"], "series": "triangles" } ] })");
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0].name, "m");
  EXPECT_EQ(s.cases[0].series, "triangles");
  const std::string mesh = s.cases[0].scene_json["objects"][0]["mesh"].get<std::string>();
  EXPECT_TRUE(fs::path(mesh).is_absolute()) << mesh;
  EXPECT_TRUE(fs::equivalent(mesh, dir_ / "tri.off"));
}

// Overrides name files relative to the scene file, as the scene does; the
// effective scene (written beside the results, read by the peer) must keep
// finding them.
TEST_F(Suite, OverridesTextureAndBumpPathsBecomeAbsolute) {
  fs::create_directories(dir_ / "scenes" / "maps");
  fs::copy_file(dir_ / "scene.json", dir_ / "scenes" / "s.json");
  // A 2x2 8-bit grey PGM: a file OpenImageIO reads (the loader opens it).
  std::ofstream(dir_ / "scenes" / "maps" / "h.pgm", std::ios::binary) << "P5\n2 2\n255\n" << std::string(4, '\x80');
  const BenchSuite s = parse(R"({ "format": "clshade-bench/1",
    "cases": [ { "name": "t", "scene": "scenes/s.json", "overrides": { "materials": { "m": {
      "texture": { "file": "maps/h.pgm", "mapping": "spherical" },
      "bump": { "file": "maps/h.pgm", "mapping": "spherical" } } } } } ] })");
  ASSERT_EQ(s.cases.size(), 1u);
  const ojson& m = s.cases[0].scene_json["materials"]["m"];
  for (const std::string path : {m["texture"]["file"].get<std::string>(), m["bump"]["file"].get<std::string>()}) {
    EXPECT_TRUE(fs::path(path).is_absolute()) << path;
    EXPECT_TRUE(fs::equivalent(path, dir_ / "scenes" / "maps" / "h.pgm")) << path;
  }
}

TEST_F(Suite, ErrorsNameThePlace) {
  const std::string head = std::string(R"({ "format": "clshade-bench/1", )") + kLights + ", ";
  EXPECT_EQ(error_of(R"({ "format": "clshade-batch/1", "cases": [] })"),
            "/format: unknown format \"clshade-batch/1\"; expected \"clshade-bench/1\"");
  EXPECT_NE(error_of(head + R"("cases": [ { "name": "a", "scene": "nope.json" } ] })").find("/cases/0/scene: scene file not found"),
            std::string::npos);
  EXPECT_EQ(error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json", "lights": "three" } ] })"),
            "/cases/0/lights: no light set is named \"three\" in /light_sets");
  EXPECT_EQ(error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json", "variants": ["fast"] } ] })"),
            "/cases/0/variants/0: no variant is named \"fast\" in /variants");
  EXPECT_EQ(error_of(head + R"("variants": { "x": { "pow": "cube" } }, "cases": [] })").rfind("/variants/x/pow: unknown power method", 0), 0u);
  EXPECT_EQ(error_of(head + R"("variants": { "x": { "tile": 12 } }, "cases": [] })"),
            "/variants/x/tile: a tile side is 8, 16, 32 or 64");
  EXPECT_EQ(error_of(head + R"("variants": { "default": {} }, "cases": [] })"),
            "/variants/default: \"default\" is a reserved variant name");
  EXPECT_EQ(error_of(head + R"("variants": { "x": { "light_threshold": 2 } }, "cases": [] })").rfind("/variants/x/light_threshold: 2 is out of range", 0), 0u);
  EXPECT_EQ(error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json", "size": [0, 10] } ] })").rfind("/cases/0/size/0: 0 is out of range", 0), 0u);
  EXPECT_EQ(error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json", "colour": 1 } ] })").rfind("/cases/0/colour: unknown key", 0), 0u);
  // Two cases with one name would overwrite each other's rows.
  EXPECT_NE(error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json" }, { "name": "a", "scene": "scene.json" } ] })")
                .find("two cases are named \"a\""),
            std::string::npos);
  // A bad scene after the overrides is refused with the scene's own place.
  const std::string bad = error_of(head + R"("cases": [ { "name": "a", "scene": "scene.json",
      "overrides": { "materials": { "m": { "kd": -1 } } } } ] })");
  EXPECT_NE(bad.find("/cases/0"), std::string::npos) << bad;
  EXPECT_NE(bad.find("/materials/m/kd"), std::string::npos) << bad;
}

BenchRow row(const std::string& c, const std::string& v, double ms, double rmse) {
  BenchRow r;
  r.case_name = c;
  r.variant = v;
  r.renderer = "clshade";
  r.frame_ms = ms;
  r.has_error = true;
  r.all.rmse = rmse;
  return r;
}

TEST(BenchPareto, FrontPerCaseWithErrorTies) {
  std::vector<BenchRow> rows = {row("a", "default", 20, 3.000e-4), row("a", "slow_same", 40, 2.999e-4),
                                row("a", "fast_worse", 10, 1e-2), row("a", "slow_better", 30, 1e-4),
                                row("a", "dominated", 35, 2e-3), row("b", "only", 100, 1)};
  rows.push_back(row("a", "failed", 1, 0));
  rows.back().failure = "no device";
  mark_pareto(rows);
  auto front = [&](const std::string& v) {
    for (const auto& r : rows)
      if (r.variant == v) return r.pareto;
    return false;
  };
  EXPECT_TRUE(front("default"));
  EXPECT_FALSE(front("slow_same"));   // the same error (within 1 %), slower
  EXPECT_TRUE(front("fast_worse"));
  EXPECT_TRUE(front("slow_better"));
  EXPECT_FALSE(front("dominated"));
  EXPECT_TRUE(front("only"));         // case b has nothing to compete with
  EXPECT_FALSE(front("failed"));
}

TEST(BenchFits, LinearSeriesRecovered) {
  BenchResults r;
  for (int k = 1; k <= 4; ++k) {
    BenchCaseInfo c;
    c.name = "t" + std::to_string(k);
    c.group = "tri";
    c.series = "triangles";
    c.triangles = size_t(k) * 1000000;
    c.width = c.height = 10;
    r.cases.push_back(c);
    r.rows.push_back(row(c.name, "default", 5.0 + 20.0 * k, 1e-4));  // 5 ms + 20 ms per M
    r.rows.push_back(row(c.name, "other", 1000, 1e-4));              // not the default: ignored
  }
  const auto fits = fit_series(r);
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].points, 4u);
  EXPECT_NEAR(fits[0].intercept_ms, 5.0, 1e-9);
  EXPECT_NEAR(fits[0].slope_ms * 1e6, 20.0, 1e-9);
  EXPECT_NEAR(fits[0].r2, 1.0, 1e-12);
  const std::string md = results_markdown(r);
  EXPECT_NE(md.find("frame ≈ 5.00 ms + 20.000 ms per million triangles"), std::string::npos) << md;
  const std::string csv = results_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 8);
  EXPECT_NE(csv.find("t3,,,default,clshade,0,0,0,65.0000"), std::string::npos) << csv;
}


// Texture variants (issue 9): the texel format and every texture's filter;
// a case's reference_filter; bad names refused at their JSON path.
TEST_F(Suite, TextureVariantsAndReferenceFilter) {
  const BenchSuite s = parse(R"({ "format": "clshade-bench/1",
    "variants": { "f": { "texels": "float" }, "n": { "texture_filter": "nearest" } },
    "cases": [ { "name": "ball", "scene": "scene.json", "reference_filter": "area", "variants": ["f", "n"] } ] })");
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0].reference_filter, TextureFilter::Area);
  EXPECT_EQ(s.variant("f").texels, TexelFormat::Float);
  EXPECT_FALSE(s.variant("f").texture_filter.has_value());
  EXPECT_EQ(s.variant("n").texture_filter, TextureFilter::Nearest);
  EXPECT_EQ(error_of(R"({ "format": "clshade-bench/1", "variants": { "x": { "texels": "rgb9" } },
    "cases": [ { "name": "b", "scene": "scene.json" } ] })"),
            "/variants/x/texels: unknown texel format \"rgb9\"; expected float, half or srgb8");
  EXPECT_EQ(error_of(R"({ "format": "clshade-bench/1",
    "cases": [ { "name": "b", "scene": "scene.json", "reference_filter": "box" } ] })"),
            "/cases/0/reference_filter: unknown texture filter \"box\"; expected nearest, bilinear, trilinear or area");
}

}  // namespace
}  // namespace clshade
