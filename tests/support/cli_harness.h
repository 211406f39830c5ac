// Shared by the tests that run the clshade binary as a user does: run it with
// arguments (and environment assignments), collect its exit code and output.
#pragma once
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace clshade::testing {

struct RunResult {
  int code = -1;       // exit code; -1 when it did not exit normally
  std::string output;  // stdout and stderr
};

// env: e.g. "POCL_MAX_PTHREAD_COUNT=1", prefixed to the command line.
inline RunResult run_clshade(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " CLSHADE_BINARY_DIR "/clshade " + args + " 2>&1";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace clshade::testing
