// Scene file reading and validation (SPEC §9). The file is parsed into a JSON
// tree (with duplicate keys rejected), then each section is read by its own
// function through Node, which knows its JSON path so that every error can
// name the place. Nothing is defaulted silently: an unknown key is an error.
#include "scene/loader.h"
#include "base/strict_json.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include <fmt/format.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "base/errors.h"

namespace clshade {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// JSON paths are RFC 6901 pointers (json_child in base/strict_json.h), so a
// material named "a/b" stays unambiguous.

// The root's pointer is "", which reads like "no place"; say so in words.
std::string shown(const std::string& path) { return path.empty() ? "top level" : path; }

// ---------------------------------------------------------------------------
// "Did you mean" hints

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The closest candidate within edit distance 2 (case-insensitive), or "".
// A distance as large as the word itself is no hint ("q" is not a typo of "n").
std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(lower(word), lower(c));
    if (d < best_d && d < std::max<std::size_t>(word.size(), 1)) best = c, best_d = d;
  }
  return best;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// "unknown key "x" (did you mean "y"?)" or "... ; allowed here: a, b, c".
std::string unknown_word(const char* what, const std::string& word,
                         const std::vector<std::string>& allowed) {
  const std::string hint = closest(word, allowed);
  if (!hint.empty()) return fmt::format("unknown {} \"{}\" (did you mean \"{}\"?)", what, word, hint);
  return fmt::format("unknown {} \"{}\"; expected one of: {}", what, word, join(allowed));
}

// ---------------------------------------------------------------------------
// Parsing: a SAX handler that builds the tree like nlohmann's own DOM parser,
// but rejects duplicate keys (nlohmann keeps the last one silently) and keeps
// the byte position of a syntax error for the line/column report.

struct ParseFailure {
  std::string place, problem;
};

// Line and column (1-based, in bytes) of the character at index `at`.
std::string line_column(const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + long(at), '\n');
  const std::size_t nl = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  const std::size_t column = nl == std::string::npos ? at + 1 : at - nl;
  return fmt::format("line {}, column {}", line, column);
}

// nlohmann's messages start with "[json.exception.parse_error.101] parse error
// at line 2, column 8: "; the place is reported separately, so drop that.
std::string syntax_problem(const nlohmann::detail::exception& ex) {
  std::string msg = ex.what();
  if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
  if (msg.rfind("parse error", 0) == 0) {
    if (auto p = msg.find(": "); p != std::string::npos) msg = msg.substr(p + 2);
  }
  if (ex.id == 406) msg += " (numbers must be finite)";
  return msg;
}

class TreeBuilder {
 public:
  explicit TreeBuilder(const std::string& text) : text_(text) {}

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(json::number_integer_t v) { return put(v); }
  bool number_unsigned(json::number_unsigned_t v) { return put(v); }
  bool number_float(json::number_float_t v, const json::string_t&) {
    // nlohmann already refuses overflow (error 406); this keeps the promise
    // "every number is finite" independent of that detail.
    if (!std::isfinite(v)) return fail(next_path(), "number is not finite (NaN or infinity)");
    return put(v);
  }
  bool string(json::string_t& v) { return put(v); }
  bool binary(json::binary_t&) { return fail(next_path(), "binary values are not JSON"); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(json::string_t& k) {
    if (stack_.back()->contains(k))
      return fail(json_child(paths_.back(), k), fmt::format("duplicate key \"{}\"", k));
    key_ = k;
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& ex) {
    // position counts the characters read, the offending one included; a
    // number that overflows is reported where it starts.
    std::size_t at = position == 0 ? 0 : position - 1;
    if (ex.id == 406 && token.size() <= position) at = position - token.size();
    return fail(line_column(text_, at), syntax_problem(ex));
  }

  json& root() { return root_; }
  const std::optional<ParseFailure>& failure() const { return failure_; }

 private:
  std::string next_path() const {
    if (stack_.empty()) return "";
    const json& top = *stack_.back();
    return top.is_array() ? json_child(paths_.back(), top.size()) : json_child(paths_.back(), key_);
  }
  // Stores v where the parser is (root, next array element, or under key_).
  json* insert(json v, std::string* path) {
    *path = next_path();
    if (stack_.empty()) return &(root_ = std::move(v));
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    return &(top[key_] = std::move(v));
  }
  bool put(json v) {
    std::string path;
    insert(std::move(v), &path);
    return true;
  }
  bool open(json v) {
    std::string path;
    stack_.push_back(insert(std::move(v), &path));
    paths_.push_back(path);
    return true;
  }
  bool close() {
    stack_.pop_back();
    paths_.pop_back();
    return true;
  }
  bool fail(std::string place, std::string problem) {
    failure_ = ParseFailure{std::move(place), std::move(problem)};
    return false;
  }

  const std::string& text_;
  json root_;
  std::vector<json*> stack_;        // open containers, innermost last
  std::vector<std::string> paths_;  // their JSON paths
  std::string key_;                 // the key of the value about to come
  std::optional<ParseFailure> failure_;
};

json parse_json(const std::string& text, const std::string& name) {
  TreeBuilder builder(text);
  if (!json::sax_parse(text, &builder)) {
    const ParseFailure f = builder.failure().value_or(ParseFailure{"", "malformed JSON"});
    throw InputError(name, f.place, f.problem);
  }
  return std::move(builder.root());
}

// ---------------------------------------------------------------------------
// Node: a JSON value with its path; every typed read checks type and range.

std::string article(const json& v) {
  const std::string t = v.type_name();
  return (t == "array" || t == "object") ? "an " + t : "a " + t;
}

class Node {
 public:
  Node(const std::string& file, const json& v, std::string path)
      : file_(&file), v_(&v), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const json& raw() const { return *v_; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(*file_, shown(path_), problem);
  }
  void check(bool ok, const std::string& problem) const {
    if (!ok) fail(problem);
  }

