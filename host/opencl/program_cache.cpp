#include "opencl/program_cache.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include "base/errors.h"
#include "base/timing.h"

namespace fs = std::filesystem;

namespace clshade::cl_runtime {

namespace {

}  // namespace

// FNV-1a, twice with different bases, for a 128-bit digest. Collisions are
// also guarded against by storing the full key text beside each binary.
std::string digest(const std::string& s) {
  uint64_t a = 1469598103934665603ull, b = 0x9e3779b97f4a7c15ull;
  for (unsigned char c : s) {
    a = (a ^ c) * 1099511628211ull;
    b = (b ^ c) * 0x100000001b3ull + 0x7f4a7c15ull;
  }
  return fmt::format("{:016x}{:016x}", a, b);
}

namespace {

// A program built, or being built, in this process: a second caller of the
// same key (the renderer after the CLI's early build, prebuild_program)
// waits for the first build instead of starting its own, which PoCL would
// only run after the first anyway (one compiler lock per process).
struct MemoryEntry {
  std::shared_future<cl::Program> program;
  std::shared_ptr<const BuildInfo> info;  // how the first caller got it, once it has
  bool claimed = false;  // a caller other than an early build has had it (later ones: "memory")
};

std::mutex g_mutex;
std::map<std::string, MemoryEntry>& memory_cache() {
  // Never destroyed: releasing the programs at exit makes PoCL free their
  // LLVM modules and its kernel library (~90 ms after a cold build) for a
  // process that is ending anyway.
  static auto* cache = new std::map<std::string, MemoryEntry>;
  return *cache;
}

std::string build_log(const cl::Program& program, const cl::Device& device) {
  try {
    return program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
  } catch (const cl::Error&) {
    return "(no build log)";
  }
}

bool read_file(const fs::path& p, std::string* out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return bool(in) || in.eof();
}

void write_file_atomic(const fs::path& p, const std::string& data) {
  fs::path tmp = p;
  tmp += fmt::format(".tmp-{}", getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(data.data(), std::streamsize(data.size()));
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      return;  // a cache that cannot be written is only slower
    }
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace

std::string cache_directory() {
  if (const char* d = std::getenv("CLSHADE_CACHE_DIR")) return std::string(d) == "off" ? "" : d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/clshade";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/clshade";
  return "";
}

bool driver_caches_programs(const Runtime& rt) {
  // PoCL keys its cache on the source, the options and the device, as clshade
  // does. Asked for CL_PROGRAM_BINARIES it compiles every kernel of the
  // program once more, for a dynamic local size clshade never launches with:
  // 1.7 s of CPU for the armadillo's program, 40 % of its cold first frame,
  // while a warm clshade cache saves only ~15 ms over PoCL's own.
  if (rt.platform.getInfo<CL_PLATFORM_NAME>().find("Portable Computing Language") == std::string::npos) return false;
  const char* kernel_cache = std::getenv("POCL_KERNEL_CACHE");
  return !kernel_cache || std::string(kernel_cache) != "0";
}

namespace {

// The disk cache, then a build from source; fills bi (not build_ms).
cl::Program fetch_or_build(Runtime& rt, const std::string& source, const std::string& options,
                           const std::string& key, const std::string& key_text, BuildInfo& bi) {
  bi.driver_cache = driver_caches_programs(rt);
  const std::string dir = bi.driver_cache ? std::string() : cache_directory();
  const fs::path bin_path = dir.empty() ? fs::path() : fs::path(dir) / (key + ".bin");
  const fs::path key_path = dir.empty() ? fs::path() : fs::path(dir) / (key + ".key");
  if (!dir.empty()) {
    std::string stored_key, binary;
    if (read_file(key_path, &stored_key) && stored_key == key_text && read_file(bin_path, &binary) &&
        !binary.empty()) {
      try {
        cl::Program::Binaries bins{std::vector<unsigned char>(binary.begin(), binary.end())};
        cl::Program program(rt.context, {rt.device}, bins);
        program.build({rt.device}, options.c_str());
        bi.from_disk = true;
        return program;
      } catch (const cl::Error&) {
        // stale or foreign binary: rebuild from source
      }
    }
  }
  cl::Program program(rt.context, source);
  try {
    program.build({rt.device}, options.c_str());
  } catch (const cl::Error& e) {
    throw RenderError(fmt::format("OpenCL program build failed ({}) with options \"{}\":\n{}", describe(e),
                                  options, build_log(program, rt.device)));
  }
  if (!dir.empty()) {
    try {
      auto binaries = program.getInfo<CL_PROGRAM_BINARIES>();
      if (!binaries.empty() && !binaries[0].empty()) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        write_file_atomic(bin_path, std::string(binaries[0].begin(), binaries[0].end()));
        write_file_atomic(key_path, key_text);
      }
    } catch (const cl::Error&) {
      // no binary to cache: only slower next time
    }
  }
  return program;
}

}  // namespace

cl::Program get_program(Runtime& rt, const std::string& source, const std::string& options, BuildInfo* info,
                        bool early) {
  const auto t0 = Clock::now();
  const std::string key_text = rt.device_description() + "\n" + rt.platform.getInfo<CL_PLATFORM_VERSION>() +
                               "\n" + options + "\n" + source;
  const std::string key = digest(key_text);
  BuildInfo local;
  BuildInfo& bi = info ? *info : local;
  bi = BuildInfo{};
  bi.key = key;
  // A program belongs to its context: two runtimes in one process (a tool's
  // and a test's) each build their own. The cached program keeps its context
  // alive, so the handle cannot be reused by another while it is here.
  const std::string memory_key = fmt::format("{}@{}", key, static_cast<const void*>(rt.context()));
  std::promise<cl::Program> promise;
  {
    std::unique_lock<std::mutex> lock(g_mutex);
    auto it = memory_cache().find(memory_key);
    if (it != memory_cache().end()) {
      const std::shared_future<cl::Program> pending = it->second.program;
      lock.unlock();
      cl::Program program = pending.get();  // rethrows the first caller's build error
      // The first request after an early build, or while a build is in
      // flight, reports how that build went, timed by its own wait.
      std::lock_guard<std::mutex> relock(g_mutex);
      MemoryEntry& entry = memory_cache()[memory_key];
      if (!entry.claimed && entry.info) bi = *entry.info;
      else bi.from_memory = true;
      entry.claimed |= !early;
      bi.build_ms = ms_since(t0);
      return program;
    }
    memory_cache()[memory_key] = MemoryEntry{promise.get_future().share(), nullptr, !early};
  }
  cl::Program program;
  try {
    program = fetch_or_build(rt, source, options, key, key_text, bi);
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      memory_cache().erase(memory_key);  // a later caller tries again
    }
    promise.set_exception(std::current_exception());
    throw;
  }
  bi.build_ms = ms_since(t0);
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    memory_cache()[memory_key].info = std::make_shared<const BuildInfo>(bi);
  }
  promise.set_value(program);
  return program;
}

}  // namespace clshade::cl_runtime
