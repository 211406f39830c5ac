#include "opencl/kernel_source.h"

#include <map>

#include "base/errors.h"

namespace clshade::embedded {
const std::map<std::string, std::string>& kernel_files();
}

namespace clshade::cl_runtime {

const std::string& kernel_file(const std::string& name) {
  const auto& files = embedded::kernel_files();
  auto it = files.find(name);
  if (it == files.end()) throw RenderError("kernel file not embedded in this build: " + name);
  return it->second;
}

std::string assemble_program(const std::string& defines, const std::vector<std::string>& files) {
  std::string src = defines;
  src += "#line 1 \"clshade_types.h\"\n" + kernel_file("clshade_types.h") + "\n";
  for (const auto& f : files) src += "#line 1 \"" + f + "\"\n" + kernel_file(f) + "\n";
  return src;
}

const std::vector<std::string>& render_program_files() {
  static const std::vector<std::string> files = {"lighting.cl", "vertex_stage.cl", "polygon_stage.cl",
                                                 "setup.cl",    "raster.cl",       "output.cl",
                                                 "shade.cl",    "shade_x8.cl"};
  return files;
}

}  // namespace clshade::cl_runtime
