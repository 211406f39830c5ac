// Scene loading (SPEC §9): defaults, every class of bad input, the built-in
// default scene and the shipped example scenes; plus the scene math in
// scene/scene.cpp (Transform::matrix, depth_cue_factor).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <chrono>
#include <sys/resource.h>
#include <fmt/format.h>

#include "base/errors.h"
#include "base/strict_json.h"
#include "scene/scene.h"
#include "scene/loader.h"

namespace clshade {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

const std::string kScenes = std::string(CLSHADE_SOURCE_DIR) + "/scenes";

// The smallest valid scene; tests change one thing in it.
json minimal() {
  return json::parse(R"({
    "camera": { "eye": [0, 0, 5], "target": [0, 0, 0] },
    "objects": [ { "mesh": { "primitive": "sphere" } } ]
  })");
}

Scene parse(const json& j, const std::string& base_dir = "") { return parse_scene(j.dump(2), "test.json", base_dir); }

// Runs `f`, expects an InputError whose message contains every piece.
template <class F>
void expect_input_error(F f, std::initializer_list<std::string> pieces) {
  try {
    f();
    ADD_FAILURE() << "no InputError; expected one mentioning " << *pieces.begin();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : pieces) EXPECT_NE(msg.find(p), std::string::npos) << "missing \"" << p << "\" in: " << msg;
  }
}

void expect_error(const json& j, std::initializer_list<std::string> pieces) {
  expect_input_error([&] { parse(j); }, pieces);
}
void expect_text_error(const std::string& text, std::initializer_list<std::string> pieces) {
  expect_input_error([&] { parse_scene(text, "bad.json", ""); }, pieces);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------
// Scene math

TEST(Transform, MatrixIsTranslateRotateScale) {
  Transform t;
  t.translate = {1, 2, 3};
  t.rotate_axis = {0, 0, 5};  // not unit: matrix() normalises it
  t.rotate_degrees = 90;
  t.scale = {2, 3, 4};
  const glm::dmat4 m = t.matrix();
  // x: scaled to (2,0,0), rotated to (0,2,0), translated to (1,4,3).
  const glm::dvec4 a = m * glm::dvec4(1, 0, 0, 1);
  EXPECT_NEAR(a.x, 1, 1e-12);
  EXPECT_NEAR(a.y, 4, 1e-12);
  EXPECT_NEAR(a.z, 3, 1e-12);
  // y: (0,3,0) -> (-3,0,0) -> (-2,2,3).
  const glm::dvec4 b = m * glm::dvec4(0, 1, 0, 1);
  EXPECT_NEAR(b.x, -2, 1e-12);
  EXPECT_NEAR(b.y, 2, 1e-12);
  EXPECT_NEAR(b.z, 3, 1e-12);
  // z: (0,0,4), unaffected by the rotation -> (1,2,7).
  const glm::dvec4 c = m * glm::dvec4(0, 0, 1, 1);
  EXPECT_NEAR(c.x, 1, 1e-12);
  EXPECT_NEAR(c.y, 2, 1e-12);
  EXPECT_NEAR(c.z, 7, 1e-12);
}

TEST(Transform, DefaultIsIdentityAndZeroAxisIsSafe) {
  EXPECT_EQ(Transform().matrix(), glm::dmat4(1.0));
  Transform t;
  t.rotate_axis = {0, 0, 0};
  t.rotate_degrees = 30;
  const glm::dmat4 m = t.matrix();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_FALSE(std::isnan(m[i][j]));
}

TEST(DepthCue, LinearBetweenFrontAndBack) {
  DepthCue d;
  d.front = 2;
  d.back = 6;
  d.s_front = 1;
  d.s_back = 0.2;
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 0.5), 1);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 2), 1);
  EXPECT_NEAR(depth_cue_factor(d, 4), 0.6, 1e-15);
  EXPECT_NEAR(depth_cue_factor(d, 3), 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 6), 0.2);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 100), 0.2);
}

TEST(DepthCue, EqualFrontAndBackIsAStep) {
  DepthCue d;
  d.front = d.back = 5;
  d.s_front = 0.9;
  d.s_back = 0.3;
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 4.999), 0.9);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 5), 0.9);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, std::nextafter(5.0, 6.0)), 0.3);
  EXPECT_DOUBLE_EQ(depth_cue_factor(d, 50), 0.3);
}

// ---------------------------------------------------------------------------
// The default scene and the shipped scenes

TEST(DefaultScene, IsTheChaptersGrid) {
  const Scene s = default_scene();
  EXPECT_EQ(s.path, "");
  ASSERT_EQ(s.objects.size(), 15u);
  const double ns[5] = {3, 5, 10, 27, 200};
  const double kss[3] = {0.1, 0.25, 0.5};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 5; ++col) {
      const Object& o = s.objects[row * 5 + col];
      const Material& m = s.materials.at(o.material);
      EXPECT_EQ(m.n, ns[col]) << row << "," << col;
      EXPECT_EQ(m.ks, kss[row]) << row << "," << col;
      EXPECT_EQ(m.ka, 0.1);
      EXPECT_EQ(m.kd, 0.45);
      EXPECT_EQ(m.Os, glm::dvec3(1));
      EXPECT_EQ(m.Od, s.materials[s.objects[0].material].Od);
      EXPECT_EQ(o.shading, Shading::Phong);
      const auto* p = std::get_if<Primitive>(&o.mesh);
      ASSERT_NE(p, nullptr);
      EXPECT_EQ(p->kind, "sphere");
      EXPECT_EQ(p->subdivisions, 4);
      EXPECT_EQ(o.transform.scale, glm::dvec3(1));
      // Columns left to right, rows top to bottom.
      if (col > 0) EXPECT_GT(o.transform.translate.x, s.objects[row * 5 + col - 1].transform.translate.x);
      if (row > 0) EXPECT_LT(o.transform.translate.y, s.objects[(row - 1) * 5 + col].transform.translate.y);
    }
  }
  EXPECT_EQ(s.ambient, glm::dvec3(1));
  EXPECT_EQ(s.image.background, glm::dvec3(0));
  ASSERT_EQ(s.lights.size(), 1u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.type, LightType::Point);
  EXPECT_EQ(l.intensity, glm::dvec3(1));
  EXPECT_FALSE(l.attenuates());
  // Up, left and in front of the grid.
  EXPECT_LT(l.position.x, 0);
  EXPECT_GT(l.position.y, 0);
  EXPECT_GT(l.position.z, 0);
}

TEST(DefaultScene, ShippedFileIsByteIdentical) {
  const std::string file = read_file(kScenes + "/default.json");
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file, std::string(default_scene_json()));
}

std::vector<std::string> shipped_scenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

