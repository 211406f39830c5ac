// A JSON value that knows its file and JSON path, so that every error while
// reading a manifest or a bench suite names the place (InputError). Reading
// is strict: unknown keys, wrong types and out-of-range numbers are errors.
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <glm/glm.hpp>

#include "base/errors.h"
#include "base/strict_json.h"

namespace clshade {

inline std::string article(const ojson& v) {
  const std::string t = v.type_name();
  return (t == "array" || t == "object") ? "an " + t : "a " + t;
}

class Field {
 public:
  Field(const std::string& file, const ojson& v, std::string path) : file_(&file), v_(&v), path_(std::move(path)) {}

  const ojson& raw() const { return *v_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(*file_, path_.empty() ? "top level" : path_, problem);
  }
  void check(bool ok, const std::string& problem) const {
    if (!ok) fail(problem);
  }

  // An object whose keys are all in `allowed`.
  void object(const std::vector<std::string>& allowed) const {
    check(v_->is_object(), "expected an object, got " + article(*v_));
    for (const auto& [key, value] : v_->items())
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        Field(*file_, value, json_child(path_, key))
            .fail(fmt::format("unknown key \"{}\"; expected one of: {}", key, fmt::join(allowed, ", ")));
  }
  std::optional<Field> get(const std::string& key) const {
    if (!v_->contains(key)) return std::nullopt;
    return Field(*file_, v_->at(key), json_child(path_, key));
  }
  Field at(const std::string& key) const {
    auto f = get(key);
    if (!f) fail(fmt::format("missing required key \"{}\"", key));
    return *f;
  }
  std::vector<Field> elements(bool allow_empty = false) const {
    check(v_->is_array(), "expected an array, got " + article(*v_));
    check(allow_empty || !v_->empty(), "the array is empty");
    std::vector<Field> out;
    for (std::size_t i = 0; i < v_->size(); ++i) out.emplace_back(*file_, v_->at(i), json_child(path_, i));
    return out;
  }

  std::string text(bool allow_empty = false) const {
    check(v_->is_string(), "expected a string, got " + article(*v_));
    check(allow_empty || !v_->get<std::string>().empty(), "the string is empty");
    return v_->get<std::string>();
  }
  double number(double lo = -HUGE_VAL, double hi = HUGE_VAL) const {
    check(v_->is_number(), "expected a number, got " + article(*v_));
    const double x = v_->get<double>();
    check(x >= lo && x <= hi, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
    return x;
  }
  int integer(int lo, int hi) const {
    check(v_->is_number_integer(), "expected an integer, got " + article(*v_));
    const auto x = v_->get<long long>();
    check(x >= lo && x <= hi, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
    return int(x);
  }
  glm::dvec3 vec3(double lo = -HUGE_VAL, double hi = HUGE_VAL) const {
    const auto items = elements();
    check(items.size() == 3, fmt::format("expected 3 numbers, got {}", items.size()));
    return {items[0].number(lo, hi), items[1].number(lo, hi), items[2].number(lo, hi)};
  }
  std::string pointer() const {
    const std::string s = text();
    check(s[0] == '/', "expected a JSON pointer into the scene, such as \"/materials/shiny/n\"");
    try {
      (void)ojson::json_pointer(s);
    } catch (const ojson::exception&) {
      fail("\"" + s + "\" is not a valid JSON pointer (RFC 6901: \"~\" must be written \"~0\", \"/\" in a key \"~1\")");
    }
    return s;
  }

 private:
  const std::string* file_;
  const ojson* v_;
  std::string path_;
};

}  // namespace clshade
