// Running another program and waiting for it (the bench's llvmpipe peer):
// posix_spawn with the given arguments (no shell, so paths need no quoting)
// and extra environment variables.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace clshade {

struct ProcessResult {
  int exit_code = -1;     // -1 when it could not start or was killed by a signal
  std::string message;    // why it did not start or how it ended, when not 0
};

// output_path: where its stdout and stderr go (truncated); empty: ours.
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::vector<std::pair<std::string, std::string>>& extra_env = {},
                          const std::string& output_path = "");

}  // namespace clshade