long primitive_triangles(const Primitive& p) {
  if (p.kind == "sphere") return 20L << (2 * p.subdivisions);
  if (p.kind == "plane") return 2;
  if (p.kind == "cube") return 12;
  return 2L * p.segments * p.rings;  // uv_sphere (an upper bound), torus
}

TEST(ShippedScenes, AllParseAndStaySmall) {
  const auto files = shipped_scenes();
  EXPECT_GE(files.size(), 12u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    Scene s;
    ASSERT_NO_THROW(s = load_scene_file(f));
    EXPECT_EQ(s.path, f);
    EXPECT_FALSE(s.objects.empty());
    if (fs::path(f).filename() == "default.json") continue;
    EXPECT_LE(s.image.width, 640);
    EXPECT_LE(s.image.height, 480);
    long tris = 0;
    for (const auto& o : s.objects)
      if (const auto* p = std::get_if<Primitive>(&o.mesh)) tris += primitive_triangles(*p);
    EXPECT_LE(tris, 20000);
  }
}

// The features the example scenes promise to show, collected over all of them.
std::set<std::string> features(const Scene& s) {
  std::set<std::string> f;
  for (const auto& l : s.lights) {
    if (l.type == LightType::Point && l.attenuation == glm::dvec3(0, 0, 1)) f.insert("inverse_square");
    if (l.type == LightType::Point && l.attenuation == glm::dvec3(1, 0.1, 0.01)) f.insert("attenuation_quadratic");
    if (l.type == LightType::Directional) f.insert("directional");
    if (l.type == LightType::Spot && l.exponent != 1) f.insert("spot_exponent");
    if (l.type == LightType::Spot && l.cutoff) f.insert("spot_cutoff");
    if (l.type == LightType::Spot && l.flaps.any()) f.insert("spot_flaps");
  }
  std::set<std::tuple<double, double, double>> colours;
  for (const auto& l : s.lights) {
    const double peak = std::max({l.intensity.x, l.intensity.y, l.intensity.z});
    if (peak == 0) continue;
    const glm::dvec3 c = l.intensity / peak;
    colours.insert({c.x, c.y, c.z});
  }
  if (colours.size() >= 3) f.insert("coloured_lights");
  if (s.depth_cue) f.insert(s.depth_cue->front < s.depth_cue->back ? "cue_linear" : "cue_step");
  for (const auto& o : s.objects) {
    if (o.shading == Shading::Flat) f.insert("flat");
    if (o.shading == Shading::Phong) f.insert("phong");
    if (o.shading == Shading::Gouraud)
      f.insert(o.interpolation == Interpolation::Screen ? "gouraud_screen" : "gouraud_perspective");
    const auto* p = std::get_if<Primitive>(&o.mesh);
    if (o.cull == Cull::None && p && p->kind == "plane") f.insert("cull_none_plane");
    const Material& m = s.materials[o.material];
    f.insert(m.specular == SpecularModel::Blinn ? "blinn" : "phong_specular");
  }
  const char* mapping[] = {"clamp", "scale_pixel", "scale_image"};
  f.insert(mapping[int(s.image.mapping)]);
  if (s.image.encoding == Encoding::SRGB) f.insert("srgb");
  if (s.camera.projection == Projection::Orthographic) f.insert("orthographic");
  return f;
}

TEST(ShippedScenes, CoverEveryFeatureGroup) {
  std::set<std::string> seen;
  for (const auto& f : shipped_scenes()) {
    const auto more = features(load_scene_file(f));
    seen.insert(more.begin(), more.end());
  }
  for (const char* want :
       {"inverse_square", "attenuation_quadratic", "directional", "spot_exponent", "spot_cutoff", "spot_flaps",
        "coloured_lights", "cue_linear", "cue_step", "flat", "gouraud_perspective", "gouraud_screen", "phong",
        "phong_specular", "blinn", "clamp", "scale_pixel", "scale_image", "srgb", "orthographic",
        "cull_none_plane"})
    EXPECT_TRUE(seen.count(want)) << want;
}

// ---------------------------------------------------------------------------
// Defaults (SPEC §9)

TEST(Defaults, MinimalSceneGetsSpecDefaults) {
  const Scene s = parse(minimal());
  EXPECT_EQ(s.path, "test.json");
  EXPECT_EQ(s.ambient, glm::dvec3(0));
  EXPECT_EQ(s.image.background, glm::dvec3(0));
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  EXPECT_EQ(s.image.mapping, Mapping::Clamp);
  EXPECT_EQ(s.image.encoding, Encoding::Linear);
  EXPECT_EQ(s.image.max_layers, 16);
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.camera.fovy, 45);
  EXPECT_EQ(s.camera.near, 0.1);
  EXPECT_EQ(s.camera.far, 1000);
  EXPECT_EQ(s.camera.projection, Projection::Perspective);
  EXPECT_FALSE(s.depth_cue);
  EXPECT_TRUE(s.lights.empty());

  ASSERT_EQ(s.objects.size(), 1u);
  const Object& o = s.objects[0];
  EXPECT_EQ(o.shading, Shading::Phong);
  EXPECT_EQ(o.interpolation, Interpolation::Perspective);
  EXPECT_EQ(o.cull, Cull::Back);
  EXPECT_TRUE(o.casts_shadows);
  EXPECT_EQ(o.normals.weighting, NormalWeighting::Angle);
  EXPECT_EQ(o.normals.source, NormalSource::Computed);
  EXPECT_EQ(o.normals.crease_angle, 180);
  EXPECT_EQ(o.transform.matrix(), glm::dmat4(1.0));
  EXPECT_EQ(std::get<Primitive>(o.mesh).subdivisions, 3);

  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[o.material];
  EXPECT_EQ(m.name, "default");
  EXPECT_EQ(m.ka, 0);
  EXPECT_EQ(m.kd, 1);
  EXPECT_EQ(m.ks, 0);
  EXPECT_EQ(m.n, 1);
  EXPECT_EQ(m.Od, glm::dvec3(1));
  EXPECT_EQ(m.Os, glm::dvec3(1));
  EXPECT_EQ(m.Ot, glm::dvec3(1));
  EXPECT_EQ(m.kt, 0);
  EXPECT_EQ(m.specular, SpecularModel::Phong);
}

TEST(Defaults, DefaultMaterialIsAddedOnce) {
  json j = minimal();
  j["materials"] = {{"red", {{"Od", {1, 0, 0}}}}};
  j["objects"].push_back({{"mesh", {{"primitive", "cube"}}}});
  j["objects"].push_back({{"mesh", {{"primitive", "cube"}}}, {"material", "red"}});
  const Scene s = parse(j);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.objects[0].material, s.objects[1].material);
  EXPECT_EQ(s.materials[s.objects[0].material].name, "default");
  EXPECT_EQ(s.materials[s.objects[2].material].name, "red");
}

TEST(Defaults, AFileMaterialNamedDefaultIsUsed) {
  json j = minimal();
  j["materials"] = {{"default", {{"kd", 0.5}}}};
  const Scene s = parse(j);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[s.objects[0].material].kd, 0.5);
}

