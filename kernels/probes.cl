/* Probe kernels: each runs one kernel-side term on arrays of inputs, so
 * tests/opencl/lighting_test.cpp can compare it with its host twin on
 * thousands of random cases, at width 1 (probe_power_w1, ...) and width 8
 * (probe_power_w8, ...) from the one source, probe_terms.h. Built only by
 * the tests (render programs leave this file out). */

/* Lane I/O at width 1: sample base. Arrays of float4 hold one sample per
 * `stride` float4s, this one at `offset`. */
CLS_INLINE vec3_w1 probe_load3_w1(global const float4* a, uint base, uint count, uint stride, uint offset) {
  return v3_of_w1(a[base * stride + offset]);
}
CLS_INLINE float probe_load_w1(global const float* a, uint base, uint count) { return a[base]; }
CLS_INLINE ClsMaterialInputs_w1 probe_material_w1(global const ClsMaterial* materials, global const uint* material,
                                                  uint base, uint count) {
  return material_inputs_w1(materials + material[base]);
}
CLS_INLINE void probe_store3_w1(global float4* a, uint base, uint count, vec3_w1 v) { a[base] = float4_of_w1(v); }
CLS_INLINE void probe_store_w1(global float* a, uint base, uint count, float v) { a[base] = v; }
CLS_INLINE void probe_store_uint_w1(global uint* a, uint base, uint count, uint v) { a[base] = v; }

/* Lane I/O at width 8: samples base … base + 7; past count, lanes repeat
 * the last sample and are not stored. */
CLS_INLINE uint8 probe_lanes(uint base, uint count) {
  return min((uint8)(base) + (uint8)(0, 1, 2, 3, 4, 5, 6, 7), (uint8)(count - 1));
}
CLS_INLINE vec3_w8 probe_load3_w8(global const float4* a, uint base, uint count, uint stride, uint offset) {
  return gather3(a, probe_lanes(base, count) * stride + offset);
}
CLS_INLINE float8 probe_load_w8(global const float* a, uint base, uint count) {
  uint8 idx = probe_lanes(base, count);
  return (float8)(a[idx.s0], a[idx.s1], a[idx.s2], a[idx.s3], a[idx.s4], a[idx.s5], a[idx.s6], a[idx.s7]);
}
CLS_INLINE ClsMaterialInputs_w8 probe_material_w8(global const ClsMaterial* materials, global const uint* material,
                                                  uint base, uint count) {
  uint8 idx = probe_lanes(base, count);
  uint8 mat = (uint8)(material[idx.s0], material[idx.s1], material[idx.s2], material[idx.s3], material[idx.s4],
                      material[idx.s5], material[idx.s6], material[idx.s7]);
  return material_inputs_w8(materials, mat);
}
CLS_INLINE void probe_store3_w8(global float4* a, uint base, uint count, vec3_w8 v) {
  float x[8], y[8], z[8];
  vstore8(v.x, 0, x);
  vstore8(v.y, 0, y);
  vstore8(v.z, 0, z);
  for (uint k = 0; k < 8 && base + k < count; ++k) a[base + k] = (float4)(x[k], y[k], z[k], 0.0f);
}
CLS_INLINE void probe_store_w8(global float* a, uint base, uint count, float8 v) {
  float x[8];
  vstore8(v, 0, x);
  for (uint k = 0; k < 8 && base + k < count; ++k) a[base + k] = x[k];
}
CLS_INLINE void probe_store_uint_w8(global uint* a, uint base, uint count, uint8 v) {
  uint x[8];
  vstore8(v, 0, x);
  for (uint k = 0; k < 8 && base + k < count; ++k) a[base + k] = x[k];
}

#define CLS_WIDTH 1
#include "probe_terms.h"
#define CLS_WIDTH 8
#include "probe_terms.h"

/* Layout check: sizes and offsets as the kernel compiler sees them. */
kernel void probe_layout(global uint* out) {
  out[0] = sizeof(ClsLight);
  out[1] = sizeof(ClsMaterial);
  out[2] = sizeof(ClsObject);
  out[3] = sizeof(ClsTriangle);
  out[4] = sizeof(ClsFrame);
  out[5] = sizeof(ClsSetup);
  out[6] = __builtin_offsetof(ClsLight, exponent);
  out[7] = __builtin_offsetof(ClsFrame, width);
  out[8] = __builtin_offsetof(ClsFrame, output_scale);
  out[9] = __builtin_offsetof(ClsMaterial, specular);
  out[10] = __builtin_offsetof(ClsSetup, z0);
}
