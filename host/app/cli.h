// The command line: `clshade render` and `clshade check` (see --help).
// Exit codes: 0 success, 1 render failure (or a failed check), 2 bad input.
#pragma once

namespace clshade {
int run_cli(int argc, char** argv);
}