TEST(Defaults, LightsAndPrimitives) {
  json j = minimal();
  j["lights"] = json::array({
      {{"type", "point"}, {"position", {1, 2, 3}}},
      {{"type", "directional"}, {"direction", {0, 0, -4}}},
      {{"type", "spot"}, {"position", {0, 5, 0}}, {"direction", {0, -2, 0}}},
  });
  j["objects"] = json::array({
      {{"mesh", {{"primitive", "uv_sphere"}}}},
      {{"mesh", {{"primitive", "plane"}}}},
      {{"mesh", {{"primitive", "cube"}}}},
      {{"mesh", {{"primitive", "torus"}}}},
  });
  const Scene s = parse(j);
  EXPECT_EQ(s.lights[0].intensity, glm::dvec3(1));
  EXPECT_EQ(s.lights[0].attenuation, glm::dvec3(1, 0, 0));
  EXPECT_EQ(s.lights[0].position, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.lights[1].direction, glm::dvec3(0, 0, -1));  // normalised
  EXPECT_EQ(s.lights[2].direction, glm::dvec3(0, -1, 0));
  EXPECT_EQ(s.lights[2].exponent, 1);
  EXPECT_FALSE(s.lights[2].cutoff);
  EXPECT_FALSE(s.lights[2].flaps.any());
  EXPECT_FALSE(s.lights[2].shadows);
  const auto prim = [&](int i) { return std::get<Primitive>(s.objects[i].mesh); };
  EXPECT_EQ(prim(0).kind, "uv_sphere");
  EXPECT_EQ(prim(0).segments, 32);
  EXPECT_EQ(prim(0).rings, 16);
  EXPECT_EQ(prim(1).size, 1);
  EXPECT_EQ(prim(2).size, 1);
  EXPECT_EQ(prim(3).major_radius, 1);
  EXPECT_EQ(prim(3).minor_radius, 0.25);
  EXPECT_EQ(prim(3).segments, 32);
  EXPECT_EQ(prim(3).rings, 16);
}

// ---------------------------------------------------------------------------
// Values that are read and stored

TEST(Reading, EverySupportedKey) {
  const std::string text = R"({
    "format": "clshade-scene/1",
    "description": "all keys",
    "image": { "width": 320, "height": 200, "background": [0.1, 0.2, 0.3],
               "mapping": "scale_image", "encoding": "srgb", "max_layers": 4 },
    "camera": { "eye": [1, 2, 3], "target": [0, 0, 0], "up": [0, 0, 1],
                "projection": "orthographic", "height": 7, "near": 0.5, "far": 20 },
    "ambient": [0.2, 0.2, 0.2],
    "depth_cue": { "front": 1, "back": 9, "s_front": 0.9, "s_back": 0.1, "color": [0.5, 0.5, 0.5] },
    "lights": [
      { "type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "intensity": [1, 0.5, 0.25],
        "attenuation": [1, 0.1, 0.01], "exponent": 8, "cutoff": 30,
        "flaps": { "x": [-1, 1], "z": [-2, 0.5] }, "shadows": false, "shadow_method": "zfail" }
    ],
    "materials": {
      "m": { "ka": 0.1, "kd": 0.4, "ks": 0.5, "n": 27, "Od": [0.8, 0.1, 0.1], "Os": [1, 1, 0.5],
             "specular": "blinn", "kt": 0, "Ot": [0.5, 0.5, 1], "transparency": "filtered" }
    },
    "objects": [
      { "mesh": "meshes/bunny.off", "material": "m", "shading": "gouraud", "interpolation": "screen",
        "normals": { "weighting": "area", "source": "file", "crease_angle": 30 }, "cull": "none",
        "casts_shadows": false,
        "transform": { "translate": [1, 2, 3], "rotate": [0, 2, 0, 30], "scale": [1, 2, 3] } },
      { "mesh": { "primitive": "torus", "major_radius": 2, "minor_radius": 0.5, "segments": 12, "rings": 6 },
        "transform": { "scale": 2 } }
    ]
  })";
  const Scene s = parse_scene(text, "all.json", "/data/scenes");
  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.mapping, Mapping::ScaleImage);
  EXPECT_EQ(s.image.encoding, Encoding::SRGB);
  EXPECT_EQ(s.image.max_layers, 4);
  EXPECT_EQ(s.image.background, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.camera.projection, Projection::Orthographic);
  EXPECT_EQ(s.camera.height, 7);
  EXPECT_EQ(s.camera.up, glm::dvec3(0, 0, 1));
  ASSERT_TRUE(s.depth_cue);
  EXPECT_EQ(s.depth_cue->s_back, 0.1);
  EXPECT_EQ(s.depth_cue->color, glm::dvec3(0.5));
  const Light& l = s.lights.at(0);
  EXPECT_EQ(l.type, LightType::Spot);
  EXPECT_EQ(l.exponent, 8);
  EXPECT_EQ(l.cutoff.value_or(-1), 30);
  EXPECT_TRUE(l.flaps.has[0] && !l.flaps.has[1] && l.flaps.has[2]);
  EXPECT_EQ(l.flaps.lo[2], -2);
  EXPECT_EQ(l.flaps.hi[2], 0.5);
  EXPECT_EQ(l.shadow_method, ShadowMethod::ZFail);
  EXPECT_TRUE(l.attenuates());
  const Material& m = s.materials.at(0);
  EXPECT_EQ(m.name, "m");
  EXPECT_EQ(m.specular, SpecularModel::Blinn);
  EXPECT_EQ(m.transparency, TransparencyMode::Filtered);
  EXPECT_EQ(m.Ot, glm::dvec3(0.5, 0.5, 1));
  const Object& o = s.objects.at(0);
  EXPECT_EQ(std::get<MeshFile>(o.mesh).path, "/data/scenes/meshes/bunny.off");
  EXPECT_EQ(o.shading, Shading::Gouraud);
  EXPECT_EQ(o.interpolation, Interpolation::Screen);
  EXPECT_EQ(o.normals.weighting, NormalWeighting::Area);
  EXPECT_EQ(o.normals.source, NormalSource::File);
  EXPECT_EQ(o.normals.crease_angle, 30);
  EXPECT_EQ(o.cull, Cull::None);
  EXPECT_FALSE(o.casts_shadows);
  EXPECT_EQ(o.transform.rotate_axis, glm::dvec3(0, 1, 0));
  EXPECT_EQ(o.transform.rotate_degrees, 30);
  EXPECT_EQ(o.transform.scale, glm::dvec3(1, 2, 3));
  EXPECT_EQ(s.objects.at(1).transform.scale, glm::dvec3(2));
  EXPECT_EQ(std::get<Primitive>(s.objects.at(1).mesh).rings, 6);
}

