// `clshade mesh IN -o OUT`: the options of the mesh shading tool
// (host/app/meshtool/tool.h) and its summary on stdout.
#include <cstdio>
#include <fmt/format.h>
#include <map>

#include "app/cli_command.h"
#include "app/meshtool/tool.h"
#include "app/report.h"

namespace clshade {
namespace {

// Every option as given on the command line; unset ones leave the scene's
// (or the defaults') values alone.
struct MeshCliValues {
  MeshToolOptions o;
  double ka = 0, kd = 0, ks = 0, n = 0, crease = 180, tolerance_levels = 1;
  std::vector<double> Od;
  std::vector<int> preview_size;
  std::string specular, weighting, normals, mapping, encoding;
  bool quiet = false;
  std::map<std::string, CLI::Option*> given;
  bool has(const std::string& name) const { return given.at(name)->count() > 0; }
};

void add_options(CLI::App* cmd, MeshCliValues& v) {
  MeshToolOptions& o = v.o;
  cmd->add_option("input", o.input, "Mesh to shade (.obj .off .ply .stl)")->required();
  cmd->add_option("-o,--output", o.output, "Shaded mesh (.ply .off .obj), written atomically")->required();
  cmd->add_option("--scene", o.scene_path,
                  "Scene file for lights, material (first object's), camera eye (viewpoint) and output mapping; "
                  "its meshes are not used");
  cmd->add_option("--material", o.material_name, "With --scene: use this material of the scene");
  const auto non_negative = CLI::NonNegativeNumber;
  v.given["ka"] = cmd->add_option("--ka", v.ka, "Material ambient coefficient")->check(non_negative);
  v.given["kd"] = cmd->add_option("--kd", v.kd, "Material diffuse coefficient")->check(non_negative);
  v.given["ks"] = cmd->add_option("--ks", v.ks, "Material specular coefficient")->check(non_negative);
  v.given["n"] = cmd->add_option("--n", v.n, "Material specular exponent")->check(non_negative);
  v.given["od"] = cmd->add_option("--od", v.Od, "Material diffuse colour Od (R G B)")->expected(3)->check(non_negative);
  v.given["specular"] = cmd->add_option("--specular", v.specular, "phong or blinn")
                            ->check(CLI::IsMember({"phong", "blinn"}));
  v.given["weighting"] = cmd->add_option("--weighting", v.weighting, "Vertex normal weighting: angle, area, uniform")
                             ->check(CLI::IsMember({"angle", "area", "uniform"}));
  v.given["crease"] = cmd->add_option("--crease", v.crease, "Crease angle in degrees (below 180 splits vertices)")
                          ->check(CLI::Range(0.0, 180.0));
  v.given["normals"] = cmd->add_option("--normals", v.normals, "computed (SPEC 4) or file (the mesh's own normals)")
                           ->check(CLI::IsMember({"computed", "file"}));
  v.given["mapping"] = cmd->add_option("--mapping", v.mapping, "clamp, scale_pixel or scale_image (over all vertices)")
                           ->check(CLI::IsMember({"clamp", "scale_pixel", "scale_image"}));
  v.given["encoding"] = cmd->add_option("--encoding", v.encoding, "8-bit encoding of the colours: linear or srgb")
                            ->check(CLI::IsMember({"linear", "srgb"}));
  cmd->add_flag("--binary", o.binary, "Binary PLY (default: ASCII)");
  cmd->add_option("--backend", o.backend, "opencl (kernels) or host (double-precision reference)")
      ->check(CLI::IsMember({"opencl", "host"}));
  cmd->add_flag("--check", o.check, "Also light with the other backend; exit 1 (writing nothing) when a mapped "
                                    "colour differs by more than --tolerance");
  cmd->add_option("--tolerance", v.tolerance_levels, "--check's limit in 8-bit levels (1: 1/255)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--device", o.device, "OpenCL device: \"platform substring[:device substring]\"");
  cmd->add_option("--preview", o.preview, "Also render the shaded mesh (Gouraud) to this image");
  v.given["preview_size"] = cmd->add_option("--preview-size", v.preview_size, "Preview width and height")
                                ->expected(2)->check(CLI::Range(1, 16384));
  cmd->add_flag("-q,--quiet", v.quiet, "Print nothing on success");
}

MeshToolOptions resolve(const MeshCliValues& v) {
  MeshToolOptions o = v.o;
  o.tolerance = v.tolerance_levels / 255;
  if (v.has("ka")) o.ka = v.ka;
  if (v.has("kd")) o.kd = v.kd;
  if (v.has("ks")) o.ks = v.ks;
  if (v.has("n")) o.n = v.n;
  if (v.has("od")) o.Od = glm::dvec3(v.Od[0], v.Od[1], v.Od[2]);
  if (v.has("specular")) o.specular = v.specular == "blinn" ? SpecularModel::Blinn : SpecularModel::Phong;
  if (v.has("weighting"))
    o.weighting = v.weighting == "area" ? NormalWeighting::Area
                  : v.weighting == "uniform" ? NormalWeighting::Uniform : NormalWeighting::Angle;
  if (v.has("crease")) o.crease_angle = v.crease;
  if (v.has("normals")) o.normal_source = v.normals == "file" ? NormalSource::File : NormalSource::Computed;
  if (v.has("mapping"))
    o.mapping = v.mapping == "scale_pixel" ? Mapping::ScalePixel
                : v.mapping == "scale_image" ? Mapping::ScaleImage : Mapping::Clamp;
  if (v.has("encoding")) o.encoding = v.encoding == "srgb" ? Encoding::SRGB : Encoding::Linear;
  if (v.has("preview_size")) o.preview_width = v.preview_size[0], o.preview_height = v.preview_size[1];
  return o;
}

std::string si(double x) {
  if (x >= 1e6) return fmt::format("{:.2f} M ", x * 1e-6);
  if (x >= 1e3) return fmt::format("{:.1f} k ", x * 1e-3);
  return fmt::format("{:.0f} ", x);
}

void print_check(const VertexComparison& c, double tolerance, bool passed) {
  std::printf("  check    device vs host reference: max abs %.3g (mapped values, vertex %zu); 8-bit: %zu of %zu "
              "channels off by > 1 (largest difference %d): %s (tolerance %.3g)\n",
              c.max_abs, c.worst_vertex, c.off_by_more_than_1, c.channels, c.worst_8bit, passed ? "PASS" : "FAIL",
              tolerance);
}

void print_summary(const MeshToolOptions& o, const MeshToolReport& r) {
  const MeshLoadReport& l = r.load;
  std::printf("clshade mesh: %s\n", o.input.c_str());
  std::printf("  read     %zu vertices, %zu faces; %zu faces kept, %zu split (non-manifold), %zu dropped "
              "(< 3 distinct vertices), %zu of zero area (written, light nothing)\n",
              l.file_vertices, l.file_faces, l.faces_kept, l.faces_split, l.faces_dropped, l.zero_area_faces);
  const std::string origin = r.mesh_vertices < l.file_vertices   ? " (identical STL corners merged)"
                             : r.mesh_vertices > l.file_vertices ? fmt::format(" ({} copies for split faces)",
                                                                               r.mesh_vertices - l.file_vertices)
                                                                 : "";
  std::printf("  vertices %zu in the mesh%s; %zu split into %zu copies (differing corner normals); %zu without a "
              "normal (ambient only)\n",
              r.mesh_vertices, origin.c_str(), r.split_vertices, r.vertex_copies, r.unlit_vertices);
  if (r.shadowed_lights > 0)
    std::printf("  shadows  %zu shadowed light%s: %zu of %zu vertices in a shadow (exact ray test, %.1f ms)\n",
                r.shadowed_lights, r.shadowed_lights == 1 ? "" : "s", r.shadowed_vertices, r.vertices_lit,
                r.times.shadows_ms);
  std::printf("  lit      %zu vertices on %s%s%s\n", r.vertices_lit, r.device.c_str(),
              r.variant.empty() ? "" : ", ", r.variant.c_str());
  if (r.check) print_check(*r.check, o.tolerance, r.check_passed);
  if (r.check_passed)
    std::printf("  wrote    %s (%s): %zu vertices, %zu faces%s%s\n", o.output.c_str(), r.format.c_str(),
                r.vertices_written, r.faces_written, r.wrote_preview ? "; preview " : "",
                r.wrote_preview ? o.preview.c_str() : "");
  else
    std::printf("  wrote    nothing: the check failed\n");
  const StageTimes& t = r.times;
  std::printf("  time     load %.1f ms%s, normals %.1f ms, device %.1f ms, build %.1f ms (%s), light %.1f ms%s, "
              "%sencode %.1f ms, write %.1f ms%s; total %.1f ms\n",
              t.load_ms, r.fast_path ? " (fast path)" : "", t.layout_ms, t.device_ms, t.build_ms, r.program_cache.empty() ? "none" : r.program_cache.c_str(),
              t.shade_ms, r.kernel_ms > 0 ? fmt::format(" (kernel {:.1f} ms)", r.kernel_ms).c_str() : "",
              r.check ? fmt::format("check {:.1f} ms, ", t.check_ms).c_str() : "", t.encode_ms, t.write_ms,
              r.wrote_preview ? fmt::format(", preview {:.1f} ms", t.preview_ms).c_str() : "", t.total_ms);
  std::printf("  speed    %svertices/s lighting, %svertices/s end to end; peak memory %.0f MB\n",
              si(r.vertices_per_second()).c_str(), si(r.vertices_lit / (t.total_ms * 1e-3)).c_str(),
              r.peak_rss_bytes / 1048576.0);
}

}  // namespace

CliCommand add_mesh_command(CLI::App& app) {
  auto values = std::make_shared<MeshCliValues>();
  CliCommand c;
  c.app = app.add_subcommand("mesh", "Light every vertex of a mesh and write it with vertex colours "
                                     "(.ply .off .obj), optionally with a preview image");
  add_options(c.app, *values);
  c.run = [values] {
    const MeshToolOptions o = resolve(*values);
    const MeshToolReport r = run_mesh_tool(o);
    for (const std::string& note : mesh_notes({r.load})) std::fprintf(stderr, "clshade: note: %s\n", note.c_str());
    if (!values->quiet || !r.check_passed) print_summary(o, r);
    return r.check_passed ? 0 : 1;
  };
  return c;
}

}  // namespace clshade
