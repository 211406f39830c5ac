#include "app/report.h"

#include "base/atomic_file.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "base/errors.h"

namespace clshade {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::pair<std::string, double>> median_passes(const std::vector<std::vector<PassTime>>& frames) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> times;
  for (const auto& f : frames)
    for (const auto& p : f) {
      if (!times.count(p.name)) order.push_back(p.name);
      times[p.name].push_back(p.ms);
    }
  std::vector<std::pair<std::string, double>> out;
  for (const auto& name : order) out.emplace_back(name, median(times[name]));
  return out;
}

std::vector<std::string> mesh_notes(const std::vector<MeshLoadReport>& meshes) {
  std::vector<std::string> notes;
  for (const auto& m : meshes) {
    if (!m.faces_split && !m.faces_dropped && !m.zero_area_faces) continue;
    notes.push_back(fmt::format("{}: {} of {} faces kept; {} non-manifold faces kept on split vertices, {} dropped "
                                "(fewer than 3 distinct vertices), {} of zero area (not drawn)",
                                m.source, m.faces_kept, m.file_faces, m.faces_split, m.faces_dropped,
                                m.zero_area_faces));
  }
  return notes;
}

std::string report_json(const RenderReport& r) {
  nlohmann::ordered_json j;
  j["scene"] = r.scene;
  j["output"] = r.output;
  j["backend"] = r.backend;
  j["device"] = r.device;
  j["variant"] = r.variant;
  j["width"] = r.width;
  j["height"] = r.height;
  j["triangles"] = r.triangles;
  j["vertices"] = r.vertices;
  j["load_ms"] = r.load_ms;
  j["setup_ms"] = r.setup_ms;
  j["build_ms"] = r.build_ms;
  j["program_cache"] = r.program_cache;
  j["first_frame_ms"] = r.first_frame_ms;
  j["cpu_ms_to_first_frame"] = r.cpu_ms_to_first_frame;
  j["kernel_helper"] = r.kernel_helper;
  j["frame_ms"] = r.frame_ms;
  j["repeats"] = r.repeats;
  j["frame_times_ms"] = r.frame_times_ms;
  nlohmann::ordered_json passes = nlohmann::ordered_json::object();
  for (const auto& [name, ms] : r.passes) passes[name] = ms;
  j["passes"] = passes;
  nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
  for (const auto& m : r.meshes) {
    nlohmann::ordered_json entry = {{"source", m.source}, {"file_vertices", m.file_vertices},
                                    {"file_faces", m.file_faces}, {"faces_kept", m.faces_kept},
                                    {"faces_split", m.faces_split}, {"faces_dropped", m.faces_dropped},
                                    {"zero_area_faces", m.zero_area_faces}};
    // Only displaced objects have it, so every other report stays as it was.
    if (const auto& d = m.displacement)
      entry["displacement"] = {{"triangles_before", d->triangles_before}, {"triangles_after", d->triangles_after},
                               {"zero_area_after", d->zero_area_after}, {"ms", d->ms}};
    meshes.push_back(entry);
  }
  j["meshes"] = meshes;
  // Only where the backend counted layers: reports of opaque scenes are unchanged.
  if (r.layers)
    j["layers"] = {{"max_layers", r.layers->max_layers},
                   {"layered_pixels", r.layers->layered_pixels},
                   {"layers", r.layers->layers},
                   {"overflow_pixels", r.layers->overflow_pixels},
                   {"overflow_fragments", r.layers->overflow_fragments},
                   {"histogram", r.layers->histogram}};
  // Only where the backend uploaded textures: other reports are unchanged.
  if (!r.textures.empty()) {
    nlohmann::ordered_json textures = nlohmann::ordered_json::array();
    for (const TextureReport& t : r.textures)
      textures.push_back({{"file", t.file}, {"width", t.width}, {"height", t.height}, {"levels", t.levels},
                          {"texel_format", t.format}, {"device_bytes", t.bytes}});
    j["textures"] = textures;
  }
  // Only where some light has shadows: other reports are unchanged.
  if (!r.shadows.empty()) {
    std::vector<ShadowStats> lights = r.shadows;
    std::stable_sort(lights.begin(), lights.end(), [](const ShadowStats& a, const ShadowStats& b) { return a.light < b.light; });
    nlohmann::ordered_json shadows = nlohmann::ordered_json::array();
    for (const ShadowStats& s : lights) {
      nlohmann::ordered_json e = {{"light", s.light}, {"method", s.method}};
      if (s.method == "zpass" || s.method == "zfail")
        e.update({{"polygons", s.polygons}, {"tile_pairs", s.pairs}, {"tile_pairs_met", s.met},
                  {"tile_pairs_kept", s.kept}, {"tile_pairs_culled", s.met - s.kept},
                  {"tile_pairs_constant", s.constant}});
      if (s.method == "raycast") e["bvh_build_ms"] = s.bvh_build_ms;
      shadows.push_back(e);
    }
    j["shadows"] = shadows;
  }
  return j.dump(2) + "\n";
}

void write_report(const std::string& path, const RenderReport& r) { write_text_atomically(path, report_json(r)); }

}  // namespace clshade
