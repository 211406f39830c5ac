// The scene keys of SPEC §5–§6 in the loader: material.texture (one or a
// list), material.bump, material.solid and object.details — each key's
// default, range and error (the message names the file, the JSON path and the
// problem), and the checks across materials and objects (Phong-only targets,
// one texture per target, Od texture beside a solid texture, opaque details).
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "scene/loader.h"
#include "scene/scene.h"

namespace clshade {
namespace {

using json = nlohmann::json;

json minimal() {
  return json::parse(R"({
    "camera": { "eye": [0, 0, 5], "target": [0, 0, 0] },
    "objects": [ { "mesh": { "primitive": "sphere" } } ]
  })");
}

// The minimal scene whose one material "m" has `key` = v.
json material_with(const char* key, json v) {
  json j = minimal();
  j["materials"] = {{"m", {{key, std::move(v)}}}};
  j["objects"][0]["material"] = "m";
  return j;
}

Scene parse(const json& j, const std::string& base_dir = "") { return parse_scene(j.dump(2), "test.json", base_dir); }

void expect_error(const json& j, std::initializer_list<std::string> pieces) {
  try {
    parse(j);
    ADD_FAILURE() << "no InputError; expected one mentioning " << *pieces.begin() << "\nscene: " << j.dump();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.json"), std::string::npos) << msg;
    for (const auto& p : pieces) EXPECT_NE(msg.find(p), std::string::npos) << "missing \"" << p << "\" in: " << msg;
  }
}

// ---------------------------------------------------------------------------
// material.texture

TEST(TextureKeys, Defaults) {
  const Scene s = parse(material_with("texture", {{"file", "tex/a.png"}}), "/scenes");
  ASSERT_EQ(s.materials[0].textures.size(), 1u);
  const Texture& t = s.materials[0].textures[0];
  EXPECT_EQ(t.file, "/scenes/tex/a.png");
  EXPECT_EQ(t.coordinates.mapping, UvMapping::Uv);
  EXPECT_EQ(t.coordinates.axis, PlanarAxis::Auto);
  EXPECT_EQ(t.coordinates.scale_uv, glm::dvec2(1, 1));
  EXPECT_EQ(t.coordinates.offset, glm::dvec2(0, 0));
  EXPECT_EQ(t.wrap, Wrap::Repeat);
  EXPECT_EQ(t.filter, TextureFilter::Trilinear);
  EXPECT_EQ(t.target, TextureTarget::Od);
  EXPECT_FALSE(t.colorspace);  // decided by the file (SPEC §5)
  EXPECT_FALSE(s.materials[0].bump);
  EXPECT_FALSE(s.materials[0].solid);
  EXPECT_FALSE(is_transparent(s.materials[0]));
  EXPECT_TRUE(parse(minimal()).materials.at(0).textures.empty());  // the added "default"
}

TEST(TextureKeys, EveryValue) {
  const Scene s = parse(material_with("texture", {{"file", "/abs/b.exr"},
                                                  {"mapping", "planar"},
                                                  {"axis", "y"},
                                                  {"wrap", "mirror"},
                                                  {"filter", "area"},
                                                  {"target", "ks"},
                                                  {"colorspace", "linear"},
                                                  {"scale_uv", {2, -3}},
                                                  {"offset", {0.25, 1}}}),
                        "/scenes");
  const Texture& t = s.materials[0].textures.at(0);
  EXPECT_EQ(t.file, "/abs/b.exr");
  EXPECT_EQ(t.coordinates.mapping, UvMapping::Planar);
  EXPECT_EQ(t.coordinates.axis, PlanarAxis::Y);
  EXPECT_EQ(t.wrap, Wrap::Mirror);
  EXPECT_EQ(t.filter, TextureFilter::Area);
  EXPECT_EQ(t.target, TextureTarget::ks);
  EXPECT_EQ(t.colorspace, ColorSpace::Linear);
  EXPECT_EQ(t.coordinates.scale_uv, glm::dvec2(2, -3));
  EXPECT_EQ(t.coordinates.offset, glm::dvec2(0.25, 1));

  const std::vector<std::pair<std::string, TextureFilter>> filters = {
      {"nearest", TextureFilter::Nearest}, {"bilinear", TextureFilter::Bilinear}, {"trilinear", TextureFilter::Trilinear}};
  for (const auto& [name, f] : filters)
    EXPECT_EQ(parse(material_with("texture", {{"file", "a.png"}, {"filter", name}})).materials[0].textures[0].filter, f);
  const std::vector<std::pair<std::string, TextureTarget>> targets = {
      {"Od", TextureTarget::Od}, {"Os", TextureTarget::Os}, {"kd", TextureTarget::kd}, {"kt", TextureTarget::kt}};
  for (const auto& [name, t] : targets)
    EXPECT_EQ(parse(material_with("texture", {{"file", "a.png"}, {"target", name}})).materials[0].textures[0].target, t);
  EXPECT_EQ(parse(material_with("texture", {{"file", "a.png"}, {"colorspace", "srgb"}})).materials[0].textures[0].colorspace,
            ColorSpace::SRGB);
  for (const char* m : {"cylindrical", "spherical"})
    EXPECT_NO_THROW(parse(material_with("texture", {{"file", "a.png"}, {"mapping", m}}))) << m;
}

TEST(TextureKeys, ListOfTexturesOnePerTarget) {
  json list = json::array({{{"file", "a.png"}},
                           {{"file", "b.png"}, {"target", "kd"}},
                           {{"file", "c.png"}, {"target", "Os"}}});
  const Scene s = parse(material_with("texture", list));
  const Material& m = s.materials[0];
  ASSERT_EQ(m.textures.size(), 3u);
  EXPECT_EQ(m.texture_for(TextureTarget::Od)->file, "a.png");
  EXPECT_EQ(m.texture_for(TextureTarget::kd)->file, "b.png");
  EXPECT_EQ(m.texture_for(TextureTarget::Os)->file, "c.png");
  EXPECT_EQ(m.texture_for(TextureTarget::ks), nullptr);
  EXPECT_TRUE(parse(material_with("texture", json::array())).materials[0].textures.empty());

  // The default target counts: two textures without "target" are both Od.
  expect_error(material_with("texture", json::array({{{"file", "a.png"}}, {{"file", "b.png"}}})),
               {"/materials/m/texture/1", "two textures with the target \"Od\"", "§5"});
  list.push_back({{"file", "d.png"}, {"target", "kd"}});
  expect_error(material_with("texture", list), {"/materials/m/texture/3/target", "two textures", "\"kd\""});
}

TEST(TextureKeys, KtTextureMakesTheMaterialTransparent) {
  const Scene s = parse(material_with("texture", {{"file", "a.png"}, {"target", "kt"}}));
  EXPECT_TRUE(is_transparent(s.materials[0]));
  EXPECT_EQ(s.objects[0].cull, Cull::None);  // SPEC §8's defaults for the objects using it
  EXPECT_FALSE(s.objects[0].casts_shadows);
}

TEST(TextureKeys, BadInput) {
  const std::string at = "/materials/m/texture";
  const auto with = [](json t) { return material_with("texture", std::move(t)); };
  expect_error(with(json::object()), {at + "/file", "missing"});
  expect_error(with({{"file", ""}}), {at + "/file", "path is empty"});
  expect_error(with({{"file", 7}}), {at + "/file", "string"});
  expect_error(with("a.png"), {at, "expected a texture object or a list"});
  expect_error(with(json::array({"a.png"})), {at + "/0", "expected an object"});
  expect_error(with({{"file", "a.png"}, {"fliter", "nearest"}}), {at + "/fliter", "did you mean \"filter\""});
  expect_error(with({{"file", "a.png"}, {"image", "a.png"}}), {at + "/image", "unknown key"});
  expect_error(with({{"file", "a.png"}, {"scale", 1}}), {at + "/scale", "unknown key"});  // bump and displacement only
  expect_error(with({{"file", "a.png"}, {"filter", "linear"}}), {at + "/filter", "unknown value \"linear\"", "bilinear"});
  expect_error(with({{"file", "a.png"}, {"filter", "trilinaer"}}), {at + "/filter", "did you mean \"trilinear\""});
  expect_error(with({{"file", "a.png"}, {"target", "od"}}), {at + "/target", "did you mean \"Od\""});
  expect_error(with({{"file", "a.png"}, {"target", "Ot"}}), {at + "/target", "unknown value \"Ot\""});
  expect_error(with({{"file", "a.png"}, {"colorspace", "sRGB "}}), {at + "/colorspace", "srgb"});
  expect_error(with({{"file", "a.png"}, {"wrap", "wrap"}}), {at + "/wrap", "repeat"});
  expect_error(with({{"file", "a.png"}, {"mapping", "box"}}), {at + "/mapping", "expected one of"});
  expect_error(with({{"file", "a.png"}, {"axis", "y"}}), {at + "/axis", "applies only to", "planar"});
  expect_error(with({{"file", "a.png"}, {"scale_uv", {1}}}), {at + "/scale_uv", "2 numbers"});
  expect_error(with({{"file", "a.png"}, {"offset", {1, "x"}}}), {at + "/offset"});
  // NaN and infinities cannot be written in JSON; a number too large for a
  // double is refused by the strict reader with its line and column.
  try {
    parse_scene(R"({"camera": {"eye": [0,0,5], "target": [0,0,0]}, "materials": {"m": {"texture":
                {"file": "a.png", "scale_uv": [1e999, 1]}}}, "objects": [{"mesh": {"primitive": "sphere"}}]})",
                "test.json", "");
    ADD_FAILURE() << "1e999 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// material.bump

