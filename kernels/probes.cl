/* Probe kernels: each runs one kernel-side function on arrays of inputs, so
 * tests/test_kernels.cpp can compare it with its host twin on thousands of
 * random cases. Built only by the tests (render programs leave this file out). */

/* The illumination equation at given points: D and S as lighting.cl sums them. */
kernel void probe_illuminate(global const float4* P, global const float4* N, global const float4* V,
                             global const uint* material, global const ClsMaterial* materials,
                             global const ClsLight* lights, constant ClsFrame* frame, global float4* D,
                             global float4* S, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  global const ClsMaterial* m = &materials[material[k]];
  LightSum s = illuminate(lights, frame, P[k].xyz, N[k].xyz, V[k].xyz, m);
  D[k] = (float4)(s.D, 0.0f);
  S[k] = (float4)(s.S, 0.0f);
}

kernel void probe_power(global const float* x, global const float* n, global float* out, uint count) {
  uint k = get_global_id(0);
  if (k < count) out[k] = power(x[k], n[k]);
}

kernel void probe_depth_cue(global const float4* I, global const float* dist, constant ClsFrame* frame,
                            global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k < count) out[k] = (float4)(apply_depth_cue(frame, I[k].xyz, dist[k]), 0.0f);
}

kernel void probe_map_encode(global const float4* I, constant ClsFrame* frame, global uchar4* out, uint count) {
  uint k = get_global_id(0);
  if (k < count) out[k] = map_encode_pixel(frame, I[k].xyz);
}

/* Barycentrics of a ray against a triangle: P0 P1 P2 o d packed per case. */
kernel void probe_barycentrics(global const float4* data, global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  global const float4* c = data + 5 * k;
  out[k] = (float4)(ray_barycentrics(c[3].xyz, c[4].xyz, c[0].xyz, c[1].xyz, c[2].xyz), 0.0f);
}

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
