/* Per-pixel shading of the visible surface (SPEC §2, §3): one work-item per
 * pixel, each visible pixel shaded once.
 *
 * The visibility key gives the triangle; the pixel's ray is intersected with
 * the triangle's plane, which yields the perspective-correct barycentrics of
 * its original vertices directly (no dependence on clipping or snapping).
 * Then: flat looks up its polygon's colour, Gouraud interpolates D and Sp,
 * Phong interpolates position and normal into the surface record and
 * evaluates the equation. Depth cueing follows at the visible point's
 * distance, then the output mapping when the frame goes straight to 8 bits.
 * Every term is shading_terms.h's at width 1; shade_x8.cl is this kernel at
 * width 8.
 *
 * The pixel's visibility key is reset to background once read (unless
 * SHADE_CLEARS_VISIBILITY is 0), so frames after the first need no clear pass.
 *
 * Switches: HAS_FLAT, HAS_GOURAUD, HAS_PHONG, HAS_SCREEN_INTERP, DEPTH_CUE,
 * SHADE_OUTPUT_LDR (write mapped, encoded RGBA8; else linear float4), MAPPING,
 * ENCODING.
 */

/* Shade's 15 arguments (23 with HAS_TEXTURING: CLS_TEX_INPUTS before the
 * output), written once for shade_pixels and shade_pixels_x8 (the host sets
 * them by position: keep the order). The output is RGBA8 with
 * SHADE_OUTPUT_LDR, else linear float4. */
#define CLS_SHADE_INPUTS                                                                                          \
  global const float4 *positions, global const float4 *normals, global const float4 *clip,                      \
      global const ClsTriangle *triangles, global const ClsObject *objects, global const ClsMaterial *materials, \
      global const ClsLight *lights, constant ClsFrame *frame, global const float4 *poly_colour,                 \
      global const float4 *poly_normals, global const float4 *vertex_lit, global const ClsSetup *setup,           \
      global const uint *shadow_mask CLS_TEX_INPUTS
#define CLS_SHADE_INPUT_NAMES                                                                                \
  positions, normals, clip, triangles, objects, materials, lights, frame, poly_colour, poly_normals, vertex_lit, \
      setup, shadow_mask CLS_TEX_INPUT_NAMES
#if SHADE_OUTPUT_LDR
#define CLS_SHADE_OUTPUT global uchar4* out
#else
#define CLS_SHADE_OUTPUT global float4* out
#endif
#define CLS_SHADE_PARAMS global ulong *vis, CLS_SHADE_INPUTS, CLS_SHADE_OUTPUT

#if HAS_SCREEN_INTERP
/* Affine barycentrics of the pixel centre in screen space: the chapter's
 * scan-line interpolation (Ia, Ib, Ip), distorted under perspective. */
CLS_INLINE float3 screen_barycentrics(constant ClsFrame* frame, float4 c0, float4 c1, float4 c2, float2 px) {
  float2 s0 = (float2)((c0.x / c0.w * 0.5f + 0.5f) * frame->width, (0.5f - c0.y / c0.w * 0.5f) * frame->height);
  float2 s1 = (float2)((c1.x / c1.w * 0.5f + 0.5f) * frame->width, (0.5f - c1.y / c1.w * 0.5f) * frame->height);
  float2 s2 = (float2)((c2.x / c2.w * 0.5f + 0.5f) * frame->width, (0.5f - c2.y / c2.w * 0.5f) * frame->height);
  float2 e1 = s1 - s0, e2 = s2 - s0, q = px - s0;
  float det = e1.x * e2.y - e1.y * e2.x;
  if (det == 0.0f) return (float3)(1.0f / 3.0f);
  float b1 = (q.x * e2.y - q.y * e2.x) / det;
  float b2 = (e1.x * q.y - e1.y * q.x) / det;
  return (float3)(1.0f - b1 - b2, b1, b2);
}

/* The same weights' derivatives per pixel column and row (constant over the
 * triangle): (∂b1/∂x, ∂b1/∂y, ∂b2/∂x, ∂b2/∂y), for texture LOD. */
