#include "base/json_field.h"

#include <algorithm>
#include <cctype>
#include <string_view>

namespace clshade {

namespace {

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

}  // namespace

std::string article(const ojson& v) {
  const std::string t = v.type_name();
  return (t == "array" || t == "object") ? "an " + t : "a " + t;
}

std::string closest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(lower(word), lower(c));
    if (d < best_d && d < std::max<std::size_t>(word.size(), 1)) best = c, best_d = d;
  }
  return best;
}

std::string unknown_word(const char* what, const std::string& word, const std::vector<std::string>& allowed) {
  const std::string hint = closest_word(word, allowed);
  if (!hint.empty()) return fmt::format("unknown {} \"{}\" (did you mean \"{}\"?)", what, word, hint);
  return fmt::format("unknown {} \"{}\"; expected one of: {}", what, word, fmt::join(allowed, ", "));
}

void Field::fail(const std::string& problem) const {
  throw InputError(*file_, path_.empty() ? "top level" : path_, problem);
}

void Field::object(const std::vector<std::string>& allowed) const {
  check(v_->is_object(), "expected an object, got " + article(*v_));
  for (const auto& [key, value] : v_->items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      Field(*file_, value, json_child(path_, key)).fail(unknown_word("key", key, allowed));
}

std::optional<Field> Field::get(const std::string& key) const {
  if (!v_->is_object()) return std::nullopt;
  const auto it = v_->find(key);
  if (it == v_->end()) return std::nullopt;
  return Field(*file_, *it, json_child(path_, key));
}

Field Field::at(const std::string& key) const {
  if (auto f = get(key)) return *f;
  throw InputError(*file_, json_child(path_, key), fmt::format("missing required key \"{}\"", key));
}

std::vector<Field> Field::elements(bool allow_empty) const {
  check(v_->is_array(), "expected an array, got " + article(*v_));
  check(allow_empty || !v_->empty(), "the array is empty");
  std::vector<Field> out;
  for (std::size_t i = 0; i < v_->size(); ++i) out.emplace_back(*file_, (*v_)[i], json_child(path_, i));
  return out;
}

std::vector<std::pair<std::string, Field>> Field::members() const {
  check(v_->is_object(), "expected an object, got " + article(*v_));
  std::vector<std::pair<std::string, Field>> out;
  for (const auto& [key, value] : v_->items()) out.emplace_back(key, Field(*file_, value, json_child(path_, key)));
  return out;
}

std::string Field::text(bool allow_empty) const {
  check(v_->is_string(), "expected a string, got " + article(*v_));
  check(allow_empty || !v_->get<std::string>().empty(), "the string is empty");
  return v_->get<std::string>();
}

bool Field::boolean() const {
  check(v_->is_boolean(), "expected true or false, got " + article(*v_));
  return v_->get<bool>();
}

double Field::number(double lo, double hi) const {
  check(v_->is_number(), "expected a number, got " + article(*v_));
  const double x = v_->get<double>();
  check(std::isfinite(x), "number is not finite");
  check(x >= lo && x <= hi, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
  return x;
}

double Field::at_least(double lo) const {
  const double x = number();
  check(x >= lo, fmt::format("must be >= {} (got {})", lo, x));
  return x;
}

double Field::above(double lo) const {
  const double x = number();
  check(x > lo, fmt::format("must be > {} (got {})", lo, x));
  return x;
}

double Field::open(double lo, double hi) const {
  const double x = number();
  check(x > lo && x < hi, fmt::format("must be in ({}, {}), exclusive (got {})", lo, hi, x));
  return x;
}

int Field::integer(int lo, int hi) const {
  check(v_->is_number(), "expected an integer, got " + article(*v_));
  const double x = v_->get<double>();
  check(std::isfinite(x) && x == std::floor(x), fmt::format("expected an integer, got {}", x));
  check(x >= lo && x <= hi, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
  return int(x);
}

std::vector<double> Field::numbers(std::size_t n) const {
  check(v_->is_array() && v_->size() == n,
        v_->is_array() ? fmt::format("expected an array of {} numbers, got {} values", n, v_->size())
                       : fmt::format("expected an array of {} numbers, got {}", n, article(*v_)));
  std::vector<double> out;
  for (const Field& e : elements()) out.push_back(e.number());
  return out;
}

glm::dvec3 Field::vec3(double lo, double hi) const {
  numbers(3);
  const auto items = elements();
  return {items[0].number(lo, hi), items[1].number(lo, hi), items[2].number(lo, hi)};
}

glm::dvec3 Field::nonzero_vec3() const {
  const glm::dvec3 v = vec3();
  check(glm::length(v) > 0, "must not be the zero vector");
  return v;
}

glm::dvec3 Field::color() const {
  const glm::dvec3 c = vec3();
  check(c.x >= 0 && c.y >= 0 && c.z >= 0,
        fmt::format("each component must be >= 0 (got [{}, {}, {}])", c.x, c.y, c.z));
  return c;
}

std::string Field::pointer() const {
  const std::string s = text();
  check(s[0] == '/', "expected a JSON pointer into the scene, such as \"/materials/shiny/n\"");
  try {
    (void)ojson::json_pointer(s);
  } catch (const ojson::exception&) {
    fail("\"" + s + "\" is not a valid JSON pointer (RFC 6901: \"~\" must be written \"~0\", \"/\" in a key \"~1\")");
  }
  return s;
}

}  // namespace clshade
