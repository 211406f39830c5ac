// Running the bench suite: for every case its geometry and double-precision
// reference once, then every variant — build, one warm-up frame, `runs` timed
// warm frames (per-pass medians) and the error of one linear frame against
// the reference — and, when asked, the llvmpipe peer on the same scene.
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "app/bench/suite.h"
#include "opencl/machine_probe.h"
#include "verify/compare.h"

namespace clshade {

struct BenchRow {
  std::string case_name, group, series, variant;
  std::string renderer;        // "clshade" or "llvmpipe"
  std::string kernel_variant;  // the renderer's own variant string (clshade), GL_RENDERER (peer)
  int width = 0, height = 0;
  size_t triangles = 0;
  int runs = 0;
  double frame_ms = 0, frame_min_ms = 0, frame_max_ms = 0;  // median, fastest, slowest warm frame
  std::vector<std::pair<std::string, double>> passes;      // per-pass medians
  std::vector<std::pair<std::string, double>> floors;      // per pass with a stated floor (floors.h), ms
  double setup_ms = 0;         // build (or program cache) and upload
  bool has_error = false;
  ErrorStats all, smooth;
  int worst_smooth_8bit = 0;
  bool pareto = false;         // no row of the same case is both faster and more accurate
  std::string failure;         // why there are no numbers
};

// Per case, measured once.
struct BenchCaseInfo {
  std::string name, group, series;
  int width = 0, height = 0;
  size_t triangles = 0, vertices = 0;
  double load_ms = 0, reference_ms = 0;
  // Rasterized fragments at pixel centres and the pixels they cover: the
  // shading that deferred shading (each visible pixel once) does not do.
  double fragments = 0, covered_pixels = 0;
};

struct BenchResults {
  std::string suite, device, machine, started;  // started: UTC ISO 8601
  int runs = 0;
  std::vector<BenchCaseInfo> cases;
  std::vector<BenchRow> rows;
  std::vector<BenchVariant> variants;           // those used, for the legend
  cl_runtime::MachineCeiling ceiling;           // measured once per run (machine_probe.h); zeros: not measured
};

struct BenchOptions {
  std::string device;          // OpenCL device selector
  std::string peer;            // path of the llvmpipe peer binary; empty: none
  std::string peer_threads = "2";  // LP_NUM_THREADS for the peer
  std::string work_dir;        // where effective scenes and peer reports go
  int runs = 0;                // 0: the suite's
  bool measure_ceiling = true; // the machine's FMA peak and bandwidth first, for the passes' floors
  std::function<void(const std::string&)> log;  // one line per measurement
};

BenchResults run_bench(const BenchSuite& suite, const std::vector<const BenchCase*>& cases, const BenchOptions& o);

// Marks, within each case, the rows on the Pareto front of (frame time, RMSE
// over all pixels): those that no other row beats in one and ties or beats in
// the other; RMSEs within 1 % of each other tie. Rows without numbers are
// never on it.
void mark_pareto(std::vector<BenchRow>& rows);

}  // namespace clshade
