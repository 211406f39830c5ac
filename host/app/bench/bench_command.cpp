// `clshade bench SUITE`: every case of a bench suite, every variant, timed
// and compared with the reference; the llvmpipe peer beside them when it is
// built; results.{json,csv,md} in the output folder (docs/performance.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>

#include "app/bench/results.h"
#include "app/bench/runner.h"
#include "app/bench/suite.h"
#include "app/cli_command.h"
#include "base/errors.h"

namespace clshade {

namespace {

namespace fs = std::filesystem;

struct BenchFlags {
  std::string suite, output_dir = "build/bench", filter, peer = "auto", peer_threads = "2", device;
  std::vector<std::string> variants;  // empty: every case's own list
  int runs = 0;
  bool list = false;
};

// "auto": the peer beside this binary, when it was built.
std::string resolve_peer(const std::string& flag) {
  if (flag == "none") return "";
  if (flag != "auto") {
    if (!fs::exists(flag)) throw InputError(flag, "", "the peer program does not exist (--peer none runs without it)");
    return flag;
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path beside = self.parent_path() / "llvmpipe_peer";
  return !ec && fs::exists(beside) ? beside.string() : "";
}

int run_bench_command(const BenchFlags& f) {
  BenchSuite suite = load_bench_suite(f.suite);
  for (const std::string& v : f.variants)
    if (std::none_of(suite.variants.begin(), suite.variants.end(), [&](const BenchVariant& x) { return x.name == v; }))
      throw InputError(f.suite, "/variants", "--variants: no variant is named \"" + v + "\"");
  if (!f.variants.empty())
    for (BenchCase& c : suite.cases)
      c.variants.erase(std::remove_if(c.variants.begin() + 1, c.variants.end(),
                                      [&](const std::string& v) {
                                        return std::find(f.variants.begin(), f.variants.end(), v) == f.variants.end();
                                      }),
                       c.variants.end());
  const auto cases = select_cases(suite, f.filter);
  if (cases.empty()) throw InputError(f.suite, "", "no case name contains \"" + f.filter + "\"");
  if (f.list) {
    for (const BenchCase* c : cases)
      std::printf("%s\t%dx%d\t%s%s\n", c->name.c_str(), c->scene.image.width, c->scene.image.height,
                  fmt::format("{}", fmt::join(c->variants, ",")).c_str(), c->peer ? ",llvmpipe" : "");
    return 0;
  }
  BenchOptions o;
  o.device = f.device;
  o.peer = resolve_peer(f.peer);
  o.peer_threads = f.peer_threads;
  o.work_dir = f.output_dir;
  o.runs = f.runs;
  o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  if (o.peer.empty()) std::fprintf(stderr, "clshade bench: no llvmpipe peer (not built, or --peer none)\n");
  const BenchResults results = run_bench(suite, cases, o);
  write_bench_results(f.output_dir, results);
  size_t failed = 0;
  for (const BenchRow& row : results.rows) failed += !row.failure.empty();
  std::printf("clshade bench: %zu case(s), %zu measurement(s), %zu failed; %s/results.{json,csv,md}\n",
              results.cases.size(), results.rows.size(), failed, f.output_dir.c_str());
  return failed ? 1 : 0;
}

}  // namespace

CliCommand add_bench_command(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  CliCommand c;
  c.app = app.add_subcommand("bench", "Time every case and variant of a bench suite against its error "
                                      "(docs/performance.md)");
  CLI::App* b = c.app;
  b->add_option("suite", flags->suite, "Bench suite (JSON, format clshade-bench/1), e.g. tools/bench/suite.json")
      ->required();
  b->add_option("-o,--output-dir", flags->output_dir, "Folder for results.{json,csv,md} (default build/bench)");
  b->add_option("--filter", flags->filter, "Only the cases whose name contains this text");
  b->add_option("--variants", flags->variants, "Only these variants (besides default), comma-separated")
      ->delimiter(',');
  b->add_option("--runs", flags->runs, "Timed warm frames per measurement (default: the suite's)")
      ->check(CLI::Range(1, 10000));
  b->add_option("--peer", flags->peer, "llvmpipe peer program: auto (beside clshade when built), none, or a path");
  b->add_option("--peer-threads", flags->peer_threads, "LP_NUM_THREADS for the peer (default 2)");
  b->add_option("--device", flags->device, "OpenCL device: \"platform substring[:device substring]\" (env CLSHADE_DEVICE)");
  b->add_flag("--list", flags->list, "Print the cases (name, size, variants) and measure nothing");
  c.run = [flags] { return run_bench_command(*flags); };
  return c;
}

}  // namespace clshade
