// SceneGeometry's side of textures (SPEC §5, §6): the built-in primitives'
// texture coordinates, each object's object-space box (as drawn, after
// displacement), one image per distinct (file, colorspace) with each
// material's indices, and the input errors found here (a "uv" mapping on a
// mesh without coordinates, a computed mapping on a flat box, unreadable
// texture files), each naming the object or the file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "image/texture_image_cache.h"
#include "scene/loader.h"

using namespace clshade;
using json = nlohmann::json;

namespace {

const std::string kTextures = std::string(CLSHADE_SOURCE_DIR) + "/scenes/textures/";

json scene_with(json objects, json materials = json::object()) {
  json j = {{"camera", {{"eye", {0, 0, 5}}, {"target", {0, 0, 0}}}}, {"objects", std::move(objects)}};
  if (!materials.empty()) j["materials"] = std::move(materials);
  return j;
}

json object(json mesh, const char* material = nullptr) {
  json o = {{"mesh", std::move(mesh)}};
  if (material) o["material"] = material;
  return o;
}

json primitive(const char* kind) { return {{"primitive", kind}}; }

Scene parse(const json& j) { return parse_scene(j.dump(2), "scene.json", kTextures); }

std::string input_error_of(const json& j) {
  try {
    build_scene_geometry(parse(j));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return "";
}

void expect_contains(const std::string& msg, std::initializer_list<std::string> pieces) {
  for (const auto& p : pieces) EXPECT_NE(msg.find(p), std::string::npos) << "missing \"" << p << "\" in: " << msg;
}

}  // namespace

// ---------------------------------------------------------------------------
// Texture coordinates of the built-in primitives

TEST(PrimitiveUv, PlaneIsSpecNine) {
  // SPEC §9: u = x/s + ½, v = ½ − z/s, whatever the object's transform.
  json o = object({{"primitive", "plane"}, {"size", 2.5}});
  o["transform"] = {{"translate", {3, 4, 5}}, {"rotate", {1, 0, 0, 30}}};
  const SceneGeometry g = build_scene_geometry(parse(scene_with({o})));
  ASSERT_EQ(g.vertices.size(), 4u);
  const glm::dmat4 inverse = glm::inverse(parse(scene_with({o})).objects[0].transform.matrix());
  for (const DrawVertex& v : g.vertices) {
    const glm::dvec3 p = glm::dvec3(inverse * glm::dvec4(v.position, 1));
    EXPECT_NEAR(v.uv.x, p.x / 2.5 + 0.5, 1e-12) << p.x << " " << p.z;
    EXPECT_NEAR(v.uv.y, 0.5 - p.z / 2.5, 1e-12) << p.x << " " << p.z;
  }
}

TEST(PrimitiveUv, UvSphereIsLongitudeAndLatitude) {
  // v = ½ + asin(y)/π, SPEC §5's spherical v; u = atan2(x, z)/2π from +z,
  // i.e. the spherical u less ½ (mod 1), 1 on the seam's far side.
  const SceneGeometry g = build_scene_geometry(parse(scene_with({object(primitive("uv_sphere"))})));
  double worst = 0;
  for (const DrawVertex& v : g.vertices) {
    const glm::dvec3& p = v.position;
    worst = std::max(worst, std::abs(v.uv.y - (0.5 + std::asin(std::clamp(p.y, -1.0, 1.0)) / M_PI)));
    if (std::abs(p.y) > 1 - 1e-12) continue;  // the poles: u is the fan's middle
    double u = std::atan2(p.x, p.z) / (2 * M_PI);
    if (u < -1e-12) u += 1;
    const double du = std::abs(v.uv.x - u);
    worst = std::max(worst, std::min(du, std::abs(du - 1)));
  }
  std::printf("uv_sphere uv vs longitude/latitude at %zu vertices: worst %.3g (tolerance 1e-12)\n", g.vertices.size(),
              worst);
  EXPECT_LE(worst, 1e-12);
}

TEST(PrimitiveUv, CubeSidesRunZeroToOne) {
  const SceneGeometry g = build_scene_geometry(parse(scene_with({object(primitive("cube"))})));
  ASSERT_EQ(g.polygons.size(), 6u);
  // Each side: its four corners carry (0,0), (1,0), (1,1), (0,1).
  for (uint32_t poly = 0; poly < 6; ++poly) {
    int seen[2][2] = {{0, 0}, {0, 0}};
    for (const DrawTriangle& t : g.triangles)
      if (t.polygon == poly)
        for (uint32_t v : t.v) {
          const glm::dvec2 uv = g.vertices[v].uv;
          ASSERT_TRUE((uv.x == 0 || uv.x == 1) && (uv.y == 0 || uv.y == 1)) << uv.x << " " << uv.y;
          seen[int(uv.x)][int(uv.y)] = 1;
        }
    EXPECT_EQ(seen[0][0] + seen[0][1] + seen[1][0] + seen[1][1], 4) << "side " << poly;
  }
}

// ---------------------------------------------------------------------------
// Object-space boxes

TEST(ObjectBox, ObjectSpaceWhateverTheTransform) {
  json a = object({{"primitive", "cube"}, {"size", 3}});
  a["transform"] = {{"translate", {10, 0, 0}}, {"scale", 2}, {"rotate", {0, 0, 1, 45}}};
  json b = object({{"primitive", "plane"}, {"size", 4}});
  const SceneGeometry g = build_scene_geometry(parse(scene_with({a, b})));
  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_EQ(g.objects[0].box_lo, glm::dvec3(-1.5));
  EXPECT_EQ(g.objects[0].box_hi, glm::dvec3(1.5));
  EXPECT_EQ(g.objects[1].box_lo, glm::dvec3(-2, 0, -2));
  EXPECT_EQ(g.objects[1].box_hi, glm::dvec3(2, 0, 2));
}

TEST(ObjectBox, AfterDisplacement) {
  // bumps.png is 0 at its corners and 1 at the bumps' tops: a plane of side
  // 1 displaced by 0.5 × h rises to 0.5 × max h, and the box follows.
  json o = object(primitive("plane"));
  o["displacement"] = {{"file", "bumps.png"}, {"scale", 0.5}, {"subdivide", 5}};
  const SceneGeometry g = build_scene_geometry(parse(scene_with({o})));
  const ObjectRange& r = g.objects[0];
  double top = -1, bottom = 1;
  for (uint32_t v = r.first_vertex; v < r.first_vertex + r.vertex_count; ++v) {
    top = std::max(top, g.vertices[v].position.y);
    bottom = std::min(bottom, g.vertices[v].position.y);
  }
  EXPECT_GT(top, 0.4);  // displaced well above the flat plane
  EXPECT_EQ(r.box_hi.y, top);
  EXPECT_EQ(r.box_lo.y, bottom);
  EXPECT_EQ(r.box_lo.x, -0.5);
  EXPECT_EQ(r.box_hi.z, 0.5);
}

// ---------------------------------------------------------------------------
// Images

TEST(MaterialImages, OnePerFileAndColorspace) {
  const std::string checker = kTextures + "checker.png", ramp = kTextures + "ramp16.png";
  const json materials = {
      {"a", {{"texture", {{"file", "checker.png"}}}}},                               // 8-bit: sRGB by default
      {"b", {{"texture", json::array({{{"file", "checker.png"}, {"colorspace", "srgb"}},  // the same image
                                      {{"file", "checker.png"}, {"colorspace", "linear"}, {"target", "kd"}}})}}},
      {"c", {{"bump", {{"file", "checker.png"}}}, {"texture", {{"file", "ramp16.png"}}}}},  // bump: linear
      {"d", {{"texture", {{"file", "ramp16.png"}, {"colorspace", "linear"}}}}},           // 16-bit: linear anyway
      {"e", json::object()}};
  const json objects = json::array({object(primitive("plane"), "a"), object(primitive("cube"), "b"),
                                    object(primitive("uv_sphere"), "c"), object(primitive("torus"), "d"),
                                    object(primitive("sphere"), "e")});
  TextureImageCache cache;
  const SceneGeometry g = build_scene_geometry(parse(scene_with(objects, materials)), cache);
  ASSERT_EQ(g.images.size(), 3u);
  EXPECT_EQ(cache.reads(), 3u);
  EXPECT_EQ(g.images[0]->path, checker);
  EXPECT_EQ(g.images[0]->colorspace, ColorSpace::SRGB);
  EXPECT_EQ(g.images[1]->path, checker);
  EXPECT_EQ(g.images[1]->colorspace, ColorSpace::Linear);
  EXPECT_EQ(g.images[2]->path, ramp);
  EXPECT_EQ(g.images[2]->colorspace, ColorSpace::Linear);
  ASSERT_EQ(g.material_images.size(), 5u);  // materials in key order: a b c d e
  EXPECT_EQ(g.material_images[0].textures, std::vector<int>({0}));
  EXPECT_EQ(g.material_images[0].bump, -1);
  EXPECT_EQ(g.material_images[1].textures, std::vector<int>({0, 1}));
  EXPECT_EQ(g.material_images[2].textures, std::vector<int>({2}));
  EXPECT_EQ(g.material_images[2].bump, 1);  // the checker read linear: the same image as b's kd texture
  EXPECT_EQ(g.material_images[3].textures, std::vector<int>({2}));
  EXPECT_TRUE(g.material_images[4].textures.empty());
  EXPECT_EQ(g.material_images[4].bump, -1);
  // The sRGB and linear images of one file differ where the curve does.
  EXPECT_LT(g.images[0]->at(128, 128).x, g.images[1]->at(128, 128).x);

  // A second build through the same cache reads nothing while the first holds them.
  const SceneGeometry again = build_scene_geometry(parse(scene_with(objects, materials)), cache);
  EXPECT_EQ(cache.reads(), 3u);
  EXPECT_EQ(again.images[0].get(), g.images[0].get());
  // Without a cache each build reads its own.
  EXPECT_NE(build_scene_geometry(parse(scene_with(objects, materials))).images[0].get(), g.images[0].get());
}

TEST(MaterialImages, NoTexturesNoImages) {
  const SceneGeometry g = build_scene_geometry(parse(scene_with({object(primitive("sphere"))})));
  EXPECT_TRUE(g.images.empty());
  ASSERT_EQ(g.material_images.size(), 1u);  // the added "default"
  EXPECT_TRUE(g.material_images[0].textures.empty());
}

// ---------------------------------------------------------------------------
// Input errors

TEST(TextureGeometryErrors, UvMappingNeedsCoordinates) {
  const json textured = {{"m", {{"texture", {{"file", "checker.png"}}}}}};
  // The icosphere has no texture coordinates (SPEC §9).
  expect_contains(input_error_of(scene_with({object(primitive("sphere"), "m")}, textured)),
                  {"scene.json", "/objects/0", "sphere(subdivisions=3) has no texture coordinates",
                   "material \"m\"'s texture (/materials/m/texture)", "\"uv\"", "spherical", "§5"});
  const json bumpy = {{"m", {{"bump", {{"file", "bricks.png"}}}}}, {"p", json::object()}};
  expect_contains(input_error_of(scene_with({object(primitive("plane"), "p"), object(primitive("sphere"), "m")}, bumpy)),
                  {"/objects/1", "no texture coordinates", "material \"m\"'s bump map (/materials/m/bump)"});
  // A computed mapping needs none.
  json spherical = {{"m", {{"texture", {{"file", "world.png"}, {"mapping", "spherical"}}}}}};
  EXPECT_NO_THROW(build_scene_geometry(parse(scene_with({object(primitive("sphere"), "m")}, spherical))));
  // A detail's texture maps with its base's coordinates.
  json base = object(primitive("sphere"), "p");
  base["details"] = json::array({{{"mesh", primitive("plane")}, {"material", "m"}}});
  expect_contains(input_error_of(scene_with({base}, {{"p", json::object()}, {"m", textured["m"]}})),
                  {"/objects/0", "no texture coordinates", "detail 0's material \"m\"'s texture"});
}

TEST(TextureGeometryErrors, ComputedMappingOnAFlatBox) {
  // The plane's box is flat in y: planar along z divides by its y extent.
  const json along_z = {{"m", {{"texture", {{"file", "checker.png"}, {"mapping", "planar"}, {"axis", "z"}}}}}};
  expect_contains(input_error_of(scene_with({object(primitive("plane"), "m")}, along_z)),
                  {"scene.json", "/objects/0", "material \"m\"'s texture", "zero extent in y", "as drawn"});
  // "auto" projects along y, the thinnest extent, which neither u nor v divides by (SPEC §5).
  const json auto_axis = {{"m", {{"texture", {{"file", "checker.png"}, {"mapping", "planar"}}}}}};
  EXPECT_NO_THROW(build_scene_geometry(parse(scene_with({object(primitive("plane"), "m")}, auto_axis))));
  const json cylindrical = {{"m", {{"bump", {{"file", "bricks.png"}, {"mapping", "cylindrical"}}}}}};
  expect_contains(input_error_of(scene_with({object(primitive("plane"), "m")}, cylindrical)),
                  {"/objects/0", "bump map", "zero extent in y"});
  // Displaced upwards, the plane's box is no longer flat: the check uses the box as drawn.
  json displaced = object(primitive("plane"), "m");
  displaced["displacement"] = {{"file", "bumps.png"}, {"subdivide", 3}, {"scale", 0.2}};
  EXPECT_NO_THROW(build_scene_geometry(parse(scene_with({displaced}, along_z))));
}

TEST(TextureGeometryErrors, UnreadableFilesNameTheFileAndTheMaterial) {
  const json missing = {{"m", {{"texture", {{"file", "no_such.png"}}}}}};
  expect_contains(input_error_of(scene_with({object(primitive("plane"), "m")}, missing)),
                  {kTextures + "no_such.png", "no such file", "the texture /materials/m/texture", "scene.json"});
  // Unused materials' files are read too.
  const json unused = {{"m", json::object()}, {"x", {{"bump", {{"file", "."}}}}}};
  expect_contains(input_error_of(scene_with({object(primitive("plane"), "m")}, unused)),
                  {"not a regular file", "the bump map /materials/x/bump"});
}
