// Reading the manifest: each section by its own function through Field, a
// JSON value that knows its path, so every error names the place.
#include "app/batch/manifest.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "base/errors.h"
#include "base/json_field.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

const char* kFormat = "clshade-batch/1";

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha((unsigned char)s[0]) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum((unsigned char)c) || c == '_')) return false;
  return true;
}

OrbitSpec read_orbit(const Field& f) {
  f.object({"frames", "degrees", "start", "axis", "center"});
  OrbitSpec o;
  o.frames = f.at("frames").integer(1, 1000000);
  if (auto v = f.get("degrees")) o.degrees = v->number(-36000, 36000);
  if (auto v = f.get("start")) o.start = v->number(-36000, 36000);
  if (auto v = f.get("axis")) {
    o.axis = v->vec3();
    v->check(glm::length(*o.axis) > 0, "the axis is the zero vector");
  }
  if (auto v = f.get("center")) o.center = v->vec3();
  return o;
}

// Values: a list, or a range {from, to, count, spacing} with both ends included.
std::vector<ojson> read_range(const Field& f) {
  f.object({"from", "to", "count", "spacing"});
  const double from = f.at("from").number(), to = f.at("to").number();
  const int count = f.at("count").integer(1, 1000000);
  std::string spacing = "linear";
  if (auto v = f.get("spacing")) {
    spacing = v->text();
    v->check(spacing == "linear" || spacing == "geometric",
             "unknown spacing \"" + spacing + "\"; expected one of: linear, geometric");
  }
  if (spacing == "geometric") f.check(from > 0 && to > 0, "a geometric range needs from > 0 and to > 0");
  std::vector<ojson> values;
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : double(i) / (count - 1);
    double x = spacing == "linear" ? from + (to - from) * t : from * std::pow(to / from, t);
    if (i == count - 1 && count > 1) x = to;  // the end exactly, whatever the rounding
    values.emplace_back(x);
  }
  return values;
}

SweepAxis read_axis(const Field& f) {
  f.object({"name", "set", "values", "range"});
  SweepAxis a;
  const Field name = f.at("name");
  a.name = name.text();
  name.check(is_identifier(a.name), "a sweep name is a placeholder: letters, digits and _, not starting with a digit");
  const Field set = f.at("set");
  if (set.raw().is_string()) a.targets.push_back(set.pointer());
  else
    for (const Field& t : set.elements()) a.targets.push_back(t.pointer());
  const auto values = f.get("values"), range = f.get("range");
  f.check(values.has_value() != range.has_value(), "give either \"values\" or \"range\"");
  if (values)
    for (const Field& v : values->elements()) a.values.push_back(v.raw());
  else
    a.values = read_range(*range);
  return a;
}

std::vector<SweepAxis> read_sweep(const Field& f) {
  std::vector<SweepAxis> axes;
  std::set<std::string> names;
  for (const Field& item : f.elements()) {
    axes.push_back(read_axis(item));
    item.check(names.insert(axes.back().name).second, "two sweep axes are named \"" + axes.back().name + "\"");
  }
  return axes;
}

ContactSheetSpec read_contact_sheet(const Field& f) {
  f.object({"output", "columns", "label", "title", "font_size", "padding", "background", "text_color", "font"});
  ContactSheetSpec s;
  s.place = f.path();
  s.output = f.at("output").text();
  if (auto v = f.get("columns")) s.columns = v->integer(1, 10000);
  if (auto v = f.get("label")) s.label = v->text(true);
  if (auto v = f.get("title")) s.title = v->text(true);
  if (auto v = f.get("font_size")) s.font_size = v->integer(4, 400);
  if (auto v = f.get("padding")) s.padding = v->integer(0, 1000);
  if (auto v = f.get("background")) s.background = v->vec3(0, 1);
  if (auto v = f.get("text_color")) s.text_color = v->vec3(0, 1);
  if (auto v = f.get("font")) s.font = v->text();
  return s;
}

RenderEntry read_entry(const Field& f, std::size_t index, const std::string& dir) {
  f.object({"name", "scene", "overrides", "set", "orbit", "sweep", "output", "contact_sheet"});
  RenderEntry e;
  e.place = f.path();
  e.name = fmt::format("render{}", index);
  if (auto v = f.get("name")) e.name = v->text();
  if (auto v = f.get("scene")) {
    fs::path p(v->text());
    e.scene = (p.is_absolute() || dir.empty() ? p : fs::path(dir) / p).lexically_normal().string();
  }
  if (auto v = f.get("overrides")) {
    v->object({"format", "description", "image", "camera", "ambient", "depth_cue", "lights", "materials",
               "objects"});
    e.overrides = v->raw();
  }
  if (auto v = f.get("set")) {
    v->check(v->raw().is_object(), "expected an object of JSON pointer → value, got " + article(v->raw()));
    for (const auto& [pointer, value] : v->raw().items()) {
      const ojson key(pointer);
      Field(v->file(), key, json_child(v->path(), pointer)).pointer();
      e.set.emplace_back(pointer, value);
    }
  }
  if (auto v = f.get("orbit")) e.orbit = read_orbit(*v);
  if (auto v = f.get("sweep")) e.sweep = read_sweep(*v);
  e.output = f.at("output").text();
  if (auto v = f.get("contact_sheet")) e.contact_sheet = read_contact_sheet(*v);
  return e;
}

Manifest read_manifest(const ojson& root, const std::string& name, const std::string& dir) {
  const Field top(name, root, "");
  top.object({"format", "description", "renders"});
  if (auto v = top.get("format"))
    v->check(v->text() == kFormat, fmt::format("unknown format \"{}\"; expected \"{}\"", v->text(), kFormat));
  if (auto v = top.get("description")) v->text(true);
  Manifest m;
  m.path = name;
  m.dir = dir;
  const auto items = top.at("renders").elements();
  for (std::size_t i = 0; i < items.size(); ++i) m.renders.push_back(read_entry(items[i], i, dir));
  return m;
}

}  // namespace

const char* default_font_path() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

Manifest parse_manifest(const std::string& text, const std::string& name, const std::string& dir) {
  return read_manifest(parse_strict_json(text, name), name, dir);
}

Manifest load_manifest(const std::string& path) {
  return read_manifest(load_strict_json(path, "manifest"), path, fs::path(path).parent_path().string());
}

}  // namespace clshade
