// llvmpipe_peer: the same scene drawn with OpenGL 4.5 on Mesa's llvmpipe —
// same geometry, camera, lights and equations, in GLSL — timed per frame and
// compared with the double-precision reference by `clshade check`'s metrics
// (tools/peer/README.md). Exit codes: 0 done, 1 GL/EGL or render
// failure, 2 bad input.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "egl_context.h"
#include "base/errors.h"
#include "geometry/scene_geometry.h"
#include "gl_renderer.h"
#include "image/image_io.h"
#include "peer_reference.h"
#include "base/atomic_file.h"
#include "peer_report.h"
#include "verify/reference_comparison.h"
#include "reference/renderer.h"
#include "scene/loader.h"
#include "base/timing.h"

namespace {

using namespace clshade;
using peer::ShadowReport;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Options {
  std::string scene_path, output, report, reference;
  int width = 0, height = 0, repeat = 16;
  bool no_check = false, no_reference = false, closed_volumes = false;
};

// Outputs go into existing folders: checked before anything renders.
void check_folder(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw InputError(path, "", "the folder " + folder.string() + " does not exist");
}

int run(const Options& o) {
  check_folder(o.output);
  check_folder(o.report);
  auto t_load = Clock::now();
  Scene scene = o.scene_path.empty() ? default_scene() : load_scene_file(o.scene_path);
  if (o.width) scene.image.width = o.width;
  if (o.height) scene.image.height = o.height;
  const bool float_output = !o.output.empty() && is_float_format(o.output);  // validates the extension
  std::optional<Image> reference_image;
  if (!o.reference.empty() && !o.no_check && !o.no_reference) reference_image = peer::read_reference_image(o.reference, scene);
  const SceneGeometry geometry = build_scene_geometry(scene);

  peer::PeerReport rep;
  rep.load_ms = ms_since(t_load);
  rep.scene = o.scene_path.empty() ? "(built-in default scene)" : o.scene_path;
  rep.width = scene.image.width;
  rep.height = scene.image.height;
  rep.triangles = geometry.triangles.size();
  rep.vertices = geometry.vertices.size();
  if (const char* t = std::getenv("LP_NUM_THREADS")) rep.threads = t;

  auto t_setup = Clock::now();
  peer::EglContext context;
  rep.renderer = context.renderer();
  rep.gl_version = context.gl_version();
  rep.glsl_version = context.glsl_version();
  if (rep.renderer.find("llvmpipe") == std::string::npos)
    std::fprintf(stderr, "llvmpipe_peer: warning: the GL renderer is \"%s\", not llvmpipe\n", rep.renderer.c_str());
  peer::GlRenderer renderer(scene, geometry, o.closed_volumes);
  rep.setup_ms = ms_since(t_setup);

  const bool shadowed = !renderer.shadowed_lights().empty();
  if (shadowed) rep.shadows.emplace();
  std::vector<uint8_t> rgba;
  for (int r = 0; r < o.repeat; ++r) {
    auto t0 = Clock::now();
    renderer.frame(rgba);
    rep.frame_times_ms.push_back(ms_since(t0));
    if (shadowed) rep.shadows->volume_times_ms.push_back(renderer.last_volume_ms());
  }
  const size_t warm = o.repeat > 1 ? 1 : 0;
  rep.first_frame_ms = rep.setup_ms + rep.frame_times_ms.front();
  rep.frame_ms = median(std::vector<double>(rep.frame_times_ms.begin() + long(warm), rep.frame_times_ms.end()));
  if (shadowed) {
    ShadowReport& s = *rep.shadows;
    s.volume_ms = median(std::vector<double>(s.volume_times_ms.begin() + long(warm), s.volume_times_ms.end()));
    s.casting_triangles = renderer.casters()->triangle_count();
    s.edges = renderer.casters()->edge_count();
    s.closed_form = o.closed_volumes;
    s.closed_objects = renderer.casters()->closed_objects();
    for (size_t k = 0; k < renderer.shadowed_lights().size(); ++k) {
      const peer::ShadowVolume& v = renderer.volumes()[k];
      peer::ShadowLightReport l;
      l.light = renderer.shadowed_lights()[k];
      l.zpass = scene.lights[size_t(l.light)].shadow_method == ShadowMethod::ZPass;
      l.facing_caps = v.facing_caps;
      l.flipped_caps = v.flipped_caps;
      l.sides_and_far_caps = v.sides_and_far_caps;
      l.silhouette_edges = v.silhouette_edges;
      l.silhouette_quads = v.silhouette_quads;
      s.lights.push_back(l);
    }
  }
  std::vector<uint8_t> diagnostics;
  renderer.frame(diagnostics, &rep.passes);
  for (size_t k = 0; shadowed && k < rep.shadows->lights.size(); ++k)
    rep.shadows->lights[k].volume_fragments = renderer.volume_fragments(k);

  // Untimed from here on.
  std::optional<Image> linear;
  if (!o.no_check || float_output) {
    linear = renderer.linear_frame();
    const std::vector<uint8_t> host = encode_8bit(apply_mapping(*linear, scene.image.mapping), scene.image.encoding);
    int worst = 0;
    size_t count = 0;
    for (size_t k = 0; k < host.size(); ++k) {
      const int d = std::abs(int(rgba[k / 3 * 4 + k % 3]) - int(host[k]));
      worst = std::max(worst, d);
      count += d != 0;
    }
    rep.frame_vs_linear_worst = worst;
    rep.frame_vs_linear_count = count;
  }
  // Shadows: the stencil against the exact definition's ray test, at the
  // peer's own visible points (needs no reference).
  std::vector<peer::ShadowTruth> truths;
  if (shadowed && !o.no_check) {
    std::vector<int32_t> triangle;
    std::vector<glm::vec3> position;
    renderer.visibility(triangle, position);
    const peer::ShadowRayTest ray_test(scene, geometry);
    for (size_t k = 0; k < renderer.shadowed_lights().size(); ++k) {
      const int l = renderer.shadowed_lights()[k];
      truths.push_back(peer::ray_test_truth(ray_test, scene.lights[size_t(l)], scene.image.width,
                                            scene.image.height, triangle, position));
      rep.shadows->lights[k].volume_closed = renderer.casters()->is_closed(scene.lights[size_t(l)], renderer.volumes()[k]);
      rep.shadows->lights[k].check =
          peer::check_stencil(scene, geometry, l, truths.back(), renderer.stencil_counts(k), triangle, position);
    }
  }
  if (!o.no_check && !o.no_reference) {
    ReferenceFrame reference;
    if (reference_image) {
      std::vector<int32_t> triangle;
      std::vector<glm::vec3> position;
      renderer.visibility(triangle, position);
      reference = peer::reference_from_image(std::move(*reference_image), scene, geometry, std::move(triangle), position);
      rep.reference = o.reference;
    } else {
      auto t0 = Clock::now();
      // With shadows: the reference (which draws none yet) recombined with the ray test's S_L.
      reference = shadowed ? peer::shadowed_reference(scene, geometry, truths) : render_reference(scene, geometry);
      rep.reference_ms = ms_since(t0);
      rep.reference = shadowed ? "rendered, shadowed lights added where the ray test finds them lit" : "rendered";
    }
    rep.error = shadowed ? peer::compare_with_shadowed_reference(scene, geometry, reference, *linear, truths)
                         : compare_with_reference(scene, geometry, reference, *linear);
  }

  if (!o.output.empty()) {
    if (float_output)
      write_image(o.output, *linear, scene.image);
    else
      write_image_8bit(o.output, scene.image.width, scene.image.height, rgb_from_rgba(rgba));
  }
  if (!o.report.empty()) write_text_atomically(o.report, peer::report_json(rep));
  std::fputs(peer::summary(rep).c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"llvmpipe_peer: the scene drawn with OpenGL 4.5 on Mesa's llvmpipe (same geometry, camera, lights "
               "and equations in GLSL), its warm frame time and its error against clshade's reference"};
  Options o;
  app.add_option("scene", o.scene_path, "Scene file (SPEC.md §9); omit for the built-in default scene");
  app.add_option("--width", o.width, "Override the image width")->check(CLI::Range(1, 16384));
  app.add_option("--height", o.height, "Override the image height")->check(CLI::Range(1, 16384));
  app.add_option("--repeat", o.repeat, "Frames to render: frame 1 is the warm-up, frame_ms the median of the others")
      ->check(CLI::Range(1, 100000));
  app.add_option("-o,--output", o.output, "Write the frame's image (.png .jpg .tif: the 8-bit frame; .exr .hdr: "
                                          "the linear frame), atomically");
  app.add_option("--report", o.report, "Write the JSON report");
  app.add_flag("--no-check", o.no_check, "Skip the comparison with the reference");
  app.add_flag("--no-reference", o.no_reference,
               "Skip the comparison with the reference but keep the shadowed lights' self-check (stencil against "
               "the ray test)");
  app.add_flag("--closed-volumes", o.closed_volumes,
               "Shadow volumes of closed meshes as GL programs draw them (light-facing near caps, back-facing far "
               "caps, silhouettes once: half the count and fill); other objects keep SPEC §7's full form");
  app.add_option("--reference", o.reference, "Compare with this float image of the reference frame (.exr .hdr, e.g. "
                                             "from clshade render --backend host) instead of rendering it");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "llvmpipe_peer: error: %s\n", e.what());
    return 2;
  } catch (const RenderError& e) {
    std::fprintf(stderr, "llvmpipe_peer: failed: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "llvmpipe_peer: failed: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "llvmpipe_peer: failed: %s\n", e.what());
    return 1;
  }
}
