// Real meshes from CGAL's data set, which Debian's libcgal-demo ships as
// /usr/share/doc/libcgal-dev/data.tar.gz (tools/install_deps.sh installs it):
// a mesh is extracted into the build tree's data/ folder on first use, so the
// tests that need one run in a fresh clone. Empty when the archive is missing;
// callers fail, naming the package, rather than skip.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace clshade::testing {

inline const char* kCgalArchive = "/usr/share/doc/libcgal-dev/data.tar.gz";

// name: a file of the archive's data/meshes/, e.g. "armadillo.off".
inline std::string cgal_mesh(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path out = fs::path(CLSHADE_BINARY_DIR) / "data" / name;
  if (fs::exists(out)) return out.string();
  if (!fs::exists(kCgalArchive)) return "";
  fs::create_directories(out.parent_path());
  // Extract to a temporary name and rename, so a test running beside this one
  // never reads half a file.
  const fs::path tmp = out.parent_path() / (".extract-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const std::string cmd = "tar -xzf " + std::string(kCgalArchive) + " -C '" + tmp.string() +
                          "' --strip-components=2 data/meshes/" + name;
  const bool ok = std::system(cmd.c_str()) == 0 && fs::exists(tmp / name);
  if (ok) fs::rename(tmp / name, out);
  fs::remove_all(tmp);
  return fs::exists(out) ? out.string() : "";
}

}  // namespace clshade::testing
