// Reading the bench suite: each section by its own function through Field
// (base/json_field.h), then the cases expanded and their scenes parsed.
#include "app/bench/suite.h"

#include <array>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "base/errors.h"
#include "base/json_field.h"
#include "backend/options.h"
#include "scene/loader.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

const char* kFormat = "clshade-bench/1";

std::string resolve(const std::string& dir, const std::string& p) {
  const fs::path path(p);
  // Absolute: the effective scene is also written elsewhere, for the peer.
  return fs::absolute(path.is_absolute() || dir.empty() ? path : fs::path(dir) / path).lexically_normal().string();
}

std::optional<Shading> shading_named(const std::string& s) {
  if (s == "flat") return Shading::Flat;
  if (s == "gouraud") return Shading::Gouraud;
  if (s == "phong") return Shading::Phong;
  return std::nullopt;
}

Shading read_shading(const Field& f) {
  const std::string s = f.text();
  const auto shading = shading_named(s);
  f.check(shading.has_value(), "unknown shading \"" + s + "\"; expected one of: flat, gouraud, phong");
  return *shading;
}

TextureFilter read_texture_filter(const Field& f) {
  static const char* names[] = {"nearest", "bilinear", "trilinear", "area"};
  for (int k = 0; k < 4; ++k)
    if (f.text() == names[k]) return TextureFilter(k);
  f.fail("unknown texture filter \"" + f.text() + "\"; expected nearest, bilinear, trilinear or area");
}

BenchVariant read_variant(const Field& f, const std::string& name) {
  f.object({"description", "disables", "pow", "generic", "fast_math", "simd", "tile", "light_cull", "light_threshold",
            "skip_background", "accumulate", "shading", "texels", "texture_filter"});
  BenchVariant v;
  v.name = name;
  auto flag = [&](const char* key, std::optional<bool>& out) {
    if (auto x = f.get(key)) {
      x->check(x->raw().is_boolean(), "expected true or false, got " + article(x->raw()));
      out = x->raw().get<bool>();
    }
  };
  if (auto x = f.get("description")) v.description = x->text();
  if (auto x = f.get("disables")) v.disables = x->text();
  if (auto x = f.get("pow")) {
    v.pow = x->text();
    PowMethod m;
    x->check(parse_pow_method(*v.pow, &m), "unknown power method \"" + *v.pow + "\"");
  }
  flag("generic", v.generic);
  flag("fast_math", v.fast_math);
  flag("simd", v.simd);
  flag("light_cull", v.light_cull);
  flag("skip_background", v.skip_background);
  if (auto x = f.get("tile")) {
    v.tile = x->integer(8, 64);
    x->check(*v.tile == 8 || *v.tile == 16 || *v.tile == 32 || *v.tile == 64, "a tile side is 8, 16, 32 or 64");
  }
  if (auto x = f.get("light_threshold")) v.light_threshold = x->number(0, 0.999999);
  if (auto x = f.get("accumulate")) {
    const std::string a = x->text();
    x->check(a == "float" || a == "double", "unknown accumulation \"" + a + "\"; expected float or double");
    v.double_accumulation = a == "double";
  }
  if (auto x = f.get("shading")) v.shading = read_shading(*x);
  if (auto x = f.get("texels")) {
    TexelFormat t;
    x->check(parse_texel_format(x->text(), &t), "unknown texel format \"" + x->text() + "\"; expected float, half or srgb8");
    v.texels = t;
  }
  if (auto x = f.get("texture_filter")) v.texture_filter = read_texture_filter(*x);
  return v;
}

// A value or a list of values: each becomes one case.
std::vector<Field> one_or_many(const Field& f) {
  if (f.raw().is_array() && !(f.raw().size() == 2 && f.raw()[0].is_number())) return f.elements();
  return {f};
}

class SuiteReader {
 public:
  SuiteReader(ojson doc, const std::string& name, const std::string& dir)
      : name_(name), dir_(dir), doc_(std::move(doc)) {}