TEST(BumpKeys, DefaultsAndValues) {
  Scene s = parse(material_with("bump", {{"file", "h.png"}}), "/d");
  ASSERT_TRUE(s.materials[0].bump);
  const BumpMap& b = *s.materials[0].bump;
  EXPECT_EQ(b.file, "/d/h.png");
  EXPECT_EQ(b.scale, 1);
  EXPECT_EQ(b.wrap, Wrap::Repeat);
  EXPECT_EQ(b.coordinates.mapping, UvMapping::Uv);
  EXPECT_EQ(b.coordinates.scale_uv, glm::dvec2(1, 1));

  s = parse(material_with("bump", {{"file", "h.png"}, {"scale", -0.5}, {"mapping", "planar"}, {"axis", "z"},
                                   {"wrap", "clamp"}, {"scale_uv", {4, 4}}, {"offset", {0, 0.5}}}));
  const BumpMap& c = *s.materials[0].bump;
  EXPECT_EQ(c.scale, -0.5);  // a negative scale digs in
  EXPECT_EQ(c.wrap, Wrap::Clamp);
  EXPECT_EQ(c.coordinates.mapping, UvMapping::Planar);
  EXPECT_EQ(c.coordinates.axis, PlanarAxis::Z);
  EXPECT_EQ(c.coordinates.scale_uv, glm::dvec2(4, 4));
  EXPECT_EQ(c.coordinates.offset, glm::dvec2(0, 0.5));
  EXPECT_FALSE(is_transparent(s.materials[0]));
}

