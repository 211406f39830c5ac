// Compile-time specialisation: what a scene uses becomes #defines, so its
// kernels contain only those features ("skip what a scene doesn't need").
// The generic variant compiles every feature and reads light kinds at run
// time; it exists to measure what specialisation saves and as a fallback.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "backend/frame.h"
#include "backend/options.h"
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

// The kernel options are the backend interface's (backend/options.h).
using clshade::KernelOptions;
using clshade::parse_pow_method;
using clshade::pow_method_name;
using clshade::PowMethod;

struct SceneFeatures {
  bool flat = false, gouraud = false, phong = false, screen_interpolation = false;
  bool specular = false, phong_specular = false, blinn_specular = false;
  bool depth_cue = false, orthographic = false;
  Mapping mapping = Mapping::Clamp;
  Encoding encoding = Encoding::Linear;
  std::vector<unsigned> light_kinds, light_flags;  // CLS_LIGHT_*, CLS_LF_*
  // Some shadowed light counts shadow volumes (auto, zpass, zfail) / casts rays (raycast).
  bool shadow_volumes = false, shadow_raycast = false;
  int shadowed_lights = 0;  // lights with shadows; light_flags hold each one's mask bit
  bool details = false;     // some object has detail polygons (SPEC §6): the details pass runs
  // Textures, bump maps, solid textures (SPEC §5, §6) of the objects' materials;
  // bit masks of the CLS_FILTER_*, CLS_WRAP_* and CLS_UVMAP_* they use.
  bool textures = false, bump = false, solid = false;
  unsigned filters = 0, wraps = 0, mappings = 0;
  bool flat_split = false;  // a flat object's material has an Od texture or a solid texture
  bool texturing() const { return textures || bump || solid; }
  // SPEC §8: some object's material makes layers (interpolated or filtered) / is a screen door.
  bool layers = false, screen_door = false;
  bool screen_door_kt = false;  // a screen door's kt comes from a texture: raster samples it (door_raster)
};

SceneFeatures scene_features(const Scene& scene);
// CLS_LF_* of a light; every spot gets CLS_LF_CULL (its tests may leave a
// part of the scene dark) until cull_flags_for_geometry knows better.
unsigned light_flags(const Light& light);
// The same with CLS_LF_SHADOW and the light's mask bit for a shadowed light.
unsigned light_flags(const Light& light, int shadow_bit);
// Clears CLS_LF_CULL of each spot whose cone, flaps and front half-space (for
// exponent > 0) contain every vertex of the geometry, with a margin: all
// three are convex, so then they contain every drawn point too, and the
// all-lanes exit could only cost (docs/performance.md, "Skipping work"). Affects speed
// only: the kernels give the same bits either way.
void cull_flags_for_geometry(SceneFeatures& f, const Scene& scene, const SceneGeometry& geometry);

// Build options (-cl-std, fast math).
std::string build_options(const KernelOptions& o);
// Lights are unrolled, each with its kind and features as constants, up to
// this many; beyond, one loop reads them at run time (still specialised in
// everything else): PoCL needs ~40 s to build 128 unrolled lights.
constexpr size_t kMaxUnrolledLights = 16;

// The variant key of one render program (Filament's Variant, llvmpipe's
// shader key): what the scene uses, the kernel options and the frame's
// output. Every decision that follows from them is made here, once: the
// program's #defines, which passes a frame runs, which buffers exist, the
// variant's name.
struct Features {
  SceneFeatures uses;  // light flags with the geometry's CLS_LF_CULL (cull_flags_for_geometry)
  KernelOptions options;
  FrameOutput output = FrameOutput::Rgba8;

  static Features of(const Scene& scene, const SceneGeometry& geometry, const KernelOptions& options,
                     FrameOutput output);
  // The same from the scene alone, before its geometry is built: what `of`
  // will give, where the scene settles it (no spot, whose CLS_LF_CULL
  // follows the vertices; no detail polygons, which may lie in no face's
  // extent). For building the program early.
  static std::optional<Features> of_scene(const Scene& scene, const KernelOptions& options, FrameOutput output);

