/* Detail polygons (SPEC §6): after raster and the shadow passes, before
 * shade. One work-item per pixel: where the visible triangle's polygon
 * carries details, the pixel's visible point — computed exactly as shade
 * computes it — is placed in the polygon's 2D frame and tested against its
 * detail triangles from the last (the later detail wins); inside one, the
 * key's triangle becomes that triangle's copy for the detail
 * (detail_types.h), and shade draws the copy with the detail's material. The
 * depth bits are kept: details never enter the depth test, so nothing can
 * depth-fight. Host twin: host/reference/details.cpp (double).
 *
 * Compiled only with HAS_DETAILS (a scene with details). */
#include "detail_types.h"

#if HAS_DETAILS

/* Contraction off: a fused a·b − c·d is not 0 at a corner, where the two
 * products are equal, so a corner would fall out of its own triangle. */
CLS_INLINE float detail_edge(float2 a, float2 b, float2 p) {
#pragma OPENCL FP_CONTRACT OFF
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

/* Inclusive of edges and corners, either winding: the reference's rule. */
CLS_INLINE bool detail_contains(ClsDetailTriangle t, float2 p) {
  float2 a = t.ab.xy, b = t.ab.zw, c = (float2)(t.cx, t.cy);
  float e0 = detail_edge(a, b, p), e1 = detail_edge(b, c, p), e2 = detail_edge(c, a, p);
  return (e0 >= 0.0f && e1 >= 0.0f && e2 >= 0.0f) || (e0 <= 0.0f && e1 <= 0.0f && e2 <= 0.0f);
}

/* The box first: four comparisons reject most points (a face's details are
 * tested from the last until one holds the point). */
CLS_INLINE bool detail_holds(global const ClsDetailTriangle* dt, float2 p) {
  const float4 box = dt->box;
  if (p.x < box.x || p.y < box.y || p.x > box.z || p.y > box.w) return false;
  return detail_contains(*dt, p);
}

/* The detail's copy of base triangle t showing at visible point P (world),
 * face f being t's polygon's; or t where no detail holds P. */
CLS_INLINE uint detail_triangle_at(uint t, float3 P, global const ClsDetailFace* face,
                                   global const ClsDetailTriangle* detail_triangles) {
  float3 q = P - face->origin.xyz;
  float2 at = (float2)(dot(q, face->axis_u.xyz), dot(q, face->axis_v.xyz));
  for (uint k = face->triangle_count; k-- > 0;) {
    global const ClsDetailTriangle* dt = detail_triangles + face->first_triangle + k;
    if (detail_holds(dt, at)) return face->first_copy + dt->slot * face->base_count + (t - face->first_base);
  }
  return t;
}

/* Eight pixels of a row per work-item, as shade_x8.cl: a group with no lane
 * on a face with details stops after reading its keys; otherwise the eight
 * visible points are computed as shade computes them, in float8 (PoCL does
 * not vectorise the float3 code across work-items: one pixel per work-item
 * cost as much as the scalar shade), then each lane on such a face is
 * tested against its details. */
kernel void detail_pixels(global ulong* vis, global const float4* positions, global const ClsTriangle* triangles,
                          global const ClsSetup* setup, constant ClsFrame* frame, global const int* polygon_face,
                          global const ClsDetailFace* faces, global const ClsDetailTriangle* detail_triangles) {
  const int W = frame->width, per_row = (W + 7) / 8;
  const int g = (int)get_global_id(0), j = g / per_row;
  if (j >= frame->height) return;
  const int i0 = (g % per_row) * 8, n = min(8, W - i0);
  const size_t p0 = (size_t)j * W + i0;
  ulong key[8];
  uint tri[8];
  int face[8], any = 0;
  for (int k = 0; k < 8; ++k) {
    key[k] = k < n ? vis[p0 + k] : CLS_BACKGROUND_KEY;
    tri[k] = key[k] == CLS_BACKGROUND_KEY ? 0u : (uint)key[k];
    face[k] = key[k] == CLS_BACKGROUND_KEY ? -1 : polygon_face[triangles[tri[k]].polygon];
    any |= face[k] >= 0;
  }
  if (!any) return;
#define DETAIL_V0(k) triangles[tri[k]].v0
#define DETAIL_V1(k) triangles[tri[k]].v1
#define DETAIL_V2(k) triangles[tri[k]].v2
#define DETAIL_SLIVER(k) ((setup[tri[k]].flags & CLS_TRI_SLIVER) != 0 ? -1 : 0)
  vec3_w8 P0 = gather3(positions, PER_LANE(uint8, DETAIL_V0)), P1 = gather3(positions, PER_LANE(uint8, DETAIL_V1)),
          P2 = gather3(positions, PER_LANE(uint8, DETAIL_V2));
  vec3_w8 o, d;
  pixel_ray_w8(frame, (float8)((float)i0) + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f),
               (float8)((float)j), &o, &d);
  vec3_w8 P = v3_blend_w8(P0, P1, P2, ray_barycentrics_w8(o, d, P0, P1, P2, PER_LANE(int8, DETAIL_SLIVER)));
  float px[8], py[8], pz[8];
  vstore8(P.x, 0, px);
  vstore8(P.y, 0, py);
  vstore8(P.z, 0, pz);
  for (int k = 0; k < n; ++k) {
    if (face[k] < 0) continue;
    const uint shown = detail_triangle_at(tri[k], (float3)(px[k], py[k], pz[k]), faces + face[k], detail_triangles);
    if (shown != tri[k]) vis[p0 + k] = (key[k] & 0xFFFFFFFF00000000UL) | (ulong)shown;
  }
#undef DETAIL_V0
#undef DETAIL_V1
#undef DETAIL_V2
#undef DETAIL_SLIVER
}

#if DETAIL_PROBES
/* Test-only (tests/opencl/details_test.cpp, never in a render program): the
 * containment test on arrays, and the records' layout as the kernel
 * compiler sees it. */
kernel void probe_detail_contains(global const ClsDetailTriangle* t, global const float2* p, global uint* out,
                                  uint count) {
  uint i = get_global_id(0);
  if (i < count) out[i] = detail_holds(t + i, p[i]) ? 1u : 0u;
}

kernel void probe_detail_layout(global uint* out) {
  if (get_global_id(0) != 0) return;
  out[0] = sizeof(ClsDetailFace);
  out[1] = sizeof(ClsDetailTriangle);
  out[2] = __builtin_offsetof(ClsDetailFace, first_triangle);
  out[3] = __builtin_offsetof(ClsDetailFace, first_copy);
  out[4] = __builtin_offsetof(ClsDetailTriangle, cx);
  out[5] = __builtin_offsetof(ClsDetailTriangle, slot);
}
#endif

#endif /* HAS_DETAILS */