TEST(BumpKeys, BadInput) {
  const std::string at = "/materials/m/bump";
  const auto with = [](json b) { return material_with("bump", std::move(b)); };
  expect_error(with(json::object()), {at + "/file", "missing"});
  expect_error(with({{"file", ""}}), {at + "/file", "bump map path is empty"});
  expect_error(with("h.png"), {at, "expected an object"});
  expect_error(with(json::array({{{"file", "h.png"}}})), {at, "expected an object"});
  expect_error(with({{"file", "h.png"}, {"colorspace", "linear"}}), {at + "/colorspace", "unknown key"});
  expect_error(with({{"file", "h.png"}, {"filter", "nearest"}}), {at + "/filter", "unknown key"});
  expect_error(with({{"file", "h.png"}, {"target", "Od"}}), {at + "/target", "unknown key"});
  expect_error(with({{"file", "h.png"}, {"scael", 2}}), {at + "/scael", "did you mean \"scale\""});
  expect_error(with({{"file", "h.png"}, {"scale", "2"}}), {at + "/scale", "number"});
  expect_error(with({{"file", "h.png"}, {"wrap", "mirored"}}), {at + "/wrap", "unknown value \"mirored\"", "mirror"});
  expect_error(with({{"file", "h.png"}, {"mapping", "cylindrical"}, {"axis", "x"}}), {at + "/axis", "planar"});
}