TEST(Reading, MeshPathsResolveAgainstTheSceneFolder) {
  json j = minimal();
  j["objects"] = json::array({{{"mesh", "meshes/a.obj"}}, {{"mesh", "/abs/b.ply"}}, {{"mesh", "../c.stl"}}});
  const Scene s = parse(j, "/x/scenes");
  EXPECT_EQ(std::get<MeshFile>(s.objects[0].mesh).path, "/x/scenes/meshes/a.obj");
  EXPECT_EQ(std::get<MeshFile>(s.objects[1].mesh).path, "/abs/b.ply");
  EXPECT_EQ(std::get<MeshFile>(s.objects[2].mesh).path, "/x/c.stl");
  const Scene rel = parse(j, "");
  EXPECT_EQ(std::get<MeshFile>(rel.objects[0].mesh).path, "meshes/a.obj");
}

TEST(Reading, LoadSceneFileUsesItsFolder) {
  const fs::path dir = fs::temp_directory_path() / "clshade_scene_loader_test";
  fs::create_directories(dir);
  const fs::path file = dir / "s.json";
  json j = minimal();
  j["objects"][0]["mesh"] = "m.off";
  std::ofstream(file) << j.dump();
  const Scene s = load_scene_file(file.string());
  EXPECT_EQ(s.path, file.string());
  EXPECT_EQ(s.base_dir, dir.string());
  EXPECT_EQ(std::get<MeshFile>(s.objects[0].mesh).path, (dir / "m.off").string());
  fs::remove_all(dir);
}

TEST(Reading, IntegralFloatsCountAsIntegers) {
  json j = minimal();
  j["image"] = {{"width", 320.0}};
  EXPECT_EQ(parse(j).image.width, 320);
}

// ---------------------------------------------------------------------------
// Bad input: every error names the file, the place and the problem

TEST(BadInput, MalformedJsonGivesLineAndColumn) {
  expect_text_error("{\n  \"camera\": ,\n}", {"bad.json", "line 2, column 13", "unexpected ','"});
  expect_text_error("{", {"bad.json", "line 1, column 2", "end of input"});
  expect_text_error("", {"bad.json", "line 1, column 1"});
  expect_text_error("{\"a\": 1}\n{}", {"bad.json", "line 2, column 1", "end of input"});
  expect_text_error("{\n\t\"camera\": {\"eye\": [0, 0, 5],, }\n}", {"line 2, column 30"});
}

TEST(BadInput, NonFiniteNumbers) {
  expect_text_error("{\"camera\": {\"eye\": [0, 0, 1e999]}}", {"bad.json", "line 1, column 27", "finite"});
  expect_text_error("{\"ambient\": [NaN, 0, 0]}", {"bad.json", "line 1, column 14"});
  expect_text_error("{\"ambient\": [-Infinity, 0, 0]}", {"bad.json", "line 1, column"});
}

// Issue 13: 100 000 nested "[" once took 27 s and 9.9 GB before the refusal.
// The one JSON reader (scenes, manifests, bench suites) stops at the 65th
// open container, where its bracket is, before anything grows.
TEST(BadInput, NestingDeeperThanTheLimitIsRefusedAtOnce) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  auto peak_kb = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return long(u.ru_maxrss);
  };
  const long peak_before = peak_kb();
  const auto start = std::chrono::steady_clock::now();
  expect_text_error(deep, {"bad.json", "line 1, column 65", "nesting deeper than 64"});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.25);                      // microseconds in practice; the old loader needed 27 s
  EXPECT_LT(peak_kb() - peak_before, 4 * 1024);  // the old one 9.9 GB
  // Objects count as arrays do, and the place is the bracket's line and column.
  std::string objects = "{\n  \"description\": ";
  for (int i = 0; i < 70; ++i) objects += "{\"a\": ";
  expect_text_error(objects, {"bad.json", fmt::format("line 2, column {}", 18 + 6 * 63), "nesting"});
  // 64 levels are allowed, by every reader.
  const std::string limit = std::string(kJsonMaxDepth, '[') + std::string(kJsonMaxDepth, ']');
  EXPECT_NO_THROW(parse_strict_json(limit, "limit.json"));
  expect_input_error([&] { parse_strict_json("[" + limit + "]", "over.json"); },
                     {"over.json", "line 1, column 65", "nesting deeper than 64"});
}

// The reader keeps the file's order (a manifest's sweep values, a bench suite's
// cases); the scene's materials are numbered in key order whatever the file's.
TEST(Parse, MaterialsInKeyOrderWhateverTheFileOrder) {
  const std::string text = R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]},
    "materials": {"zinc": {"kd": 0.1}, "brass": {"kd": 0.2}, "copper": {"kd": 0.3}},
    "objects": [{"mesh": {"primitive": "sphere"}, "material": "zinc"}]})";
  const Scene s = parse_scene(text, "order.json", "");
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[0].name, "brass");
  EXPECT_EQ(s.materials[1].name, "copper");
  EXPECT_EQ(s.materials[2].name, "zinc");
  EXPECT_EQ(s.objects[0].material, 2);
  const ojson doc = parse_strict_json(R"({"b": 1, "a": 2})", "o.json");
  EXPECT_EQ(doc.begin().key(), "b");
}

TEST(BadInput, DuplicateKey) {
  expect_text_error(R"({"camera": {"eye": [0,0,5], "target": [0,0,0], "eye": [1,1,1]}})",
                    {"bad.json", "/camera/eye", "duplicate"});
}

TEST(BadInput, UnknownKeysWithHints) {
  json j = minimal();
  j["objcts"] = json::array();
  expect_error(j, {"test.json", "/objcts", "unknown key", "did you mean \"objects\""});

  j = minimal();
  j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}},
                             {{"type", "point"}, {"positon", {0, 1, 0}}}});
  expect_error(j, {"/lights/1/positon", "unknown key", "did you mean \"position\""});

  j = minimal();
  j["objects"][0]["transform"] = {{"scael", 2}};
  expect_error(j, {"/objects/0/transform/scael", "did you mean \"scale\""});

  j = minimal();
  j["objects"][0]["mesh"]["subdivision"] = 2;
  expect_error(j, {"/objects/0/mesh/subdivision", "did you mean \"subdivisions\""});

  j = minimal();
  j["image"] = {{"widht", 10}};
  expect_error(j, {"/image/widht", "did you mean \"width\""});

  j = minimal();
  j["camera"]["fov"] = 30;
  expect_error(j, {"/camera/fov", "did you mean \"fovy\""});

  j = minimal();
  j["materials"] = {{"m", {{"od", {1, 1, 1}}}}};
  expect_error(j, {"/materials/m/od", "did you mean \"Od\""});

  j = minimal();
  j["depth_cue"] = {{"front", 1}, {"back", 2}, {"colour", {0, 0, 0}}};
  expect_error(j, {"/depth_cue/colour", "did you mean \"color\""});

  j = minimal();
  j["objects"][0]["normals"] = {{"crease", 30}};
  expect_error(j, {"/objects/0/normals/crease", "unknown key", "expected one of"});

  j = minimal();
  j["lights"] = json::array({{{"type", "spot"}, {"position", {0, 1, 0}}, {"direction", {0, -1, 0}},
                              {"flaps", {{"w", {0, 1}}}}}});
  expect_error(j, {"/lights/0/flaps/w", "unknown key"});

  j = minimal();
  j["banana"] = 1;  // nothing close: the allowed keys are listed instead
  expect_error(j, {"/banana", "unknown key", "objects"});
}

