#include "app/bench/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "backend/backend.h"
#include "verify/reference_comparison.h"
#include "reference/renderer.h"
#include "app/report.h"
#include "app/bench/floors.h"
#include "opencl/runtime.h"
#include "base/subprocess.h"
#include "base/timing.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;

std::string machine_description() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return fmt::format("{}, {} hardware threads", model, std::thread::hardware_concurrency());
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// "armadillo/phong/4 lights" → "armadillo_phong_4_lights": a file name.
std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum((unsigned char)c) || c == '-' || c == '.' ? c : '_';
  return s;
}

KernelOptions kernel_options(const BenchVariant& v) {
  KernelOptions k;
  if (v.pow) parse_pow_method(*v.pow, &k.pow_method);
  if (v.generic) k.specialise = !*v.generic;
  if (v.fast_math) k.fast_relaxed_math = *v.fast_math;
  if (v.simd) k.simd = *v.simd;
  if (v.tile) k.tile = *v.tile;
  if (v.light_cull) k.light_cull = *v.light_cull;
  if (v.light_threshold) k.light_threshold = float(*v.light_threshold);
  if (v.skip_background) k.skip_background = *v.skip_background;
  if (v.double_accumulation) k.double_accumulation = *v.double_accumulation;
  if (v.texels) k.texels = *v.texels;
  return k;
}

void set_texture_filters(Scene& s, TextureFilter filter) {
  for (auto& m : s.materials)
    for (auto& t : m.textures) t.filter = filter;
}

Scene variant_scene(const Scene& scene, const BenchVariant& v) {
  Scene s = scene;
  if (v.shading)
    for (auto& obj : s.objects) obj.shading = *v.shading;
  if (v.texture_filter) set_texture_filters(s, *v.texture_filter);
  return s;
}

// The scene the case's reference draws: its own, or with every texture
// filtered by the case's reference_filter (the area ground truth).
Scene reference_scene(const BenchCase& c) {
  Scene s = c.scene;
  if (c.reference_filter) set_texture_filters(s, *c.reference_filter);
  return s;
}

void set_error(BenchRow& row, const ReferenceComparison& c) {
  row.has_error = true;
  row.all = c.comparison.all;
  row.smooth = c.comparison.smooth;
  row.worst_smooth_8bit = c.worst_smooth_8bit;
}

// What a frame of the case must do (floors.h): the shading cost per
// covered pixel is the objects' models and the lights', weighted by triangles.
FrameWork frame_work(const Scene& scene, const SceneGeometry& g, const BenchCaseInfo& info) {
  FrameWork w;
  w.vertices = double(g.vertices.size());
  w.triangles = double(g.triangles.size());
  w.polygons = double(g.polygons.size());
  w.pixels = double(info.width) * info.height;
  w.covered = info.covered_pixels;
  double flops = 0, weight = 0;
  for (size_t k = 0; k < g.objects.size() && k < scene.objects.size(); ++k) {
    const Shading s = scene.objects[k].shading;
    const char* model = s == Shading::Flat ? "flat" : s == Shading::Gouraud ? "gouraud" : "phong";
    flops += g.objects[k].triangle_count * shade_flops_per_pixel(model, int(scene.lights.size()));
    weight += g.objects[k].triangle_count;
  }
  w.shade_flops_per_pixel = weight > 0 ? flops / weight : 0;
  return w;
}

class Runner {
 public:
  Runner(const BenchSuite& suite, const BenchOptions& o) : suite_(suite), o_(o) {
    runs_ = o.runs > 0 ? o.runs : suite.runs;
  }

  BenchResults run(const std::vector<const BenchCase*>& cases) {
    results_.suite = suite_.path;
    results_.runs = runs_;
    results_.started = utc_now();
    results_.machine = machine_description();
    backend_ = open_backend("opencl", o_.device);
    results_.device = backend_->device();
    if (o_.measure_ceiling) {
      cl_runtime::Runtime rt = cl_runtime::open_runtime(o_.device);
      results_.ceiling = cl_runtime::measure_machine_ceiling(rt);
      const auto& m = results_.ceiling;
      log(fmt::format("machine: FMA {:.1f} GFLOP/s on float8, {:.1f} on float16; copy {:.1f} GB/s, fill {:.1f} GB/s",
                      m.fma_w8_gflops, m.fma_w16_gflops, m.copy_gbs, m.fill_gbs));
    }
    for (const auto& v : suite_.variants)
      for (const BenchCase* c : cases)
        if (std::find(c->variants.begin(), c->variants.end(), v.name) != c->variants.end()) {
          results_.variants.push_back(v);
          break;
        }
    for (size_t i = 0; i < cases.size(); ++i) run_case(*cases[i], i, cases.size());
    mark_pareto(results_.rows);
    return std::move(results_);
  }