// ---------------------------------------------------------------------------
// material.solid

TEST(SolidKeys, DefaultsAndValues) {
  Scene s = parse(material_with("solid", {{"pattern", "wood"}, {"colors", {{0.1, 0.2, 0.3}, {1, 0.5, 0}}}}));
  ASSERT_TRUE(s.materials[0].solid);
  const SolidTexture& t = *s.materials[0].solid;
  EXPECT_EQ(t.pattern, SolidPattern::Wood);
  EXPECT_EQ(t.colors[0], glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(t.colors[1], glm::dvec3(1, 0.5, 0));
  EXPECT_EQ(t.frequency, 1);
  EXPECT_EQ(t.turbulence, 0);
  EXPECT_EQ(t.octaves, 6);

  s = parse(material_with("solid", {{"pattern", "marble"}, {"colors", {{0, 0, 0}, {2, 2, 2}}}, {"frequency", 0.25},
                                    {"turbulence", 5}, {"octaves", 16}}));
  EXPECT_EQ(s.materials[0].solid->pattern, SolidPattern::Marble);
  EXPECT_EQ(s.materials[0].solid->frequency, 0.25);
  EXPECT_EQ(s.materials[0].solid->turbulence, 5);
  EXPECT_EQ(s.materials[0].solid->octaves, 16);
  EXPECT_EQ(s.materials[0].solid->colors[1], glm::dvec3(2));  // colours are >= 0, like Od
  for (const auto& [name, p] : std::vector<std::pair<std::string, SolidPattern>>{
           {"noise", SolidPattern::Noise}, {"turbulence", SolidPattern::Turbulence}}) {
    const json j = material_with("solid", {{"pattern", name}, {"colors", {{0, 0, 0}, {1, 1, 1}}}, {"octaves", 1}});
    EXPECT_EQ(parse(j).materials[0].solid->pattern, p) << name;
  }
}

TEST(SolidKeys, BadInput) {
  const std::string at = "/materials/m/solid";
  const json two = {{0, 0, 0}, {1, 1, 1}};
  const auto with = [](json b) { return material_with("solid", std::move(b)); };
  expect_error(with({{"colors", two}}), {at + "/pattern", "missing"});
  expect_error(with({{"pattern", "marble"}}), {at + "/colors", "missing"});
  expect_error(with({{"pattern", "marbel"}, {"colors", two}}), {at + "/pattern", "did you mean \"marble\""});
  expect_error(with({{"pattern", "checker"}, {"colors", two}}), {at + "/pattern", "expected one of", "wood"});
  expect_error(with({{"pattern", "wood"}, {"colors", {{0, 0, 0}}}}), {at + "/colors", "two colours", "got 1"});
  expect_error(with({{"pattern", "wood"}, {"colors", {{0, 0, 0}, {1, 1, 1}, {1, 1, 1}}}}), {at + "/colors", "got 3"});
  expect_error(with({{"pattern", "wood"}, {"colors", json::array()}}), {at + "/colors"});
  expect_error(with({{"pattern", "wood"}, {"colors", {0, 0}}}), {at + "/colors/0", "array"});
  expect_error(with({{"pattern", "wood"}, {"colors", {{0, 0, 0}, {1, -1, 1}}}}), {at + "/colors/1"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"frequency", 0}}), {at + "/frequency", "> 0"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"frequency", -2}}), {at + "/frequency"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"turbulence", -0.1}}), {at + "/turbulence"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"octaves", 0}}), {at + "/octaves", "[1, 16]"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"octaves", 17}}), {at + "/octaves", "[1, 16]"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"octaves", 2.5}}), {at + "/octaves", "integer"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"frequncy", 2}}), {at + "/frequncy", "frequency"});
  expect_error(with({{"pattern", "wood"}, {"colors", two}, {"file", "a.png"}}), {at + "/file", "unknown key"});
  expect_error(with("marble"), {at, "expected an object"});
}

