#include "app/batch/runner.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "app/batch/outputs.h"
#include "app/batch/contact_sheet.h"
#include "base/errors.h"
#include "app/batch/geometry_cache.h"
#include "image/image_io.h"
#include "backend/backend.h"
#include "base/timing.h"

namespace clshade {

namespace fs = std::filesystem;

const char* status_name(JobStatus s) {
  switch (s) {
    case JobStatus::Rendered: return "rendered";
    case JobStatus::Skipped: return "skipped";
    default: return "failed";
  }
}

const char* status_name(SheetStatus s) {
  switch (s) {
    case SheetStatus::Written: return "written";
    case SheetStatus::UpToDate: return "up_to_date";
    case SheetStatus::Sharded: return "left_to_an_unsharded_run";
    case SheetStatus::Incomplete: return "incomplete";
    default: return "failed";
  }
}

std::size_t BatchResult::count(JobStatus s) const {
  return std::count_if(jobs.begin(), jobs.end(), [s](const JobResult& r) { return r.status == s; });
}

bool BatchResult::ok() const {
  return count(JobStatus::Failed) == 0 &&
         std::none_of(sheets.begin(), sheets.end(), [](const SheetResult& s) { return s.status == SheetStatus::Failed; });
}

namespace {

class Runner {
 public:
  Runner(const BatchPlan& plan, const BatchOptions& options, BatchObserver& observer)
      : plan_(plan), options_(options), observer_(observer) {}

  BatchResult run() {
    const auto t0 = Clock::now();
    std::vector<std::size_t> mine;
    for (const BatchJob& j : plan_.jobs)
      if (options_.shard.owns(j.index)) mine.push_back(j.index);
    result_.temporaries_removed = remove_stale_temporaries(owned_outputs(mine));
    if (result_.temporaries_removed)
      observer_.note(fmt::format("removed {} temporary file(s) left by an interrupted run",
                                 result_.temporaries_removed));
    std::vector<bool> complete(mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k) complete[k] = output_complete(plan_.jobs[mine[k]].output, options_.verify);
    observer_.started(plan_, mine.size(), std::count(complete.begin(), complete.end(), false));
    const auto loop = Clock::now();
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const BatchJob& job = plan_.jobs[mine[k]];
      JobResult r = complete[k] ? JobResult{job.index, JobStatus::Skipped, 0, ""} : render(job);
      if (r.status == JobStatus::Rendered) rendered_.push_back(job.index);
      observer_.job_done(job, r);
      result_.jobs.push_back(std::move(r));
    }
    result_.render_s = ms_since(loop) / 1000;
    for (std::size_t s = 0; s < plan_.sheets.size(); ++s) {
      SheetResult r = sheet(s);
      observer_.sheet_done(plan_.sheets[s], r);
      result_.sheets.push_back(std::move(r));
    }
    result_.geometry_builds = geometry_.builds();
    if (backend_) result_.textures = backend_->texture_sharing();
    result_.wall_s = ms_since(t0) / 1000;
    return std::move(result_);
  }

 private:
  std::vector<std::string> owned_outputs(const std::vector<std::size_t>& mine) const {
    std::vector<std::string> outputs;
    for (std::size_t j : mine) outputs.push_back(plan_.jobs[j].output);
    if (!options_.shard.sharded())
      for (const SheetJob& s : plan_.sheets) outputs.push_back(s.output);
    return outputs;
  }

  // Opened on first use, so a rerun with nothing left to render needs no device.
  Backend& backend() {
    if (backend_error_) throw RenderError(*backend_error_);
    if (!backend_) {
      try {
        backend_ = open_backend("opencl", options_.device);
        result_.device = backend_->device();
      } catch (const std::exception& e) {
        backend_error_ = std::string("OpenCL device: ") + e.what();
        throw RenderError(*backend_error_);
      }
    }
    return *backend_;
  }

  JobResult render(const BatchJob& job) {
    const auto t0 = Clock::now();
    JobResult r{job.index, JobStatus::Rendered, 0, ""};
    try {
      const fs::path parent = fs::path(job.output).parent_path();
      if (!parent.empty()) fs::create_directories(parent);
      const auto geometry = geometry_.get(job.scene);
      const std::unique_ptr<SceneRenderer> renderer = backend().load(job.scene, *geometry, options_.kernel);
      if (is_float_format(job.output)) {
        write_image(job.output, renderer->render(FrameOutput::Linear).linear, job.scene.image);
      } else {
        const Frame f = renderer->render(FrameOutput::Rgba8);
        write_image_8bit(job.output, f.width, f.height, rgb_from_rgba(f.rgba8.data(), f.rgba8.size()));
      }
    } catch (const std::bad_alloc&) {
      r.status = JobStatus::Failed;
      r.error = "out of memory";
    } catch (const std::exception& e) {
      r.status = JobStatus::Failed;
      r.error = e.what();
    }
    r.ms = ms_since(t0);
    return r;
  }

  // Rebuilt when missing, when one of its images was rendered in this run or
  // is newer than it (rendered by the shards of an array job, say).
  bool sheet_current(const SheetJob& s) const {
    std::error_code ec;
    if (!fs::exists(s.output, ec)) return false;
    const auto sheet_time = fs::last_write_time(s.output, ec);
    for (std::size_t j : s.jobs) {
      if (std::binary_search(rendered_.begin(), rendered_.end(), j)) return false;
      if (fs::last_write_time(plan_.jobs[j].output, ec) > sheet_time) return false;
    }
    return true;
  }

  SheetResult sheet(std::size_t index) {
    const SheetJob& s = plan_.sheets[index];
    SheetResult r{index, SheetStatus::Written, 0, ""};
    if (options_.shard.sharded()) return r.status = SheetStatus::Sharded, r;
    std::vector<std::string> images;
    for (std::size_t j : s.jobs) {
      if (!output_complete(plan_.jobs[j].output, false)) {
        r.status = SheetStatus::Incomplete;
        r.error = "missing " + plan_.jobs[j].output;
        return r;
      }
      images.push_back(plan_.jobs[j].output);
    }
    if (sheet_current(s)) return r.status = SheetStatus::UpToDate, r;
    const auto t0 = Clock::now();
    try {
      const fs::path parent = fs::path(s.output).parent_path();
      if (!parent.empty()) fs::create_directories(parent);
      write_contact_sheet(s, images);
    } catch (const std::exception& e) {
      r.status = SheetStatus::Failed;
      r.error = e.what();
    }
    r.ms = ms_since(t0);
    return r;
  }

  const BatchPlan& plan_;
  const BatchOptions& options_;
  BatchObserver& observer_;
  BatchResult result_;
  GeometryCache geometry_;
  std::unique_ptr<Backend> backend_;
  std::optional<std::string> backend_error_;
  std::vector<std::size_t> rendered_;  // ascending job indices
};

}  // namespace

BatchResult run_batch(const BatchPlan& plan, const BatchOptions& options, BatchObserver& observer) {
  return Runner(plan, options, observer).run();
}

}  // namespace clshade