 private:
  void log(const std::string& line) const {
    if (o_.log) o_.log(line);
  }

  void run_case(const BenchCase& c, size_t index, size_t count) {
    BenchCaseInfo info;
    info.name = c.name;
    info.group = c.group;
    info.series = c.series;
    info.width = c.scene.image.width;
    info.height = c.scene.image.height;
    auto t0 = Clock::now();
    const SceneGeometry geometry = build_scene_geometry(c.scene);
    info.load_ms = ms_since(t0);
    info.triangles = geometry.triangles.size();
    info.vertices = geometry.vertices.size();
    t0 = Clock::now();
    const ReferenceFrame reference = render_reference(reference_scene(c), geometry);
    info.reference_ms = ms_since(t0);
    log(fmt::format("[{}/{}] {}: {}x{}, {} triangles; loaded in {:.0f} ms, reference in {:.0f} ms", index + 1, count,
                    c.name, info.width, info.height, info.triangles, info.load_ms, info.reference_ms));
    overdraw(c.scene, geometry, info);
    default_kernel_.clear();
    for (const std::string& name : c.variants) {
      std::optional<BenchRow> row = measure(c, suite_.variant(name), geometry, reference, info);
      if (!row) continue;
      log_row(*row);
      results_.rows.push_back(std::move(*row));
    }
    if (c.peer && !o_.peer.empty()) {
      BenchRow row = peer(c, info);
      log_row(row);
      results_.rows.push_back(std::move(row));
    }
    results_.cases.push_back(info);
  }

  void log_row(const BenchRow& row) const {
    if (!row.failure.empty())
      log(fmt::format("    {:<22} failed: {}", row.variant, row.failure));
    else
      log(fmt::format("    {:<22} {:8.2f} ms  RMSE {:.3g}  worst smooth 8-bit {}", row.variant, row.frame_ms,
                      row.all.rmse, row.worst_smooth_8bit));
  }

  BenchRow base_row(const BenchCase& c, const BenchCaseInfo& info, const std::string& variant) const {
    BenchRow row;
    row.case_name = c.name;
    row.group = c.group;
    row.series = c.series;
    row.variant = variant;
    row.width = info.width;
    row.height = info.height;
    row.triangles = info.triangles;
    return row;
  }

  // nullopt: the variant builds the very kernel the default does for this
  // scene (e.g. --no-simd where SIMD does not apply), so there is nothing to measure.
  std::optional<BenchRow> measure(const BenchCase& c, const BenchVariant& v, const SceneGeometry& geometry,
                                  const ReferenceFrame& reference, const BenchCaseInfo& info) {
    BenchRow row = base_row(c, info, v.name);
    row.renderer = "clshade";
    try {
      const Scene scene = variant_scene(c.scene, v);
      auto t0 = Clock::now();
      const std::unique_ptr<SceneRenderer> renderer = backend_->load(scene, geometry, kernel_options(v));
      renderer->prepare(FrameOutput::Rgba8);
      row.setup_ms = ms_since(t0);
      row.kernel_variant = renderer->variant();
      if (v.name == "default") default_kernel_ = row.kernel_variant;
      else if (!v.shading && !v.texture_filter && row.kernel_variant == default_kernel_) {
        log(fmt::format("    {:<22} (same kernel as default here: not measured)", v.name));
        return std::nullopt;
      }
      renderer->render(FrameOutput::Rgba8);  // warm-up: first-enqueue compilation per local size
      std::vector<std::vector<PassTime>> frames;
      std::vector<double> times;
      for (int r = 0; r < runs_; ++r) {  // each frame freed before the next: its pages are reused
        t0 = Clock::now();
        Frame f = renderer->render(FrameOutput::Rgba8);
        times.push_back(ms_since(t0));
        frames.push_back(std::move(f.passes));
      }
      row.runs = runs_;
      row.frame_ms = median(times);
      row.frame_min_ms = *std::min_element(times.begin(), times.end());
      row.frame_max_ms = *std::max_element(times.begin(), times.end());
      row.passes = median_passes(frames);
      std::vector<std::string> names;
      for (const auto& pass : row.passes) names.push_back(pass.first);
      row.floors = pass_floors(names, frame_work(scene, geometry, info), results_.ceiling);
      const Frame linear = renderer->render(FrameOutput::Linear);
      set_error(row, compare_with_reference(reference_scene(c), geometry, reference, linear.linear));
    } catch (const std::exception& e) {
      row.failure = e.what();
    }
    return row;
  }

