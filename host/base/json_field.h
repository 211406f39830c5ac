// A JSON value that knows its file and JSON path, so that every error while
// reading a scene, a manifest or a bench suite names the place (InputError).
// Reading is strict: unknown keys (with a "did you mean" hint), wrong types
// and out-of-range numbers are errors; nothing is defaulted silently.
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <glm/glm.hpp>

#include "base/errors.h"
#include "base/strict_json.h"

namespace clshade {

// "a string", "an array".
std::string article(const ojson& v);
// The candidate closest to `word` (case-insensitive edit distance at most 2,
// and less than the word's length: "q" is no typo of "n"), or "".
std::string closest_word(const std::string& word, const std::vector<std::string>& candidates);
// "unknown key "x" (did you mean "y"?)", or "...; expected one of: a, b, c".
std::string unknown_word(const char* what, const std::string& word, const std::vector<std::string>& allowed);

class Field {
 public:
  Field(const std::string& file, const ojson& v, std::string path) : file_(&file), v_(&v), path_(std::move(path)) {}

  const ojson& raw() const { return *v_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& problem) const;
  void check(bool ok, const std::string& problem) const {
    if (!ok) fail(problem);
  }

  // --- containers
  // An object whose keys are all in `allowed`.
  void object(const std::vector<std::string>& allowed) const;
  bool has(const std::string& key) const { return v_->is_object() && v_->contains(key); }
  std::optional<Field> get(const std::string& key) const;
  // A missing key is reported at the place it should be ("/camera/eye").
  Field at(const std::string& key) const;
  std::vector<Field> elements(bool allow_empty = false) const;
  std::vector<std::pair<std::string, Field>> members() const;  // in file order

  // --- scalars
  std::string text(bool allow_empty = false) const;
  bool boolean() const;
  double number(double lo = -HUGE_VAL, double hi = HUGE_VAL) const;  // "x is out of range [lo, hi]"
  double at_least(double lo) const;                                  // x >= lo
  double above(double lo) const;                                     // x > lo
  double open(double lo, double hi) const;                           // lo < x < hi
  // An integral value (2 and 2.0, as a swept range writes it), in [lo, hi].
  int integer(int lo, int hi) const;
  std::vector<double> numbers(std::size_t n) const;  // exactly n numbers
  glm::dvec3 vec3(double lo = -HUGE_VAL, double hi = HUGE_VAL) const;
  glm::dvec3 nonzero_vec3() const;
  glm::dvec3 color() const;  // also intensities: each channel >= 0
  // An RFC 6901 pointer into the scene, such as "/materials/shiny/n".
  std::string pointer() const;
  // One of the named options.
  template <class E>
  E choice(const std::vector<std::pair<std::string, E>>& options) const {
    const std::string s = text(true);
    std::vector<std::string> names;
    for (const auto& [name, value] : options) {
      if (name == s) return value;
      names.push_back(name);
    }
    fail(unknown_word("value", s, names));
  }

 private:
  const std::string* file_;
  const ojson* v_;
  std::string path_;
};

}  // namespace clshade
