// Scene file reading and validation (SPEC §9). The file is parsed by the one
// JSON reader (base/strict_json.h: duplicate keys, nesting depth and syntax
// errors refused with line/column), then each section is read by its own
// function through Field (base/json_field.h), which knows its JSON path so
// that every error can name the place. Nothing is defaulted silently: an
// unknown key is an error.
#include "scene/loader.h"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <glm/glm.hpp>

#include "base/errors.h"
#include "base/json_field.h"
#include "base/strict_json.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Sections

const char* kFormat = "clshade-scene/1";

ImageSettings read_image(const Field& n) {
  n.object({"width", "height", "background", "mapping", "encoding", "max_layers"});
  ImageSettings im;
  if (auto v = n.get("width")) im.width = v->integer(1, 16384);
  if (auto v = n.get("height")) im.height = v->integer(1, 16384);
  if (auto v = n.get("background")) im.background = v->color();
  if (auto v = n.get("mapping"))
    im.mapping = v->choice<Mapping>(
        {{"clamp", Mapping::Clamp}, {"scale_pixel", Mapping::ScalePixel}, {"scale_image", Mapping::ScaleImage}});
  if (auto v = n.get("encoding"))
    im.encoding = v->choice<Encoding>({{"linear", Encoding::Linear}, {"srgb", Encoding::SRGB}});
  if (auto v = n.get("max_layers")) im.max_layers = v->integer(1, kMaxLayers);
  return im;
}

// fovy belongs to perspective and height to orthographic; a key for the other
// projection would be silently ignored, so it is an error like a typo.
void read_projection(const Field& n, Camera& c) {
  if (auto v = n.get("projection"))
    c.projection = v->choice<Projection>(
        {{"perspective", Projection::Perspective}, {"orthographic", Projection::Orthographic}});
  if (c.projection == Projection::Orthographic) {
    if (auto v = n.get("fovy")) v->fail("\"fovy\" applies only to the perspective projection");
    c.height = n.at("height").above(0);
  } else {
    if (auto v = n.get("height"))
      v->fail("\"height\" applies only to \"projection\": \"orthographic\"");
    if (auto v = n.get("fovy")) c.fovy = v->open(0, 180);
  }
}

Camera read_camera(const Field& n) {
  n.object({"eye", "target", "up", "fovy", "near", "far", "projection", "height"});
  Camera c;
  c.eye = n.at("eye").vec3();
  const Field target = n.at("target");
  c.target = target.vec3();
  target.check(c.target != c.eye, "target must differ from eye");
  if (auto v = n.get("up")) {
    c.up = v->nonzero_vec3();
    const glm::dvec3 view = glm::normalize(c.target - c.eye);
    v->check(glm::length(glm::cross(view, glm::normalize(c.up))) > 1e-9,
             "up is parallel to the view direction (target - eye)");
  } else {
    const glm::dvec3 view = glm::normalize(c.target - c.eye);
    target.check(glm::length(glm::cross(view, c.up)) > 1e-9,
                 "the view direction is parallel to the default up [0, 1, 0]; give \"up\"");
  }
  read_projection(n, c);
  if (auto v = n.get("near")) c.near = v->above(0);
  if (auto v = n.get("far")) {
    c.far = v->number();
    v->check(c.far > c.near, fmt::format("far must be > near ({}) (got {})", c.near, c.far));
  } else {
    n.check(c.far > c.near, fmt::format("near ({}) must be < the default far ({})", c.near, c.far));
  }
  return c;
}

DepthCue read_depth_cue(const Field& n) {
  n.object({"front", "back", "s_front", "s_back", "color"});
  DepthCue d;
  d.front = n.at("front").number();
  const Field back = n.at("back");
  d.back = back.number();
  back.check(d.front <= d.back, fmt::format("back must be >= front ({}) (got {})", d.front, d.back));
  if (auto v = n.get("s_front")) d.s_front = v->number(0, 1);
  if (auto v = n.get("s_back")) d.s_back = v->number(0, 1);
  if (auto v = n.get("color")) d.color = v->color();
  return d;
}