CLS_INLINE float4 screen_barycentric_derivatives(constant ClsFrame* frame, float4 c0, float4 c1, float4 c2) {
  float2 s0 = (float2)((c0.x / c0.w * 0.5f + 0.5f) * frame->width, (0.5f - c0.y / c0.w * 0.5f) * frame->height);
  float2 s1 = (float2)((c1.x / c1.w * 0.5f + 0.5f) * frame->width, (0.5f - c1.y / c1.w * 0.5f) * frame->height);
  float2 s2 = (float2)((c2.x / c2.w * 0.5f + 0.5f) * frame->width, (0.5f - c2.y / c2.w * 0.5f) * frame->height);
  float2 e1 = s1 - s0, e2 = s2 - s0;
  float det = e1.x * e2.y - e1.y * e2.x;
  if (det == 0.0f) return (float4)(0.0f);
  return (float4)(e2.y, -e2.x, -e1.y, e1.x) / det;
}

CLS_INLINE bool crosses_depth_range(float4 c) { return c.z < -c.w || c.z > c.w; }
#endif

#include "surface_textures.h"

/* The colour of triangle t at pixel (i, j) with shadow bits `shadow`.
 * *kt: the layer's kt in, replaced where its material has a kt texture
 * (SPEC §5; layers.cl composites with it, shade ignores it). */
CLS_INLINE float3 shade_visible(uint t, int i, int j, cls_shadow_w1 shadow, float* kt, CLS_SHADE_INPUTS) {
  ClsTriangle tri = triangles[t];
  ClsObject obj = objects[tri.object];
  const uint flags = setup[t].flags;
  int back = (flags & CLS_TRI_BACK) != 0;
  vec3_w1 P0 = v3_of_w1(positions[tri.v0]), P1 = v3_of_w1(positions[tri.v1]), P2 = v3_of_w1(positions[tri.v2]);
  vec3_w1 o, d;
  pixel_ray_w1(frame, (float)i, (float)j, &o, &d);
  vec3_w1 b = ray_barycentrics_w1(o, d, P0, P1, P2, (flags & CLS_TRI_SLIVER) != 0);
  ClsSurface_w1 s;
  s.P = v3_blend_w1(P0, P1, P2, b);
  s.material = material_inputs_w1(&materials[obj.material]);
#if HAS_SHADOWS
  s.shadow = shadow;
#else
  (void)shadow;
#endif
#if HAS_TEXTURING
  vec3_w1 bumped_N;
  const int bumped = texture_surface(&s.material, kt, &bumped_N, obj.shading == CLS_SHADE_PHONG, t, tri, obj, P0, P1,
                                     P2, s.P, b, i, j, frame, clip, normals, poly_normals CLS_TEX_INPUT_NAMES);
#else
  (void)kt;
#endif
  vec3_w1 I;
#if HAS_FLAT
  if (obj.shading == CLS_SHADE_FLAT) {
    global const float4* colour = poly_colour + CLS_POLY_COLOUR_STRIDE * tri.polygon + (back ? CLS_POLY_TERMS : 0);
#if FLAT_SPLIT
    /* D and Sp of the polygon, the pixel's Od (a texture or solid texture) */
    vec3_w1 D = v3_of_w1(colour[0]), Sp = v3_of_w1(colour[1]);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) /* the lit shadowed lights' own D_L, Sp_L */
      if (!((shadow >> k) & 1u)) {
        D = v3_add_w1(D, v3_of_w1(colour[2 * CLS_POLY_TERMS * (1 + k)]));
        Sp = v3_add_w1(Sp, v3_of_w1(colour[2 * CLS_POLY_TERMS * (1 + k) + 1]));
      }
#endif
    I = gouraud_colour_w1(D, Sp, &s.material);
#else
    I = v3_of_w1(colour[0]);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) /* the lit shadowed lights' own colours */
      if (!((shadow >> k) & 1u)) I = v3_add_w1(I, v3_of_w1(colour[2 * (1 + k)]));
#endif
#endif
  } else
