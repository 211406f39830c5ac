// The summary a batch writes at the end (format "clshade-batch-summary/1"):
// the shard, the counts, the rate, and per render its output, status
// (rendered, skipped, failed), time and error; per contact sheet the same.
#pragma once
#include <string>

#include "app/batch/manifest.h"
#include "app/batch/plan.h"
#include "app/batch/runner.h"

namespace clshade {

ojson summary_json(const Manifest& manifest, const BatchPlan& plan, const BatchOptions& options,
                   const BatchResult& result);
// Written atomically (app/batch/outputs.h). Throws RenderError.
void write_summary(const std::string& path, const ojson& summary);
// batch_summary.json, or batch_summary.shard-K-of-N.json for a shard, in the output folder.
std::string default_summary_path(const std::string& output_dir, const Shard& shard);

}  // namespace clshade
