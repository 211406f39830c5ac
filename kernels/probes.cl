/* Probe kernels: each runs one kernel-side function on arrays of inputs, so
 * tests/opencl/lighting_test.cpp can compare it with its host twin on thousands of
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

#if SHADE_SIMD
/* The 8-wide twins (kernels/shade_x8.cl): samples 8g … 8g+7 per work-item;
 * count is a multiple of 8. */
CLS_INLINE rvec3 probe_load8(global const float4* a, uint base) {
  uint8 idx = (uint8)(base) + (uint8)(0, 1, 2, 3, 4, 5, 6, 7);
  return gather3(a, idx);
}

kernel void probe_illuminate_x8(global const float4* P, global const float4* N, global const float4* V,
                                global const uint* material, global const ClsMaterial* materials,
                                global const ClsLight* lights, constant ClsFrame* frame, global float4* D,
                                global float4* S, uint count) {
  uint base = 8 * get_global_id(0);
  if (base >= count) return;
  uint8 mat = vload8(0, material + base);
  global const ClsMaterial* mm[8] = {materials + mat.s0, materials + mat.s1, materials + mat.s2, materials + mat.s3,
                                     materials + mat.s4, materials + mat.s5, materials + mat.s6, materials + mat.s7};
  MatX8 m;
  m.ka = PER_LANE(real, KA); m.kd = PER_LANE(real, KD); m.ks = PER_LANE(real, KS); m.n = PER_LANE(real, NE);
  m.blinn = PER_LANE(int8, BLINN);
  m.Od = gather3((global const float4*)materials + 0, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
  m.Os = gather3((global const float4*)materials + 1, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
  LightSumX8 s = illuminate_x8(lights, frame, probe_load8(P, base), probe_load8(N, base), probe_load8(V, base), &m);
  float dx[8], dy[8], dz[8], sx[8], sy[8], sz[8];
  vstore8(s.D.x, 0, dx); vstore8(s.D.y, 0, dy); vstore8(s.D.z, 0, dz);
  vstore8(s.S.x, 0, sx); vstore8(s.S.y, 0, sy); vstore8(s.S.z, 0, sz);
  for (int k = 0; k < 8; ++k) {
    D[base + k] = (float4)(dx[k], dy[k], dz[k], 0.0f);
    S[base + k] = (float4)(sx[k], sy[k], sz[k], 0.0f);
  }
}

kernel void probe_power_x8(global const float* x, global const float* n, global float* out, uint count) {
  uint base = 8 * get_global_id(0);
  if (base < count) vstore8(power_x8(vload8(0, x + base), vload8(0, n + base)), 0, out + base);
}

kernel void probe_map_encode_x8(global const float4* I, constant ClsFrame* frame, global uint* out, uint count) {
  uint base = 8 * get_global_id(0);
  if (base < count) vstore8(map_encode_x8(frame, probe_load8(I, base)), 0, out + base);
}
#endif