  // --- containers
  void expect_object() const { check(v_->is_object(), "expected an object, got " + article(*v_)); }
  void expect_array() const { check(v_->is_array(), "expected an array, got " + article(*v_)); }

  // Rejects any key outside `allowed`, naming the closest allowed one.
  void allow_keys(const std::vector<std::string>& allowed) const {
    expect_object();
    for (const auto& item : v_->items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        Node(*file_, item.value(), json_child(path_, item.key())).fail(unknown_word("key", item.key(), allowed));
    }
  }
  bool has(const std::string& key) const { return v_->contains(key); }
  std::optional<Node> get(const std::string& key) const {
    auto it = v_->find(key);
    if (it == v_->end()) return std::nullopt;
    return Node(*file_, *it, json_child(path_, key));
  }
  Node at(const std::string& key) const {
    if (auto n = get(key)) return *n;
    throw InputError(*file_, json_child(path_, key), fmt::format("missing required key \"{}\"", key));
  }
  std::vector<Node> elements() const {
    expect_array();
    std::vector<Node> out;
    for (std::size_t i = 0; i < v_->size(); ++i) out.emplace_back(*file_, (*v_)[i], json_child(path_, i));
    return out;
  }
  std::vector<std::pair<std::string, Node>> members() const {
    expect_object();
    std::vector<std::pair<std::string, Node>> out;
    for (const auto& item : v_->items())
      out.emplace_back(item.key(), Node(*file_, item.value(), json_child(path_, item.key())));
    return out;
  }

  // --- scalars
  double number() const {
    check(v_->is_number(), "expected a number, got " + article(*v_));
    const double x = v_->get<double>();
    check(std::isfinite(x), "number is not finite");
    return x;
  }
  double at_least(double lo) const {
    const double x = number();
    check(x >= lo, fmt::format("must be >= {} (got {})", lo, x));
    return x;
  }
  double above(double lo) const {
    const double x = number();
    check(x > lo, fmt::format("must be > {} (got {})", lo, x));
    return x;
  }
  double closed(double lo, double hi) const {  // [lo, hi]
    const double x = number();
    check(x >= lo && x <= hi, fmt::format("must be in [{}, {}] (got {})", lo, hi, x));
    return x;
  }
  double open(double lo, double hi) const {  // (lo, hi)
    const double x = number();
    check(x > lo && x < hi, fmt::format("must be in ({}, {}), exclusive (got {})", lo, hi, x));
    return x;
  }
  int integer(int lo, int hi) const {
    const double x = number();
    check(x == std::floor(x), fmt::format("must be an integer (got {})", x));
    check(x >= lo && x <= hi, fmt::format("must be an integer in [{}, {}] (got {})", lo, hi, x));
    return int(x);
  }
  bool boolean() const {
    check(v_->is_boolean(), "expected true or false, got " + article(*v_));
    return v_->get<bool>();
  }
  std::string text() const {
    check(v_->is_string(), "expected a string, got " + article(*v_));
    return v_->get<std::string>();
  }
  // Exactly `n` numbers.
  std::vector<double> numbers(std::size_t n) const {
    check(v_->is_array() && v_->size() == n,
          v_->is_array() ? fmt::format("expected an array of {} numbers, got {} values", n, v_->size())
                         : fmt::format("expected an array of {} numbers, got {}", n, article(*v_)));
    std::vector<double> out;
    for (const Node& e : elements()) out.push_back(e.number());
    return out;
  }
  glm::dvec3 vec3() const {
    const auto x = numbers(3);
    return {x[0], x[1], x[2]};
  }
  glm::dvec3 nonzero_vec3() const {
    const glm::dvec3 v = vec3();
    check(glm::length(v) > 0, "must not be the zero vector");
    return v;
  }
  glm::dvec3 color() const {  // also intensities: each channel >= 0
    const glm::dvec3 c = vec3();
    check(c.x >= 0 && c.y >= 0 && c.z >= 0,
          fmt::format("each component must be >= 0 (got [{}, {}, {}])", c.x, c.y, c.z));
    return c;
  }
  template <class E>
  E choice(const std::vector<std::pair<std::string, E>>& options) const {
    const std::string s = text();
    std::vector<std::string> names;
    for (const auto& [name, value] : options) {
      if (name == s) return value;
      names.push_back(name);
    }
    fail(unknown_word("value", s, names));
  }