TEST(SolidKeys, OdTextureBesideSolidTexture) {
  json j = minimal();
  j["materials"] = {{"m", {{"solid", {{"pattern", "noise"}, {"colors", {{0, 0, 0}, {1, 1, 1}}}}},
                           {"texture", {{"file", "a.png"}}}}}};
  j["objects"][0]["material"] = "m";
  expect_error(j, {"/materials/m/solid", "solid texture and an \"Od\" texture", "§5"});
  // Another target beside a solid texture is fine.
  j["materials"]["m"]["texture"]["target"] = "kd";
  const Scene s = parse(j);
  EXPECT_TRUE(s.materials[0].solid);
  EXPECT_EQ(s.materials[0].textures.at(0).target, TextureTarget::kd);
}

// ---------------------------------------------------------------------------
// Phong-only surface detail, named at the object

TEST(SurfaceDetailChecks, FlatAndGouraudTakeOnlyOdTextures) {
  for (const char* shading : {"flat", "gouraud"}) {
    json j = material_with("texture", {{"file", "a.png"}});
    j["objects"][0]["shading"] = shading;
    EXPECT_NO_THROW(parse(j)) << shading;  // Od: Od ⊙ D + Sp
    for (const char* target : {"Os", "kd", "ks", "kt"}) {
      j["materials"]["m"]["texture"]["target"] = target;
      expect_error(j, {"/objects/0/shading", "material \"m\"", std::string("\"") + target + "\" texture",
                       "phong", shading, "§5"});
    }
    json b = material_with("bump", {{"file", "h.png"}});
    b["objects"][0]["shading"] = shading;
    expect_error(b, {"/objects/0/shading", "bump map", "phong", "§6"});
    json solid = material_with("solid", {{"pattern", "marble"}, {"colors", {{0, 0, 0}, {1, 1, 1}}}});
    solid["objects"][0]["shading"] = shading;
    EXPECT_NO_THROW(parse(solid)) << shading;  // solid textures work in every model (SPEC §6)
  }
  json j = material_with("texture", {{"file", "a.png"}, {"target", "ks"}});
  j["objects"][0]["shading"] = "phong";
  EXPECT_NO_THROW(parse(j));
}

TEST(SurfaceDetailChecks, TheOffendingObjectIsNamed) {
  json j = material_with("bump", {{"file", "h.png"}});
  j["materials"]["plain"] = json::object();
  j["objects"] = json::array({{{"mesh", {{"primitive", "plane"}}}, {"material", "plain"}, {"shading", "flat"}},
                              {{"mesh", {{"primitive", "plane"}}}, {"material", "m"}},
                              {{"mesh", {{"primitive", "plane"}}}, {"material", "m"}, {"shading", "gouraud"}}});
  expect_error(j, {"/objects/2/shading", "bump map"});
}

// ---------------------------------------------------------------------------
// object.details