  BenchSuite read() {
    const Field top(name_, doc_, "");
    top.object({"format", "description", "runs", "light_sets", "variants", "cases"});
    const Field format = top.at("format");
    format.check(format.text() == kFormat, fmt::format("unknown format \"{}\"; expected \"{}\"", format.text(), kFormat));
    suite_.path = name_;
    if (auto v = top.get("description")) suite_.description = v->text();
    if (auto v = top.get("runs")) suite_.runs = v->integer(1, 10000);
    if (auto v = top.get("light_sets")) {
      v->check(v->raw().is_object(), "expected an object of named light lists");
      for (const auto& [key, value] : v->raw().items()) {
        const Field set(name_, value, json_child(v->path(), key));
        set.elements();  // a non-empty array; the scene loader checks each light
        light_sets_.emplace(key, value);
      }
    }
    suite_.variants.emplace_back();
    suite_.variants.back().name = "default";
    suite_.variants.back().description = "the renderer's defaults";
    if (auto v = top.get("variants")) {
      v->check(v->raw().is_object(), "expected an object of named variants");
      for (const auto& [key, value] : v->raw().items()) {
        const Field item(name_, value, json_child(v->path(), key));
        item.check(key != "default" && key != "llvmpipe", "\"" + key + "\" is a reserved variant name");
        suite_.variants.push_back(read_variant(item, key));
      }
    }
    for (const Field& c : top.at("cases").elements()) read_case(c);
    std::set<std::string> names;
    for (const BenchCase& c : suite_.cases)
      if (!names.insert(c.name).second) top.at("cases").fail("two cases are named \"" + c.name + "\"");
    return std::move(suite_);
  }

 private:
  void read_case(const Field& f) {
    f.object({"name", "scene", "overrides", "shading", "lights", "size", "mesh", "variants", "series", "peer",
              "reference_filter"});
    BenchCase base;
    base.group = f.at("name").text();
    const Field scene = f.at("scene");
    base.scene_path = resolve(dir_, scene.text());
    if (!fs::exists(base.scene_path)) scene.fail("scene file not found: " + base.scene_path);
    ojson doc = load_strict_json(base.scene_path, "scene file");
    if (auto v = f.get("overrides")) {
      v->check(v->raw().is_object(), "expected an object (an RFC 7396 merge patch onto the scene)");
      doc.merge_patch(v->raw());
    }
    absolute_files(doc, fs::path(base.scene_path).parent_path().string());
    if (auto v = f.get("series")) {
      base.series = v->text();
      v->check(base.series == "triangles" || base.series == "pixels",
               "unknown series \"" + base.series + "\"; expected triangles or pixels");
    }
    if (auto v = f.get("peer")) {
      v->check(v->raw().is_boolean(), "expected true or false");
      base.peer = v->raw().get<bool>();
    }
    if (auto v = f.get("reference_filter")) base.reference_filter = read_texture_filter(*v);
    base.variants.push_back("default");
    if (auto v = f.get("variants")) {
      for (const Field& n : v->elements()) {
        const std::string name = n.text();
        if (name == "default") continue;
        const bool known = std::any_of(suite_.variants.begin(), suite_.variants.end(),
                                       [&](const BenchVariant& x) { return x.name == name; });
        n.check(known, "no variant is named \"" + name + "\" in /variants");
        base.variants.push_back(name);
      }
    }
    // The case axes, slowest first: mesh, shading, lights, size.
    const auto none = std::vector<std::optional<Field>>{std::nullopt};
    auto axis = [&](const char* key) {
      std::vector<std::optional<Field>> out;
      if (auto v = f.get(key))
        for (const Field& x : one_or_many(*v)) out.emplace_back(x);
      return out.empty() ? none : out;
    };
    const auto meshes = axis("mesh"), shadings = axis("shading"), lights = axis("lights"), sizes = axis("size");
    // A case's name shows the values of the axes that vary.
    named_ = {meshes.size() > 1, shadings.size() > 1, lights.size() > 1, sizes.size() > 1};
    for (const auto& m : meshes)
      for (const auto& s : shadings)
        for (const auto& l : lights)
          for (const auto& z : sizes) expand(base, doc, f, m, s, l, z);
  }