  // One extra frame that counts, per pixel, the triangles covering its centre.
  void overdraw(const Scene& scene, const SceneGeometry& geometry, BenchCaseInfo& info) {
    try {
      KernelOptions k;
      k.coverage_count = true;
      const std::unique_ptr<SceneRenderer> renderer = backend_->load(scene, geometry, k);
      renderer->render(FrameOutput::Linear);
      for (uint64_t n : renderer->visibility()) {
        if (n == 0) continue;
        info.fragments += double(n);
        info.covered_pixels += 1;
      }
    } catch (const std::exception& e) {
      log(fmt::format("    (no overdraw count: {})", e.what()));
    }
  }

  BenchRow peer(const BenchCase& c, const BenchCaseInfo& info) {
    BenchRow row = base_row(c, info, "llvmpipe");
    row.renderer = "llvmpipe";
    try {
      const fs::path dir = fs::path(o_.work_dir);
      fs::create_directories(dir / "scenes");
      fs::create_directories(dir / "peer");
      const std::string stem = file_stem(c.name);
      const std::string scene_path = (dir / "scenes" / (stem + ".json")).string();
      const std::string report_path = (dir / "peer" / (stem + ".json")).string();
      {
        std::ofstream out(scene_path);
        out << c.scene_json.dump(2) << "\n";
        if (!out) throw RenderError("cannot write " + scene_path);
      }
      fs::remove(report_path);
      const std::string log_path = (dir / "peer" / (stem + ".log")).string();
      const ProcessResult p =
          run_process({o_.peer, scene_path, "--repeat", std::to_string(runs_ + 1), "--report", report_path},
                      {{"LP_NUM_THREADS", o_.peer_threads}}, log_path);
      if (p.exit_code != 0) throw RenderError(p.message + " (its output: " + log_path + ")");
      const ojson r = load_strict_json(report_path, "peer report");
      row.kernel_variant = r.value("renderer", "");
      row.runs = runs_;
      row.setup_ms = r.value("setup_ms", 0.0);
      row.frame_ms = r.at("frame_ms").get<double>();
      if (r.contains("frame_times_ms") && r["frame_times_ms"].size() > 1) {
        std::vector<double> t;
        for (size_t i = 1; i < r["frame_times_ms"].size(); ++i) t.push_back(r["frame_times_ms"][i].get<double>());
        row.frame_min_ms = *std::min_element(t.begin(), t.end());
        row.frame_max_ms = *std::max_element(t.begin(), t.end());
      }
      if (r.contains("error") && r["error"].is_object()) {
        const ojson& e = r["error"];
        row.has_error = true;
        row.all = error_stats_from_json(e.at("all"));
        row.smooth = error_stats_from_json(e.at("smooth"));
        row.worst_smooth_8bit = e.value("worst_smooth_8bit", 0);
      }
    } catch (const std::exception& e) {
      row.failure = e.what();
    }
    return row;
  }

  const BenchSuite& suite_;
  const BenchOptions& o_;
  int runs_ = 7;
  std::unique_ptr<Backend> backend_;
  std::string default_kernel_;  // the current case's default kernel variant
  BenchResults results_;
};

}  // namespace

void mark_pareto(std::vector<BenchRow>& rows) {
  // Errors within kErrorTie of each other are the same error: variants that
  // differ in the 7th digit of the RMSE are not a trade-off.
  constexpr double kErrorTie = 0.01;
  auto usable = [](const BenchRow& r) { return r.failure.empty() && r.has_error; };
  for (BenchRow& a : rows) {
    a.pareto = usable(a);
    if (!a.pareto) continue;
    for (const BenchRow& b : rows) {
      if (&a == &b || b.case_name != a.case_name || !usable(b)) continue;
      const bool error_tie = std::abs(b.all.rmse - a.all.rmse) <= kErrorTie * std::max(a.all.rmse, b.all.rmse);
      const bool no_worse = b.frame_ms <= a.frame_ms && (error_tie || b.all.rmse < a.all.rmse);
      const bool better = b.frame_ms < a.frame_ms || (!error_tie && b.all.rmse < a.all.rmse);
      if (no_worse && better) {
        a.pareto = false;
        break;
      }
    }
  }
}

BenchResults run_bench(const BenchSuite& suite, const std::vector<const BenchCase*>& cases, const BenchOptions& o) {
  return Runner(suite, o).run(cases);
}

}  // namespace clshade