TEST(BadInput, UnknownEnumerationValues) {
  json j = minimal();
  j["objects"][0]["shading"] = "gourad";
  expect_error(j, {"/objects/0/shading", "unknown value \"gourad\"", "did you mean \"gouraud\""});
  j = minimal();
  j["image"] = {{"mapping", "scale"}};
  expect_error(j, {"/image/mapping", "unknown value"});
  j = minimal();
  j["objects"][0]["mesh"] = {{"primitive", "cone"}};
  expect_error(j, {"/objects/0/mesh/primitive", "cone"});
  j = minimal();
  j["lights"] = json::array({{{"type", "area"}}});
  expect_error(j, {"/lights/0/type", "area", "point"});
  for (const char* key : {"cull", "interpolation"}) {
    j = minimal();
    j["objects"][0][key] = "front";
    expect_error(j, {std::string("/objects/0/") + key, "unknown value"});
  }
}

TEST(BadInput, WrongTypes) {
  json j = minimal();
  j["image"] = {{"width", "640"}};
  expect_error(j, {"/image/width", "expected an integer", "string"});
  j = minimal();
  j["camera"]["eye"] = {0, 5};
  expect_error(j, {"/camera/eye", "3 numbers", "got 2"});
  j = minimal();
  j["ambient"] = 1;
  expect_error(j, {"/ambient", "3 numbers"});
  j = minimal();
  j["ambient"] = {1, "a", 1};
  expect_error(j, {"/ambient/1", "expected a number"});
  j = minimal();
  j["objects"][0]["shading"] = 3;
  expect_error(j, {"/objects/0/shading", "expected a string"});
  j = minimal();
  j["objects"][0]["casts_shadows"] = "yes";
  expect_error(j, {"/objects/0/casts_shadows", "true or false"});
  j = minimal();
  j["objects"] = {{"mesh", 1}};
  expect_error(j, {"/objects", "array"});
  j = minimal();
  j["objects"][0]["mesh"] = 7;
  expect_error(j, {"/objects/0/mesh", "primitive"});
  j = minimal();
  j["materials"] = json::array();
  expect_error(j, {"/materials", "expected an object"});
  expect_text_error("[1, 2]", {"bad.json", "top level", "expected an object"});
  j = minimal();
  j["objects"][0]["transform"] = {{"rotate", {0, 1, 0}}};
  expect_error(j, {"/objects/0/transform/rotate", "4 numbers"});
}

TEST(BadInput, OutOfRange) {
  const auto with = [](const std::string& ptr, json v) {
    json j = minimal();
    j[json::json_pointer(ptr)] = std::move(v);
    return j;
  };
  expect_error(with("/image/width", 0), {"/image/width", "[1, 16384]"});
  expect_error(with("/image/height", 16385), {"/image/height", "[1, 16384]"});
  expect_error(with("/image/width", 2.5), {"/image/width", "integer"});
  expect_error(with("/image/max_layers", 0), {"/image/max_layers", "[1, 64]"});
  expect_error(with("/image/max_layers", 65), {"/image/max_layers", "[1, 64]"});
  expect_error(with("/image/max_layers", 256), {"/image/max_layers", "[1, 64]"});
  expect_error(with("/image/max_layers", 8.5), {"/image/max_layers", "integer"});
  expect_error(with("/image/background", {0, -0.1, 0}), {"/image/background", ">= 0"});
  expect_error(with("/ambient", {-1, 0, 0}), {"/ambient", ">= 0"});
  expect_error(with("/camera/fovy", 180), {"/camera/fovy", "(0, 180)"});
  expect_error(with("/camera/fovy", 0), {"/camera/fovy"});
  expect_error(with("/camera/near", 0), {"/camera/near", "> 0"});
  expect_error(with("/camera/far", 0.05), {"/camera/far", "near"});
  expect_error(with("/camera/target", {0, 0, 5}), {"/camera/target", "differ from eye"});
  expect_error(with("/camera/up", {0, 0, 2}), {"/camera/up", "parallel"});
  expect_error(with("/camera/up", {0, 0, 0}), {"/camera/up", "zero"});
  expect_error(with("/materials", {{"m", {{"ks", -0.5}}}}), {"/materials/m/ks", ">= 0"});
  expect_error(with("/materials", {{"m", {{"n", -1}}}}), {"/materials/m/n", ">= 0"});
  expect_error(with("/materials", {{"m", {{"kt", 1.5}}}}), {"/materials/m/kt", "[0, 1]"});
  expect_error(with("/materials", {{"m", {{"Od", {1, -1, 1}}}}}), {"/materials/m/Od", ">= 0"});
  expect_error(with("/objects/0/mesh/subdivisions", 9), {"/objects/0/mesh/subdivisions", "[0, 8]"});
  expect_error(with("/objects/0/mesh", {{"primitive", "plane"}, {"size", 0}}), {"/objects/0/mesh/size", "> 0"});
  expect_error(with("/objects/0/mesh", {{"primitive", "uv_sphere"}, {"rings", 1}}), {"/objects/0/mesh/rings"});
  expect_error(with("/objects/0/mesh", {{"primitive", "torus"}, {"minor_radius", 1}}),
               {"/objects/0/mesh/minor_radius", "major_radius"});
  expect_error(with("/objects/0/normals", {{"crease_angle", 181}}), {"/objects/0/normals/crease_angle", "[0, 180]"});
  expect_error(with("/objects/0/transform", {{"scale", 0}}), {"/objects/0/transform/scale", "> 0"});
  expect_error(with("/objects/0/transform", {{"scale", {1, -1, 1}}}), {"/objects/0/transform/scale", "> 0"});
  expect_error(with("/objects/0/transform", {{"rotate", {0, 0, 0, 10}}}), {"/objects/0/transform/rotate", "zero"});
  expect_error(with("/depth_cue", {{"front", 5}, {"back", 2}}), {"/depth_cue/back", "front"});
  expect_error(with("/depth_cue", {{"front", 1}, {"back", 2}, {"s_front", 2}}), {"/depth_cue/s_front", "[0, 1]"});
  expect_error(with("/depth_cue", {{"front", 1}, {"back", 2}, {"color", {0, 0, -1}}}), {"/depth_cue/color"});

  const auto light = [&](json l) { return with("/lights", json::array({std::move(l)})); };
  const json spot = {{"type", "spot"}, {"position", {0, 1, 0}}, {"direction", {0, -1, 0}}};
  const auto spot_with = [&](const char* key, json v) {
    json l = spot;
    l[key] = std::move(v);
    return light(l);
  };
  expect_error(spot_with("cutoff", 181), {"/lights/0/cutoff", "[0, 180]"});
  expect_error(spot_with("exponent", -1), {"/lights/0/exponent", ">= 0"});
  expect_error(spot_with("intensity", {1, -1, 1}), {"/lights/0/intensity", ">= 0"});
  expect_error(spot_with("attenuation", {0, 0, 0}), {"/lights/0/attenuation", "zero"});
  expect_error(spot_with("attenuation", {1, -0.1, 0}), {"/lights/0/attenuation", ">= 0"});
  expect_error(spot_with("direction", {0, 0, 0}), {"/lights/0/direction", "zero"});
  expect_error(spot_with("flaps", {{"x", {2, 1}}}), {"/lights/0/flaps/x", "lo <= hi"});
  expect_error(spot_with("flaps", {{"y", {1}}}), {"/lights/0/flaps/y", "2 numbers"});
}

