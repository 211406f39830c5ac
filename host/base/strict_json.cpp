// Duplicate keys are found through nlohmann's parser callback: it reports
// each container's start and end and each key and value, from which a stack
// of open containers gives both the duplicate and its JSON path.
#include "base/strict_json.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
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

// One open object or array, with the place of its next member.
struct Open {
  bool array = false;
  std::size_t next_index = 0;
  std::string key;  // the key of the member being read (objects)
  std::string path;
  std::set<std::string> keys;
};

class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& name) : name_(name) {}

  bool operator()(int, ojson::parse_event_t event, ojson& parsed) {
    using E = ojson::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start: {
        std::string path = member_path();
        advance();
        open_.push_back(Open{event == E::array_start, 0, "", std::move(path), {}});
        break;
      }
      case E::object_end:
      case E::array_end: open_.pop_back(); break;
      case E::key: key(parsed.get<std::string>()); break;
      case E::value: advance(); break;
    }
    return true;
  }

 private:
  std::string member_path() const {
    if (open_.empty()) return "";
    const Open& top = open_.back();
    return top.array ? json_child(top.path, top.next_index) : json_child(top.path, top.key);
  }
  void advance() {
    if (!open_.empty() && open_.back().array) ++open_.back().next_index;
  }
  void key(const std::string& k) {
    Open& top = open_.back();
    if (!top.keys.insert(k).second) throw InputError(name_, json_child(top.path, k), "duplicate key \"" + k + "\"");
    top.key = k;
  }

  const std::string& name_;
  std::vector<Open> open_;
};

std::string line_column(const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  const std::size_t line = 1 + std::count(text.begin(), text.begin() + long(at), '\n');
  const std::size_t nl = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  return fmt::format("line {}, column {}", line, nl == std::string::npos ? at + 1 : at - nl);
}

// "[json.exception.parse_error.101] parse error at line 2, column 8: syntax
// error ..." → "syntax error ..." (the place is reported on its own).
std::string problem_of(const ojson::exception& e) {
  std::string msg = e.what();
  if (auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
  if (msg.rfind("parse error", 0) == 0)
    if (auto p = msg.find(": "); p != std::string::npos) msg = msg.substr(p + 2);
  return msg;
}

}  // namespace

ojson parse_strict_json(const std::string& text, const std::string& name) {
  DuplicateKeyCheck check(name);
  try {
    return ojson::parse(text, std::ref(check));
  } catch (const ojson::parse_error& e) {
    throw InputError(name, line_column(text, e.byte == 0 ? 0 : e.byte - 1), problem_of(e));
  } catch (const ojson::exception& e) {  // e.g. a number too large for a double
    throw InputError(name, "", problem_of(e) + " (numbers must be finite)");
  }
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