  void expand(const BenchCase& base, ojson doc, const Field& f, const std::optional<Field>& mesh,
              const std::optional<Field>& shading, const std::optional<Field>& lights,
              const std::optional<Field>& size) {
    BenchCase c = base;
    std::vector<std::string> parts{base.group};
    auto name_part = [&](int axis, const std::string& value) {
      if (named_[axis]) parts.push_back(value);
    };
    if (mesh) {
      const std::string path = resolve(dir_, mesh->text());
      bool any = false;
      // Mesh files only: a floor or other primitive stays as it is.
      for (auto& obj : doc["objects"])
        if (obj.contains("mesh") && obj["mesh"].is_string()) obj["mesh"] = path, any = true;
      mesh->check(any, "the scene has no object with a mesh file to replace");
      c.mesh = fs::path(path).stem().string();
      name_part(0, c.mesh);
    }
    if (shading) {
      const std::string s = shading->text();
      (void)read_shading(*shading);
      for (auto& obj : doc["objects"]) obj["shading"] = s;
      c.shading = s;
      name_part(1, s);
      // A variant that sets this very model changes nothing here.
      c.variants.erase(std::remove_if(c.variants.begin(), c.variants.end(),
                                      [&](const std::string& v) {
                                        const auto& sh = suite_.variant(v).shading;
                                        return sh && *sh == read_shading(*shading);
                                      }),
                       c.variants.end());
    }
    if (lights) {
      const std::string s = lights->text();
      const auto it = light_sets_.find(s);
      lights->check(it != light_sets_.end(), "no light set is named \"" + s + "\" in /light_sets");
      doc["lights"] = it->second;
      c.lights = s;
      name_part(2, s);
    }
    if (size) {
      const auto wh = size->elements();
      size->check(wh.size() == 2, "expected [width, height]");
      const int w = wh[0].integer(1, 16384), h = wh[1].integer(1, 16384);
      doc["image"]["width"] = w;
      doc["image"]["height"] = h;
      name_part(3, fmt::format("{}x{}", w, h));
    }
    c.name = fmt::format("{}", fmt::join(parts, "/"));
    c.scene_json = doc;
    try {
      c.scene = read_scene(doc, base.scene_path, fs::path(base.scene_path).parent_path().string());
    } catch (const InputError& err) {
      f.fail(fmt::format("case \"{}\": scene {}: {}: {}", c.name, base.scene_path,
                         err.place().empty() ? "top level" : err.place(), err.problem()));
    }
    suite_.cases.push_back(std::move(c));
  }

  // The effective scene is written out (for the peer, and beside the case's
  // results): every file it names — meshes, detail meshes, displacement,
  // texture and bump maps, whether from the scene or from the case's
  // overrides, which are written relative to the scene file too — must
  // resolve from anywhere.
  static void absolute_files(ojson& doc, const std::string& scene_dir) {
    const auto absolute = [&](ojson& owner, const char* key) {
      if (owner.is_object() && owner.contains(key) && owner[key].is_string())
        owner[key] = resolve(scene_dir, owner[key].get<std::string>());
    };
    if (doc.contains("objects") && doc["objects"].is_array())
      for (auto& obj : doc["objects"]) {
        if (!obj.is_object()) continue;
        absolute(obj, "mesh");
        if (obj.contains("displacement")) absolute(obj["displacement"], "file");
        if (obj.contains("details") && obj["details"].is_array())
          for (auto& detail : obj["details"]) absolute(detail, "mesh");
      }
    if (doc.contains("materials") && (doc["materials"].is_object() || doc["materials"].is_array()))
      for (auto& material : doc["materials"]) {
        if (!material.is_object()) continue;
        if (material.contains("bump")) absolute(material["bump"], "file");
        if (!material.contains("texture")) continue;
        ojson& texture = material["texture"];
        if (texture.is_array())
          for (auto& t : texture) absolute(t, "file");
        else
          absolute(texture, "file");
      }
  }

  std::string name_, dir_;
  ojson doc_;
  std::map<std::string, ojson> light_sets_;
  std::array<bool, 4> named_{};
  BenchSuite suite_;
};

}  // namespace

const BenchVariant& BenchSuite::variant(const std::string& name) const {
  for (const auto& v : variants)
    if (v.name == name) return v;
  throw std::out_of_range("no bench variant " + name);
}

BenchSuite parse_bench_suite(const std::string& text, const std::string& name, const std::string& dir) {
  return SuiteReader(parse_strict_json(text, name), name, dir).read();
}

BenchSuite load_bench_suite(const std::string& path) {
  return SuiteReader(load_strict_json(path, "bench suite"), path, fs::path(path).parent_path().string()).read();
}

std::vector<const BenchCase*> select_cases(const BenchSuite& suite, const std::string& filter) {
  std::vector<const BenchCase*> out;
  for (const BenchCase& c : suite.cases)
    if (filter.empty() || c.name.find(filter) != std::string::npos) out.push_back(&c);
  return out;
}

}  // namespace clshade
