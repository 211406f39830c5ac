// The mesh tool bakes an Od texture or a solid texture into vertex colours
// (app/meshtool/vertex_textures.h): Od at each vertex's uv (the corner of the
// lowest-numbered face on a seam), bilinear on level 0 with the wrap mode,
// or the computed mapping on the lit vertices' box; a solid texture at each
// vertex's position; and the colours lit with Od = 1 and Od = 0 combined.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "app/meshtool/vertex_layout.h"
#include "app/meshtool/vertex_textures.h"
#include "base/errors.h"
#include "geometry/mesh_loader.h"
#include "scene/loader.h"
#include "support/cli_harness.h"

using namespace clshade;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kTextures = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("clshade_meshtool_bake_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// A unit quad in z = 0 and a triangle beside it sharing the edge x = 1,
// whose two shared vertices carry other uv in the second face (a seam).
// The uv sit at texel centres of odd5x3.png (5 × 3), except vertex 5's,
// half way between texels 0 and 1 of the bottom row.
std::string seam_obj() {
  return write_file("seam.obj", R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
vt 0.1 0.16666666666666666
vt 0.3 0.16666666666666666
vt 0.3 0.8333333333333334
vt 0.1 0.5
vt 0.9 0.16666666666666666
vt 0.2 0.16666666666666666
vt 0.5 0.5
f 1/1 2/2 3/3 4/4
f 2/5 5/6 3/7
)");
}

// odd5x3.png's texel (i, r), r from the bottom: (60 i, 120 r, 200), read linear.
glm::dvec3 odd_texel(int i, int r) { return glm::dvec3(float(60 * i / 255.0), float(120 * r / 255.0), float(200 / 255.0)); }

Material material(const json& m) {
  const json j = {{"camera", {{"eye", {0, 0, 5}}, {"target", {0, 0, 0}}}},
                  {"materials", {{"m", m}}},
                  {"objects", {{{"mesh", {{"primitive", "plane"}}}, {"material", "m"}}}}};
  return parse_scene(j.dump(), "scene.json", kTextures).materials.at(0);
}

std::vector<glm::dvec3> bake(const Material& m, const std::string& mesh_path) {
  const LoadedMesh mesh = load_mesh_file(mesh_path);
  const VertexLayout layout = build_vertex_layout(mesh, NormalOptions{});
  EXPECT_EQ(layout.size(), mesh.mesh.n_vertices()) << "a flat mesh splits no vertex";
  return baked_od(m, mesh, layout, "scene.json");
}

// The mesh's own uv are floats (OpenMesh's TexCoord2D): 0.1 is off by
// ~1.5e-9, i.e. ~1e-8 of a texel across 5 texels, and a texel step is at
// most 1, so 1e-7 bounds their effect; computed mappings are in double.
void expect_near(const glm::dvec3& got, const glm::dvec3& want, const std::string& what, double tolerance = 1e-12) {
  EXPECT_NEAR(got.x, want.x, tolerance) << what;
  EXPECT_NEAR(got.y, want.y, tolerance) << what;
  EXPECT_NEAR(got.z, want.z, tolerance) << what;
}

// The vertex colours of an ASCII PLY the tool wrote: r g b per vertex.
std::vector<glm::ivec3> ply_colours(const std::string& path) {
  std::istringstream in(clshade::testing::read_bytes(path));
  std::string line;
  size_t vertices = 0;
  while (std::getline(in, line) && line != "end_header")
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoul(line.substr(15));
  std::vector<glm::ivec3> out;
  for (size_t v = 0; v < vertices && std::getline(in, line); ++v) {
    std::istringstream row(line);
    double x, y, z;
    glm::ivec3 c;
    row >> x >> y >> z >> c.x >> c.y >> c.z;
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(MeshToolBake, OdTextureAtEachVertexsUvLowestFaceOnSeams) {
  const Material m = material({{"texture", {{"file", "odd5x3.png"}, {"colorspace", "linear"}}}});
  ASSERT_TRUE(bakes_od(m));
  ASSERT_TRUE(bakes_mesh_uv(m));
  const std::vector<glm::dvec3> od = bake(m, seam_obj());
  ASSERT_EQ(od.size(), 5u);
  expect_near(od[0], odd_texel(0, 0), "vertex 1", 1e-7);
  expect_near(od[1], odd_texel(1, 0), "vertex 2: face 0's uv, not face 1's (texel 4)", 1e-7);
  expect_near(od[2], odd_texel(1, 2), "vertex 3: face 0's uv, not face 1's (texel (2, 1))", 1e-7);
  expect_near(od[3], odd_texel(0, 1), "vertex 4", 1e-7);
  expect_near(od[4], 0.5 * (odd_texel(0, 0) + odd_texel(1, 0)), "vertex 5: bilinear half way", 1e-7);
}

TEST(MeshToolBake, ComputedMappingOnTheLitBoxWithWrap) {
  // The box is [0, 2] × [0, 1] × 0: "auto" projects along z, u = x/2, v = y.
  // Vertex 2 (1, 0, 0) → (s, t) = (2.5, 0): column 2, and t − ½ = −½ wraps
  // half to row 2 (repeat) and half to row 0; clamp keeps row 0.
  json t = {{"file", "odd5x3.png"}, {"colorspace", "linear"}, {"mapping", "planar"}};
  std::vector<glm::dvec3> od = bake(material({{"texture", t}}), seam_obj());
  expect_near(od[1], 0.5 * (odd_texel(2, 2) + odd_texel(2, 0)), "repeat");
  t["wrap"] = "clamp";
  od = bake(material({{"texture", t}}), seam_obj());
  expect_near(od[1], odd_texel(2, 0), "clamp");
  // scale_uv and offset apply after the mapping: u = 0.5·2 + 0.1 = 1.1 → s = 5.5 → column 0 (repeat).
  t["wrap"] = "repeat";
  t["scale_uv"] = {2, 1};
  t["offset"] = {0.1, 0.5};
  od = bake(material({{"texture", t}}), seam_obj());
  expect_near(od[1], odd_texel(0, 1), "scale_uv and offset");  // v = 0.5 → t = 1.5 → row 1
}

TEST(MeshToolBake, SolidTextureAtEachVertex) {
  // Perlin noise is 0 at every lattice point: the "noise" pattern's t = ½ there.
  const Material m = material({{"solid", {{"pattern", "noise"}, {"colors", {{0.2, 0.4, 0}, {1, 0, 0.5}}}}}});
  ASSERT_TRUE(bakes_od(m));
  EXPECT_FALSE(bakes_mesh_uv(m));
  for (const glm::dvec3& c : bake(m, seam_obj())) expect_near(c, glm::dvec3(0.6, 0.2, 0.25), "lattice point");
  // Off the lattice the pattern varies and stays between the two colours.
  const std::string off = write_file("off.off", "OFF\n3 1 0\n0.3 0.7 0.1\n1.6 0.2 0.45\n0.9 1.8 0.25\n3 0 1 2\n");
  const std::vector<glm::dvec3> od = bake(m, off);
  EXPECT_NE(od[0], od[1]);
  for (const glm::dvec3& c : od) {
    const double t = (c.x - 0.2) / 0.8;  // c = (1 − t)·c0 + t·c1, channel by channel
    EXPECT_GE(t, 0);
    EXPECT_LE(t, 1);
    EXPECT_NEAR(c.y, 0.4 * (1 - t), 1e-12);
    EXPECT_NEAR(c.z, 0.5 * t, 1e-12);
  }
}

TEST(MeshToolBake, CombineIsAffineInOd) {
  const std::vector<glm::dvec3> od = {{0, 0.5, 1}};
  const std::vector<glm::vec3> white = {{0.8f, 0.6f, 1.5f}}, black = {{0.1f, 0.2f, 0.3f}};
  const glm::vec3 c = combine_baked(od, white, black)[0];
  EXPECT_FLOAT_EQ(c.x, 0.1f);
  EXPECT_FLOAT_EQ(c.y, 0.4f);
  EXPECT_FLOAT_EQ(c.z, 1.5f);
}

TEST(MeshToolBake, BadInputNamesTheMaterial) {
  const std::string off = write_file("no_uv.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto error_of = [&](const json& m, const std::string& mesh) -> std::string {
    try {
      bake(material(m), mesh);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
  };
  std::string msg = error_of({{"texture", {{"file", "odd5x3.png"}}}}, off);
  EXPECT_NE(msg.find("scene.json: /materials/m/texture: the mesh " + off + " has no texture coordinates"),
            std::string::npos)
      << msg;
  msg = error_of({{"texture", {{"file", "odd5x3.png"}, {"mapping", "planar"}, {"axis", "x"}}}}, off);
  EXPECT_NE(msg.find("zero extent in z"), std::string::npos) << msg;
  msg = error_of({{"texture", {{"file", "missing.png"}}}}, seam_obj());
  EXPECT_NE(msg.find("missing.png: no such file (the texture /materials/m/texture in scene.json)"), std::string::npos)
      << msg;
}

// Through the binary: a constant texture bakes as the same constant Od does
// (within a code: (I₁ − I₀)·Od + I₀ rounds differently from Od·D + Sp), and
// the device and the reference agree (--check).
TEST(MeshToolBake, ConstantTextureBakesAsItsColourAndChecks) {
  const std::string png = (temp_dir() / "grey.png").string();
  {
    auto out = OIIO::ImageOutput::create(png);
    ASSERT_TRUE(out && out->open(png, OIIO::ImageSpec(2, 2, 3, OIIO::TypeDesc::UINT8)));
    const std::vector<uint8_t> px = {200, 100, 50, 200, 100, 50, 200, 100, 50, 200, 100, 50};
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
    out->close();
  }
  const auto scene = [&](const std::string& name, const std::string& material) {
    return write_file(name, R"({"camera": {"eye": [0.5, 0.5, 3], "target": [0.5, 0.5, 0]},
      "ambient": [0.2, 0.2, 0.2],
      "lights": [{"type": "point", "position": [2, 2, 3]}, {"type": "directional", "direction": [0, 0, -1]}],
      "materials": {"m": )" + material + R"(},
      "objects": [{"mesh": {"primitive": "plane"}, "material": "m", "shading": "gouraud"}]})");
  };
  const std::string constants = R"("ka": 0.3, "kd": 0.6, "ks": 0.4, "n": 12)";
  const std::string textured =
      scene("textured.json", "{" + constants + ", \"texture\": {\"file\": \"" + png + "\", \"colorspace\": \"linear\"}}");
  const std::string plain = scene("plain.json", "{" + constants + ", \"Od\": [" + std::to_string(200 / 255.0) + ", " +
                                                    std::to_string(100 / 255.0) + ", " + std::to_string(50 / 255.0) +
                                                    "]}");
  const std::string mesh = seam_obj();
  const std::string a = (temp_dir() / "textured.ply").string(), b = (temp_dir() / "plain.ply").string();
  auto r = clshade::testing::run_clshade("mesh " + mesh + " --scene " + textured + " --check -o " + a);
  ASSERT_EQ(r.code, 0) << r.output;
  r = clshade::testing::run_clshade("mesh " + mesh + " --scene " + plain + " --backend host -o " + b);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<glm::ivec3> ca = ply_colours(a), cb = ply_colours(b);
  ASSERT_EQ(ca.size(), 5u);
  ASSERT_EQ(cb.size(), 5u);
  int worst = 0;
  for (size_t v = 0; v < ca.size(); ++v)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(ca[v][k] - cb[v][k]));
  std::printf("constant texture vs constant Od, 5 vertices: worst %d codes (tolerance 1)\n", worst);
  EXPECT_LE(worst, 1);
  EXPECT_GT(ca[0].x, ca[0].z) << "the texture's colour, not white";
  // --od beside a texture would be ignored: refused.
  const std::string c = (temp_dir() / "od.ply").string();
  r = clshade::testing::run_clshade("mesh " + mesh + " --scene " + textured + " --od 1 1 1 -o " + c);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--od conflicts"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(c));
}
