/* SPEC §2 output mapping and 8-bit encoding, as kernels/output.cl does it:
 * clamp or scale_pixel per pixel, scale_image by a factor from the image
 * maximum (image_max.comp), then the sRGB curve if asked, then round(255·v)
 * half up. The result is stored to an RGBA8 target as k/255, which GL's
 * conversion turns back into k exactly. */
float srgb_encode(float v) {
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

vec4 map_encode(vec3 I, float image_scale) {
#if MAPPING == MAP_SCALE_PIXEL
  float peak = max(I.x, max(I.y, I.z));
  if (peak > 1.0) I = I / peak;
#elif MAPPING == MAP_SCALE_IMAGE
  I = I * image_scale;
#endif
  I = clamp(I, 0.0, 1.0);
#if ENCODING == ENC_SRGB
  I = vec3(srgb_encode(I.x), srgb_encode(I.y), srgb_encode(I.z));
#endif
  return vec4(floor(I * 255.0 + 0.5) / 255.0, 1.0);
}
