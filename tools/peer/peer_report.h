// What the peer measured: the --report JSON (read by `clshade bench`; the
// field names are its interface) and the short summary on stdout.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "backend/frame.h"
#include "shadow_check.h"
#include "verify/reference_comparison.h"

namespace clshade::peer {

// Shadowed lights (SPEC §7): the volumes the frames drew and the self-check.
struct ShadowLightReport {
  int light = 0;                           // scene index
  bool zpass = false;                      // "shadow_method": "zpass"; every other method is counted z-fail
  size_t facing_caps = 0, flipped_caps = 0, sides_and_far_caps = 0;  // triangles drawn into the stencil
  size_t silhouette_edges = 0, silhouette_quads = 0;
  uint64_t volume_fragments = 0;
  std::optional<bool> volume_closed;       // ShadowCasters::is_closed (none with --no-check)           // the stencil pass's fill (untimed count, depth test off)
  std::optional<ShadowCheck> check;        // stencil against the ray test (none with --no-check)
};
struct ShadowReport {
  size_t casting_triangles = 0, edges = 0;
  bool closed_form = false;                // --closed-volumes
  size_t closed_objects = 0;               // objects drawn in the closed form
  std::vector<ShadowLightReport> lights;
  std::vector<double> volume_times_ms;     // per frame: every light's volume built and uploaded (CPU)
  double volume_ms = 0;                    // median of frames 2..N, part of frame_ms
};

struct PeerReport {
  std::string scene;                        // path, or "(built-in default scene)"
  std::string renderer, gl_version, glsl_version;
  std::optional<std::string> threads;       // LP_NUM_THREADS as set, or none
  int width = 0, height = 0;
  size_t triangles = 0, vertices = 0;
  double load_ms = 0;                       // scene file, meshes, normals
  double setup_ms = 0;                      // EGL context, uploads, shader builds, render targets
  double first_frame_ms = 0;                // set-up + frame 1 (like clshade render's report)
  double frame_ms = 0;                      // median of frames 2..N (frame 1 when N = 1)
  std::vector<double> frame_times_ms;       // every frame, frame 1 first
  std::vector<PassTime> passes;             // the diagnostics frame (glFinish after each pass)
  std::optional<ReferenceComparison> error; // none with --no-check
  std::string reference;                    // "rendered" or the --reference file
  std::optional<double> reference_ms;       // rendering the reference (none when read or skipped)
  // The timed frame's 8-bit image against the host's mapping and encoding of
  // the peer's own linear frame: the GL mapping passes, checked.
  std::optional<int> frame_vs_linear_worst;
  std::optional<size_t> frame_vs_linear_count;
  std::optional<ShadowReport> shadows;      // scenes with shadowed lights
};

std::string report_json(const PeerReport& r);
std::string summary(const PeerReport& r);

}  // namespace clshade::peer
