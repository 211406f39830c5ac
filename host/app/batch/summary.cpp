#include "app/batch/summary.h"

#include <filesystem>
#include <fmt/format.h>

#include "app/batch/outputs.h"

namespace clshade {

ojson summary_json(const Manifest& manifest, const BatchPlan& plan, const BatchOptions& options,
                   const BatchResult& result) {
  ojson j;
  j["format"] = "clshade-batch-summary/1";
  j["manifest"] = manifest.path;
  j["shard"] = {{"index", options.shard.index}, {"count", options.shard.count}, {"from", options.shard.source}};
  j["device"] = result.device;
  j["ok"] = result.ok();
  const std::size_t rendered = result.count(JobStatus::Rendered);
  j["counts"] = {{"manifest", plan.jobs.size()},
                 {"shard", result.jobs.size()},
                 {"rendered", rendered},
                 {"skipped", result.count(JobStatus::Skipped)},
                 {"failed", result.count(JobStatus::Failed)}};
  j["wall_s"] = result.wall_s;
  j["render_s"] = result.render_s;
  j["renders_per_second"] = result.render_s > 0 ? rendered / result.render_s : 0.0;
  j["geometry_builds"] = result.geometry_builds;
  j["texture_stores"] = {{"builds", result.textures.builds},
                         {"reuses", result.textures.reuses},
                         {"bytes_uploaded", result.textures.bytes_built},
                         {"bytes_reused", result.textures.bytes_reused}};
  j["temporaries_removed"] = result.temporaries_removed;
  ojson renders = ojson::array();
  for (const JobResult& r : result.jobs) {
    const BatchJob& job = plan.jobs[r.job];
    ojson item = {{"index", job.index}, {"output", job.output}, {"status", status_name(r.status)}, {"ms", r.ms},
                  {"values", job.values}};
    if (!r.error.empty()) item["error"] = r.error;
    renders.push_back(std::move(item));
  }
  j["renders"] = std::move(renders);
  ojson sheets = ojson::array();
  for (const SheetResult& r : result.sheets) {
    ojson item = {{"output", plan.sheets[r.sheet].output}, {"status", status_name(r.status)}, {"ms", r.ms}};
    if (!r.error.empty()) item["error"] = r.error;
    sheets.push_back(std::move(item));
  }
  j["contact_sheets"] = std::move(sheets);
  return j;
}

void write_summary(const std::string& path, const ojson& summary) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  write_text_atomically(path, summary.dump(2) + "\n");
}

std::string default_summary_path(const std::string& output_dir, const Shard& shard) {
  const std::string name = shard.sharded()
                               ? fmt::format("batch_summary.shard-{}-of-{}.json", shard.index, shard.count)
                               : std::string("batch_summary.json");
  return (std::filesystem::path(output_dir) / name).lexically_normal().string();
}

}  // namespace clshade
