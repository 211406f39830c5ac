// Textures, bump maps and solid textures on the device (SPEC §5, §6): the
// kernels' MIP pyramids, built here on the host (independently of the
// reference's, host/reference/, so the two can be compared), the texel
// buffer in the chosen format, and the records of kernels/clshade_types.h
// that shade's texturing stage reads (kernels/surface_textures.h).
//
// Uploaded once per renderer, one pyramid per distinct image of
// SceneGeometry::images (every material and object naming a file shares
// it, and so does every frame); the pyramids' texel buffer is a TexelStore
// (opencl/texel_store.h), which renderers of one context share through a
// TexelStoreCache (a batch's jobs build each pyramid once).
#pragma once
#include <CL/opencl.hpp>
#include <cstdint>
#include <string>
#include <vector>
#include <glm/glm.hpp>

#include "backend/frame.h"
#include "backend/options.h"
#include "opencl/device_scene.h"
#include "opencl/texel_store.h"
#include "geometry/scene_geometry.h"
#include "image/texture_image.h"
#include "kernels/clshade_types.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

// One MIP level: linear RGB, row 0 the bottom row (TextureImage's convention).
struct MipLevel {
  int width = 0, height = 0;
  std::vector<glm::vec3> texels;
};

// SPEC §5's pyramid: level 0 is the image; W_k = max(1, ⌊W_{k−1}/2⌋) (H
// likewise) down to 1×1, each texel the area-weighted mean of level k−1 over
// its footprint [i·W_{k−1}/W_k, (i+1)·W_{k−1}/W_k) × (rows likewise), summed in
// double (the footprint is a rectangle, so the weights separate by axis).
std::vector<MipLevel> build_mip_pyramid(const TextureImage& image);
// One level from the one before it.
MipLevel downsample(const MipLevel& finer);

// sRGB's exact piecewise curves on [0, 1] (8-bit codes for srgb8 texels).
double srgb_encode_exact(double linear);
double srgb_decode_exact(double encoded);
// A linear value as the srgb8 format stores it: round(255·encode(clamp(v))).
uint8_t srgb8_code(float linear);
// Rounded to half and back (round to nearest even), as the half format stores it.
float half_round_trip(float v);

// The pyramid's levels as the kernels read them in format f, appended to
// `bytes` (16-byte aligned), their records appended to `levels`.
void append_levels(const std::vector<MipLevel>& pyramid, TexelFormat f, std::vector<uint8_t>& bytes,
                   std::vector<ClsTexLevel>& levels);
// The 256 decoded values of srgb8's codes, the first 1024 bytes of every
// texel buffer (kernels/texture_sampling.h reads them for that format).
std::vector<float> srgb8_decode_table();

// The object-space record of one object (ClsObjectSpace).
ClsObjectSpace make_object_space(const Object& object, const ObjectRange& range);
// A texture's or bump map's record without its levels.
ClsTexture make_texture_record(const TextureCoordinates& c, Wrap wrap, TextureFilter filter, TextureTarget target);
ClsSolid make_solid(const SolidTexture& s);

// SPEC §6's Pu, Pv of every triangle whose material has a bump map, in
// object space, from its three vertices and their final (u, v) under the
// bump map's coordinates (a triangle across the atan2 seam unwrapped so
// its three u lie within ½ of the first): two float4 per triangle, w = 1,
// or w = 0 (and zero vectors) where the uv triangle has zero area. Other
// triangles hold zeros.
std::vector<cls_float4> bump_frames(const Scene& scene, const SceneGeometry& geometry);

struct DeviceTextures {
  // Nothing textured: every buffer holds one element and shade takes none of them.
  bool any = false;
  cl::Buffer object_space, material_textures, textures, levels, texels, solids, bump_frames, uvs;
  // levels and texels are the store's (held here: a cache may drop it)
  std::shared_ptr<const TexelStore> store;  // null when nothing is textured
  std::vector<TextureReport> reports;  // per image and use, in the order the materials first use them

  // `scene_buffers`: the uploaded scene, whose detail copies (detail_copies.h)
  // the per-vertex, per-object and per-triangle records extend to.
  // `cache`: where the texel store is looked up (null: built for this renderer alone).
  DeviceTextures(cl::Context& context, const Scene& scene, const SceneGeometry& geometry,
                 const DeviceScene& scene_buffers, TexelFormat format, TexelStoreCache* cache = nullptr);
};

// The scene's materials have some texture, bump map or solid texture that an object uses.
bool scene_has_texturing(const Scene& scene);

}  // namespace clshade::cl_runtime