// ---- lights

const std::vector<std::string> kLightKeys = {"type",     "position", "direction", "intensity",
                                             "attenuation", "exponent", "cutoff", "flaps",
                                             "shadows",  "shadow_method"};

// Which light kinds each kind-specific key belongs to.
void check_light_keys(const Field& n, LightType type) {
  const bool point = type == LightType::Point, dir = type == LightType::Directional,
             spot = type == LightType::Spot;
  const std::vector<std::tuple<const char*, bool, const char*>> rules = {
      {"position", !dir, "point and spot lights"},
      {"attenuation", !dir, "point and spot lights"},
      {"direction", !point, "directional and spot lights"},
      {"exponent", spot, "spot lights"},
      {"cutoff", spot, "spot lights"},
      {"flaps", spot, "spot lights"},
  };
  for (const auto& [key, ok, owners] : rules) {
    if (auto v = n.get(key); v && !ok) v->fail(fmt::format("\"{}\" applies only to {}", key, owners));
  }
}

glm::dvec3 read_attenuation(const Field& n) {
  const glm::dvec3 c = n.color();  // same check: each >= 0
  n.check(c != glm::dvec3(0), "attenuation coefficients must not all be zero");
  return c;
}

// One world-space axis range [lo, hi] of Warn's flaps.
void read_flap(const Field& n, int axis, Flaps& f) {
  const auto r = n.numbers(2);
  n.check(r[0] <= r[1], fmt::format("expected [lo, hi] with lo <= hi (got [{}, {}])", r[0], r[1]));
  f.has[axis] = true;
  f.lo[axis] = r[0];
  f.hi[axis] = r[1];
}

Flaps read_flaps(const Field& n) {
  n.object({"x", "y", "z"});
  Flaps f;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (auto v = n.get(axes[a])) read_flap(*v, a, f);
  return f;
}

Light read_light(const Field& n) {
  n.object(kLightKeys);
  Light l;
  l.type = n.at("type").choice<LightType>(
      {{"point", LightType::Point}, {"directional", LightType::Directional}, {"spot", LightType::Spot}});
  check_light_keys(n, l.type);
  if (l.type != LightType::Directional) l.position = n.at("position").vec3();
  if (l.type != LightType::Point) l.direction = glm::normalize(n.at("direction").nonzero_vec3());
  if (auto v = n.get("intensity")) l.intensity = v->color();
  if (auto v = n.get("attenuation")) l.attenuation = read_attenuation(*v);
  if (auto v = n.get("exponent")) l.exponent = v->at_least(0);
  if (auto v = n.get("cutoff")) l.cutoff = v->number(0, 180);
  if (auto v = n.get("flaps")) l.flaps = read_flaps(*v);
  if (auto v = n.get("shadows")) {
    l.shadows = v->boolean();
  }
  if (auto v = n.get("shadow_method"))
    l.shadow_method = v->choice<ShadowMethod>(
        {{"auto", ShadowMethod::Auto},
         {"zpass", ShadowMethod::ZPass},
         {"zfail", ShadowMethod::ZFail},
         {"raycast", ShadowMethod::Raycast}});
  return l;
}

// ---- meshes