TEST(BadInput, MissingRequiredKeys) {
  json j = minimal();
  j.erase("camera");
  expect_error(j, {"test.json", "/camera", "missing required key \"camera\""});
  j = minimal();
  j["camera"].erase("eye");
  expect_error(j, {"/camera/eye", "missing required key"});
  j = minimal();
  j["camera"].erase("target");
  expect_error(j, {"/camera/target", "missing"});
  j = minimal();
  j["camera"]["projection"] = "orthographic";
  expect_error(j, {"/camera/height", "missing"});
  j = minimal();
  j.erase("objects");
  expect_error(j, {"/objects", "missing"});
  j = minimal();
  j["objects"][0].erase("mesh");
  expect_error(j, {"/objects/0/mesh", "missing"});
  j = minimal();
  j["objects"][0]["mesh"] = json::object();
  expect_error(j, {"/objects/0/mesh/primitive", "missing"});
  j = minimal();
  j["lights"] = json::array({{{"type", "point"}}});
  expect_error(j, {"/lights/0/position", "missing"});
  j["lights"] = json::array({{{"type", "directional"}}});
  expect_error(j, {"/lights/0/direction", "missing"});
  j["lights"] = json::array({{{"type", "spot"}, {"position", {0, 1, 0}}}});
  expect_error(j, {"/lights/0/direction", "missing"});
  j["lights"] = json::array({{{"position", {0, 1, 0}}}});
  expect_error(j, {"/lights/0/type", "missing"});
  j = minimal();
  j["depth_cue"] = {{"front", 1}};
  expect_error(j, {"/depth_cue/back", "missing"});
}

TEST(BadInput, KeysForTheWrongKind) {
  json j = minimal();
  for (const char* key : {"cutoff", "exponent"}) {
    j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}, {key, 10}}});
    expect_error(j, {std::string("/lights/0/") + key, "only to spot"});
  }
  j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}, {"flaps", json::object()}}});
  expect_error(j, {"/lights/0/flaps", "only to spot"});
  j["lights"] = json::array({{{"type", "directional"}, {"direction", {0, -1, 0}}, {"attenuation", {0, 0, 1}}}});
  expect_error(j, {"/lights/0/attenuation", "only to point and spot"});
  j["lights"] = json::array({{{"type", "directional"}, {"direction", {0, -1, 0}}, {"position", {0, 1, 0}}}});
  expect_error(j, {"/lights/0/position", "only to point and spot"});
  j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}, {"direction", {0, -1, 0}}}});
  expect_error(j, {"/lights/0/direction", "only to directional and spot"});
  j = minimal();
  j["camera"]["height"] = 3;
  expect_error(j, {"/camera/height", "orthographic"});
  j["camera"]["projection"] = "orthographic";
  j["camera"]["fovy"] = 30;
  expect_error(j, {"/camera/fovy", "perspective"});
  j = minimal();
  j["objects"][0]["normals"] = {{"source", "file"}};
  expect_error(j, {"/objects/0/normals/source", "mesh file"});
  j = minimal();
  j["objects"][0]["mesh"] = {{"primitive", "plane"}, {"subdivisions", 2}};
  expect_error(j, {"/objects/0/mesh/subdivisions", "unknown key"});
}

TEST(BadInput, UnknownMaterial) {
  json j = minimal();
  j["materials"] = {{"red", json::object()}, {"green", json::object()}};
  j["objects"][0]["material"] = "rde";
  expect_error(j, {"test.json", "/objects/0/material", "unknown material \"rde\"", "did you mean \"red\""});
  j["objects"][0]["material"] = "purple";
  expect_error(j, {"/objects/0/material", "unknown material", "green, red"});
  j.erase("materials");
  expect_error(j, {"/objects/0/material", "unknown material", "defines no materials"});
}

TEST(BadInput, EmptyObjects) {
  json j = minimal();
  j["objects"] = json::array();
  expect_error(j, {"test.json", "/objects", "no objects"});
}

TEST(BadInput, WrongFormat) {
  json j = minimal();
  j["format"] = "clshade-scene/2";
  expect_error(j, {"/format", "unsupported format", "clshade-scene/1"});
  j["format"] = "clshade-scene/1";
  EXPECT_NO_THROW(parse(j));
}

TEST(BadInput, AcceptedForLater) {
  json j = minimal();
  // What is accepted and stored for later.
  j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}, {"shadows", false}}});
  j["lights"][0]["shadow_method"] = "zpass";
  j["materials"] = {{"m", {{"Ot", {1, 0.5, 0}}, {"transparency", "screen_door"}, {"kt", 0}}}};
  j["objects"][0]["material"] = "m";
  j["objects"][0]["casts_shadows"] = false;
  const Scene s = parse(j);
  EXPECT_EQ(s.lights[0].shadow_method, ShadowMethod::ZPass);
  EXPECT_EQ(s.materials[0].transparency, TransparencyMode::ScreenDoor);
  EXPECT_FALSE(s.objects[0].casts_shadows);
}

