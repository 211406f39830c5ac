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

kernel void detail_pixels(global ulong* vis, global const float4* positions, global const ClsTriangle* triangles,
                          global const ClsSetup* setup, constant ClsFrame* frame, global const int* polygon_face,
                          global const ClsDetailFace* faces, global const ClsDetailTriangle* detail_triangles) {
  uint p = get_global_id(0);
  int width = frame->width;
  if (p >= (uint)(width * frame->height)) return;
  ulong key = vis[p];
  if (key == CLS_BACKGROUND_KEY) return;
  uint t = (uint)key;
  ClsTriangle tri = triangles[t];
  int f = polygon_face[tri.polygon];
  if (f < 0) return;
  ClsDetailFace face = faces[f];
  vec3_w1 P0 = v3_of_w1(positions[tri.v0]), P1 = v3_of_w1(positions[tri.v1]), P2 = v3_of_w1(positions[tri.v2]);
  vec3_w1 o, d;
  pixel_ray_w1(frame, (float)(p % (uint)width), (float)(p / (uint)width), &o, &d);
  vec3_w1 b = ray_barycentrics_w1(o, d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
  float3 q = v3_blend_w1(P0, P1, P2, b) - face.origin.xyz;
  float2 at = (float2)(dot(q, face.axis_u.xyz), dot(q, face.axis_v.xyz));
  for (uint k = face.triangle_count; k-- > 0;) {
    ClsDetailTriangle dt = detail_triangles[face.first_triangle + k];
    if (detail_contains(dt, at)) {
      uint copy = face.first_copy + dt.slot * face.base_count + (t - face.first_base);
      vis[p] = (key & 0xFFFFFFFF00000000UL) | (ulong)copy;
      return;
    }
  }
}

#if DETAIL_PROBES
/* Test-only (tests/opencl/details_test.cpp, never in a render program): the
 * containment test on arrays, and the records' layout as the kernel
 * compiler sees it. */
kernel void probe_detail_contains(global const ClsDetailTriangle* t, global const float2* p, global uint* out,
                                  uint count) {
  uint i = get_global_id(0);
  if (i < count) out[i] = detail_contains(t[i], p[i]) ? 1u : 0u;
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
