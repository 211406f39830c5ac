#include "app/cli.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <future>
#include <optional>

#include "verify/check.h"
#include "app/cli_command.h"
#include "app/kernel_helper.h"
#include "verify/compare.h"
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "image/image_io.h"
#include "backend/backend.h"
#include "app/report.h"
#include "scene/loader.h"
#include "base/timing.h"

namespace clshade {

namespace {

struct CommonOptions {
  std::string scene_path;  // empty: the built-in default scene
  int width = 0, height = 0;
  std::string device;
  std::string pow_method = "poly";
  bool generic = false, fast_math = false, no_simd = false;
  int tile = 16;
  bool no_light_cull = false, no_skip_background = false;
  float light_threshold = 0;
  std::string accumulate = "float";
  std::string texels = "half";
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("scene", o.scene_path, "Scene file (SPEC.md §9); omit for the built-in default scene");
  cmd->add_option("--width", o.width, "Override the image width")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", o.height, "Override the image height")->check(CLI::Range(1, 16384));
  cmd->add_option("--device", o.device, "OpenCL device: \"platform substring[:device substring]\" (env CLSHADE_DEVICE)");
  cmd->add_option("--pow", o.pow_method,
                  "How x^n is computed in kernels: poly (default), squaring, exp2_log2, pow, powr, native_powr")
      ->check(CLI::IsMember({"poly", "squaring", "pow", "powr", "exp2_log2", "native_powr"}));
  cmd->add_flag("--generic", o.generic, "Use the all-features kernel instead of the scene-specialised one");
  cmd->add_flag("--fast-math", o.fast_math, "Build kernels with -cl-fast-relaxed-math");
  cmd->add_flag("--no-simd", o.no_simd, "Shade one pixel per work-item even where 8-wide SIMD applies");
  cmd->add_option("--tile", o.tile, "Raster tile side in pixels")->check(CLI::IsMember({8, 16, 32, 64}));
  cmd->add_flag("--no-light-cull", o.no_light_cull,
                "Evaluate every light fully before its zero tests (measurement; same image)");
  cmd->add_option("--light-threshold", o.light_threshold,
                  "Skip a light where its contribution's bound is below E, in [0, 1) (approximate; 0 = exact)")
      ->check(CLI::Validator(
          [](std::string& v) {
            const double e = std::atof(v.c_str());
            return e >= 0 && e < 1 ? std::string() : "must be in [0, 1), got " + v;
          },
          "in [0, 1)"));
  cmd->add_flag("--no-skip-background", o.no_skip_background,
                "Shade 8-pixel groups that show only background too (measurement; same image)");
  cmd->add_option("--accumulate", o.accumulate, "Precision of the sums over lights: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd->add_option("--texels", o.texels,
                  "Device format of colour texture texels: half (default), float, srgb8 (docs/decisions.md)")
      ->check(CLI::IsMember({"float", "half", "srgb8"}));
}

Scene load(const CommonOptions& o) {
  Scene s = o.scene_path.empty() ? default_scene() : load_scene_file(o.scene_path);
  if (o.width) s.image.width = o.width;
  if (o.height) s.image.height = o.height;
  return s;
}

KernelOptions kernel_options(const CommonOptions& o) {
  KernelOptions k;
  k.specialise = !o.generic;
  parse_pow_method(o.pow_method, &k.pow_method);
  k.fast_relaxed_math = o.fast_math;
  k.simd = !o.no_simd;
  k.tile = o.tile;
  k.light_cull = !o.no_light_cull;
  k.light_threshold = o.light_threshold;
  k.skip_background = !o.no_skip_background;
  k.double_accumulation = o.accumulate == "double";
  parse_texel_format(o.texels, &k.texels);
  return k;
}

// Opening the device (for PoCL: loading and relocating its LLVM, querying
// the CPU: ~60 ms) needs nothing of the scene, so it runs on a second thread
// while the scene is read and its geometry built (docs/performance.md,
// "Start-up"). An error in the scene still wins: it is thrown first, and the
// future's destructor waits for the device.
std::future<std::unique_ptr<Backend>> open_backend_async(const std::string& backend, const std::string& device) {
  return std::async(std::launch::async, [backend, device] { return open_backend(backend, device); });
}

// Once the device is open and the scene read, the program the frame will
// most likely need is built on that thread too, while the geometry (a mesh
// file's load and normals) is built on this one: PoCL's cold build of the
// armadillo's program is ~0.9 s of one core (docs/performance.md, "Cold
// start"). The renderer then finds it in the in-memory program cache, or
// waits for it to finish. `scene` must outlive the future.
std::future<std::unique_ptr<Backend>> prebuild_async(std::future<std::unique_ptr<Backend>> opening,
                                                     const Scene& scene, const KernelOptions& options,
                                                     FrameOutput output) {
  return std::async(std::launch::async, [opening = std::move(opening), &scene, options, output]() mutable {
    std::unique_ptr<Backend> device = opening.get();
    device->prebuild(scene, options, output);
    return device;
  });
}

// What `render` runs as: the render itself, or its cold start's helper
// (app/kernel_helper.h), which compiles kernels ahead and writes nothing.
struct RenderRole {
  std::vector<std::string> arguments;  // the command line, for a helper
  bool kernel_helper = false;
};

int cmd_render(const CommonOptions& o, const std::string& out_path, const std::string& backend,
               const std::string& report_path, int repeat, bool quiet, const RenderRole& role) {
  auto t_load = Clock::now();
  std::future<std::unique_ptr<Backend>> opening = open_backend_async(backend, o.device);
  const Scene scene = load(o);
  const bool float_out = is_float_format(out_path);  // also validates the extension
  const FrameOutput kind = float_out ? FrameOutput::Linear : FrameOutput::Rgba8;
  // On empty program caches a second process compiles the frame's last
  // kernels while this one compiles its first (docs/performance.md, "Cold start").
  std::unique_ptr<KernelHelper> helper;
  if (!role.kernel_helper && KernelHelper::worth_starting() &&
      !kernels_likely_compiled(backend, o.device, scene, kernel_options(o), kind))
    helper = std::make_unique<KernelHelper>(role.arguments);
  opening = prebuild_async(std::move(opening), scene, kernel_options(o), kind);
  SceneGeometry geometry = build_scene_geometry(scene);
  RenderReport rep;
  rep.load_ms = ms_since(t_load);
  rep.scene = o.scene_path.empty() ? "(built-in default scene)" : o.scene_path;
  rep.output = out_path;
  rep.backend = backend;
  rep.width = scene.image.width;
  rep.height = scene.image.height;
  rep.triangles = geometry.triangles.size();
  rep.vertices = geometry.vertices.size();
  rep.repeats = repeat;
  rep.meshes = geometry.reports;
  for (const auto& note : mesh_notes(geometry.reports)) std::fprintf(stderr, "clshade: note: %s\n", note.c_str());
  // Only the last frame's image is kept: holding every one would make each
  // frame pay for fresh pages (a 1080p frame's 8 MB: ~3 ms) instead of
  // reusing the freed ones, as an application rendering in a loop does.
  Frame last;
  std::vector<std::vector<PassTime>> passes;
  auto keep = [&](Frame f) {
    passes.push_back(f.passes);
    last = std::move(f);
  };
  auto t_setup = Clock::now();
  const std::unique_ptr<Backend> device = opening.get();
  const std::unique_ptr<SceneRenderer> renderer = device->load(scene, geometry, kernel_options(o));
  if (role.kernel_helper) {
    renderer->compile_ahead(kind);
    return 0;
  }
  renderer->prepare(kind);
  rep.setup_ms = ms_since(t_setup);
  rep.device = device->device();
  rep.variant = renderer->variant();
  rep.build_ms = renderer->program_info().build_ms;
  rep.program_cache = renderer->program_info().cache;
  for (int r = 0; r < repeat; ++r) {
    auto t0 = Clock::now();
    last = Frame{};  // freed before the next is made, so its pages are reused
    Frame f = renderer->render(kind);
    rep.frame_times_ms.push_back(ms_since(t0));
    keep(std::move(f));
  }
  rep.first_frame_ms = rep.setup_ms + rep.frame_times_ms.front();
  rep.cpu_ms_to_first_frame = process_cpu_ms();
  rep.kernel_helper = helper && helper->running();
  helper.reset();  // done or no longer of use
  note_kernels_compiled(backend, o.device, scene, kernel_options(o), kind);
  std::vector<double> warm(rep.frame_times_ms.begin() + (repeat > 1 ? 1 : 0), rep.frame_times_ms.end());
  rep.frame_ms = median(warm);
  rep.passes = median_passes(std::vector<std::vector<PassTime>>(passes.begin() + (repeat > 1 ? 1 : 0), passes.end()));
  rep.layers = last.layers;
  rep.shadows = last.shadows;
  rep.textures = last.textures;
  if (!last.rgba8.empty())
    write_image_8bit(out_path, last.width, last.height, rgb_from_rgba(last.rgba8.data(), last.rgba8.size()));
  else
    write_image(out_path, last.linear, scene.image);
  if (!report_path.empty()) write_report(report_path, rep);
  if (!quiet) {
    std::string passes;
    for (const auto& [name, ms] : rep.passes) passes += fmt::format(" {}={:.2f}", name, ms);
    std::printf("%s: %dx%d, %zu triangles, %s on %s\n", out_path.c_str(), rep.width, rep.height, rep.triangles,
                rep.variant.c_str(), rep.device.c_str());
    std::printf("first frame %.1f ms, frame %.2f ms (median of %zu);%s\n", rep.first_frame_ms, rep.frame_ms,
                warm.size(), passes.c_str());
  }
  return 0;
}

void print_stats(const char* label, const ErrorStats& s) {
  std::printf("  %-26s values %10zu  max abs %.4g  RMSE %.4g  PSNR %s dB  8-bit off by >1: %zu (%.4f%%)\n", label,
              s.values, s.max_abs, s.rmse, std::isinf(s.psnr) ? "inf" : fmt::format("{:.2f}", s.psnr).c_str(),
              s.count_8bit_off, 100.0 * s.share_8bit_off);
}

int cmd_check(const CommonOptions& o, int tolerance, double max_share, const std::string& images_dir) {
  std::future<std::unique_ptr<Backend>> opening = open_backend_async("opencl", o.device);
  Scene scene = load(o);
  SceneGeometry geometry = build_scene_geometry(scene);
  const std::unique_ptr<Backend> device = opening.get();
  CheckResult r = check_scene(*device, scene, geometry, kernel_options(o));
  std::printf("check %s: %dx%d, %zu triangles, kernels %s (%.1f ms) vs reference (%.1f ms)\n",
              o.scene_path.empty() ? "(default scene)" : o.scene_path.c_str(), scene.image.width,
              scene.image.height, geometry.triangles.size(), r.variant.c_str(), r.kernel_ms, r.reference_ms);
  print_stats("all pixels", r.comparison.all);
  print_stats("away from discontinuities", r.comparison.smooth);
  const bool ok = r.passes(tolerance, max_share);
  std::printf("  largest 8-bit difference away from discontinuities: %d (tolerance %d); share off by >1 overall "
              "%.4f%% (limit %.4f%%): %s\n",
              r.worst_smooth_8bit, tolerance, 100.0 * r.comparison.all.share_8bit_off, 100.0 * max_share,
              ok ? "PASS" : "FAIL");
  if (!images_dir.empty()) {
    write_image(images_dir + "/kernel.png", r.kernel.linear, scene.image);
    write_image(images_dir + "/reference.png", r.reference.frame.linear, scene.image);
    const auto k8 = encode_8bit(apply_mapping(r.kernel.linear, scene.image.mapping), scene.image.encoding);
    const auto r8 = encode_8bit(apply_mapping(r.reference.frame.linear, scene.image.mapping), scene.image.encoding);
    Image diff(scene.image.width, scene.image.height);
    for (size_t i = 0; i < k8.size(); ++i) diff.rgb[i] = std::min(1.0f, std::abs(int(k8[i]) - int(r8[i])) / 4.0f);
    for (size_t p = 0; p < r.mask.size(); ++p)
      if (r.mask[p] && diff.rgb[3 * p] == 0) diff.rgb[3 * p + 2] = 0.15f;  // discontinuities in dim blue
    write_image(images_dir + "/difference.png", diff, ImageSettings{});
  }
  return ok ? 0 : 1;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{"clshade: the classic illumination and shading models (Foley & van Dam ch. 16), OpenCL kernels on PoCL "
               "checked against a double-precision host reference"};
  app.require_subcommand(1);
  CommonOptions render_opts, check_opts;
  std::string out_path = "clshade.png", backend = "opencl", report_path;
  int repeat = 1;
  bool quiet = false;
  CLI::App* render = app.add_subcommand("render", "Render a scene to an image (.png .jpg .tif .exr .hdr)");
  add_common(render, render_opts);
  render->add_option("-o,--output", out_path, "Output image; written atomically")->required();
  render->add_option("--backend", backend, "opencl (kernels) or host (double-precision reference)")
      ->check(CLI::IsMember({"opencl", "host"}));
  render->add_option("--report", report_path, "Write a JSON report (timings per pass, device, variant)");
  render->add_option("--repeat", repeat, "Render N times; the report gives the median of the warm ones")
      ->check(CLI::Range(1, 100000));
  render->add_flag("-q,--quiet", quiet, "Print nothing on success");
  RenderRole role;
  role.arguments.assign(argv + 1, argv + argc);
  render->add_flag("--kernel-helper", role.kernel_helper, "Internal: a cold start's helper process (writes nothing)")
      ->group("");  // not in --help

  int tolerance = 1;
  double max_share = 0.001;
  std::string images_dir;
  CLI::App* check = app.add_subcommand("check", "Render with both backends and compare (exit 1 beyond tolerance)");
  add_common(check, check_opts);
  check->add_option("--tolerance", tolerance, "Largest 8-bit difference allowed away from discontinuities")
      ->check(CLI::Range(0, 255));
  check->add_option("--max-share", max_share, "Largest share of 8-bit values allowed to differ by more than 1")
      ->check(CLI::Range(0.0, 1.0));
  check->add_option("--images", images_dir, "Folder to write kernel.png, reference.png and difference.png into");

  CliCommand mesh = add_mesh_command(app);
  CliCommand batch = add_batch_command(app);
  CliCommand bench = add_bench_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*render) return cmd_render(render_opts, out_path, backend, report_path, repeat, quiet, role);
    if (*mesh.app) return mesh.run();
    if (*batch.app) return batch.run();
    if (*bench.app) return bench.run();
    return cmd_check(check_opts, tolerance, max_share, images_dir);
  } catch (const InputError& e) {
    std::fprintf(stderr, "clshade: error: %s\n", e.what());
    return 2;
  } catch (const RenderError& e) {
    std::fprintf(stderr, "clshade: render failed: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "clshade: render failed: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clshade: render failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace clshade