TEST(DetailKeys, MeshAndMaterial) {
  json j = minimal();
  j["materials"] = {{"m", json::object()}, {"paint", {{"Od", {1, 0, 0}}}}};
  j["objects"][0]["material"] = "m";
  j["objects"][0]["details"] = json::array({{{"mesh", "door.obj"}, {"material", "paint"}},
                                            {{"mesh", {{"primitive", "plane"}, {"size", 0.5}}}, {"material", "m"}}});
  const Scene s = parse(j, "/house");
  const Object& o = s.objects[0];
  ASSERT_EQ(o.details.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<MeshFile>(o.details[0].mesh));
  EXPECT_EQ(std::get<MeshFile>(o.details[0].mesh).path, "/house/door.obj");
  EXPECT_EQ(s.materials[size_t(o.details[0].material)].name, "paint");
  ASSERT_TRUE(std::holds_alternative<Primitive>(o.details[1].mesh));
  EXPECT_EQ(std::get<Primitive>(o.details[1].mesh).kind, "plane");
  EXPECT_EQ(std::get<Primitive>(o.details[1].mesh).size, 0.5);
  EXPECT_EQ(s.materials[size_t(o.details[1].material)].name, "m");
  EXPECT_TRUE(parse(minimal()).objects[0].details.empty());
  j["objects"][0]["details"] = json::array();
  EXPECT_TRUE(parse(j).objects[0].details.empty());
}

TEST(DetailKeys, BadInput) {
  const std::string at = "/objects/0/details";
  const auto with = [](json d) {
    json j = minimal();
    j["materials"] = {{"m", json::object()},
                      {"glass", {{"kt", 0.5}}},
                      {"veil", {{"texture", {{"file", "a.png"}, {"target", "kt"}}}}},
                      {"shiny", {{"texture", {{"file", "a.png"}, {"target", "ks"}}}}}};
    j["objects"][0]["material"] = "m";
    j["objects"][0]["details"] = std::move(d);
    return j;
  };
  expect_error(with(json::object()), {at, "array"});
  expect_error(with(json::array({"door.obj"})), {at + "/0", "expected an object"});
  expect_error(with(json::array({{{"material", "m"}}})), {at + "/0/mesh", "missing"});
  expect_error(with(json::array({{{"mesh", "door.obj"}}})), {at + "/0/material", "missing"});
  expect_error(with(json::array({{{"mesh", "door.obj"}, {"material", "n"}}})), {at + "/0/material", "unknown material \"n\""});
  expect_error(with(json::array({{{"mesh", "door.obj"}, {"material", "glas"}}})), {at + "/0/material", "did you mean \"glass\""});
  expect_error(with(json::array({{{"mesh", "door.obj"}, {"material", "m"}, {"shading", "flat"}}})),
               {at + "/0/shading", "unknown key"});
  expect_error(with(json::array({{{"mesh", {{"primitive", "cone"}}}, {"material", "m"}}})), {at + "/0/mesh/primitive"});
  expect_error(with(json::array({{{"mesh", ""}, {"material", "m"}}})), {at + "/0/mesh", "path is empty"});
  expect_error(with(json::array({{{"mesh", "a.obj"}, {"material", "m"}}, {{"mesh", "b.obj"}, {"material", "glass"}}})),
               {at + "/1/material", "\"glass\" is transparent", "kt > 0", "opaque", "§6"});
  expect_error(with(json::array({{{"mesh", "a.obj"}, {"material", "veil"}}})),
               {at + "/0/material", "\"veil\" is transparent", "\"kt\" texture"});
  // A detail is shaded as its base would be: the base's model decides.
  json j = with(json::array({{{"mesh", "a.obj"}, {"material", "shiny"}}}));
  EXPECT_NO_THROW(parse(j));
  j["objects"][0]["shading"] = "gouraud";
  expect_error(j, {"/objects/0/shading", "detail 0's material \"shiny\"", "\"ks\" texture"});
}

}  // namespace
}  // namespace clshade