// object.displacement (SPEC §6, coordinates as in §5).
TEST(SceneLoader, DisplacementKeys) {
  json j = minimal();
  j["objects"][0]["displacement"] = {{"file", "textures/h.png"}};
  Scene s = parse(j, "/scenes/here");
  ASSERT_TRUE(s.objects[0].displacement);
  const Displacement& d = *s.objects[0].displacement;
  EXPECT_EQ(d.file, "/scenes/here/textures/h.png");  // resolved against the scene's folder
  EXPECT_EQ(d.scale, 1);
  EXPECT_EQ(d.subdivide, 0);
  EXPECT_EQ(d.wrap, Wrap::Repeat);
  EXPECT_EQ(d.coordinates.mapping, UvMapping::Uv);
  EXPECT_EQ(d.coordinates.axis, PlanarAxis::Auto);
  EXPECT_EQ(d.coordinates.scale_uv, glm::dvec2(1, 1));
  EXPECT_EQ(d.coordinates.offset, glm::dvec2(0, 0));
  EXPECT_FALSE(parse(minimal()).objects[0].displacement);

  j["objects"][0]["displacement"] = {{"file", "/abs/h.exr"}, {"scale", -0.25}, {"subdivide", 8},
                                     {"mapping", "planar"}, {"axis", "x"}, {"wrap", "mirror"},
                                     {"scale_uv", {2, 3}}, {"offset", {0.5, -1}}};
  s = parse(j, "/scenes/here");
  const Displacement& e = *s.objects[0].displacement;
  EXPECT_EQ(e.file, "/abs/h.exr");
  EXPECT_EQ(e.scale, -0.25);
  EXPECT_EQ(e.subdivide, 8);
  EXPECT_EQ(e.wrap, Wrap::Mirror);
  EXPECT_EQ(e.coordinates.mapping, UvMapping::Planar);
  EXPECT_EQ(e.coordinates.axis, PlanarAxis::X);
  EXPECT_EQ(e.coordinates.scale_uv, glm::dvec2(2, 3));
  EXPECT_EQ(e.coordinates.offset, glm::dvec2(0.5, -1));
  for (const auto& [name, mapping] : std::vector<std::pair<std::string, UvMapping>>{
           {"uv", UvMapping::Uv}, {"cylindrical", UvMapping::Cylindrical}, {"spherical", UvMapping::Spherical}}) {
    json k = minimal();
    k["objects"][0]["displacement"] = {{"file", "h.png"}, {"mapping", name}};
    EXPECT_EQ(parse(k).objects[0].displacement->coordinates.mapping, mapping) << name;
  }
}

TEST(BadInput, DisplacementKeys) {
  const auto with = [](json d) {
    json j = minimal();
    j["objects"][0]["displacement"] = std::move(d);
    return j;
  };
  const std::string at = "/objects/0/displacement";
  expect_error(with(json::object()), {"test.json", at + "/file", "missing"});
  expect_error(with({{"file", ""}}), {at + "/file", "path is empty"});
  expect_error(with({{"file", 3}}), {at + "/file", "string"});
  expect_error(with({{"file", "h.png"}, {"scael", 1}}), {at + "/scael", "did you mean \"scale\""});
  expect_error(with({{"file", "h.png"}, {"subdivde", 1}}), {at + "/subdivde", "did you mean \"subdivide\""});
  expect_error(with({{"file", "h.png"}, {"subdivisions", 1}}), {at + "/subdivisions", "unknown key", "subdivide"});
  expect_error(with({{"file", "h.png"}, {"colorspace", "linear"}}), {at + "/colorspace", "unknown key"});
  expect_error(with({{"file", "h.png"}, {"subdivide", 9}}), {at + "/subdivide", "out of range [0, 8]"});
  expect_error(with({{"file", "h.png"}, {"subdivide", -1}}), {at + "/subdivide", "out of range"});
  expect_error(with({{"file", "h.png"}, {"subdivide", 1.5}}), {at + "/subdivide", "integer"});
  expect_error(with({{"file", "h.png"}, {"scale", "big"}}), {at + "/scale", "number"});
  expect_error(with({{"file", "h.png"}, {"mapping", "sphere"}}), {at + "/mapping", "spherical"});
  expect_error(with({{"file", "h.png"}, {"wrap", "mirrored"}}), {at + "/wrap", "mirror"});
  expect_error(with({{"file", "h.png"}, {"mapping", "planar"}, {"axis", "w"}}), {at + "/axis", "expected one of"});
  expect_error(with({{"file", "h.png"}, {"axis", "z"}}), {at + "/axis", "applies only to", "planar"});
  expect_error(with({{"file", "h.png"}, {"mapping", "spherical"}, {"axis", "z"}}), {at + "/axis", "planar"});
  expect_error(with({{"file", "h.png"}, {"scale_uv", {1, 2, 3}}}), {at + "/scale_uv", "2 numbers"});
  expect_error(with({{"file", "h.png"}, {"offset", 1}}), {at + "/offset", "2 numbers"});
  expect_error(with("h.png"), {at, "expected an object"});
}

