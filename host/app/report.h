// The render report (`clshade render --report FILE.json`): what ran, where,
// and how long each pass took (median over the warm repeats).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "backend/frame.h"
#include "geometry/scene_geometry.h"

namespace clshade {

struct RenderReport {
  std::string scene, output, backend, device, variant;
  int width = 0, height = 0;
  size_t triangles = 0, vertices = 0;
  double load_ms = 0;         // scene file and meshes
  double setup_ms = 0;        // backend set-up: uploads and program build (OpenCL)
  double build_ms = 0;        // program build alone
  std::string program_cache;  // "memory", "disk", "driver" or "built" (BuildInfo::source)
  double first_frame_ms = 0;  // the first frame, set-up included
  double cpu_ms_to_first_frame = 0;  // this process's CPU time until then, load included (not a helper's)
  bool kernel_helper = false;        // a cold start's helper process ran beside it (app/kernel_helper.h)
  double frame_ms = 0;        // median of the warm repeats (the first frame when there is one render)
  int repeats = 0;
  std::vector<double> frame_times_ms;
  std::vector<std::pair<std::string, double>> passes;  // per-pass median over the warm repeats
  std::vector<MeshLoadReport> meshes;                  // what loading did to each object's mesh
  std::optional<LayerStats> layers;                    // transparent layers of the last frame (SPEC §8)
  std::vector<ShadowStats> shadows;                    // per shadowed light, of the last frame (SPEC §7)
  std::vector<TextureReport> textures;                 // the images the backend uploaded (SPEC §5, §6)
};

// One line per mesh whose loading changed something (split non-manifold
// faces, dropped or zero-area faces); empty when nothing was changed.
std::vector<std::string> mesh_notes(const std::vector<MeshLoadReport>& meshes);

double median(std::vector<double> v);
// Per-pass medians over frames (passes matched by name, in first-seen order).
// Takes the frames' pass lists, not the frames: holding every frame's image
// until the end would time fresh page faults instead of the renderer.
std::vector<std::pair<std::string, double>> median_passes(const std::vector<std::vector<PassTime>>& frames);
std::string report_json(const RenderReport& r);
// Writes the report atomically; throws RenderError on failure.
void write_report(const std::string& path, const RenderReport& r);

}  // namespace clshade
