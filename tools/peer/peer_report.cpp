#include "peer_report.h"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/errors.h"

namespace clshade::peer {

namespace {

using json = nlohmann::ordered_json;

json threads_json(const std::optional<std::string>& t) {
  if (!t) return nullptr;
  char* end = nullptr;
  const long n = std::strtol(t->c_str(), &end, 10);
  if (!t->empty() && *end == '\0') return n;
  return *t;
}

std::string stats_line(const ErrorStats& s) {
  return fmt::format("max abs {:.4g}, RMSE {:.4g}, PSNR {}, 8-bit off by >1: {} ({:.4f}%)", s.max_abs, s.rmse,
                     std::isfinite(s.psnr) ? fmt::format("{:.2f} dB", s.psnr) : "inf", s.count_8bit_off,
                     100.0 * s.share_8bit_off);
}

}  // namespace

std::string report_json(const PeerReport& r) {
  json j;
  j["peer"] = "llvmpipe";
  j["scene"] = r.scene;
  j["renderer"] = r.renderer;
  j["gl_version"] = r.gl_version;
  j["glsl_version"] = r.glsl_version;
  j["threads"] = threads_json(r.threads);
  j["width"] = r.width;
  j["height"] = r.height;
  j["triangles"] = r.triangles;
  j["vertices"] = r.vertices;
  j["load_ms"] = r.load_ms;
  j["setup_ms"] = r.setup_ms;
  j["first_frame_ms"] = r.first_frame_ms;
  j["frame_ms"] = r.frame_ms;
  j["repeats"] = r.frame_times_ms.size();
  j["frame_times_ms"] = r.frame_times_ms;
  json passes = json::object();
  for (const auto& p : r.passes) passes[p.name] = p.ms;
  j["passes"] = passes;
  if (r.error) {
    j["error"] = {{"all", error_stats_json(r.error->comparison.all)},
                  {"smooth", error_stats_json(r.error->comparison.smooth)},
                  {"worst_smooth_8bit", r.error->worst_smooth_8bit}};
  } else {
    j["error"] = nullptr;
  }
  j["reference"] = r.error ? json(r.reference) : json(nullptr);
  j["reference_ms"] = r.reference_ms ? json(*r.reference_ms) : json(nullptr);
  if (r.frame_vs_linear_worst)
    j["frame_vs_linear_8bit"] = {{"worst", *r.frame_vs_linear_worst}, {"count_off", *r.frame_vs_linear_count}};
  else
    j["frame_vs_linear_8bit"] = nullptr;
  if (r.shadows) {
    const ShadowReport& s = *r.shadows;
    j["shadow_volumes_ms"] = s.volume_ms;
    json lights = json::array();
    for (const ShadowLightReport& l : s.lights) {
      json e = {{"light", l.light},
                {"counting", l.zpass ? "zpass" : "zfail"},
                {"near_caps", l.facing_caps + l.flipped_caps},
                {"flipped_caps", l.flipped_caps},
                {"sides_and_far_caps", l.sides_and_far_caps},
                {"silhouette_edges", l.silhouette_edges},
                {"silhouette_quads", l.silhouette_quads},
                {"volume_fragments", l.volume_fragments},
                {"volume_closed", l.volume_closed ? json(*l.volume_closed) : json(nullptr)}};
      if (l.check) {
        const ShadowCheck& c = *l.check;
        e["self_check"] = {{"visible", c.visible},   {"unlit_side", c.unlit_side}, {"boundary", c.boundary},
                           {"compared", c.compared}, {"in_shadow", c.in_shadow},   {"disagree", c.disagree},
                           {"disagree_share", c.compared ? double(c.disagree) / double(c.compared) : 0.0}};
      } else {
        e["self_check"] = nullptr;
      }
      lights.push_back(e);
    }
    j["shadows"] = {{"method", "stencil shadow volumes, z-fail with near and far caps, depth clamp for the far plane at "
                               "infinity; volumes built on the CPU per light and frame"},
                    {"volume_form", s.closed_form ? "closed meshes: light-facing near caps, back-facing far caps, "
                                                    "silhouettes once; other objects full"
                                                  : "full: every triangle oriented to the light, edges with "
                                                    "multiplicity (SPEC 7)"},
                    {"closed_objects", s.closed_objects},
                    {"casting_triangles", s.casting_triangles},
                    {"edges", s.edges},
                    {"volume_times_ms", s.volume_times_ms},
                    {"lights", lights}};
  }
  return j.dump(2) + "\n";
}

std::string summary(const PeerReport& r) {
  std::string s = fmt::format("llvmpipe peer: {} ({}x{}, {} triangles) on {}, OpenGL {}, LP_NUM_THREADS={}\n",
                              r.scene, r.width, r.height, r.triangles, r.renderer, r.gl_version,
                              r.threads ? *r.threads : "(unset)");
  std::string passes;
  for (const auto& p : r.passes) passes += fmt::format(" {}={:.2f}", p.name, p.ms);
  s += fmt::format("  set-up {:.1f} ms, first frame {:.1f} ms (set-up included), frame {:.2f} ms (median of {}); "
                   "diagnostics frame:{}\n",
                   r.setup_ms, r.first_frame_ms, r.frame_ms,
                   r.frame_times_ms.size() > 1 ? r.frame_times_ms.size() - 1 : 1, passes);
  if (r.error) {
    s += fmt::format("  error against the reference ({}{}):\n", r.reference,
                     r.reference_ms ? fmt::format(", {:.0f} ms", *r.reference_ms) : "");
    s += "    all pixels:                " + stats_line(r.error->comparison.all) + "\n";
    s += "    away from discontinuities: " + stats_line(r.error->comparison.smooth) + "\n";
    s += fmt::format("    largest 8-bit difference away from discontinuities: {}\n", r.error->worst_smooth_8bit);
  }
  if (r.shadows) {
    s += fmt::format("  shadows: {} casting triangles, {} edges, closed-form objects: {}; volumes built {:.2f} ms per frame (median, in the frame)\n",
                     r.shadows->casting_triangles, r.shadows->edges, r.shadows->closed_objects, r.shadows->volume_ms);
    for (const ShadowLightReport& l : r.shadows->lights) {
      s += fmt::format("    light {} ({}): {} near caps, {} sides and far caps, {} silhouette edges ({} quads), {:.1f}M fragments", l.light,
                       l.zpass ? "z-pass" : "z-fail", l.facing_caps + l.flipped_caps, l.sides_and_far_caps, l.silhouette_edges, l.silhouette_quads,
                       double(l.volume_fragments) * 1e-6);
      if (l.check)
        s += fmt::format("; stencil vs ray test: {} of {} compared pixels disagree ({} in shadow; {} at boundaries, not "
                         "compared; {} seen from the unlit side)",
                         l.check->disagree, l.check->compared, l.check->in_shadow, l.check->boundary,
                         l.check->unlit_side);
      s += "\n";
    }
  }
  if (r.frame_vs_linear_worst)
    s += fmt::format("  frame's 8-bit image vs host mapping of its linear frame: largest difference {}, {} values "
                     "differ\n",
                     *r.frame_vs_linear_worst, *r.frame_vs_linear_count);
  return s;
}

}  // namespace clshade::peer
