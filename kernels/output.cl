/* Output stage for frames that need the whole image first: scale_image finds
 * the largest channel value (background included) with a two-level max
 * reduction, then maps and encodes every pixel (map_encode_pixel, as shade
 * does when it writes 8 bits itself). Host twin: host/image/image.cpp
 * apply_mapping + encode_8bit. */
/* map_encode_w1 (shading_terms.h) as the uchar4 an 8-bit image holds:
 * R in the low byte. */
CLS_INLINE uchar4 map_encode_pixel(constant ClsFrame* frame, float3 I) {
  return as_uchar4(map_encode_w1(frame, v3_w1(I.x, I.y, I.z)));
}

#ifndef REDUCE_WG
#define REDUCE_WG 64
#endif

kernel void image_max(global const float4* hdr, uint count, global float* partial) {
  local float scratch[REDUCE_WG];
  uint lid = get_local_id(0), group = get_group_id(0);
  uint stride = get_global_size(0);
  float m = 0.0f;
  for (uint p = get_global_id(0); p < count; p += stride) {
    float4 v = hdr[p];
    m = fmax(m, fmax(v.x, fmax(v.y, v.z)));
  }
  scratch[lid] = m;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint s = REDUCE_WG / 2; s > 0; s >>= 1) {
    if (lid < s) scratch[lid] = fmax(scratch[lid], scratch[lid + s]);
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  if (lid == 0) partial[group] = scratch[0];
}

kernel void map_encode(global const float4* hdr, constant ClsFrame* frame, global uchar4* out, uint count) {
  uint p = get_global_id(0);
  if (p < count) out[p] = map_encode_pixel(frame, hdr[p].xyz);
}