  // Gouraud objects (or the generic program): light_vertices runs and
  // vertex_lit holds its D and Sp per vertex; shade interpolates them.
  bool lights_vertices() const { return !options.specialise || uses.gouraud; }
  // Flat objects (or generic): light_polygons runs, poly_colour holds its colours.
  bool lights_polygons() const { return !options.specialise || uses.flat; }
  // Shade writes linear float4 (hdr): for a linear frame, and for
  // scale_image, whose divisor needs every pixel first. Else it maps and
  // encodes to RGBA8 itself (SHADE_OUTPUT_LDR).
  // With layers too: they are composited over shade's linear colours.
  bool shade_writes_linear() const {
    return output == FrameOutput::Linear || uses.mapping == Mapping::ScaleImage || has_layers();
  }
  // An 8-bit frame whose shade wrote linear colours: map_encode runs after
  // shade (and after layer_composite).
  bool maps_after_shade() const { return output == FrameOutput::Rgba8 && shade_writes_linear(); }
  // An 8-bit scale_image frame: image_max and image_max_host before map_encode.
  bool scales_image() const { return output == FrameOutput::Rgba8 && uses.mapping == Mapping::ScaleImage; }
  // SPEC §8's layers: the layer stream, layer_capture and layer_composite
  // run (HAS_LAYERS), shade writes linear colours under them. Not in a
  // coverage-count frame (the bench's overdraw): there vis holds counts, and
  // setup, ignoring CLS_OBJ_NO_RASTER, lets raster count the layers' triangles too.
  bool has_layers() const { return uses.layers && !options.coverage_count; }
  // Screen-door objects: raster tests the Bayer pattern (SCREEN_DOOR).
  bool has_screen_door() const { return uses.screen_door; }
  // A screen door with a kt texture: door_raster draws it, sampling kt at
  // each covered centre (SCREEN_DOOR_KT, kernels/screen_door.cl).
  bool has_textured_screen_door() const { return uses.screen_door_kt; }
  // shade_pixels_x8, 8 pixels of a row per work-item (kernels/shade_x8.cl).
  bool shades_8_wide() const { return options.simd; }
  // Shade leaves background in the visibility buffer, so later frames skip clear.
  bool shade_clears_visibility() const { return !(options.keep_visibility || options.coverage_count); }
  // Some light casts shadows: shadow_mask exists (a bit per shadowed light
  // and pixel, written by the shadow passes before shade), shade reads it.
  // Follows the scene in the generic program too: the mask and the per-light
  // Gouraud/flat terms are data of the scene's shadowed lights.
  bool has_shadows() const { return uses.shadowed_lights > 0; }
  // 32-bit shadow words per pixel and layer: 2 with more than 32 shadowed
  // lights (SHADOW_WORDS 2: the second plane, CLS_SHADOW_PLANE), else 1.
  int shadow_words() const { return uses.shadowed_lights > 32 ? 2 : 1; }
  // float4 per vertex in vertex_lit / per polygon in poly_colour: the
  // unshadowed sums, then each shadowed light's own (kernels/lighting.cl).
  size_t vertex_lit_stride() const { return 4 * (1 + size_t(uses.shadowed_lights)); }
  size_t poly_colour_stride() const { return 2 * (1 + size_t(uses.shadowed_lights)) * (uses.flat_split ? 2 : 1); }
  // Shade's texturing stage and its buffers (kernels/surface_textures.h).
  // Follows the scene in the generic program too (its filters, wraps and
  // mappings all compiled there).
  bool textures_surface() const { return uses.texturing(); }
  // The shadow-volume passes run (SPEC §7 counting: auto, zpass, zfail).
  bool counts_shadow_volumes() const { return uses.shadow_volumes; }
  // The ray-cast shadow pass runs ("shadow_method": "raycast").
  bool casts_shadow_rays() const { return uses.shadow_raycast; }
  bool unrolls_lights() const { return options.specialise && uses.light_kinds.size() <= kMaxUnrolledLights; }

  std::string defines() const;  // the #define block of the program
  std::string build_options() const { return cl_runtime::build_options(options); }
  std::string variant() const;  // a short human-readable name, for reports
};

// The same decisions for callers that hold the parts (the kernel tests):
// Features{f, o, shade_output_ldr ? Rgba8 : Linear}. shade_output_ldr: the
// shade kernel maps and encodes to 8 bits itself (not with scale_image).
std::string program_defines(const SceneFeatures& f, const KernelOptions& o, bool shade_output_ldr);
std::string variant_name(const SceneFeatures& f, const KernelOptions& o);

// Throws RenderError when options ask for double accumulation and the
// device's extension list (CL_DEVICE_EXTENSIONS) lacks cl_khr_fp64.
void require_double_accumulation(const KernelOptions& o, const std::string& device_extensions,
                                 const std::string& device_name);
// light_threshold as a C99 hexadecimal float literal (exact; the define's text).
std::string float_literal(float x);

}  // namespace clshade::cl_runtime
