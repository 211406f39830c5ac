#include "base/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "base/errors.h"

namespace clshade {

namespace fs = std::filesystem;

void write_text_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw RenderError("cannot write " + path);
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw RenderError("cannot write " + path + ": " + why);
  }
}

}  // namespace clshade
