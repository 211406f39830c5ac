#include "app/meshtool/tool.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <optional>
#include <sys/resource.h>
#include <fmt/format.h>

#include "base/errors.h"
#include "image/image_io.h"
#include "geometry/face_list_normals.h"
#include "geometry/mesh_loader.h"
#include "geometry/ply_fast_path.h"
#include "app/meshtool/face_list_views.h"
#include "app/meshtool/writer.h"
#include "backend/backend.h"
#include "scene/loader.h"
#include "app/meshtool/shading.h"
#include "app/meshtool/vertex_layout.h"
#include "app/meshtool/vertex_shadows.h"
#include "app/meshtool/vertex_textures.h"
#include "base/timing.h"

namespace clshade {
namespace {

namespace fs = std::filesystem;
void require_folder(const std::string& path) {
  const fs::path folder = fs::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw InputError(path, "", fmt::format("the folder {} does not exist", folder.string()));
}

// Everything that can be checked before the mesh is read.
void validate(const MeshToolOptions& o) {
  const MeshFormat format = mesh_output_format(o.output);
  if (o.binary && format != MeshFormat::Ply)
    throw InputError(o.output, "", "--binary applies to PLY output only (OFF and OBJ are written as text)");
  require_folder(o.output);
  if (!o.preview.empty()) {
    is_float_format(o.preview);  // throws InputError for an unknown image extension
    require_folder(o.preview);
  }
  if (!o.material_name.empty() && o.scene_path.empty())
    throw InputError("", "--material", "names a material of --scene, and no scene was given (use --ka, --kd, "
                                       "--ks, --n, --od to change the default material)");
  if (o.backend != "opencl" && o.backend != "host")
    throw InputError("", "--backend", "expected opencl or host, found " + o.backend);
}

// The scene's part of the setup: lights, ambient, depth cue, camera, image
// settings, the chosen material and the first object's normal options.
struct SceneChoice {
  ShadingSetup setup;
  NormalOptions normals;
};

Material pick_material(const Scene& s, const std::string& path, const std::string& name) {
  if (!name.empty()) {
    std::string known;
    for (const Material& m : s.materials) {
      if (m.name == name) return m;
      known += (known.empty() ? "" : ", ") + m.name;
    }
    throw InputError(path, "--material", fmt::format("no material named '{}' (the scene defines: {})", name,
                                                     known.empty() ? std::string("none") : known));
  }
  if (!s.objects.empty()) return s.materials.at(s.objects[0].material);
  for (const Material& m : s.materials)
    if (m.name == "default") return m;
  return Material{};
}

// What a vertex colour cannot hold (SPEC §5, §6): a bump map perturbs the
// normal per pixel, detail polygons need their own faces, and a texture of
// any target but Od changes more than the affine Od term the tool bakes
// (app/meshtool/vertex_textures.h). An Od texture and a solid texture are
// baked.
void refuse_unbakeable(const Scene& s, const std::string& path, const Material& m, bool first_objects) {
  const std::string at = "/materials/" + m.name;
  if (m.bump)
    throw InputError(path, at + "/bump", "a bump map perturbs normals per pixel and cannot be baked into vertex colours");
  for (size_t k = 0; k < m.textures.size(); ++k)
    if (m.textures[k].target != TextureTarget::Od)
      throw InputError(path, at + "/texture" + (m.textures.size() > 1 ? fmt::format("/{}", k) : std::string()),
                       "only an \"Od\" texture can be baked into vertex colours (this one's target is not Od)");
  if (first_objects && !s.objects.empty() && !s.objects[0].details.empty())
    throw InputError(path, "/objects/0/details",
                     "detail polygons are drawn on their base faces and cannot be baked into vertex colours");
}

SceneChoice from_scene(const MeshToolOptions& o) {
  SceneChoice c;
  Scene s = load_scene_file(o.scene_path);
  c.setup.material = pick_material(s, o.scene_path, o.material_name);
  refuse_unbakeable(s, o.scene_path, c.setup.material, o.material_name.empty());
  // A vertex colour has nothing behind it to show through (SPEC §8).
  if (c.setup.material.kt > 0)
    throw InputError(o.scene_path, "/materials/" + c.setup.material.name + "/kt",
                     "a transparent material (kt > 0) cannot be baked into vertex colours");
  if (!s.objects.empty()) c.normals = s.objects[0].normals;
  c.setup.scene = std::move(s);
  return c;
}

void apply_normal_overrides(const MeshToolOptions& o, NormalOptions& normals) {
  if (o.weighting) normals.weighting = *o.weighting;
  if (o.crease_angle) normals.crease_angle = *o.crease_angle;
  if (o.normal_source) normals.source = *o.normal_source;
}

void apply_setup_overrides(const MeshToolOptions& o, ShadingSetup& setup) {
  Material& m = setup.material;
  if (o.ka) m.ka = *o.ka;
  if (o.kd) m.kd = *o.kd;
  if (o.ks) m.ks = *o.ks;
  if (o.n) m.n = *o.n;
  if (o.Od) m.Od = *o.Od;
  if (o.specular) m.specular = *o.specular;
  ImageSettings& img = setup.scene.image;
  if (o.mapping) img.mapping = *o.mapping;
  if (o.encoding) img.encoding = *o.encoding;
  if (o.preview_width) img.width = o.preview_width;
  if (o.preview_height) img.height = o.preview_height;
}

void bounding_box(const PolyMesh& mesh, glm::dvec3& lo, glm::dvec3& hi) {
  lo = glm::dvec3(INFINITY), hi = glm::dvec3(-INFINITY);
  for (auto v : mesh.vertices()) {
    const PolyMesh::Point& p = mesh.point(v);
    const glm::dvec3 q(p[0], p[1], p[2]);
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
}

void bounding_box(const FaceList& mesh, glm::dvec3& lo, glm::dvec3& hi) {
  lo = glm::dvec3(INFINITY), hi = glm::dvec3(-INFINITY);
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const glm::dvec3 q = mesh.position(v);
    lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
}

bool is_ply(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".ply";
}

// The loader keeps what the file gives: per-corner or per-vertex normals
// and texture coordinates (geometry/mesh_loader.h's MeshTraits), 40 bytes per
// halfedge or vertex. The tool needs the file's normals only for
// normals.source "file", and the texture coordinates only for an Od texture
// mapped with the mesh's uv (vertex_textures.h): freeing the rest before the
// normals are computed keeps the peak near the loaded mesh's size.
void release_unused_attributes(LoadedMesh& m, const NormalOptions& normals, bool keep_uv) {
  if (!keep_uv) {
    m.mesh.release_halfedge_texcoords2D();
    m.mesh.release_vertex_texcoords2D();
    m.uv = AttributeSource::None;
  }
  if (normals.source == NormalSource::File) return;
  m.mesh.release_halfedge_normals();
  m.mesh.release_vertex_normals();
  m.normals = AttributeSource::None;
}

// The mesh as written: the layout's vertices with their colours, the mesh's
// faces (all of them, zero-area ones too) on the layout's corners.
class LayoutMesh : public ColouredMesh {
 public:
  LayoutMesh(const PolyMesh& mesh, const VertexLayout& layout, const std::vector<uint8_t>& rgb)
      : mesh_(mesh), layout_(layout), rgb_(rgb) {}
  size_t vertex_count() const override { return layout_.size(); }
  glm::dvec3 position(size_t v) const override {
    const PolyMesh::Point& p = mesh_.point(OpenMesh::VertexHandle(int(layout_.source(v))));
    return {p[0], p[1], p[2]};
  }
  const uint8_t* colour(size_t v) const override { return &rgb_[3 * v]; }
  size_t face_count() const override { return mesh_.n_faces(); }
  void face(size_t f, std::vector<uint32_t>& corners) const override {
    corners.clear();
    for (OpenMesh::HalfedgeHandle h : mesh_.fh_range(OpenMesh::FaceHandle(int(f))))
      corners.push_back(layout_.corner_vertex[h.idx()]);
  }

 private:
  const PolyMesh& mesh_;
  const VertexLayout& layout_;
  const std::vector<uint8_t>& rgb_;
};

// The preview: `clshade render` of the mesh as the one Gouraud object of
// the setup's scene, seen from the shading viewpoint.
void render_preview(const MeshToolOptions& o, const ShadingSetup& setup, const NormalOptions& normals,
                    std::unique_ptr<Backend>& backend) {
  Scene scene = setup.scene;
  scene.materials = {setup.material};
  Object object;
  object.mesh = MeshFile{o.input};
  object.material = 0;
  object.shading = Shading::Gouraud;
  object.normals = normals;
  scene.objects = {object};
  const SceneGeometry geometry = build_scene_geometry(scene);
  if (!backend || backend->name() != o.backend) backend = open_backend(o.backend, o.device);
  write_image(o.preview, backend->load(scene, geometry)->render(FrameOutput::Linear).linear, scene.image);
}

size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return size_t(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

}  // namespace

double MeshToolReport::vertices_per_second() const {
  return times.shade_ms > 0 ? double(vertices_lit) / (times.shade_ms * 1e-3) : 0;
}

ShadingSetup default_setup(const glm::dvec3& lo, const glm::dvec3& hi) {
  ShadingSetup s;
  const glm::dvec3 centre = 0.5 * (lo + hi);
  double radius = 0.5 * glm::length(hi - lo);
  if (!(radius > 0 && std::isfinite(radius))) radius = 1;
  Camera& cam = s.scene.camera;
  cam.fovy = 40;
  // In front (+z, OBJ's usual view axis with y up), a little above; the
  // bounding sphere fills the height with 5% to spare.
  const glm::dvec3 toward_eye = glm::normalize(glm::dvec3(0, 0.25, 1));
  const double distance = 1.05 * radius / std::sin(glm::radians(cam.fovy / 2));
  cam.eye = centre + distance * toward_eye;
  cam.target = centre;
  cam.up = {0, 1, 0};
  cam.near = 0.5 * (distance - radius);
  cam.far = 2 * (distance + radius);
  // Over the viewer's left shoulder: from behind the eye, up and to the left.
  const glm::dvec3 forward = -toward_eye, right = glm::normalize(glm::cross(forward, cam.up));
  const glm::dvec3 up = glm::cross(right, forward);
  Light light;
  light.type = LightType::Directional;
  light.direction = -glm::normalize(-0.5 * right + 0.6 * up + toward_eye);
  light.intensity = glm::dvec3(1);
  s.scene.lights = {light};
  s.scene.ambient = glm::dvec3(1);
  s.scene.image.width = 800;
  s.scene.image.height = 600;
  s.material.name = "default";
  s.material.ka = 0.1, s.material.kd = 0.7, s.material.ks = 0.3, s.material.n = 20;
  return s;
}

namespace {

// One run's stages, in order; each fills its part of the report.
class MeshToolRun {
 public:
  explicit MeshToolRun(const MeshToolOptions& o) : o_(o), start_(Clock::now()) {
    rep_.backend = o.backend;
    if (!o.scene_path.empty()) chosen_ = from_scene(o);
  }

  MeshToolReport run() {
    // The kernels' device (PoCL: its LLVM, the CPU query) opens on a second
    // thread while the mesh is read; nothing of it depends on the mesh.
    if (o_.backend == "opencl" || o_.check)
      opening_ = std::async(std::launch::async, [device = o_.device] { return open_backend("opencl", device); });
    normals_ = chosen_ ? chosen_->normals : NormalOptions{};
    apply_normal_overrides(o_, normals_);
    if (!fast_path()) {
      LoadedMesh mesh = load();
      const VertexLayout layout = lay_out(mesh);
      shadows_ = find_shadows(mesh.mesh, layout);
      if (bakes_od(setup_.material)) od_ = baked_od(setup_.material, mesh, layout, o_.scene_path);
      const std::vector<uint8_t> rgb = light(LayoutVertices(mesh.mesh, layout, &shadows_));
      if (rep_.check_passed) write(mesh.mesh, layout, rgb);
    }  // the mesh, layout and colours are freed before the preview
    if (rep_.check_passed && !o_.preview.empty()) preview();
    rep_.times.total_ms = ms_since(start_);
    rep_.peak_rss_bytes = peak_rss_bytes();
    return rep_;
  }

 private:
  // The plain case, without OpenMesh's half-edge mesh (docs/meshtool.md,
  // "Fast path"): a plain binary PLY (geometry/ply_fast_path.h) of a
  // manifold mesh, smooth computed normals, no shadowed light and no baked
  // Od. The same output bytes as the general path; false, having changed
  // nothing but the time spent, where the file or the options leave it.
  bool fast_path() {
    if (!is_ply(o_.input) || normals_.source != NormalSource::Computed || normals_.crease_angle < 180) return false;
    if (chosen_ && (shadowed_light_count(chosen_->setup.scene) > 0 || bakes_od(chosen_->setup.material))) return false;
    const auto t0 = Clock::now();
    std::optional<FaceList> mesh = read_plain_binary_ply(o_.input);
    if (!mesh) return false;
    if (!is_manifold(*mesh, vertex_faces(*mesh))) return false;
    rep_.times.load_ms = ms_since(t0);
    const auto t1 = Clock::now();
    std::optional<FaceListNormals> normals = smooth_face_list_normals(*mesh, normals_.weighting);
    const double normals_ms = ms_since(t1);
    if (!normals) return false;
    MeshLoadReport& r = rep_.load;
    r.source = o_.input;
    r.file_vertices = rep_.mesh_vertices = mesh->vertex_count();
    r.file_faces = r.faces_kept = mesh->face_count();
    for (char z : normals->zero_area) r.zero_area_faces += z;
    normals->zero_area = {};
    if (chosen_) {
      setup_ = chosen_->setup;
    } else {
      glm::dvec3 lo, hi;
      bounding_box(*mesh, lo, hi);
      setup_ = default_setup(lo, hi);
    }
    apply_setup_overrides(o_, setup_);
    rep_.times.layout_ms = normals_ms;
    rep_.unlit_vertices = normals->unlit_vertices;
    rep_.vertices_lit = mesh->vertex_count();
    rep_.fast_path = true;
    const std::vector<uint8_t> rgb = light(FaceListVertices(*mesh, normals->normals));
    normals->normals = {};
    if (rep_.check_passed) {
      const auto t2 = Clock::now();
      write_coloured_mesh(o_.output, FaceListOutput(*mesh, rgb), o_.binary);
      rep_.times.write_ms = ms_since(t2);
      rep_.vertices_written = mesh->vertex_count();
      rep_.faces_written = mesh->face_count();
      rep_.format = mesh_format_name(mesh_output_format(o_.output), o_.binary);
    }
    return true;
  }

  LoadedMesh load() {
    const auto t0 = Clock::now();
    LoadedMesh mesh = load_mesh_file(o_.input);
    rep_.times.load_ms = ms_since(t0);
    rep_.load = mesh.report;
    rep_.mesh_vertices = mesh.mesh.n_vertices();
    if (chosen_) {
      setup_ = chosen_->setup;
    } else {
      glm::dvec3 lo, hi;
      bounding_box(mesh.mesh, lo, hi);
      setup_ = default_setup(lo, hi);
    }
    apply_setup_overrides(o_, setup_);
    if (o_.Od && bakes_od(setup_.material))
      throw InputError(o_.scene_path, "/materials/" + setup_.material.name,
                       "--od conflicts with the material's texture or solid texture, which supplies Od");
    release_unused_attributes(mesh, normals_, bakes_mesh_uv(setup_.material));
    return mesh;
  }

  VertexLayout lay_out(const LoadedMesh& mesh) {
    const auto t0 = Clock::now();
    VertexLayout layout = build_vertex_layout(mesh, normals_);
    rep_.times.layout_ms = ms_since(t0);
    rep_.vertex_copies = layout.copy_of.size();
    rep_.split_vertices = layout.split_vertices;
    rep_.unlit_vertices = layout.unlit_vertices;
    rep_.vertices_lit = layout.size();
    rep_.load.zero_area_faces = layout.zero_area_faces;  // counted where normals are made, as geometry/scene_geometry.cpp does
    return layout;
  }

  // S_L per vertex and shadowed light, by the exact ray test (vertex_shadows.h).
  std::vector<uint64_t> find_shadows(const PolyMesh& mesh, const VertexLayout& layout) {
    const auto t0 = Clock::now();
    std::vector<uint64_t> masks = vertex_shadow_masks(setup_.scene, mesh, layout);
    rep_.times.shadows_ms = ms_since(t0);
    rep_.shadowed_lights = size_t(shadowed_light_count(setup_.scene));
    for (uint64_t m : masks) rep_.shadowed_vertices += m != 0;
    return masks;
  }

  // The chosen backend's colours, mapped and encoded; with --check the other
  // backend's too, compared.
  std::vector<uint8_t> light(const VertexSource& vertices) {
    const bool device_first = o_.backend == "opencl";
    std::vector<glm::vec3> device, reference;
    if (device_first || o_.check)
      device = light_on_device(vertices, device_first ? rep_.times.shade_ms : rep_.times.check_ms);
    if (!device_first || o_.check) {
      const auto t0 = Clock::now();
      reference = with_baked_od([&](const ShadingSetup& s) { return open_backend("host")->shade_vertices(s, vertices, nullptr); });
      (device_first ? rep_.times.check_ms : rep_.times.shade_ms) = ms_since(t0);
      if (!device_first) rep_.device = "host reference (double precision, 1 thread)";
    }
    if (o_.check) {
      rep_.check = compare_vertex_colours(device, reference, setup_.scene.image);
      rep_.check_passed = rep_.check->within(o_.tolerance);
    }
    const auto t0 = Clock::now();
    std::vector<uint8_t> rgb = encode_vertex_colours(device_first ? device : reference, setup_.scene.image);
    rep_.times.encode_ms = ms_since(t0);
    return rgb;
  }

  std::vector<glm::vec3> light_on_device(const VertexSource& vertices, double& shade_ms) {
    const auto t0 = Clock::now();
    backend_ = opening_.get();  // the time it still took after the mesh was ready
    rep_.times.device_ms = ms_since(t0);
    VertexShadingInfo info;
    shade_ms = 0;
    std::vector<glm::vec3> lit = with_baked_od([&](const ShadingSetup& s) {
      VertexShadingInfo run;
      std::vector<glm::vec3> out = backend_->shade_vertices(s, vertices, &run);
      if (info.variant.empty()) info = run;
      else info.kernel_ms += run.kernel_ms, info.shade_ms += run.shade_ms;
      return out;
    });
    rep_.device = backend_->device();
    rep_.variant = info.variant;
    rep_.program_cache = info.program_cache;
    rep_.kernel_ms = info.kernel_ms;
    rep_.times.build_ms = info.build_ms;
    shade_ms = info.shade_ms;
    return lit;
  }

  // The setup's colours; with a baked Od, lit with Od = 1 and Od = 0 and
  // combined (vertex_textures.h).
  template <class Shade>
  std::vector<glm::vec3> with_baked_od(Shade shade) {
    if (od_.empty()) return shade(setup_);
    ShadingSetup white = setup_, black = setup_;
    for (ShadingSetup* s : {&white, &black}) s->material.textures.clear(), s->material.solid.reset();
    white.material.Od = glm::dvec3(1);
    black.material.Od = glm::dvec3(0);
    const std::vector<glm::vec3> lit_white = shade(white);
    return combine_baked(od_, lit_white, shade(black));
  }

  void write(const PolyMesh& mesh, const VertexLayout& layout, const std::vector<uint8_t>& rgb) {
    const auto t0 = Clock::now();
    write_coloured_mesh(o_.output, LayoutMesh(mesh, layout, rgb), o_.binary);
    rep_.times.write_ms = ms_since(t0);
    rep_.vertices_written = layout.size();
    rep_.faces_written = mesh.n_faces();
    rep_.format = mesh_format_name(mesh_output_format(o_.output), o_.binary);
  }

  void preview() {
    const auto t0 = Clock::now();
    render_preview(o_, setup_, normals_, backend_);
    rep_.times.preview_ms = ms_since(t0);
    rep_.wrote_preview = true;
  }

  const MeshToolOptions& o_;
  const Clock::time_point start_;
  std::optional<SceneChoice> chosen_;
  ShadingSetup setup_;
  NormalOptions normals_;
  std::vector<uint64_t> shadows_;     // per vertex, its shadow bits (empty without shadowed lights)
  std::vector<glm::dvec3> od_;        // per vertex, a baked Od (empty without an Od texture or solid texture)
  std::future<std::unique_ptr<Backend>> opening_;  // the OpenCL backend, opened while the mesh loads
  std::unique_ptr<Backend> backend_;  // the one --check or the preview opened
  MeshToolReport rep_;
};

}  // namespace

MeshToolReport run_mesh_tool(const MeshToolOptions& o) {
  validate(o);
  return MeshToolRun(o).run();
}

}  // namespace clshade