Primitive read_primitive(const Field& n) {
  n.check(n.raw().is_object(), "expected an object, got " + article(n.raw()));
  Primitive p;
  p.kind = n.at("primitive").choice<std::string>(
      {{"sphere", "sphere"}, {"uv_sphere", "uv_sphere"}, {"plane", "plane"}, {"cube", "cube"}, {"torus", "torus"}});
  if (p.kind == "sphere") {
    n.object({"primitive", "subdivisions"});
    if (auto v = n.get("subdivisions")) p.subdivisions = v->integer(0, 8);
  } else if (p.kind == "uv_sphere") {
    n.object({"primitive", "segments", "rings"});
    if (auto v = n.get("segments")) p.segments = v->integer(3, 2048);
    if (auto v = n.get("rings")) p.rings = v->integer(2, 1024);
  } else if (p.kind == "plane" || p.kind == "cube") {
    n.object({"primitive", "size"});
    if (auto v = n.get("size")) p.size = v->above(0);
  } else {  // torus
    n.object({"primitive", "major_radius", "minor_radius", "segments", "rings"});
    if (auto v = n.get("major_radius")) p.major_radius = v->above(0);
    if (auto v = n.get("minor_radius")) p.minor_radius = v->above(0);
    if (auto v = n.get("segments")) p.segments = v->integer(3, 2048);
    if (auto v = n.get("rings")) p.rings = v->integer(3, 1024);
    if (p.minor_radius >= p.major_radius) {
      const Field at = n.get("minor_radius").value_or(n);
      at.fail(fmt::format("minor_radius ({}) must be < major_radius ({})", p.minor_radius, p.major_radius));
    }
  }
  return p;
}

