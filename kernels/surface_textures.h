/* The texturing stage of shade (SPEC §5, §6): between the material inputs
 * and the shading model, what the material's textures, solid texture and
 * bump map change at the visible point — Od (a texture or a solid texture),
 * Os, kd, ks, kt (scalars the first channel; kt clamped to [0, 1]) and,
 * for Phong, the normal. Width 1: shade.cl calls it once per pixel,
 * shade_x8.cl once per textured lane of a group texture_stage_x8.h does not
 * take (its width-8 twin, the same texture_lanes.h arithmetic). Gouraud and
 * flat then use
 * Od ⊙ D + Sp (docs/decisions.md).
 *
 * Compiled only with HAS_TEXTURING (HAS_TEXTURES, HAS_BUMP, HAS_SOLID say
 * which); its buffers are CLS_TEX_INPUTS, appended to shade's arguments.
 */
#if HAS_TEXTURING
#include "texture_sampling.h"
#include "texture_coords.h"
#include "bump.h"
#include "solid_noise.h"
#define CLS_WIDTH 1
#include "solid_point.h"
#define CLS_WIDTH 8
#include "solid_point.h"

#define CLS_TEX_INPUTS                                                                                          \
  , global const ClsObjectSpace *object_space, global const ClsMaterialTextures *material_textures,             \
      global const ClsTexture *textures, global const ClsTexLevel *tex_levels, global const uchar *texels,      \
      global const ClsSolid *solids, global const float4 *bump_frames, global const float2 *uvs
#define CLS_TEX_INPUT_NAMES , object_space, material_textures, textures, tex_levels, texels, solids, bump_frames, uvs

/* One colour texture at the pixel, filtered as it asks. */
CLS_INLINE float3 texture_colour(const ClsTexture* tx, const ClsTexPixel* px, global const ClsObjectSpace* os,
                                 global const ClsTexLevel* tex_levels, global const uchar* texels, float2 uv0,
                                 float2 uv1, float2 uv2) {
  const ClsTexCoord c = tex_coord(tx, px, os, uv0, uv1, uv2);
  global const ClsTexLevel* lv = tex_levels + tx->first_level;
  const ClsTexLevel lv0 = lv[0];
  uint filter = tx->filter;
#ifdef TEX_FILTER_ONLY
  filter = TEX_FILTER_ONLY;
#endif
  if (TEX_USES_FILTER(CLS_FILTER_NEAREST) && filter == CLS_FILTER_NEAREST)
    return tex_nearest(texels, lv0, c.uv.x * (float)lv0.width, c.uv.y * (float)lv0.height, tx->wrap);
  if (TEX_USES_FILTER(CLS_FILTER_BILINEAR) && filter == CLS_FILTER_BILINEAR)
    return tex_level_bilinear(texels, lv0, c.uv, tx->wrap);
#if TEX_USES_FILTER(CLS_FILTER_AREA)
  if (filter == CLS_FILTER_AREA) {
    const float3 mean = tex_fetch(texels, lv[tx->levels - 1], 0, 0); /* the 1×1 level: level 0's mean */
    if (px->horizon) return mean;
    const float2 size = (float2)((float)lv0.width, (float)lv0.height), st = c.uv * size;
    const float2 origin = floor(st), centre = st - origin;
    float2 corner[4];
    for (int k = 0; k < 4; ++k) corner[k] = centre + tex_corner_change(tx, px, os, uv0, uv1, uv2, &c, k) * size;
    if (!(isfinite(origin.x) && isfinite(origin.y))) return mean;
    return tex_area(texels, lv0, corner, origin, centre, tx->wrap, mean);
  }
#endif
  const float lambda = c.infinite ? INFINITY : tex_lambda(c.uv_dx, c.uv_dy, lv0);
  return tex_trilinear(texels, lv, (int)tx->levels, c.uv, lambda, tx->wrap);
}

/* The stage. m: the material inputs (changed in place); *kt: the kt
 * texture's value where there is one (left alone otherwise). With
 * `want_normal` (Phong) and a bump map, *N receives the perturbed world
 * normal (front side: the caller negates it on back faces) and the result
 * is 1; else 0. P: the visible point; b: its perspective barycentrics. */
