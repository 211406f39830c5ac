// `clshade batch MANIFEST`: read and expand the manifest (every scene checked
// before anything renders), pick this process's shard, run it with progress
// on stderr, write the summary, and exit 0 only when nothing failed.
#include <cstdio>
#include <fmt/format.h>

#include "app/batch/manifest.h"
#include "app/batch/outputs.h"
#include "app/batch/plan.h"
#include "app/batch/progress.h"
#include "app/batch/runner.h"
#include "app/batch/shard.h"
#include "app/batch/summary.h"
#include "app/cli_command.h"

namespace clshade {

namespace {

struct BatchFlags {
  std::string manifest, output_dir = ".", shard, summary, progress = "auto", device;
  int shard_count = 0, width = 0, height = 0;
  bool verify = false, list = false, allow_outside_output = false;
};

void list_plan(const BatchPlan& plan, const Shard& shard) {
  for (const BatchJob& j : plan.jobs)
    if (shard.owns(j.index)) std::printf("%zu\t%s\t%s\n", j.index, j.output.c_str(), j.values.dump().c_str());
  if (!shard.sharded())
    for (const SheetJob& s : plan.sheets) std::printf("sheet\t%s\t%zu images\n", s.output.c_str(), s.jobs.size());
}

int run_batch_command(const BatchFlags& f) {
  const Manifest manifest = load_manifest(f.manifest);
  BatchOptions options;
  options.shard = resolve_shard(f.shard, f.shard_count);
  options.verify = f.verify;
  options.device = f.device;
  const BatchPlan plan = expand_plan(manifest, PlanOptions{f.output_dir, f.width, f.height, f.allow_outside_output});
  if (f.list) return list_plan(plan, options.shard), 0;

  BatchProgress progress(progress_mode(f.progress));
  const BatchResult result = run_batch(plan, options, progress);
  const std::string summary = f.summary.empty() ? default_summary_path(f.output_dir, options.shard) : f.summary;
  remove_stale_temporaries({summary});
  write_summary(summary, summary_json(manifest, plan, options, result));
  const std::size_t rendered = result.count(JobStatus::Rendered);
  std::printf("clshade batch: %zu render(s) in shard %d/%d: %zu rendered, %zu skipped (complete), %zu failed; "
              "%.1f s, %.2f renders/s; summary %s\n",
              result.jobs.size(), options.shard.index, options.shard.count, rendered,
              result.count(JobStatus::Skipped), result.count(JobStatus::Failed), result.wall_s,
              result.render_s > 0 ? rendered / result.render_s : 0.0, summary.c_str());
  return result.ok() ? 0 : 1;
}

}  // namespace

CliCommand add_batch_command(CLI::App& app) {
  auto flags = std::make_shared<BatchFlags>();
  CliCommand c;
  c.app = app.add_subcommand("batch", "Render every job of a batch manifest (docs/batch.md); "
                                      "reruns skip complete outputs");
  CLI::App* b = c.app;
  b->add_option("manifest", flags->manifest, "Batch manifest (JSON, format clshade-batch/1)")->required();
  b->add_option("-o,--output-dir", flags->output_dir, "Folder that relative output paths resolve against (default .)");
  b->add_option("--shard", flags->shard, "Render shard K of N (0-based: jobs with index mod N == K)");
  b->add_option("--shard-count", flags->shard_count, "Number of shards for JOB_COMPLETION_INDEX (Kubernetes), "
                                                     "or to override SLURM_ARRAY_TASK_COUNT (env CLSHADE_SHARD_COUNT)")
      ->check(CLI::Range(1, 1000000));
  b->add_option("--summary", flags->summary, "Summary JSON (default OUTPUT_DIR/batch_summary[.shard-K-of-N].json)");
  b->add_option("--progress", flags->progress, "auto (a bar on a terminal, else lines), bar, lines or quiet")
      ->check(CLI::IsMember({"auto", "bar", "lines", "quiet"}));
  b->add_flag("--verify", flags->verify, "Decode existing outputs and render again those that do not decode");
  b->add_flag("--allow-outside-output", flags->allow_outside_output,
              "Let the manifest's output patterns be absolute or leave OUTPUT_DIR (refused by default)");
  b->add_flag("--list", flags->list, "Print this shard's jobs (index, output, values) and render nothing");
  b->add_option("--width", flags->width, "Override every render's image width")->check(CLI::Range(1, 16384));
  b->add_option("--height", flags->height, "Override every render's image height")->check(CLI::Range(1, 16384));
  b->add_option("--device", flags->device, "OpenCL device: \"platform substring[:device substring]\" (env CLSHADE_DEVICE)");
  c.run = [flags] { return run_batch_command(*flags); };
  return c;
}

}  // namespace clshade
