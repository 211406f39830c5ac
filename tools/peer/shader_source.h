// The GLSL of the peer's programs: the embedded files of tools/peer/shaders
// after a preamble of #defines that specialise them for the scene, as
// host/opencl/specialisation.cpp does for the kernels (light kinds and
// features as constants, projection, depth cue, mapping, encoding) and per
// surface program (shading model, specular model, interpolation, output).
#pragma once
#include <string>
#include <tuple>
#include <vector>

#include "gl_program.h"
#include "scene/scene.h"

namespace clshade::peer {

enum class SpecularTerm { None, Phong, Blinn };

// Which lights a surface program sums (LIGHT_PASS in shaders/frame.glsl):
// every light and the ambient term (the one pass of a scene without shadowed
// lights), or with shadowed lights the ambient term and the unshadowed lights
// (the first pass), or one shadowed light alone (its pass, where its
// stencil is 0).
enum class LightPass { All, Unshadowed, OneLight };

// What distinguishes the surface programs of one scene.
struct SurfaceVariant {
  Shading shading = Shading::Phong;
  SpecularTerm specular = SpecularTerm::None;
  bool screen = false;  // Gouraud with "interpolation": "screen"
  bool ldr = true;      // mapped, encoded 8-bit values; else linear
  LightPass pass = LightPass::All;
  int light = -1;       // LightPass::OneLight: the light's index
  // Phong surfaces with textures, a solid texture or a bump map: the
  // #defines of shaders/surface_detail.glsl (empty: none of it compiled).
  std::string detail;
  // SPEC §8: 0 opaque, 1 screen door (the Bayer coverage test), 2 a
  // depth-peeling pass over layer-making objects (shaders/surface.frag).
  int transparency = 0;
  bool operator<(const SurfaceVariant& o) const {
    return std::tie(shading, specular, screen, ldr, pass, light, detail, transparency) <
           std::tie(o.shading, o.specular, o.screen, o.ldr, o.pass, o.light, o.detail, o.transparency);
  }
};

// Throws InputError for surface detail the peer does not draw (textures,
// solid textures or bump maps on flat and Gouraud objects; the area filter;
// kt textures).
// `axes`: the object's planar axis per texture of its material, resolved on
// its box (tools/peer/gl_scene.h Draw::texture_axes), `bump_axis` its bump map's.
SurfaceVariant variant_of(const Scene& scene, const Object& object, bool ldr,
                          const std::vector<PlanarAxis>& axes = {}, PlanarAxis bump_axis = PlanarAxis::Z);

// More lights than this are looped over at run time (as the kernels do).
constexpr size_t kMaxUnrolledLights = 16;

std::vector<StageSource> surface_program(const Scene& scene, const SurfaceVariant& v);
std::vector<StageSource> surface_id_program(const Scene& scene);
std::vector<StageSource> map_encode_program(const Scene& scene);
// Depth peeling's accumulation of one layer, or (final) the opaque colour behind all.
std::vector<StageSource> layer_composite_program(const Scene& scene, bool final);
std::vector<StageSource> image_max_program(const Scene& scene);
// The stencil pass's volumes (shaders/shadow_volume.vert, .frag); with
// geometry_stage, a pass-through geometry stage as surface.geom has (the near
// caps of Gouraud "screen" objects).
std::vector<StageSource> shadow_volume_program(const Scene& scene, bool geometry_stage = false);

}  // namespace clshade::peer
