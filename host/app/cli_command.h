// A subcommand of the `clshade` binary defined in its own file: it adds its
// options to the app and returns how to run it. app/cli.cpp turns InputError
// into exit code 2 and RenderError into 1 for all of them.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace clshade {

struct CliCommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  // called when app was chosen; returns the exit code
};

// `clshade mesh`: per-vertex shading of a mesh file (host/app/meshtool/mesh_command.cpp).
CliCommand add_mesh_command(CLI::App& app);
// `clshade batch`: many renders from a manifest (host/app/batch/batch_command.cpp).
CliCommand add_batch_command(CLI::App& app);
// `clshade bench`: the benchmark suite, time against error (host/app/bench/bench_command.cpp).
CliCommand add_bench_command(CLI::App& app);

}  // namespace clshade
