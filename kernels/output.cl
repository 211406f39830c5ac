/* Output stage for frames that need the whole image first: scale_image finds
 * the largest channel value (background included) with a two-level max
 * reduction, then maps and encodes every pixel (shade.cl's map_encode_pixel).
 * Host twin: host/image/image.cpp apply_mapping + encode_8bit. */
CLS_INLINE float srgb_encode(float v) {
  return v <= 0.0031308f ? 12.92f * v : 1.055f * exp2(log2(v) * (1.0f / 2.4f)) - 0.055f;
}

/* SPEC §2 output mapping per pixel (clamp or scale_pixel; scale_image comes
 * with frame->output_scale), then the encoding and round(255·v). */
CLS_INLINE uchar4 map_encode_pixel(constant ClsFrame* frame, float3 I) {
#if MAPPING == CLS_MAP_SCALE_PIXEL
  float peak = fmax(I.x, fmax(I.y, I.z));
  if (peak > 1.0f) I = I / peak;
#elif MAPPING == CLS_MAP_SCALE_IMAGE
  I = I * frame->output_scale;
#endif
  I = clamp(I, 0.0f, 1.0f);
#if ENCODING == CLS_ENC_SRGB
  I = (float3)(srgb_encode(I.x), srgb_encode(I.y), srgb_encode(I.z));
#endif
  uint3 q = convert_uint3(I * 255.0f + 0.5f); /* round half up, as the host does */
  return (uchar4)((uchar)q.x, (uchar)q.y, (uchar)q.z, 255);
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
