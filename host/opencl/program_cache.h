// Built programs, cached in memory (one process, e.g. a batch) and on disk
// (across runs), keyed by device, driver, build options and the exact source.
// PoCL takes about a second to compile a program; a warm cache skips it.
// The disk cache lives in $CLSHADE_CACHE_DIR, else $XDG_CACHE_HOME/clshade,
// else ~/.cache/clshade; CLSHADE_CACHE_DIR=off disables it.
#pragma once
#include <CL/opencl.hpp>
#include <string>

#include "opencl/runtime.h"

namespace clshade::cl_runtime {

struct BuildInfo {
  bool from_memory = false, from_disk = false;
  double build_ms = 0;
  std::string key;  // hex digest of what was built
};

// Builds (or fetches) the program; on a build failure throws RenderError with
// the build log.
cl::Program get_program(Runtime& rt, const std::string& source, const std::string& options,
                        BuildInfo* info = nullptr);

std::string cache_directory();

}  // namespace clshade::cl_runtime
