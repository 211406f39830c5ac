// Placeholder until the mesh command lands (being written now).
#include "cli_command.h"

namespace clshade {

CliCommand add_mesh_command(CLI::App& app) {
  CliCommand c;
  c.app = app.add_subcommand("mesh", "(not available yet)");
  c.run = [] { return 1; };
  return c;
}

}  // namespace clshade