 private:
  const std::string* file_;
  const json* v_;
  std::string path_;
};

// ---------------------------------------------------------------------------
// Sections

const char* kFormat = "clshade-scene/1";

ImageSettings read_image(const Node& n) {
  n.allow_keys({"width", "height", "background", "mapping", "encoding", "max_layers"});
  ImageSettings im;
  if (auto v = n.get("width")) im.width = v->integer(1, 16384);
  if (auto v = n.get("height")) im.height = v->integer(1, 16384);
  if (auto v = n.get("background")) im.background = v->color();
  if (auto v = n.get("mapping"))
    im.mapping = v->choice<Mapping>(
        {{"clamp", Mapping::Clamp}, {"scale_pixel", Mapping::ScalePixel}, {"scale_image", Mapping::ScaleImage}});
  if (auto v = n.get("encoding"))
    im.encoding = v->choice<Encoding>({{"linear", Encoding::Linear}, {"srgb", Encoding::SRGB}});
  if (auto v = n.get("max_layers")) im.max_layers = v->integer(1, 256);
  return im;
}

// fovy belongs to perspective and height to orthographic; a key for the other
// projection would be silently ignored, so it is an error like a typo.
void read_projection(const Node& n, Camera& c) {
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

Camera read_camera(const Node& n) {
  n.allow_keys({"eye", "target", "up", "fovy", "near", "far", "projection", "height"});
  Camera c;
  c.eye = n.at("eye").vec3();
  const Node target = n.at("target");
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

DepthCue read_depth_cue(const Node& n) {
  n.allow_keys({"front", "back", "s_front", "s_back", "color"});
  DepthCue d;
  d.front = n.at("front").number();
  const Node back = n.at("back");
  d.back = back.number();
  back.check(d.front <= d.back, fmt::format("back must be >= front ({}) (got {})", d.front, d.back));
  if (auto v = n.get("s_front")) d.s_front = v->closed(0, 1);
  if (auto v = n.get("s_back")) d.s_back = v->closed(0, 1);
  if (auto v = n.get("color")) d.color = v->color();
  return d;
}

// ---- lights

const std::vector<std::string> kLightKeys = {"type",     "position", "direction", "intensity",
                                             "attenuation", "exponent", "cutoff", "flaps",
                                             "shadows",  "shadow_method"};

// Which light kinds each kind-specific key belongs to.
void check_light_keys(const Node& n, LightType type) {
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

glm::dvec3 read_attenuation(const Node& n) {
  const glm::dvec3 c = n.color();  // same check: each >= 0
  n.check(c != glm::dvec3(0), "attenuation coefficients must not all be zero");
  return c;
}

// One world-space axis range [lo, hi] of Warn's flaps.
void read_flap(const Node& n, int axis, Flaps& f) {
  const auto r = n.numbers(2);
  n.check(r[0] <= r[1], fmt::format("expected [lo, hi] with lo <= hi (got [{}, {}])", r[0], r[1]));
  f.has[axis] = true;
  f.lo[axis] = r[0];
  f.hi[axis] = r[1];
}

Flaps read_flaps(const Node& n) {
  n.allow_keys({"x", "y", "z"});
  Flaps f;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (auto v = n.get(axes[a])) read_flap(*v, a, f);
  return f;
}

Light read_light(const Node& n) {
  n.allow_keys(kLightKeys);
  Light l;
  l.type = n.at("type").choice<LightType>(
      {{"point", LightType::Point}, {"directional", LightType::Directional}, {"spot", LightType::Spot}});
  check_light_keys(n, l.type);
  if (l.type != LightType::Directional) l.position = n.at("position").vec3();
  if (l.type != LightType::Point) l.direction = glm::normalize(n.at("direction").nonzero_vec3());
  if (auto v = n.get("intensity")) l.intensity = v->color();
  if (auto v = n.get("attenuation")) l.attenuation = read_attenuation(*v);
  if (auto v = n.get("exponent")) l.exponent = v->at_least(0);
  if (auto v = n.get("cutoff")) l.cutoff = v->closed(0, 180);
  if (auto v = n.get("flaps")) l.flaps = read_flaps(*v);
  if (auto v = n.get("shadows")) {
    l.shadows = v->boolean();
    v->check(!l.shadows, "shadows are not supported yet (SPEC §7)");
  }
  if (auto v = n.get("shadow_method"))
    l.shadow_method = v->choice<ShadowMethod>(
        {{"auto", ShadowMethod::Auto}, {"zpass", ShadowMethod::ZPass}, {"zfail", ShadowMethod::ZFail}});
  return l;
}

// ---- materials

void reject_unsupported(const Node& n, const std::string& key, const char* section) {
  if (auto v = n.get(key)) v->fail(fmt::format("\"{}\" is not supported yet (SPEC {})", key, section));
}

Material read_material(const std::string& name, const Node& n) {
  n.allow_keys({"ka", "kd", "ks", "n", "Od", "Os", "specular", "kt", "Ot", "transparency", "texture",
                "bump", "solid"});
  reject_unsupported(n, "texture", "§5");
  reject_unsupported(n, "bump", "§6");
  reject_unsupported(n, "solid", "§6");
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
  if (auto v = n.get("kt")) {
    m.kt = v->closed(0, 1);
    v->check(m.kt == 0, "transparent materials (kt > 0) are not supported yet (SPEC §8)");
  }
  return m;
}

// ---- meshes

Primitive read_primitive(const Node& n) {
  n.expect_object();
  Primitive p;
  p.kind = n.at("primitive").choice<std::string>(
      {{"sphere", "sphere"}, {"uv_sphere", "uv_sphere"}, {"plane", "plane"}, {"cube", "cube"}, {"torus", "torus"}});
  if (p.kind == "sphere") {
    n.allow_keys({"primitive", "subdivisions"});
    if (auto v = n.get("subdivisions")) p.subdivisions = v->integer(0, 8);
  } else if (p.kind == "uv_sphere") {
    n.allow_keys({"primitive", "segments", "rings"});
    if (auto v = n.get("segments")) p.segments = v->integer(3, 2048);
    if (auto v = n.get("rings")) p.rings = v->integer(2, 1024);
  } else if (p.kind == "plane" || p.kind == "cube") {
    n.allow_keys({"primitive", "size"});
    if (auto v = n.get("size")) p.size = v->above(0);
  } else {  // torus
    n.allow_keys({"primitive", "major_radius", "minor_radius", "segments", "rings"});
    if (auto v = n.get("major_radius")) p.major_radius = v->above(0);
    if (auto v = n.get("minor_radius")) p.minor_radius = v->above(0);
    if (auto v = n.get("segments")) p.segments = v->integer(3, 2048);
    if (auto v = n.get("rings")) p.rings = v->integer(3, 1024);
    if (p.minor_radius >= p.major_radius) {
      const Node at = n.get("minor_radius").value_or(n);
      at.fail(fmt::format("minor_radius ({}) must be < major_radius ({})", p.minor_radius, p.major_radius));
    }
  }
  return p;
}

// A path is kept as given when absolute, else resolved against the scene's
// folder; it is not opened here (the mesh loader reports a missing file).
MeshFile read_mesh_path(const Node& n, const std::string& base_dir) {
  const std::string s = n.text();
  n.check(!s.empty(), "mesh path is empty");
  fs::path p(s);
  if (!p.is_absolute() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return MeshFile{p.lexically_normal().string()};
}

MeshSource read_mesh(const Node& n, const std::string& base_dir) {
  if (n.raw().is_string()) return read_mesh_path(n, base_dir);
  n.check(n.raw().is_object(),
          "expected a mesh file path (string) or a primitive ({\"primitive\": ...}), got " + article(n.raw()));
  return read_primitive(n);
}

Transform read_transform(const Node& n) {
  n.allow_keys({"translate", "rotate", "scale"});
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

NormalOptions read_normals(const Node& n, bool from_file) {
  n.allow_keys({"weighting", "source", "crease_angle"});
  NormalOptions o;
  if (auto v = n.get("weighting"))
    o.weighting = v->choice<NormalWeighting>(
        {{"angle", NormalWeighting::Angle}, {"area", NormalWeighting::Area}, {"uniform", NormalWeighting::Uniform}});
  if (auto v = n.get("source")) {
    o.source = v->choice<NormalSource>({{"computed", NormalSource::Computed}, {"file", NormalSource::File}});
    v->check(from_file || o.source != NormalSource::File,
             "\"source\": \"file\" needs a mesh file; primitives have no stored normals");
  }
  if (auto v = n.get("crease_angle")) o.crease_angle = v->closed(0, 180);
  return o;
}

// ---- objects

// Material names → indices; objects without "material" use the one named
// "default" (the file's own if it defines one, else SPEC §9 defaults, added once).
class MaterialTable {
 public:
  explicit MaterialTable(std::vector<Material>& list) : list_(list) {}
  int find(const Node& name_node) const {
    const std::string name = name_node.text();
    for (std::size_t i = 0; i < list_.size(); ++i)
      if (list_[i].name == name) return int(i);
    std::vector<std::string> names;
    for (const auto& m : list_) names.push_back(m.name);
    const std::string hint = closest(name, names);
    name_node.fail(fmt::format("unknown material \"{}\"{}", name,
                               hint.empty() ? (names.empty() ? std::string(" (the scene defines no materials)")
                                                             : "; defined: " + join(names))
                                            : fmt::format(" (did you mean \"{}\"?)", hint)));
  }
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

Object read_object(const Node& n, MaterialTable& materials, const std::string& base_dir) {
  n.allow_keys({"mesh", "material", "transform", "shading", "interpolation", "normals", "cull",
                "casts_shadows", "displacement", "details"});
  reject_unsupported(n, "displacement", "§6");
  reject_unsupported(n, "details", "§6");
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
  if (auto v = n.get("cull")) o.cull = v->choice<Cull>({{"back", Cull::Back}, {"none", Cull::None}});
  if (auto v = n.get("casts_shadows")) o.casts_shadows = v->boolean();
  return o;
}

// ---- the whole file

void read_format(const Node& n) {
  const std::string f = n.text();
  n.check(f == kFormat, fmt::format("unsupported format \"{}\" (expected \"{}\")", f, kFormat));
}

void read_objects(const Node& n, Scene& s) {
  const auto items = n.elements();
  n.check(!items.empty(), "the scene has no objects (objects is empty)");
  MaterialTable table(s.materials);
  for (const Node& item : items) s.objects.push_back(read_object(item, table, s.base_dir));
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir) {
  const json root = parse_json(text, name);
  const Node top(name, root, "");
  // "description" is free text for people (the example scenes say what they show).
  top.allow_keys({"format", "description", "image", "camera", "ambient", "depth_cue", "lights", "materials",
                  "objects"});
  Scene s;
  s.path = name;
  s.base_dir = base_dir;
  if (auto v = top.get("format")) read_format(*v);
  if (auto v = top.get("description")) v->text();
  if (auto v = top.get("image")) s.image = read_image(*v);
  s.camera = read_camera(top.at("camera"));
  if (auto v = top.get("ambient")) s.ambient = v->color();
  if (auto v = top.get("depth_cue")) s.depth_cue = read_depth_cue(*v);
  if (auto v = top.get("lights"))
    for (const Node& l : v->elements()) s.lights.push_back(read_light(l));
  if (auto v = top.get("materials"))
    for (const auto& [mname, m] : v->members()) s.materials.push_back(read_material(mname, m));
  read_objects(top.at("objects"), s);
  return s;
}

Scene load_scene_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "scene file not found");
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", fmt::format("cannot open scene file: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", fmt::format("cannot read scene file: {}", std::strerror(errno)));
  return parse_scene(text.str(), path, fs::path(path).parent_path().string());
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
