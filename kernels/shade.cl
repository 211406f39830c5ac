/* Per-pixel shading of the visible surface (SPEC §2, §3): one work-item per
 * pixel, each visible pixel shaded once.
 *
 * The visibility key gives the triangle; the pixel's ray is intersected with
 * the triangle's plane, which yields the perspective-correct barycentrics of
 * its original vertices directly (no dependence on clipping or snapping).
 * Then: flat looks up its polygon's colour, Gouraud interpolates D and Sp,
 * Phong interpolates position and normal and evaluates the equation. Depth
 * cueing follows at the visible point's distance, then the output mapping
 * when the frame goes straight to 8 bits.
 *
 * The pixel's visibility key is reset to background once read (unless
 * SHADE_CLEARS_VISIBILITY is 0), so frames after the first need no clear pass.
 *
 * Switches: HAS_FLAT, HAS_GOURAUD, HAS_PHONG, HAS_SCREEN_INTERP, DEPTH_CUE,
 * SHADE_OUTPUT_LDR (write mapped, encoded RGBA8; else linear float4), MAPPING,
 * ENCODING.
 */

/* Shade's 14 arguments, written once for shade_pixels and shade_pixels_x8
 * (the host sets them by position: keep the order). The output is RGBA8
 * with SHADE_OUTPUT_LDR, else linear float4. */
#define CLS_SHADE_INPUTS                                                                                          \
  global const float4 *positions, global const float4 *normals, global const float4 *clip,                      \
      global const ClsTriangle *triangles, global const ClsObject *objects, global const ClsMaterial *materials, \
      global const ClsLight *lights, constant ClsFrame *frame, global const float4 *poly_colour,                 \
      global const float4 *poly_normals, global const float4 *vertex_lit, global const ClsSetup *setup
#define CLS_SHADE_INPUT_NAMES \
  positions, normals, clip, triangles, objects, materials, lights, frame, poly_colour, poly_normals, vertex_lit, setup
#if SHADE_OUTPUT_LDR
#define CLS_SHADE_OUTPUT global uchar4* out
#else
#define CLS_SHADE_OUTPUT global float4* out
#endif
#define CLS_SHADE_PARAMS global ulong *vis, CLS_SHADE_INPUTS, CLS_SHADE_OUTPUT

/* Barycentrics (b0, b1, b2) of the point where the ray o + t·d meets the
 * plane of P0 P1 P2 (Möller–Trumbore without the inside test). */
CLS_INLINE float3 ray_barycentrics(float3 o, float3 d, float3 P0, float3 P1, float3 P2) {
  float3 e1 = P1 - P0, e2 = P2 - P0;
  float3 pv = cross(d, e2);
  float det = dot(e1, pv);
  if (det == 0.0f) return (float3)(1.0f / 3.0f); /* ray in the plane: edge-on, any point */
  float inv = 1.0f / det;
  float3 tv = o - P0;
  float b1 = dot(tv, pv) * inv;
  float3 qv = cross(tv, e1);
  float b2 = dot(d, qv) * inv;
  return (float3)(1.0f - b1 - b2, b1, b2);
}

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

CLS_INLINE bool crosses_depth_range(float4 c) { return c.z < -c.w || c.z > c.w; }
#endif

CLS_INLINE float3 shade_visible(uint t, int i, int j, CLS_SHADE_INPUTS) {
  ClsTriangle tri = triangles[t];
  ClsObject obj = objects[tri.object];
  global const ClsMaterial* m = &materials[obj.material];
  bool back = (setup[t].flags & CLS_TRI_BACK) != 0;
  float3 P0 = positions[tri.v0].xyz, P1 = positions[tri.v1].xyz, P2 = positions[tri.v2].xyz;
  float fi = (float)i, fj = (float)j;
#if ORTHOGRAPHIC
  float3 o = frame->ray_origin.xyz + fi * frame->ray_dx.xyz + fj * frame->ray_dy.xyz;
  float3 d = frame->ray_dir.xyz;
#else
  float3 o = frame->ray_origin.xyz;
  float3 d = frame->ray_dir.xyz + fi * frame->ray_dx.xyz + fj * frame->ray_dy.xyz;
#endif
  float3 b = ray_barycentrics(o, d, P0, P1, P2);
  float3 P = b.x * P0 + b.y * P1 + b.z * P2;
  float3 I;
#if HAS_FLAT
  if (obj.shading == CLS_SHADE_FLAT) {
    I = poly_colour[2 * tri.polygon + (back ? 1 : 0)].xyz;
  } else
#endif
#if HAS_GOURAUD
  if (obj.shading == CLS_SHADE_GOURAUD) {
    float3 w = b;
#if HAS_SCREEN_INTERP
    if (obj.flags & CLS_OBJ_SCREEN_INTERP) {
      float4 c0 = clip[tri.v0], c1 = clip[tri.v1], c2 = clip[tri.v2];
      if (!(crosses_depth_range(c0) || crosses_depth_range(c1) || crosses_depth_range(c2)))
        w = screen_barycentrics(frame, c0, c1, c2, (float2)(fi + 0.5f, fj + 0.5f));
    }
#endif
    uint side = back ? 2 : 0;
    float3 D = w.x * vertex_lit[4 * tri.v0 + side].xyz + w.y * vertex_lit[4 * tri.v1 + side].xyz +
               w.z * vertex_lit[4 * tri.v2 + side].xyz;
    float3 Sp = w.x * vertex_lit[4 * tri.v0 + side + 1].xyz + w.y * vertex_lit[4 * tri.v1 + side + 1].xyz +
                w.z * vertex_lit[4 * tri.v2 + side + 1].xyz;
    I = m->Od.xyz * D + Sp;
  } else
#endif
  {
#if HAS_PHONG
    float3 n = b.x * normals[tri.v0].xyz + b.y * normals[tri.v1].xyz + b.z * normals[tri.v2].xyz;
    float len2 = dot(n, n);
    float3 N = len2 > 0.0f ? n * rsqrt(len2) : poly_normals[tri.polygon].xyz; /* SPEC §4 fallback */
    if (back) N = -N;
    I = surface_colour(illuminate(lights, frame, P, N, view_vector(frame, P), m), m);
#else
    I = (float3)(0.0f);
#endif
  }
#if DEPTH_CUE
  I = apply_depth_cue(frame, I, dot(P - frame->eye.xyz, frame->forward.xyz));
#endif
  return I;
}

kernel void shade_pixels(CLS_SHADE_PARAMS) {
  uint p = get_global_id(0);
  int width = frame->width;
  if (p >= (uint)(width * frame->height)) return;
  ulong key = vis[p];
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
    I = shade_visible((uint)key, i, j, CLS_SHADE_INPUT_NAMES);
  }
#if SHADE_OUTPUT_LDR
  out[p] = map_encode_pixel(frame, I);
#else
  out[p] = (float4)(I, 0.0f);
#endif
}
