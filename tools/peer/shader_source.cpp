#include "shader_source.h"

#include <fmt/format.h>
#include <map>
#include <string>

#include "base/errors.h"

namespace clshade::embedded {
const std::map<std::string, std::string>& kernel_files();  // tools/embed_kernels.cmake: here the GLSL files
}

namespace clshade::peer {

namespace {

const std::string& shader_file(const std::string& name) {
  const auto& files = embedded::kernel_files();
  auto it = files.find(name);
  if (it == files.end()) throw RenderError("no embedded shader file " + name);
  return it->second;
}

int light_kind(LightType t) {
  switch (t) {
    case LightType::Point: return 0;
    case LightType::Directional: return 1;
    default: return 2;
  }
}

// Same features as the kernels' light_flags (host/opencl/specialisation.cpp).
int light_flags(const Light& l) {
  int f = 0;
  if (l.type != LightType::Directional && l.attenuates()) f |= 1;
  if (l.type == LightType::Spot && l.cutoff) f |= 2;
  if (l.type == LightType::Spot && l.flaps.any()) f |= 4;
  return f;
}

// The pass's lights (LightPass): all, the unshadowed ones, or one, unrolled
// up to kMaxUnrolledLights (one light always is).
std::string scene_defines(const Scene& scene, LightPass pass = LightPass::All, int one = -1) {
  const size_t n = scene.lights.size();
  std::string d = fmt::format("#define NUM_LIGHTS {}\n#define LIGHT_ARRAY_SIZE {}\n", n, std::max<size_t>(n, 1));
  if (pass != LightPass::All) d += fmt::format("#define LIGHT_PASS {}\n", int(pass));
  auto in_pass = [&](size_t i) {
    return pass == LightPass::All || (pass == LightPass::Unshadowed ? !scene.lights[i].shadows : int(i) == one);
  };
  if (n <= kMaxUnrolledLights || pass == LightPass::OneLight) {
    std::string each;
    for (size_t i = 0; i < n; ++i)
      if (in_pass(i))
        each += fmt::format(" X({}, {}, {})", i, light_kind(scene.lights[i].type), light_flags(scene.lights[i]));
    d += "#define SPECIALISED_LIGHTS 1\n#define FOR_EACH_LIGHT(X)" + each + "\n";
  } else {
    d += "#define SPECIALISED_LIGHTS 0\n";
  }
  d += fmt::format("#define ORTHOGRAPHIC {}\n", scene.camera.projection == Projection::Orthographic ? 1 : 0);
  d += fmt::format("#define DEPTH_CUE {}\n", scene.depth_cue ? 1 : 0);
  d += fmt::format("#define MAPPING {}\n", int(scene.image.mapping));
  d += fmt::format("#define ENCODING {}\n", scene.image.encoding == Encoding::SRGB ? 1 : 0);
  return d;
}

// Piece 0 is the preamble; piece k ≥ 1 is a file, opened with "#line 1 k"
// so compiler logs read "k:line".
StageSource stage(GLenum kind, const std::string& defines, const std::vector<std::string>& files) {
  StageSource s{kind, {"#version 450 core\n" + defines}, {"(preamble)"}};
  for (const auto& f : files) {
    s.pieces.push_back(fmt::format("#line 1 {}\n", s.pieces.size()) + shader_file(f));
    s.names.push_back(f);
  }
  return s;
}

std::string variant_defines(const SurfaceVariant& v) {
  return fmt::format(
      "#define SHADING {}\n#define SPECULAR {}\n#define SCREEN_INTERP {}\n#define OUTPUT_LDR {}\n#define TRANSPARENCY {}\n",
      int(v.shading), int(v.specular), v.screen ? 1 : 0, v.ldr ? 1 : 0, v.transparency);
}

int axis_code(PlanarAxis a) { return a == PlanarAxis::X ? 0 : a == PlanarAxis::Y ? 1 : 2; }

// The #defines of shaders/surface_detail.glsl for a Phong object's material;
// `axes` are the object's resolved planar axes per texture (Auto decided on
// its box by the caller through resolve_planar_axis).
std::string detail_defines(const Scene& scene, const Material& m, const std::vector<PlanarAxis>& axes,
                           PlanarAxis bump_axis, bool screen) {
  std::string d;
  const char* names[] = {"OD", "OS", "KD", "KS", "KT"};
  for (size_t k = 0; k < m.textures.size(); ++k) {
    const Texture& t = m.textures[k];
    const std::string place = "/materials/" + m.name + "/texture";
    if (t.target == TextureTarget::kt)
      throw InputError(scene.path, place, "the llvmpipe peer draws no kt textures (no transparency)");
    if (t.filter == TextureFilter::Area)
      throw InputError(scene.path, place, "the llvmpipe peer has no \"area\" filter (OpenGL has none)");
    const char* n = names[int(t.target)];
    d += fmt::format("#define DETAIL_TEX_{} 1\n#define TEX_{}_MAPPING {}\n#define TEX_{}_AXIS {}\n", n, n,
                     int(t.coordinates.mapping), n, axis_code(axes.at(k)));
  }
  if (m.solid)
    d += fmt::format("#define DETAIL_SOLID {}\n#define SOLID_OCTAVES {}\n", int(m.solid->pattern), m.solid->octaves);
  if (m.bump)
    d += fmt::format("#define DETAIL_BUMP 1\n#define BUMP_MAPPING {}\n#define BUMP_AXIS {}\n",
                     int(m.bump->coordinates.mapping), axis_code(bump_axis));
  if (d.empty()) return d;
  if (!m.solid) d += "#define DETAIL_SOLID -1\n";
  if (screen) d += "#define DETAIL_UV_SCREEN 1\n";
  return "#define SURFACE_DETAIL 1\n" + d;
}

}  // namespace

SurfaceVariant variant_of(const Scene& scene, const Object& object, bool ldr, const std::vector<PlanarAxis>& axes,
                          PlanarAxis bump_axis) {
  const Material& m = scene.materials[object.material];
  SurfaceVariant v;
  v.shading = object.shading;
  v.specular = m.ks == 0 ? SpecularTerm::None
               : m.specular == SpecularModel::Blinn ? SpecularTerm::Blinn : SpecularTerm::Phong;
  v.screen = object.shading == Shading::Gouraud && object.interpolation == Interpolation::Screen;
  v.ldr = ldr;
  if (is_transparent(m)) v.transparency = makes_layers(m) ? 2 : 1;
  if (!m.textures.empty() || m.solid || m.bump) {
    if (object.shading != Shading::Phong)
      throw InputError(scene.path, "/materials/" + m.name,
                       "the llvmpipe peer draws textures, solid textures and bump maps on Phong objects only");
    v.detail = detail_defines(scene, m, axes, bump_axis, object.interpolation == Interpolation::Screen);
  }
  return v;
}

std::vector<StageSource> surface_program(const Scene& scene, const SurfaceVariant& v) {
  static_assert(int(Shading::Flat) == 0 && int(Shading::Gouraud) == 1 && int(Shading::Phong) == 2,
                "SHADE_* in frame.glsl");
  static_assert(int(LightPass::All) == 0 && int(LightPass::Unshadowed) == 1 && int(LightPass::OneLight) == 2,
                "PASS_* in frame.glsl");
  const std::string d = scene_defines(scene, v.pass, v.light) + variant_defines(v) + v.detail;
  std::vector<StageSource> stages{stage(GL_VERTEX_SHADER, d, {"frame.glsl", "lighting.glsl", "surface.vert"})};
  if (v.screen) stages.push_back(stage(GL_GEOMETRY_SHADER, d, {"surface.geom"}));
  if (v.detail.empty())
    stages.push_back(stage(GL_FRAGMENT_SHADER, d, {"frame.glsl", "lighting.glsl", "output.glsl", "surface.frag"}));
  else
    stages.push_back(
        stage(GL_FRAGMENT_SHADER, d, {"frame.glsl", "surface_detail.glsl", "lighting.glsl", "output.glsl", "surface.frag"}));
  return stages;
}

std::vector<StageSource> surface_id_program(const Scene& scene) {
  SurfaceVariant v;  // Phong's vertex stage passes the world position on
  v.ldr = false;
  const std::string d = scene_defines(scene) + variant_defines(v);
  return {stage(GL_VERTEX_SHADER, d, {"frame.glsl", "lighting.glsl", "surface.vert"}),
          stage(GL_FRAGMENT_SHADER, d, {"frame.glsl", "surface_id.frag"})};
}

std::vector<StageSource> map_encode_program(const Scene& scene) {
  const std::string d = scene_defines(scene);
  return {stage(GL_VERTEX_SHADER, d, {"fullscreen.vert"}),
          stage(GL_FRAGMENT_SHADER, d, {"frame.glsl", "output.glsl", "map_encode.frag"})};
}

std::vector<StageSource> layer_composite_program(const Scene& scene, bool final) {
  const std::string d = scene_defines(scene) + fmt::format("#define FINAL {}\n", final ? 1 : 0);
  return {stage(GL_VERTEX_SHADER, d, {"fullscreen.vert"}), stage(GL_FRAGMENT_SHADER, d, {"layer_composite.frag"})};
}

std::vector<StageSource> image_max_program(const Scene& scene) {
  return {stage(GL_COMPUTE_SHADER, scene_defines(scene), {"image_max.comp"})};
}

std::vector<StageSource> shadow_volume_program(const Scene& scene, bool geometry_stage) {
  const std::string d = scene_defines(scene);
  std::vector<StageSource> stages{stage(GL_VERTEX_SHADER, d, {"frame.glsl", "shadow_volume.vert"})};
  if (geometry_stage) stages.push_back(stage(GL_GEOMETRY_SHADER, d, {"shadow_volume.geom"}));
  stages.push_back(stage(GL_FRAGMENT_SHADER, d, {"shadow_volume.frag"}));
  return stages;
}

}  // namespace clshade::peer
