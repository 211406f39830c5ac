#include "opencl/kernel_source.h"

#include <map>
#include <sstream>

#include "base/errors.h"

namespace clshade::embedded {
const std::map<std::string, std::string>& kernel_files();
}

namespace clshade::cl_runtime {

namespace {

// The name in a line `#include "name"` (spaces allowed around #), else "".
// Angle includes are left to the compiler (clshade_types.h has one for the
// host side only).
std::string quoted_include(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  if (i == std::string::npos || line[i] != '#') return "";
  i = line.find_first_not_of(" \t", i + 1);
  if (i == std::string::npos || line.compare(i, 7, "include") != 0) return "";
  i = line.find_first_not_of(" \t", i + 7);
  if (i == std::string::npos || line[i] != '"') return "";
  const size_t end = line.find('"', i + 1);
  if (end == std::string::npos) return "";
  return line.substr(i + 1, end - i - 1);
}

// Appends file `name` to out with its quoted includes inlined, each opened by
// a #line marker and followed by one that returns to the includer. A file may
// be included any number of times: width-generic headers are included once
// per width with other defines (kernels/shading_terms.h), so nothing is
// deduplicated; headers that must appear once carry their own guard.
void append_file(const std::string& name, int depth, std::string* out) {
  if (depth > 16) throw RenderError("kernel includes nest deeper than 16 (a cycle?) at " + name);
  *out += "#line 1 \"" + name + "\"\n";
  std::istringstream in(kernel_file(name));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string inc = quoted_include(line);
    if (inc.empty()) {
      *out += line + "\n";
      continue;
    }
    append_file(inc, depth + 1, out);
    *out += "#line " + std::to_string(number + 1) + " \"" + name + "\"\n";
  }
}

}  // namespace

const std::string& kernel_file(const std::string& name) {
  const auto& files = embedded::kernel_files();
  auto it = files.find(name);
  if (it == files.end()) throw RenderError("kernel file not embedded in this build: " + name);
  return it->second;
}

std::string assemble_program(const std::string& defines, const std::vector<std::string>& files) {
  std::string src = defines;
  append_file("clshade_types.h", 0, &src);
  for (const auto& f : files) append_file(f, 0, &src);
  return src;
}

const std::vector<std::string>& render_program_files() {
  static const std::vector<std::string> files = {"lighting.cl", "vertex_stage.cl", "polygon_stage.cl",
                                                 "setup.cl",    "raster.cl",       "output.cl",
                                                 "shadow_raycast.cl", "shade.cl",    "shade_x8.cl",
                                                 "shadow_volumes.cl", "details.cl", "layers.cl",
                                                 "screen_door.cl"};
  return files;
}

}  // namespace clshade::cl_runtime
