// Line and number helpers for the mesh file checks and the OFF reader: the
// file's text as numbered lines of whitespace-separated tokens, and numbers
// that must fill the whole token (so "1.5x" or "nan" is caught, not cut short).
#pragma once
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace clshade {

struct TextLine {
  size_t number;  // from 1
  std::vector<std::string_view> tokens;
};

// Lines with no tokens (blank, or only a comment) are left out. `comment`
// starts a comment running to the end of the line ('\0': none).
inline std::vector<TextLine> split_lines(std::string_view text, char comment = '#') {
  std::vector<TextLine> lines;
  size_t number = 0, pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    ++number;
    pos = end + 1;
    if (comment) line = line.substr(0, line.find(comment));
    TextLine out{number, {}};
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) out.tokens.push_back(line.substr(i, j - i));
      i = j;
    }
    if (!out.tokens.empty()) lines.push_back(std::move(out));
  }
  return lines;
}

// The whole token as a number; false if it is not one. Non-finite values
// ("nan", "inf", 1e999) parse: the caller decides what to do with them.
inline bool parse_double(std::string_view token, double& out) {
  const std::string s(token);
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  if (errno == ERANGE && std::isinf(out)) return true;  // overflow: an Inf, reported as such
  return !s.empty() && end == s.c_str() + s.size();
}

inline bool parse_long(std::string_view token, long& out) {
  const std::string s(token);
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && end == s.c_str() + s.size() && errno == 0;
}

inline std::string quoted(std::string_view token) { return "'" + std::string(token) + "'"; }

}  // namespace clshade