CLS_INLINE int texture_surface(ClsMaterialInputs_w1* m, float* kt, float3* N, int want_normal, uint t, ClsTriangle tri,
                               ClsObject obj, float3 P0, float3 P1, float3 P2, float3 P, float3 b, int i, int j,
                               constant ClsFrame* frame, global const float4* clip, global const float4* normals,
                               global const float4* poly_normals CLS_TEX_INPUTS) {
  global const ClsMaterialTextures* mt = material_textures + obj.material;
  if (!mt->any) return 0;
  global const ClsObjectSpace* os = object_space + tri.object;
  int screen = 0;
  float3 bs = b;
  float4 screen_d = (float4)(0.0f);
#if HAS_SCREEN_INTERP
  if (obj.flags & CLS_OBJ_SCREEN_INTERP) {
    float4 c0 = clip[tri.v0], c1 = clip[tri.v1], c2 = clip[tri.v2];
    if (!(crosses_depth_range(c0) || crosses_depth_range(c1) || crosses_depth_range(c2))) {
      screen = 1;
      bs = screen_barycentrics(frame, c0, c1, c2, (float2)((float)i + 0.5f, (float)j + 0.5f));
      screen_d = screen_barycentric_derivatives(frame, c0, c1, c2);
    }
  }
#endif
  const ClsTexPixel px = tex_pixel(frame, os, P0, P1, P2, P, b, i, j, screen, bs, screen_d);
  const float2 uv0 = uvs[tri.v0], uv1 = uvs[tri.v1], uv2 = uvs[tri.v2];
#if HAS_SOLID
  if (mt->solid >= 0)
    m->Od = solid_colour(solids + mt->solid, solid_point_w1(frame, os, P0, P1, P2, P, (float)i, (float)j));
#endif
#if HAS_TEXTURES
#define CLS_TEXTURE_TARGET(k, apply)                                                             \
  if (mt->texture[k] >= 0) {                                                                     \
    const ClsTexture tx = textures[mt->texture[k]];                                              \
    const float3 c = texture_colour(&tx, &px, os, tex_levels, texels, uv0, uv1, uv2);            \
    apply;                                                                                       \
  }
  CLS_TEXTURE_TARGET(CLS_TARGET_OD, m->Od = c)
  CLS_TEXTURE_TARGET(CLS_TARGET_OS, m->Os = c)
  CLS_TEXTURE_TARGET(CLS_TARGET_KD, m->kd = c.x)
  CLS_TEXTURE_TARGET(CLS_TARGET_KS, m->ks = c.x)
  CLS_TEXTURE_TARGET(CLS_TARGET_KT, *kt = clamp(c.x, 0.0f, 1.0f))
#undef CLS_TEXTURE_TARGET
#else
  (void)kt;
#endif
#if HAS_BUMP
  if (want_normal && mt->bump >= 0) {
    const ClsTexture tx = textures[mt->bump];
    const ClsTexCoord c = tex_coord(&tx, &px, os, uv0, uv1, uv2);
    /* n̂: the vertex normals brought back to object space (Mᵀ·n, each
     * renormalised), interpolated and renormalised, as the reference does */
    global const float4* to_obj = os->normal_to_object;
    const float3 n = shading_normal_w1(normalize(os_apply3(to_obj, normals[tri.v0].xyz)),
                                       normalize(os_apply3(to_obj, normals[tri.v1].xyz)),
                                       normalize(os_apply3(to_obj, normals[tri.v2].xyz)), b,
                                       normalize(os_apply3(to_obj, poly_normals[tri.polygon].xyz)), 0);
    const float3 n_world = shading_normal_w1(normals[tri.v0].xyz, normals[tri.v1].xyz, normals[tri.v2].xyz, b,
                                             poly_normals[tri.polygon].xyz, 0);
    const float3 nb = bump_normal(&tx, tex_levels[tx.first_level], texels, c.uv, bump_frames[2 * t],
                                  bump_frames[2 * t + 1], n);
    const float3 w = os_apply3(os->normal_to_world, nb);
    const float len2 = dot(w, w);
    *N = len2 > 0.0f && isfinite(len2) ? w / sqrt(len2) : n_world;
    return 1;
  }
#else
  (void)want_normal;
  (void)N;
  (void)normals;
  (void)poly_normals;
  (void)t;
#endif
  return 0;
}

#else
#define CLS_TEX_INPUTS
#define CLS_TEX_INPUT_NAMES
#endif
