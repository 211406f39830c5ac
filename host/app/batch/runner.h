// Runs a batch plan: this shard's jobs in order, each skipped when its output
// is already complete (app/batch/outputs.h), else rendered with the kernels and
// written atomically. One OpenCL context (opened only when something needs
// rendering) and one program cache serve every render; draw geometry is
// shared through a GeometryCache, and the device textures (MIP pyramids in the
// texel format, opencl/texel_store.h) through the backend. A failing render is recorded with its
// message and the batch goes on. Contact sheets follow, in unsharded runs.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "app/batch/plan.h"
#include "app/batch/shard.h"
#include "backend/frame.h"
#include "backend/options.h"

namespace clshade {

enum class JobStatus { Rendered, Skipped, Failed };
enum class SheetStatus { Written, UpToDate, Sharded, Incomplete, Failed };
const char* status_name(JobStatus s);
const char* status_name(SheetStatus s);

struct JobResult {
  std::size_t job = 0;  // BatchPlan::jobs index
  JobStatus status = JobStatus::Skipped;
  double ms = 0;        // load, render and write (0 when skipped)
  std::string error;
};

struct SheetResult {
  std::size_t sheet = 0;  // BatchPlan::sheets index
  SheetStatus status = SheetStatus::UpToDate;
  double ms = 0;
  std::string error;
};

struct BatchOptions {
  Shard shard;
  bool verify = false;  // decode existing outputs before trusting them
  std::string device;   // OpenCL device selector ("" = CLSHADE_DEVICE or PoCL)
  KernelOptions kernel;
};

struct BatchResult {
  std::vector<JobResult> jobs;  // this shard's, in order
  std::vector<SheetResult> sheets;
  std::string device;           // empty when nothing was rendered
  double wall_s = 0;            // the whole run
  double render_s = 0;          // the render loop alone (renders per second = rendered / render_s)
  std::size_t geometry_builds = 0, temporaries_removed = 0;
  TextureSharing textures;      // the device pyramids built once and reused across renders
  std::size_t count(JobStatus s) const;
  bool ok() const;              // no render and no sheet failed
};

// Told about each step as it happens (the progress display).
class BatchObserver {
 public:
  virtual ~BatchObserver() = default;
  virtual void started(const BatchPlan&, std::size_t /*jobs_in_shard*/, std::size_t /*to_render*/) {}
  virtual void job_done(const BatchJob&, const JobResult&) {}
  virtual void sheet_done(const SheetJob&, const SheetResult&) {}
  virtual void note(const std::string&) {}
};

BatchResult run_batch(const BatchPlan& plan, const BatchOptions& options, BatchObserver& observer);

}  // namespace clshade
