// Placeholder until the batch command lands (being written now).
#include "cli_command.h"

namespace clshade {

CliCommand add_batch_command(CLI::App& app) {
  CliCommand c;
  c.app = app.add_subcommand("batch", "(not available yet)");
  c.run = [] { return 1; };
  return c;
}

}  // namespace clshade