// SPEC §8: kt, Ot, transparency, max_layers, and the defaults a transparent
// material gives the objects that use it.
TEST(SceneLoader, TransparencyKeys) {
  json j = minimal();
  j["image"] = {{"max_layers", 64}};
  j["materials"] = {{"glass", {{"kt", 0.5}, {"Ot", {0.2, 0.4, 1}}, {"transparency", "filtered"}}},
                    {"door", {{"kt", 0.25}, {"transparency", "screen_door"}}},
                    {"clear", {{"kt", 1}}},
                    {"solid", {{"kt", 0}}}};
  j["objects"] = json::array();
  for (const char* m : {"glass", "door", "clear", "solid"})
    j["objects"].push_back({{"mesh", {{"primitive", "sphere"}}}, {"material", m}});
  j["objects"].push_back({{"mesh", {{"primitive", "sphere"}}}, {"material", "glass"}, {"cull", "back"},
                          {"casts_shadows", true}});
  j["objects"].push_back({{"mesh", {{"primitive", "sphere"}}}, {"material", "solid"}, {"cull", "none"},
                          {"casts_shadows", false}});
  const Scene s = parse(j);
  EXPECT_EQ(s.image.max_layers, 64);
  // Materials in key order: clear, door, glass, solid.
  ASSERT_EQ(s.materials.size(), 4u);
  const Material& clear = s.materials[0];
  const Material& door = s.materials[1];
  const Material& glass = s.materials[2];
  const Material& solid = s.materials[3];
  EXPECT_EQ(glass.kt, 0.5);
  EXPECT_EQ(glass.Ot, glm::dvec3(0.2, 0.4, 1));
  EXPECT_EQ(glass.transparency, TransparencyMode::Filtered);
  EXPECT_EQ(door.transparency, TransparencyMode::ScreenDoor);
  EXPECT_EQ(clear.kt, 1);
  EXPECT_EQ(clear.transparency, TransparencyMode::Interpolated);  // the default
  EXPECT_EQ(clear.Ot, glm::dvec3(1));                              // the default
  EXPECT_TRUE(is_transparent(glass) && is_transparent(door) && is_transparent(clear));
  EXPECT_FALSE(is_transparent(solid));
  EXPECT_TRUE(makes_layers(glass) && makes_layers(clear));
  EXPECT_FALSE(makes_layers(door) || makes_layers(solid));
  // Transparent (screen door too): cull none, no shadows cast; opaque: back, true.
  for (int k : {0, 1, 2}) {
    EXPECT_EQ(s.objects[size_t(k)].cull, Cull::None) << k;
    EXPECT_FALSE(s.objects[size_t(k)].casts_shadows) << k;
  }
  EXPECT_EQ(s.objects[3].cull, Cull::Back);
  EXPECT_TRUE(s.objects[3].casts_shadows);
  // Explicit keys win either way.
  EXPECT_EQ(s.objects[4].cull, Cull::Back);
  EXPECT_TRUE(s.objects[4].casts_shadows);
  EXPECT_EQ(s.objects[5].cull, Cull::None);
  EXPECT_FALSE(s.objects[5].casts_shadows);
  EXPECT_TRUE(has_transparency(s));
  EXPECT_TRUE(has_layers(s));

  // A screen-door material alone: transparency but no layers.
  json d = minimal();
  d["materials"] = {{"door", {{"kt", 0.5}, {"transparency", "screen_door"}}}};
  d["objects"][0]["material"] = "door";
  const Scene sd = parse(d);
  EXPECT_TRUE(has_transparency(sd));
  EXPECT_FALSE(has_layers(sd));
  // An unused transparent material changes nothing.
  json u = minimal();
  u["materials"] = {{"glass", {{"kt", 0.5}}}};
  EXPECT_FALSE(has_transparency(parse(u)));
  EXPECT_EQ(parse(u).objects[0].cull, Cull::Back);

  // Refusals: kt out of [0, 1], NaN-free numbers, an unknown mode, Ot's shape.
  const auto material_with = [](const char* key, json v) {
    json m = minimal();
    m["materials"] = {{"m", {{key, std::move(v)}}}};
    return m;
  };
  expect_error(material_with("kt", -0.01), {"/materials/m/kt", "[0, 1]"});
  expect_error(material_with("kt", 1.01), {"/materials/m/kt", "[0, 1]"});
  expect_error(material_with("kt", "half"), {"/materials/m/kt", "expected a number"});
  expect_error(material_with("transparency", "additive"), {"/materials/m/transparency", "unknown value"});
  expect_error(material_with("transparency", "screendoor"), {"/materials/m/transparency", "did you mean \"screen_door\""});
  expect_error(material_with("Ot", {1, 1}), {"/materials/m/Ot", "3 numbers"});
  expect_error(material_with("Ot", {1, -1, 1}), {"/materials/m/Ot", ">= 0"});
  expect_error(material_with("kT", 0.5), {"/materials/m/kT", "unknown key", "did you mean \"kt\""});
  expect_text_error(R"({"camera": {"eye": [0,0,5], "target": [0,0,0]}, "materials": {"m": {"kt": 0.5, "kt": 0.2}},
                        "objects": [{"mesh": {"primitive": "sphere"}}]})",
                    {"/materials/m/kt", "duplicate"});
}

// apply_material_defaults on a scene built in code: follows kt, keeps given keys.
TEST(SceneLoader, MaterialDefaultsFollowKt) {
  Scene s = parse(minimal());
  s.materials[0].kt = 0.3;
  apply_material_defaults(s);
  EXPECT_EQ(s.objects[0].cull, Cull::None);
  EXPECT_FALSE(s.objects[0].casts_shadows);
  s.materials[0].kt = 0;
  apply_material_defaults(s);
  EXPECT_EQ(s.objects[0].cull, Cull::Back);
  EXPECT_TRUE(s.objects[0].casts_shadows);
  s.objects[0].cull = Cull::None;
  s.objects[0].cull_given = true;
  apply_material_defaults(s);
  EXPECT_EQ(s.objects[0].cull, Cull::None);
}

TEST(SceneLoader, ShadowKeys) {
  json j = minimal();
  j["lights"] = json::array({{{"type", "point"}, {"position", {0, 1, 0}}, {"shadows", true}},
                             {{"type", "directional"}, {"direction", {0, -1, 0}}, {"shadow_method", "raycast"}}});
  j["objects"][0]["casts_shadows"] = false;
  const Scene s = parse(j);
  EXPECT_TRUE(s.lights[0].shadows);
  EXPECT_EQ(s.lights[0].shadow_method, ShadowMethod::Auto);
  EXPECT_FALSE(s.lights[1].shadows);
  EXPECT_EQ(s.lights[1].shadow_method, ShadowMethod::Raycast);
  EXPECT_FALSE(s.objects[0].casts_shadows);
  EXPECT_EQ(shadowed_light_count(s), 1);
  j["lights"][0]["shadow_method"] = "zfial";
  expect_error(j, {"/lights/0/shadow_method", "zfail"});
  j["lights"][0]["shadow_method"] = "zfail";
  j["lights"][0]["shadows"] = 1;
  expect_error(j, {"/lights/0/shadows", "true or false"});
  j["lights"] = json::array();
  // 64 shadowed lights load (two 32-bit shadow words), the 65th is refused;
  // lights without shadows do not count.
  j["lights"].push_back({{"type", "point"}, {"position", {0, 1, 0}}});
  for (int i = 0; i < 64; ++i)
    j["lights"].push_back({{"type", "point"}, {"position", {0, 1, 0}}, {"shadows", true}});
  EXPECT_EQ(shadowed_light_count(parse(j)), 64);
  j["lights"].push_back({{"type", "point"}, {"position", {0, 1, 0}}, {"shadows", true}});
  expect_error(j, {"/lights/65", "at most 64 lights may cast shadows", "shadowed light 65"});
}

TEST(BadInput, MissingOrUnreadableSceneFile) {
  expect_input_error([] { load_scene_file("/no/such/dir/scene.json"); }, {"/no/such/dir/scene.json", "not found"});
  const std::string dir = fs::temp_directory_path().string();
  expect_input_error([&] { load_scene_file(dir); }, {dir, "directory"});
}

TEST(BadInput, FileErrorsNameTheFile) {
  const fs::path file = fs::temp_directory_path() / "clshade_bad_scene.json";
  std::ofstream(file) << "{\n  \"camera\": { \"eye\": [0, 0, 5], \"target\": [0, 0, 0] },\n  \"objects\": [}\n";
  expect_input_error([&] { load_scene_file(file.string()); }, {file.string(), "line 3, column 15"});
  std::ofstream(file) << R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "objects": [{"mesh": "x.off", "shadng": "flat"}]})";
  expect_input_error([&] { load_scene_file(file.string()); }, {file.string(), "/objects/0/shadng", "shading"});
  fs::remove(file);
}

TEST(BadInput, ErrorCarriesItsParts) {
  json j = minimal();
  j["ambient"] = {0, 0, -1};
  try {
    parse(j);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.place(), "/ambient");
    EXPECT_NE(e.problem().find(">= 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace clshade
