#include "opencl/specialisation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <glm/glm.hpp>

#include "base/errors.h"

#include "kernels/clshade_types.h"

namespace clshade::cl_runtime {

unsigned light_flags(const Light& l) {
  unsigned f = 0;
  if (l.type != LightType::Directional && l.attenuates()) f |= CLS_LF_ATTENUATION;
  if (l.type == LightType::Spot && l.cutoff) f |= CLS_LF_CUTOFF;
  if (l.type == LightType::Spot && l.flaps.any()) f |= CLS_LF_FLAPS;
  if (l.type == LightType::Spot) f |= CLS_LF_CULL;
  return f;
}

unsigned light_flags(const Light& l, int shadow_bit) {
  unsigned f = light_flags(l);
  if (l.shadows) f |= CLS_LF_SHADOW | (unsigned(shadow_bit) << CLS_LF_SHADOW_SHIFT);
  return f;
}

// Whether every vertex lies well inside the spot's cone, flaps and (for
// p > 0) front half-space; margins far above float rounding.
static bool spot_contains_all(const Light& l, const SceneGeometry& g) {
  const glm::dvec3 axis = glm::normalize(l.direction);
  const double cos_cutoff = l.cutoff ? std::cos(glm::radians(*l.cutoff)) : -2.0;
  if (l.cutoff && *l.cutoff >= 90) return false;  // the cone is not convex
  for (const DrawVertex& v : g.vertices) {
    const glm::dvec3 to_point = v.position - l.position;
    const double d = glm::length(to_point);
    if (!(d > 0)) return false;
    const double cos_gamma = glm::dot(to_point / d, axis);
    if (l.cutoff && !(cos_gamma >= cos_cutoff + 1e-4)) return false;
    if (l.exponent > 0 && !(cos_gamma > 1e-4)) return false;
    for (int a = 0; a < 3; ++a)
      if (l.flaps.has[a]) {
        const double margin = 1e-5 * (1 + std::abs(v.position[a]));
        if (!(v.position[a] >= l.flaps.lo[a] + margin && v.position[a] <= l.flaps.hi[a] - margin)) return false;
      }
  }
  return true;
}

void cull_flags_for_geometry(SceneFeatures& f, const Scene& scene, const SceneGeometry& geometry) {
  for (size_t i = 0; i < scene.lights.size() && i < f.light_flags.size(); ++i)
    if ((f.light_flags[i] & CLS_LF_CULL) && spot_contains_all(scene.lights[i], geometry))
      f.light_flags[i] &= ~CLS_LF_CULL;
}

static unsigned light_kind(LightType t) {
  switch (t) {
    case LightType::Point: return CLS_LIGHT_POINT;
    case LightType::Directional: return CLS_LIGHT_DIRECTIONAL;
    default: return CLS_LIGHT_SPOT;
  }
}

namespace {

// What one material shading object o adds: its own, or a detail's (shaded
// by o's model with its own material, textures sampled with o's coordinates).
void add_material(SceneFeatures& f, const Object& o, const Material& m) {
  // SPEC §5: a textured object's uv is interpolated in screen space in every model
  const bool textured = !m.textures.empty() || m.bump || m.solid;
  f.screen_interpolation |= textured && o.interpolation == Interpolation::Screen;
  for (const Texture& t : m.textures) {
    f.textures = true;
    f.filters |= 1u << unsigned(t.filter);
    f.wraps |= 1u << unsigned(t.wrap);
    f.mappings |= 1u << unsigned(t.coordinates.mapping);
  }
  if (m.bump) {
    f.bump = true;
    f.wraps |= 1u << unsigned(m.bump->wrap);
    f.mappings |= 1u << unsigned(m.bump->coordinates.mapping);
  }
  f.solid |= m.solid.has_value();
  f.flat_split |= o.shading == Shading::Flat && (m.solid || m.texture_for(TextureTarget::Od));
  if (m.ks > 0) {
    f.specular = true;
    f.phong_specular |= m.specular == SpecularModel::Phong;
    f.blinn_specular |= m.specular == SpecularModel::Blinn;
  }
}

}  // namespace

SceneFeatures scene_features(const Scene& scene) {
  SceneFeatures f;
  for (const auto& o : scene.objects) {
    const Material& m = scene.materials.at(o.material);
    f.flat |= o.shading == Shading::Flat;
    f.gouraud |= o.shading == Shading::Gouraud;
    f.phong |= o.shading == Shading::Phong;
    f.screen_interpolation |= o.shading == Shading::Gouraud && o.interpolation == Interpolation::Screen;
    f.layers |= makes_layers(m);
    f.screen_door |= is_transparent(m) && !makes_layers(m);
    f.screen_door_kt |= is_transparent(m) && !makes_layers(m) && m.texture_for(TextureTarget::kt) != nullptr;
    add_material(f, o, m);
    for (const Detail& detail : o.details) {
      f.details = true;
      add_material(f, o, scene.materials.at(detail.material));
    }
  }
  f.depth_cue = scene.depth_cue.has_value();
  f.orthographic = scene.camera.projection == Projection::Orthographic;
  f.mapping = scene.image.mapping;
  f.encoding = scene.image.encoding;
  int shadow_bit = 0;
  for (const auto& l : scene.lights) {
    f.light_kinds.push_back(light_kind(l.type));
    f.light_flags.push_back(light_flags(l, shadow_bit));
    if (!l.shadows) continue;
    f.shadowed_lights = ++shadow_bit;
    if (l.shadow_method == ShadowMethod::Raycast) f.shadow_raycast = true;
    else f.shadow_volumes = true;
  }
  return f;
}

Features Features::of(const Scene& scene, const SceneGeometry& geometry, const KernelOptions& options,
                      FrameOutput output) {
  Features f{scene_features(scene), options, output};
  cull_flags_for_geometry(f.uses, scene, geometry);
  f.uses.details = !geometry.detail_faces.empty();  // details in no face's extent have nothing to draw
  return f;
}

std::optional<Features> Features::of_scene(const Scene& scene, const KernelOptions& options, FrameOutput output) {
  Features f{scene_features(scene), options, output};
  for (unsigned flags : f.uses.light_flags)
    if (flags & CLS_LF_CULL) return std::nullopt;  // cull_flags_for_geometry may clear it
  if (f.uses.details) return std::nullopt;         // `of` keeps it only where some detail lies in a face
  return f;
}

std::string float_literal(float x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%af", double(x));
  return buf;
}

static void validate(const KernelOptions& o) {
  if (!(o.light_threshold >= 0.0f && o.light_threshold < 1.0f))
    throw RenderError(fmt::format("light_threshold {} is outside [0, 1)", o.light_threshold));
}

void require_double_accumulation(const KernelOptions& o, const std::string& device_extensions,
                                 const std::string& device_name) {
  if (!o.double_accumulation) return;
  // whole words of the space-separated list
  const std::string list = " " + device_extensions + " ";
  if (list.find(" cl_khr_fp64 ") == std::string::npos)
    throw RenderError("--accumulate double needs double precision (cl_khr_fp64), which the device " + device_name +
                      " does not offer; use --accumulate float");
}

std::string Features::defines() const {
  const SceneFeatures& f = uses;
  const KernelOptions& o = options;
  validate(o);
  const bool s = o.specialise;
  auto flag = [](const char* name, bool on) { return fmt::format("#define {} {}\n", name, on ? 1 : 0); };
  std::string d;
  if (o.double_accumulation) d += "#pragma OPENCL EXTENSION cl_khr_fp64 : enable\n";
  d += flag("SPECIALISED_LIGHTS", unrolls_lights());
  d += flag("HAS_FLAT", lights_polygons());
  d += flag("HAS_GOURAUD", lights_vertices());
  d += flag("HAS_PHONG", !s || f.phong);
  d += flag("HAS_SCREEN_INTERP", !s || f.screen_interpolation);
  d += flag("HAS_SPECULAR", !s || f.specular);
  d += flag("HAS_PHONG_SPEC", !s || f.phong_specular);
  d += flag("HAS_BLINN_SPEC", !s || f.blinn_specular);
  d += flag("DEPTH_CUE", !s || f.depth_cue);
  d += flag("ORTHOGRAPHIC", f.orthographic);
  d += flag("SHADE_OUTPUT_LDR", !shade_writes_linear());
  d += flag("SHADE_SIMD", shades_8_wide());
  d += fmt::format("#define MAPPING {}\n#define ENCODING {}\n", int(f.mapping), int(f.encoding));
  d += fmt::format("#define POW_METHOD {}\n#define TILE {}\n", int(o.pow_method), o.tile);
  if (o.coverage_count) d += "#define RASTER_COVERAGE_COUNT 1\n";
  d += flag("SHADE_CLEARS_VISIBILITY", shade_clears_visibility());
  d += flag("LIGHT_CULL", o.light_cull);
  d += flag("HAS_LIGHT_THRESHOLD", o.light_threshold > 0.0f);
  if (o.light_threshold > 0.0f) d += "#define LIGHT_THRESHOLD " + float_literal(o.light_threshold) + "\n";
  d += flag("SKIP_BACKGROUND", o.skip_background);
  d += flag("DOUBLE_ACCUMULATION", o.double_accumulation);
  d += flag("HAS_SHADOWS", has_shadows());
  d += fmt::format("#define SHADOWED_LIGHTS {}\n", f.shadowed_lights);
  if (shadow_words() > 1) d += fmt::format("#define SHADOW_WORDS {}\n", shadow_words());  // 32 or fewer: text unchanged
  d += flag("SHADOW_VOLUMES", counts_shadow_volumes());
  d += flag("SHADOW_RAYCAST", casts_shadow_rays());
  d += flag("HAS_DETAILS", f.details);
  if (textures_surface()) {  // nothing of it for a scene without (its program's text is unchanged)
    // a single filter, wrap or mapping becomes a constant; --generic compiles all
    auto mask = [&](const char* name, const char* only, unsigned used, unsigned all) {
      const unsigned m = s ? used : all;
      std::string r = fmt::format("#define {} {}\n", name, m);
      for (unsigned k = 0; k < 8; ++k)
        if (m == (1u << k)) r += fmt::format("#define {} {}\n", only, k);
      return r;
    };
    d += flag("HAS_TEXTURING", true);
    d += flag("HAS_TEXTURES", f.textures);
    d += flag("HAS_BUMP", f.bump);
    d += flag("HAS_SOLID", f.solid);
    d += flag("FLAT_SPLIT", f.flat_split);
    d += fmt::format("#define TEXEL_FORMAT {}\n", int(o.texels));
    // bump maps sample bilinear through the same footprint
    d += mask("TEX_FILTERS", "TEX_FILTER_ONLY", f.filters | (f.bump ? 2u : 0u), 15u);
    d += mask("TEX_WRAPS", "TEX_WRAP_ONLY", f.wraps, 7u);
    d += mask("TEX_MAPPINGS", "TEX_MAPPING_ONLY", f.mappings, 15u);
  }
  if (has_layers()) d += flag("HAS_LAYERS", true);
  if (has_screen_door()) d += flag("SCREEN_DOOR", true);
  if (has_textured_screen_door()) d += flag("SCREEN_DOOR_KT", true);
  if (unrolls_lights()) {
    std::string each;
    for (size_t i = 0; i < f.light_kinds.size(); ++i) {
      d += fmt::format("#define LIGHT_KIND_{0} {1}u\n#define LIGHT_FLAGS_{0} {2}u\n", i, f.light_kinds[i],
                       f.light_flags[i]);
      each += fmt::format(" X({})", i);
    }
    d += "#define FOR_EACH_LIGHT(X)" + each + "\n";
  }
  return d;
}

std::string program_defines(const SceneFeatures& f, const KernelOptions& o, bool shade_output_ldr) {
  const Features features{f, o, shade_output_ldr ? FrameOutput::Rgba8 : FrameOutput::Linear};
  if (shade_output_ldr && features.shade_writes_linear())
    throw RenderError("program_defines: scale_image has no program whose shade writes 8 bits");
  return features.defines();
}

std::string build_options(const KernelOptions& o) {
  std::string opts = "-cl-std=CL1.2";
  if (o.fast_relaxed_math) opts += " -cl-fast-relaxed-math";
  // For investigating kernels (e.g. "-g" makes vectoriser remarks name lines).
  if (const char* extra = std::getenv("CLSHADE_CL_OPTIONS")) opts += std::string(" ") + extra;
  return opts;
}

std::string Features::variant() const {
  const SceneFeatures& f = uses;
  const KernelOptions& o = options;
  std::string models;
  if (!o.specialise) models = "all";
  else {
    if (f.flat) models += "flat+";
    if (f.gouraud) models += f.screen_interpolation ? "gouraud(screen)+" : "gouraud+";
    if (f.phong) models += "phong+";
    if (!models.empty()) models.pop_back();
  }
  std::string lights;
  for (size_t i = 0; i < f.light_kinds.size(); ++i) {
    static const char* k[] = {"P", "D", "S"};
    lights += k[f.light_kinds[i]];
    if (f.light_flags[i] & CLS_LF_ATTENUATION) lights += "a";
    if (f.light_flags[i] & CLS_LF_CUTOFF) lights += "c";
    if (f.light_flags[i] & CLS_LF_FLAPS) lights += "f";
    if (o.light_cull && (f.light_flags[i] & CLS_LF_CULL)) lights += "x";  // its all-lanes exit is compiled in
    if (f.light_flags[i] & CLS_LF_SHADOW) lights += "s";
  }
  if (shades_8_wide()) models += "(x8)";
  // options away from their defaults (docs/performance.md, "Skipping work")
  std::string skips;
  if (!o.light_cull) skips += ":nocull";
  if (o.light_threshold > 0.0f) skips += fmt::format(":threshold={}", o.light_threshold);
  if (!o.skip_background) skips += ":noskipbg";
  if (o.double_accumulation) skips += ":accum=double";
  if (f.shadow_volumes) skips += ":shadows=volumes";
  if (f.shadow_raycast) skips += ":shadows=raycast";
  if (f.details) skips += ":details";
  if (f.texturing()) {
    std::string tex;
    if (f.textures) {
      static const char* filter[] = {"nearest", "bilinear", "trilinear", "area"};
      for (unsigned k = 0; k < 4; ++k)
        if (f.filters & (1u << k)) tex += std::string(tex.empty() ? "" : "+") + filter[k];
      tex += std::string("/") + texel_format_name(o.texels);
    }
    if (f.bump) tex += tex.empty() ? "bump" : "+bump";
    if (f.solid) tex += tex.empty() ? "solid" : "+solid";
    skips += ":tex=" + tex;
  }
  if (has_layers()) skips += ":layers";
  if (f.screen_door) skips += f.screen_door_kt ? ":screendoor+kt" : ":screendoor";
  return fmt::format("{}:{}:lights={}:pow={}{}{}{}:tile={}", o.specialise ? "specialised" : "generic", models,
                     unrolls_lights() ? lights : std::to_string(f.light_kinds.size()) + "(loop)",
                     pow_method_name(o.pow_method),
                     o.specialise && f.depth_cue ? ":depthcue" : "", o.fast_relaxed_math ? ":fastmath" : "", skips,
                     o.tile);
}

std::string variant_name(const SceneFeatures& f, const KernelOptions& o) {
  return Features{f, o, FrameOutput::Rgba8}.variant();
}

}  // namespace clshade::cl_runtime