// A path is kept as given when absolute, else resolved against the scene's
// folder; it is not opened here (the reader that opens it reports a missing
// file: the mesh loader, or for a height map the geometry builder).
std::string read_resolved_path(const Field& n, const std::string& base_dir, const char* what) {
  const std::string s = n.text(true);
  n.check(!s.empty(), fmt::format("{} path is empty", what));
  fs::path p(s);
  if (!p.is_absolute() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

MeshFile read_mesh_path(const Field& n, const std::string& base_dir) {
  return MeshFile{read_resolved_path(n, base_dir, "mesh")};
}

MeshSource read_mesh(const Field& n, const std::string& base_dir) {
  if (n.raw().is_string()) return read_mesh_path(n, base_dir);
  n.check(n.raw().is_object(),
          "expected a mesh file path (string) or a primitive ({\"primitive\": ...}), got " + article(n.raw()));
  return read_primitive(n);
}

Transform read_transform(const Field& n) {
  n.object({"translate", "rotate", "scale"});
  Transform t;
  if (auto v = n.get("translate")) t.translate = v->vec3();
  if (auto v = n.get("rotate")) {
    const auto r = v->numbers(4);
    const glm::dvec3 axis(r[0], r[1], r[2]);
    v->check(glm::length(axis) > 0, "rotation axis [ax, ay, az] must not be zero");
    t.rotate_axis = glm::normalize(axis);
    t.rotate_degrees = r[3];
  }
  if (auto v = n.get("scale")) {
    if (v->raw().is_number()) {
      t.scale = glm::dvec3(v->above(0));
    } else {
      t.scale = v->vec3();
      v->check(t.scale.x > 0 && t.scale.y > 0 && t.scale.z > 0,
               fmt::format("each scale factor must be > 0 (got [{}, {}, {}])", t.scale.x, t.scale.y, t.scale.z));
    }
  }
  return t;
}

NormalOptions read_normals(const Field& n, bool from_file) {
  n.object({"weighting", "source", "crease_angle"});
  NormalOptions o;
  if (auto v = n.get("weighting"))
    o.weighting = v->choice<NormalWeighting>(
        {{"angle", NormalWeighting::Angle}, {"area", NormalWeighting::Area}, {"uniform", NormalWeighting::Uniform}});
  if (auto v = n.get("source")) {
    o.source = v->choice<NormalSource>({{"computed", NormalSource::Computed}, {"file", NormalSource::File}});
    v->check(from_file || o.source != NormalSource::File,
             "\"source\": \"file\" needs a mesh file; primitives have no stored normals");
  }
  if (auto v = n.get("crease_angle")) o.crease_angle = v->number(0, 180);
  return o;
}

// ---- texture targets (SPEC §5)

const std::vector<std::pair<std::string, TextureTarget>> kTextureTargets = {
    {"Od", TextureTarget::Od}, {"Os", TextureTarget::Os}, {"kd", TextureTarget::kd},
    {"ks", TextureTarget::ks}, {"kt", TextureTarget::kt}};

TextureTarget read_texture_target(const Field& n) { return n.choice<TextureTarget>(kTextureTargets); }

std::string texture_target_name(TextureTarget t) {
  for (const auto& [name, value] : kTextureTargets)
    if (value == t) return name;
  return "?";
}

// ---- displacement (SPEC §6, coordinates as in §5)

// mapping, axis, scale_uv and offset: the keys every texture-like section
// shares. "axis" belongs to the planar mapping alone.
TextureCoordinates read_texture_coordinates(const Field& n) {
  TextureCoordinates c;
  if (auto v = n.get("mapping"))
    c.mapping = v->choice<UvMapping>({{"uv", UvMapping::Uv},
                                      {"planar", UvMapping::Planar},
                                      {"cylindrical", UvMapping::Cylindrical},
                                      {"spherical", UvMapping::Spherical}});
  if (auto v = n.get("axis")) {
    v->check(c.mapping == UvMapping::Planar, "\"axis\" applies only to \"mapping\": \"planar\"");
    c.axis = v->choice<PlanarAxis>(
        {{"auto", PlanarAxis::Auto}, {"x", PlanarAxis::X}, {"y", PlanarAxis::Y}, {"z", PlanarAxis::Z}});
  }
  if (auto v = n.get("scale_uv")) {
    const auto r = v->numbers(2);
    c.scale_uv = {r[0], r[1]};
  }
  if (auto v = n.get("offset")) {
    const auto r = v->numbers(2);
    c.offset = {r[0], r[1]};
  }
  return c;
}

Wrap read_wrap(const Field& n) {
  return n.choice<Wrap>({{"repeat", Wrap::Repeat}, {"clamp", Wrap::Clamp}, {"mirror", Wrap::Mirror}});
}

Displacement read_displacement(const Field& n, const std::string& base_dir) {
  n.object({"file", "scale", "subdivide", "mapping", "axis", "wrap", "scale_uv", "offset"});
  Displacement d;
  d.file = read_resolved_path(n.at("file"), base_dir, "height map");
  if (auto v = n.get("scale")) d.scale = v->number();
  if (auto v = n.get("subdivide")) d.subdivide = v->integer(0, 8);
  if (auto v = n.get("wrap")) d.wrap = read_wrap(*v);
  d.coordinates = read_texture_coordinates(n);
  return d;
}

// ---- textures, bump maps and solid textures (SPEC §5, §6)

Texture read_texture(const Field& n, const std::string& base_dir) {
  n.object({"file", "mapping", "axis", "wrap", "filter", "target", "colorspace", "scale_uv", "offset"});
  Texture t;
  t.file = read_resolved_path(n.at("file"), base_dir, "texture");
  t.coordinates = read_texture_coordinates(n);
  if (auto v = n.get("wrap")) t.wrap = read_wrap(*v);
  if (auto v = n.get("filter"))
    t.filter = v->choice<TextureFilter>({{"nearest", TextureFilter::Nearest},
                                         {"bilinear", TextureFilter::Bilinear},
                                         {"trilinear", TextureFilter::Trilinear},
                                         {"area", TextureFilter::Area}});
  if (auto v = n.get("target")) t.target = read_texture_target(*v);
  if (auto v = n.get("colorspace"))
    t.colorspace = v->choice<ColorSpace>({{"srgb", ColorSpace::SRGB}, {"linear", ColorSpace::Linear}});
  return t;
}

// One texture object or a list of them, at most one per target.
std::vector<Texture> read_textures(const Field& n, const std::string& base_dir) {
  std::vector<Texture> list;
  if (!n.raw().is_array()) {
    n.check(n.raw().is_object(), "expected a texture object or a list of them, got " + article(n.raw()));
    list.push_back(read_texture(n, base_dir));
    return list;
  }
  for (const Field& item : n.elements(true)) {
    Texture t = read_texture(item, base_dir);
    for (const Texture& earlier : list)
      if (earlier.target == t.target)
        item.get("target").value_or(item).fail(
            fmt::format("two textures with the target \"{}\" (one texture per target, SPEC §5)",
                        texture_target_name(t.target)));
    list.push_back(std::move(t));
  }
  return list;
}

BumpMap read_bump(const Field& n, const std::string& base_dir) {
  n.object({"file", "scale", "mapping", "axis", "wrap", "scale_uv", "offset"});
  BumpMap b;
  b.file = read_resolved_path(n.at("file"), base_dir, "bump map");
  if (auto v = n.get("scale")) b.scale = v->number();
  if (auto v = n.get("wrap")) b.wrap = read_wrap(*v);
  b.coordinates = read_texture_coordinates(n);
  return b;
}

// SPEC §6 gives the defaults; the ranges are the project's (docs/inputs.md).
constexpr int kMaxSolidOctaves = 16;

SolidTexture read_solid(const Field& n) {
  n.object({"pattern", "colors", "frequency", "turbulence", "octaves"});
  SolidTexture s;
  s.pattern = n.at("pattern").choice<SolidPattern>({{"marble", SolidPattern::Marble},
                                                    {"wood", SolidPattern::Wood},
                                                    {"noise", SolidPattern::Noise},
                                                    {"turbulence", SolidPattern::Turbulence}});
  const Field colors = n.at("colors");
  const auto pair = colors.elements();
  colors.check(pair.size() == 2, fmt::format("expected two colours [c0, c1], got {}", pair.size()));
  s.colors[0] = pair[0].color();
  s.colors[1] = pair[1].color();
  if (auto v = n.get("frequency")) s.frequency = v->above(0);
  if (auto v = n.get("turbulence")) s.turbulence = v->at_least(0);
  if (auto v = n.get("octaves")) s.octaves = v->integer(1, kMaxSolidOctaves);
  return s;
}

// ---- materials

Material read_material(const std::string& name, const Field& n, const std::string& base_dir) {
  n.object({"ka", "kd", "ks", "n", "Od", "Os", "specular", "kt", "Ot", "transparency", "texture",
            "bump", "solid"});
  Material m;
  m.name = name;
  if (auto v = n.get("ka")) m.ka = v->at_least(0);
  if (auto v = n.get("kd")) m.kd = v->at_least(0);
  if (auto v = n.get("ks")) m.ks = v->at_least(0);
  if (auto v = n.get("n")) m.n = v->at_least(0);
  if (auto v = n.get("Od")) m.Od = v->color();
  if (auto v = n.get("Os")) m.Os = v->color();
  if (auto v = n.get("Ot")) m.Ot = v->color();
  if (auto v = n.get("specular"))
    m.specular = v->choice<SpecularModel>({{"phong", SpecularModel::Phong}, {"blinn", SpecularModel::Blinn}});
  if (auto v = n.get("transparency"))
    m.transparency = v->choice<TransparencyMode>({{"interpolated", TransparencyMode::Interpolated},
                                                  {"filtered", TransparencyMode::Filtered},
                                                  {"screen_door", TransparencyMode::ScreenDoor}});
  if (auto v = n.get("kt")) m.kt = v->number(0, 1);
  if (auto v = n.get("texture")) m.textures = read_textures(*v, base_dir);
  if (auto v = n.get("bump")) m.bump = read_bump(*v, base_dir);
  if (auto v = n.get("solid")) {
    m.solid = read_solid(*v);
    v->check(m.texture_for(TextureTarget::Od) == nullptr,
             "a solid texture and an \"Od\" texture both supply Od; give one of them (SPEC §5)");
  }
  return m;
}

// ---- objects

// Material names → indices; objects without "material" use the one named
// "default" (the file's own if it defines one, else SPEC §9 defaults, added once).
class MaterialTable {
 public:
  explicit MaterialTable(std::vector<Material>& list) : list_(list) {}
  int find(const Field& name_node) const {
    const std::string name = name_node.text(true);
    for (std::size_t i = 0; i < list_.size(); ++i)
      if (list_[i].name == name) return int(i);
    std::vector<std::string> names;
    for (const auto& m : list_) names.push_back(m.name);
    const std::string hint = closest_word(name, names);
    name_node.fail(fmt::format("unknown material \"{}\"{}", name,
                               hint.empty() ? (names.empty() ? std::string(" (the scene defines no materials)")
                                                             : "; defined: " + fmt::format("{}", fmt::join(names, ", ")))
                                            : fmt::format(" (did you mean \"{}\"?)", hint)));
  }
  const Material& at(int i) const { return list_[size_t(i)]; }
  int default_material() {
    for (std::size_t i = 0; i < list_.size(); ++i)
      if (list_[i].name == "default") return int(i);
    Material m;
    m.name = "default";
    list_.push_back(m);
    return int(list_.size() - 1);
  }

 private:
  std::vector<Material>& list_;
};

// object.details (SPEC §6): a mesh in the object's own space and a material
// by name, which must be opaque (a detail is drawn instead of its base).
Detail read_detail(const Field& n, const MaterialTable& materials, const std::string& base_dir) {
  n.object({"mesh", "material"});
  Detail d;
  d.mesh = read_mesh(n.at("mesh"), base_dir);
  const Field name = n.at("material");
  d.material = materials.find(name);
  const Material& m = materials.at(d.material);
  name.check(!is_transparent(m),
             fmt::format("material \"{}\" is transparent ({}); a detail's material must be opaque (SPEC §6)", m.name,
                         m.kt > 0 ? "kt > 0" : "a \"kt\" texture"));
  return d;
}

// Phong-only surface detail (SPEC §5, §6): with flat or Gouraud shading a
// material may only have an "Od" texture (or a solid texture), no bump map.
void check_shading_supports(const Field& object, const Object& o, const Material& m, const std::string& whose) {
  if (o.shading == Shading::Phong) return;
  const Field at = object.get("shading").value_or(object);
  const char* shading = o.shading == Shading::Flat ? "flat" : "gouraud";
  for (const Texture& t : m.textures)
    at.check(t.target == TextureTarget::Od,
             fmt::format("{} material \"{}\" has a \"{}\" texture, which needs \"shading\": \"phong\" (with \"{}\" "
                         "only an \"Od\" texture may be used, SPEC §5)",
                         whose, m.name, texture_target_name(t.target), shading));
  at.check(!m.bump, fmt::format("{} material \"{}\" has a bump map, which needs \"shading\": \"phong\" (not \"{}\", "
                                "SPEC §6)",
                                whose, m.name, shading));
}

void check_object_surface_detail(const Field& n, const Object& o, const std::vector<Material>& materials) {
  check_shading_supports(n, o, materials[size_t(o.material)], "its");
  for (size_t i = 0; i < o.details.size(); ++i)
    check_shading_supports(n, o, materials[size_t(o.details[i].material)], fmt::format("detail {}'s", i));
}

Object read_object(const Field& n, MaterialTable& materials, const std::string& base_dir) {
  n.object({"mesh", "material", "transform", "shading", "interpolation", "normals", "cull",
            "casts_shadows", "displacement", "details"});
  Object o;
  o.mesh = read_mesh(n.at("mesh"), base_dir);
  o.material = n.has("material") ? materials.find(*n.get("material")) : materials.default_material();
  if (auto v = n.get("transform")) o.transform = read_transform(*v);
  if (auto v = n.get("shading"))
    o.shading = v->choice<Shading>({{"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}});
  if (auto v = n.get("interpolation"))
    o.interpolation = v->choice<Interpolation>(
        {{"perspective", Interpolation::Perspective}, {"screen", Interpolation::Screen}});
  if (auto v = n.get("normals")) o.normals = read_normals(*v, std::holds_alternative<MeshFile>(o.mesh));
  if (auto v = n.get("cull")) {
    o.cull = v->choice<Cull>({{"back", Cull::Back}, {"none", Cull::None}});
    o.cull_given = true;
  }
  if (auto v = n.get("casts_shadows")) {
    o.casts_shadows = v->boolean();
    o.casts_shadows_given = true;
  }
  if (auto v = n.get("displacement")) o.displacement = read_displacement(*v, base_dir);
  if (auto v = n.get("details"))
    for (const Field& d : v->elements(true)) o.details.push_back(read_detail(d, materials, base_dir));
  return o;
}

// ---- the whole file

void read_format(const Field& n) {
  const std::string f = n.text();
  n.check(f == kFormat, fmt::format("unsupported format \"{}\" (expected \"{}\")", f, kFormat));
}

// Materials are numbered in key order (byte-wise), as they always have been:
// the order of the file's keys does not change the scene.
std::vector<std::pair<std::string, Field>> materials_in_key_order(const Field& n) {
  auto members = n.members();
  std::stable_sort(members.begin(), members.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return members;
}

void read_objects(const Field& n, Scene& s) {
  const auto items = n.elements(true);
  n.check(!items.empty(), "the scene has no objects (objects is empty)");
  MaterialTable table(s.materials);
  for (const Field& item : items) {
    s.objects.push_back(read_object(item, table, s.base_dir));
    check_object_surface_detail(item, s.objects.back(), s.materials);
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
  return read_scene(parse_strict_json(text, name), name, base_dir);
}

Scene read_scene(const ojson& root, const std::string& name, const std::string& base_dir) {
  const Field top(name, root, "");
  // "description" is free text for people (the example scenes say what they show).
  top.object({"format", "description", "image", "camera", "ambient", "depth_cue", "lights", "materials",
             "objects"});
  Scene s;
  s.path = name;
  s.base_dir = base_dir;
  if (auto v = top.get("format")) read_format(*v);
  if (auto v = top.get("description")) v->text(true);
  if (auto v = top.get("image")) s.image = read_image(*v);
  s.camera = read_camera(top.at("camera"));
  if (auto v = top.get("ambient")) s.ambient = v->color();
  if (auto v = top.get("depth_cue")) s.depth_cue = read_depth_cue(*v);
  if (auto v = top.get("lights"))
    for (const Field& l : v->elements(true)) {
      s.lights.push_back(read_light(l));
      // The kernels keep one bit per shadowed light and pixel (two 32-bit words).
      if (s.lights.back().shadows)
        l.check(shadowed_light_count(s) <= kMaxShadowedLights,
                fmt::format("at most {} lights may cast shadows (\"shadows\": true); this is shadowed light {}",
                            kMaxShadowedLights, shadowed_light_count(s)));
    }
  if (auto v = top.get("materials"))
    for (const auto& [mname, m] : materials_in_key_order(*v)) s.materials.push_back(read_material(mname, m, s.base_dir));
  read_objects(top.at("objects"), s);
  apply_material_defaults(s);
  return s;
}

Scene load_scene_file(const std::string& path) {
  const ojson root = load_strict_json(path, "scene file");
  return read_scene(root, path, fs::path(path).parent_path().string());
}

// ---------------------------------------------------------------------------
// The chapter's figure (scenes/default.json is byte-identical; a test checks).
// Columns: n = 3, 5, 10, 27, 200; rows (top to bottom): ks = 0.1, 0.25, 0.5.

const char* default_scene_json() {
  return R"json({
  "format": "clshade-scene/1",
  "description": "The chapter's figure: Phong's model on 15 spheres. Left to right n = 3, 5, 10, 27, 200; top to bottom ks = 0.1, 0.25, 0.5; ka = 0.1, kd = 0.45, one white point light up, left and in front.",
  "image": { "width": 1000, "height": 600, "background": [0, 0, 0],
             "mapping": "clamp", "encoding": "linear" },
  "camera": { "eye": [0, 0, 16], "target": [0, 0, 0], "up": [0, 1, 0],
              "fovy": 30, "near": 1, "far": 100 },
  "ambient": [1, 1, 1],
  "lights": [
    { "type": "point", "position": [-10, 10, 20], "intensity": [1, 1, 1] }
  ],
  "materials": {
    "ks0.10_n3":   { "ka": 0.1, "kd": 0.45, "ks": 0.1,  "n": 3,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.10_n5":   { "ka": 0.1, "kd": 0.45, "ks": 0.1,  "n": 5,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.10_n10":  { "ka": 0.1, "kd": 0.45, "ks": 0.1,  "n": 10,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.10_n27":  { "ka": 0.1, "kd": 0.45, "ks": 0.1,  "n": 27,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.10_n200": { "ka": 0.1, "kd": 0.45, "ks": 0.1,  "n": 200, "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.25_n3":   { "ka": 0.1, "kd": 0.45, "ks": 0.25, "n": 3,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.25_n5":   { "ka": 0.1, "kd": 0.45, "ks": 0.25, "n": 5,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.25_n10":  { "ka": 0.1, "kd": 0.45, "ks": 0.25, "n": 10,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.25_n27":  { "ka": 0.1, "kd": 0.45, "ks": 0.25, "n": 27,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.25_n200": { "ka": 0.1, "kd": 0.45, "ks": 0.25, "n": 200, "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.50_n3":   { "ka": 0.1, "kd": 0.45, "ks": 0.5,  "n": 3,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.50_n5":   { "ka": 0.1, "kd": 0.45, "ks": 0.5,  "n": 5,   "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.50_n10":  { "ka": 0.1, "kd": 0.45, "ks": 0.5,  "n": 10,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.50_n27":  { "ka": 0.1, "kd": 0.45, "ks": 0.5,  "n": 27,  "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] },
    "ks0.50_n200": { "ka": 0.1, "kd": 0.45, "ks": 0.5,  "n": 200, "Od": [0.9, 0.35, 0.1], "Os": [1, 1, 1] }
  },
  "objects": [
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.10_n3",   "shading": "phong", "transform": { "translate": [-5,  2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.10_n5",   "shading": "phong", "transform": { "translate": [-2.5, 2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.10_n10",  "shading": "phong", "transform": { "translate": [0,  2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.10_n27",  "shading": "phong", "transform": { "translate": [2.5, 2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.10_n200", "shading": "phong", "transform": { "translate": [5,  2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.25_n3",   "shading": "phong", "transform": { "translate": [-5,  0, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.25_n5",   "shading": "phong", "transform": { "translate": [-2.5, 0, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.25_n10",  "shading": "phong", "transform": { "translate": [0,  0, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.25_n27",  "shading": "phong", "transform": { "translate": [2.5, 0, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.25_n200", "shading": "phong", "transform": { "translate": [5,  0, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.50_n3",   "shading": "phong", "transform": { "translate": [-5,  -2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.50_n5",   "shading": "phong", "transform": { "translate": [-2.5, -2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.50_n10",  "shading": "phong", "transform": { "translate": [0,  -2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.50_n27",  "shading": "phong", "transform": { "translate": [2.5, -2.5, 0] } },
    { "mesh": { "primitive": "sphere", "subdivisions": 4 }, "material": "ks0.50_n200", "shading": "phong", "transform": { "translate": [5,  -2.5, 0] } }
  ]
}
)json";
}

Scene default_scene() {
  Scene s = parse_scene(default_scene_json(), "<default scene>", "");
  s.path = "";  // built-in: no file
  return s;
}

}  // namespace clshade
