// Error types. InputError is bad input (exit code 2): it always names the file,
// the place in it (line:column or JSON path) and the problem. RenderError is a
// failure while rendering (exit code 1).
#pragma once
#include <stdexcept>
#include <string>

namespace clshade {

class InputError : public std::runtime_error {
 public:
  // file: path as the user gave it; place: "line 3, column 7", "/lights/1/position",
  // "face 12", or empty when the whole file is meant.
  InputError(const std::string& file, const std::string& place, const std::string& problem);
  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_, place_, problem_;
};

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace clshade
