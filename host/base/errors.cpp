#include "base/errors.h"

namespace clshade {

static std::string compose(const std::string& file, const std::string& place,
                           const std::string& problem) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!place.empty()) s += ": " + place;
  return s + ": " + problem;
}

InputError::InputError(const std::string& file, const std::string& place, const std::string& problem)
    : std::runtime_error(compose(file, place, problem)), file_(file), place_(place), problem_(problem) {}

}  // namespace clshade
