// A SAX handler builds the tree as nlohmann's own DOM parser would, but checks
// each key against its object's keys and each new container against the depth
// limit, and stops at the first problem. The parser reads through a counting
// iterator, so that a container refused for its depth is reported where its
// bracket is (the handler itself is not told the position).
#include "base/strict_json.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "base/errors.h"

namespace clshade {

std::string json_child(const std::string& path, const std::string& key) {
  std::string out = path + "/";
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string json_child(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

namespace {

// A const char* that also records how far the parser has read.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char** read) : p_(p), read_(read) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    *read_ = ++p_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char** read_;
};

// Line and column (1-based, in bytes) of the character at index `at`.
std::string line_column(const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + long(at), '\n');
  const std::size_t nl = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  return fmt::format("line {}, column {}", line, nl == std::string::npos ? at + 1 : at - nl);
}

// "[json.exception.parse_error.101] parse error at line 2, column 8: syntax
// error ..." → "syntax error ..." (the place is reported on its own).
std::string syntax_problem(const nlohmann::detail::exception& ex) {
  std::string msg = ex.what();
  if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
  if (msg.rfind("parse error", 0) == 0)
    if (auto p = msg.find(": "); p != std::string::npos) msg = msg.substr(p + 2);
  if (ex.id == 406) msg += " (numbers must be finite)";
  return msg;
}

struct ParseFailure {
  std::string place, problem;
};

class TreeBuilder {
 public:
  TreeBuilder(const std::string& text, const char* const* read) : text_(text), read_(read) {}

  bool null() { return put(nullptr); }
  bool boolean(bool v) { return put(v); }
  bool number_integer(ojson::number_integer_t v) { return put(v); }
  bool number_unsigned(ojson::number_unsigned_t v) { return put(v); }
  bool number_float(ojson::number_float_t v, const ojson::string_t&) {
    // nlohmann already refuses overflow (error 406); this keeps the promise
    // "every number is finite" independent of that detail.
    if (!std::isfinite(v)) return fail(next_path(), "number is not finite (NaN or infinity)");
    return put(v);
  }
  bool string(ojson::string_t& v) { return put(v); }
  bool binary(ojson::binary_t&) { return fail(next_path(), "binary values are not JSON"); }
  bool start_object(std::size_t) { return open(ojson::object()); }
  bool start_array(std::size_t) { return open(ojson::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(ojson::string_t& k) {
    if (stack_.back()->contains(k)) return fail(json_child(paths_.back(), k), fmt::format("duplicate key \"{}\"", k));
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

  ojson& root() { return root_; }
  const std::optional<ParseFailure>& failure() const { return failure_; }

 private:
  std::string next_path() const {
    if (stack_.empty()) return "";
    const ojson& top = *stack_.back();
    return top.is_array() ? json_child(paths_.back(), top.size()) : json_child(paths_.back(), key_);
  }
  // Stores v where the parser is (root, next array element, or under key_).
  ojson* insert(ojson v) {
    if (stack_.empty()) return &(root_ = std::move(v));
    ojson& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    return &(top[key_] = std::move(v));
  }
  bool put(ojson v) {
    insert(std::move(v));
    return true;
  }
  bool open(ojson v) {
    // The bracket just read is the last character consumed.
    if (stack_.size() >= std::size_t(kJsonMaxDepth))
      return fail(line_column(text_, std::size_t(*read_ - text_.data()) - 1),
                  fmt::format("nesting deeper than {} arrays and objects", kJsonMaxDepth));
    std::string path = next_path();
    stack_.push_back(insert(std::move(v)));
    paths_.push_back(std::move(path));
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
  const char* const* read_;         // one past the last character the parser read
  ojson root_;
  std::vector<ojson*> stack_;       // open containers, innermost last (at most kJsonMaxDepth)
  std::vector<std::string> paths_;  // their JSON paths
  std::string key_;                 // the key of the value about to come
  std::optional<ParseFailure> failure_;
};

}  // namespace

ojson parse_strict_json(const std::string& text, const std::string& name) {
  const char* read = text.data();
  TreeBuilder builder(text, &read);
  const CountingIterator first(text.data(), &read), last(text.data() + text.size(), &read);
  if (!ojson::sax_parse(first, last, &builder)) {
    const ParseFailure f = builder.failure().value_or(ParseFailure{"", "malformed JSON"});
    throw InputError(name, f.place, f.problem);
  }
  return std::move(builder.root());
}

ojson load_strict_json(const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", fmt::format("{} not found", what));
  if (fs::is_directory(path, ec)) throw InputError(path, "", fmt::format("is a directory, not a {}", what));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", fmt::format("cannot open {}: {}", what, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", fmt::format("cannot read {}: {}", what, std::strerror(errno)));
  return parse_strict_json(text.str(), path);
}

}  // namespace clshade
