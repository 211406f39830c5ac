#include "app/batch/outputs.h"

#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>

#include "base/errors.h"
#include "image/image_io.h"

namespace clshade {

namespace fs = std::filesystem;

bool output_complete(const std::string& path, bool verify) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  if (!verify) return true;
  try {
    read_image(path);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::size_t remove_stale_temporaries(const std::vector<std::string>& outputs) {
  // One scan per folder: a folder may hold thousands of outputs.
  std::map<fs::path, std::set<std::string>> by_folder;
  for (const auto& o : outputs) {
    const fs::path p(o);
    by_folder[p.parent_path().empty() ? fs::path(".") : p.parent_path()].insert(p.filename().string());
  }
  std::size_t removed = 0;
  for (const auto& [folder, names] : by_folder) {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string f = it->path().filename().string();
      const auto tmp = f.rfind(".tmp-");
      if (f.size() < 2 || f[0] != '.' || tmp == std::string::npos || !names.count(f.substr(1, tmp - 1))) continue;
      std::error_code rm;
      if (fs::remove(it->path(), rm)) ++removed;
    }
  }
  return removed;
}

}  // namespace clshade