#endif
#if HAS_GOURAUD
  if (obj.shading == CLS_SHADE_GOURAUD) {
    vec3_w1 w = b;
#if HAS_SCREEN_INTERP
    if (obj.flags & CLS_OBJ_SCREEN_INTERP) {
      float4 c0 = clip[tri.v0], c1 = clip[tri.v1], c2 = clip[tri.v2];
      if (!(crosses_depth_range(c0) || crosses_depth_range(c1) || crosses_depth_range(c2))) {
        float3 ws = screen_barycentrics(frame, c0, c1, c2, (float2)((float)i + 0.5f, (float)j + 0.5f));
        w = v3_w1(ws.x, ws.y, ws.z);
      }
    }
#endif
    uint side = back ? 2 : 0;
    global const float4* l0 = vertex_lit + CLS_VERTEX_LIT_STRIDE * tri.v0 + side;
    global const float4* l1 = vertex_lit + CLS_VERTEX_LIT_STRIDE * tri.v1 + side;
    global const float4* l2 = vertex_lit + CLS_VERTEX_LIT_STRIDE * tri.v2 + side;
    vec3_w1 D = v3_blend_w1(v3_of_w1(l0[0]), v3_of_w1(l1[0]), v3_of_w1(l2[0]), w);
    vec3_w1 Sp = v3_blend_w1(v3_of_w1(l0[1]), v3_of_w1(l1[1]), v3_of_w1(l2[1]), w);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) /* the lit shadowed lights' own D_L, Sp_L */
      if (!((shadow >> k) & 1u)) {
        uint o = 4 * (1 + k);
        D = v3_add_w1(D, v3_blend_w1(v3_of_w1(l0[o]), v3_of_w1(l1[o]), v3_of_w1(l2[o]), w));
        Sp = v3_add_w1(Sp, v3_blend_w1(v3_of_w1(l0[o + 1]), v3_of_w1(l1[o + 1]), v3_of_w1(l2[o + 1]), w));
      }
#endif
    I = gouraud_colour_w1(D, Sp, &s.material);
  } else
#endif
  {
#if HAS_PHONG
    s.N = shading_normal_w1(v3_of_w1(normals[tri.v0]), v3_of_w1(normals[tri.v1]), v3_of_w1(normals[tri.v2]), b,
                            v3_of_w1(poly_normals[tri.polygon]), back);
#if HAS_BUMP
    if (bumped) s.N = back ? -bumped_N : bumped_N;
#endif
    s.V = view_vector_w1(frame, s.P);
    I = surface_colour_w1(illuminate_w1(lights, frame, &s), &s.material);
#else
    I = v3_of_w1((float4)(0.0f));
#endif
  }
#if DEPTH_CUE
  I = apply_depth_cue_w1(frame, I, view_distance_w1(frame, s.P));
#endif
  return (float3)(I.x, I.y, I.z);
}

/* tile_drawn, drawn: raster's tile record and this frame's stamp; a pixel of
 * a tile no pair fell in is background without reading its key. */
kernel void shade_pixels(CLS_SHADE_PARAMS, global const uint* tile_drawn, uint drawn) {
  uint p = get_global_id(0);
  int width = frame->width;
  if (p >= (uint)(width * frame->height)) return;
  const uint w = (uint)width;
  const bool drawn_tile = tile_drawn[CLS_TILE_INDEX(w, (uint)TILE, (p % w) / TILE, (p / w) / TILE)] == drawn;
  const ulong key = drawn_tile ? vis[p] : CLS_BACKGROUND_KEY;
#if SHADE_CLEARS_VISIBILITY
  /* ready for the next frame, no separate clear pass; background keys are
   * left alone, which spares most of the write traffic */
  if (key != CLS_BACKGROUND_KEY) vis[p] = CLS_BACKGROUND_KEY;
#endif
  float3 I;
  if (key == CLS_BACKGROUND_KEY) {
    I = frame->background.xyz;
  } else {
    int i = (int)(p % (uint)width), j = (int)(p / (uint)width);
#if HAS_SHADOWS && SHADOW_WORDS > 1
    const ulong shadow = upsample(shadow_mask[CLS_SHADOW_PLANE((uint)(width * frame->height)) + p], shadow_mask[p]);
#elif HAS_SHADOWS
    uint shadow = shadow_mask[p];
#else
    uint shadow = 0u;
#endif
    float kt = 0.0f; /* the kt texture's value: unused by an opaque pixel */
    I = shade_visible((uint)key, i, j, shadow, &kt, CLS_SHADE_INPUT_NAMES);
  }
#if SHADE_OUTPUT_LDR
  out[p] = map_encode_pixel(frame, I);
#else
  out[p] = (float4)(I, 0.0f);
#endif
}
