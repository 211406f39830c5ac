/* Probe kernels, written once for any width (the pattern: shading_terms.h):
 * each runs one shading term on arrays of inputs, CLS_WIDTH samples per
 * work-item (samples base … base + CLS_WIDTH - 1, base = CLS_WIDTH·id), so
 * tests/opencl/lighting_test.cpp can hold power_w1 and power_w8 alike to
 * the host's double twin. The lane I/O (probe_load3_w1, ...) is probes.cl's. */
#include "width_begin.h"

/* The illumination equation at given points: D and S as illuminate sums them. */
kernel void W(probe_illuminate)(global const float4* P, global const float4* N, global const float4* V,
                                global const uint* material, global const ClsMaterial* materials,
                                global const ClsLight* lights, constant ClsFrame* frame, global float4* D,
                                global float4* S, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  W(ClsSurface) s;
  s.P = W(probe_load3)(P, base, count, 1, 0);
  s.N = W(probe_load3)(N, base, count, 1, 0);
  s.V = W(probe_load3)(V, base, count, 1, 0);
  s.material = W(probe_material)(materials, material, base, count);
  W(LightSum) sum = W(illuminate)(lights, frame, &s);
  W(probe_store3)(D, base, count, sum.D);
  W(probe_store3)(S, base, count, sum.S);
}

kernel void W(probe_power)(global const float* x, global const float* n, global float* out, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  W(probe_store)(out, base, count, W(power)(W(probe_load)(x, base, count), W(probe_load)(n, base, count)));
}

kernel void W(probe_depth_cue)(global const float4* I, global const float* dist, constant ClsFrame* frame,
                               global float4* out, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  W(probe_store3)(out, base, count,
                  W(apply_depth_cue)(frame, W(probe_load3)(I, base, count, 1, 0), W(probe_load)(dist, base, count)));
}

/* RGBA8 packed, R in the low byte */
kernel void W(probe_map_encode)(global const float4* I, constant ClsFrame* frame, global uint* out, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  W(probe_store_uint)(out, base, count, W(map_encode)(frame, W(probe_load3)(I, base, count, 1, 0)));
}

/* Barycentrics of a ray against a triangle, sliver or not (as setup decides
 * it): P0 P1 P2 o d packed per case. */
kernel void W(probe_barycentrics)(global const float4* data, global float4* out, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  vec3_t P0 = W(probe_load3)(data, base, count, 5, 0), P1 = W(probe_load3)(data, base, count, 5, 1),
         P2 = W(probe_load3)(data, base, count, 5, 2), o = W(probe_load3)(data, base, count, 5, 3),
         d = W(probe_load3)(data, base, count, 5, 4);
  W(probe_store3)(out, base, count, W(ray_barycentrics)(o, d, P0, P1, P2, W(is_sliver)(P0, P1, P2)));
}

/* Phong's normal as shade_x8.cl forms it: the face normal read only when
 * normal_degenerate says some lane needs it. data per case: N0 N1 N2 b face,
 * back (x ≠ 0: a back face). */
kernel void W(probe_shading_normal)(global const float4* data, global float4* out, uint count) {
  const uint base = CLS_WIDTH * get_global_id(0);
  if (base >= count) return;
  vec3_t N0 = W(probe_load3)(data, base, count, 6, 0), N1 = W(probe_load3)(data, base, count, 6, 1),
         N2 = W(probe_load3)(data, base, count, 6, 2), b = W(probe_load3)(data, base, count, 6, 3);
  vec3_t face = ANY(W(normal_degenerate)(N0, N1, N2, b)) ? W(probe_load3)(data, base, count, 6, 4) : N0;
  mask_t back = W(probe_load3)(data, base, count, 6, 5).x != 0.0f;
  W(probe_store3)(out, base, count, W(shading_normal)(N0, N1, N2, b, face, back));
}

#include "width_end.h"
