// Built programs, cached in memory (one process, e.g. a batch) and on disk
// (across runs), keyed by device, driver, build options and the exact source.
// PoCL takes about a second to compile a program; a warm cache skips it.
// The disk cache lives in $CLSHADE_CACHE_DIR, else $XDG_CACHE_HOME/clshade,
// else ~/.cache/clshade; CLSHADE_CACHE_DIR=off disables it. It is used only
// for drivers that keep no cache of their own: PoCL does ($POCL_CACHE_DIR,
// unless POCL_KERNEL_CACHE=0), and asking it for the binary to store costs
// more than the cache saves (docs/performance.md, "Cold start").
#pragma once
#include <CL/opencl.hpp>
#include <string>

#include "opencl/runtime.h"

namespace clshade::cl_runtime {

struct BuildInfo {
  bool from_memory = false, from_disk = false;
  bool driver_cache = false;  // built by a driver that caches programs itself (clshade's disk cache skipped)
  double build_ms = 0;
  std::string key;  // hex digest of what was built
  // For reports: "memory", "disk", "driver" (handed to the driver's own
  // cache, hit or miss) or "built".
  const char* source() const {
    return from_memory ? "memory" : from_disk ? "disk" : driver_cache ? "driver" : "built";
  }
};

// True where the driver keeps its own cache of built programs (PoCL with
// POCL_KERNEL_CACHE not 0), so clshade's disk cache is not used.
bool driver_caches_programs(const Runtime& rt);

// Builds (or fetches) the program; on a build failure throws RenderError with
// the build log. A request while another thread builds the same program
// waits for that build. early: a build ahead of need (prebuild_render_program),
// whose BuildInfo the first later request reports as its own (not "memory").
cl::Program get_program(Runtime& rt, const std::string& source, const std::string& options,
                        BuildInfo* info = nullptr, bool early = false);

std::string cache_directory();

// The 128-bit hex digest the caches name entries by.
std::string digest(const std::string& text);

}  // namespace clshade::cl_runtime
