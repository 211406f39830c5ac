#include "image/oiio.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>

#include "base/errors.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModuleFile = "libclshade_oiio.so";

// Where to look, in order: beside the executable (an installed or copied
// build), then the build folder (tests run from build/tests/).
std::vector<fs::path> candidates() {
  std::vector<fs::path> paths;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back(exe.parent_path() / kModuleFile);
  paths.push_back(fs::path(CLSHADE_MODULE_DIR) / kModuleFile);
  return paths;
}

struct Loaded {
  const oiio_module::Functions* functions = nullptr;
  std::string error;
};

Loaded load() {
  std::string tried;
  for (const fs::path& path : candidates()) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path.string();
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: its objects live to exit
    if (!handle) return {nullptr, "cannot load " + path.string() + ": " + dlerror()};
    using Entry = const oiio_module::Functions* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, oiio_module::kEntryPoint));
    const oiio_module::Functions* f = entry ? entry() : nullptr;
    if (!f || f->version != oiio_module::kVersion)
      return {nullptr, path.string() + " is not this build's OpenImageIO module (" + oiio_module::kEntryPoint +
                           " missing or of another version); rebuild clshade"};
    return {f, ""};
  }
  return {nullptr, std::string("cannot find ") + kModuleFile + " (looked at " + tried + ")"};
}

}  // namespace

const oiio_module::Functions& oiio() {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  if (!loaded.functions)
    throw RenderError("OpenImageIO is needed to read images and to write formats other than PNG: " + loaded.error);
  return *loaded.functions;
}

}  // namespace clshade
