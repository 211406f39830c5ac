/* Solid textures' arithmetic, width-generic (kernels/shading_terms.h
 * explains the pattern; solid_noise.h includes this at width 1 and 8, after
 * the permutation cls_perlin). Each lane computes what the width-1 code
 * computes, by the same float expressions in the same order (selects
 * where it branched), so both widths give the same bits except where the
 * library's sin differs between float and float8 (texture_test measures
 * it). */
#include "width_begin.h"

/* p[i] of the reference's doubled table (p[i + 256] = p[i]): a gather at
 * width 8. */
#if CLS_WIDTH == 1
CLS_INLINE int_t W(perlin_hash)(int_t i) { return cls_perlin[i & 255]; }
#else
CLS_INLINE int_t W(perlin_hash)(int_t i) {
  i &= 255;
  return (int8)(cls_perlin[i.s0], cls_perlin[i.s1], cls_perlin[i.s2], cls_perlin[i.s3], cls_perlin[i.s4],
                cls_perlin[i.s5], cls_perlin[i.s6], cls_perlin[i.s7]);
}
#endif
CLS_INLINE real_t W(perlin_fade)(real_t t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); }
CLS_INLINE real_t W(perlin_lerp)(real_t t, real_t a, real_t b) { return a + t * (b - a); }
/* The reference's grad: h < 8 ? x : y, h < 4 ? y : h ∈ {12, 14} ? x : z, signs from h's low bits. */
CLS_INLINE real_t W(perlin_grad)(int_t hash, real_t x, real_t y, real_t z) {
  const int_t h = hash & 15;
  const real_t u = select(y, x, h < 8), v = select(select(z, x, (h == 12) | (h == 14)), y, h < 4);
  return select(-u, u, (h & 1) == 0) + select(-v, v, (h & 2) == 0);
}

CLS_INLINE real_t W(perlin_noise)(vec3_t p) {
  const real_t fx = floor(p.x), fy = floor(p.y), fz = floor(p.z);
  const int_t X = CONVERT_INT(fx) & 255, Y = CONVERT_INT(fy) & 255, Z = CONVERT_INT(fz) & 255;
  const real_t x = p.x - fx, y = p.y - fy, z = p.z - fz;
  const real_t u = W(perlin_fade)(x), v = W(perlin_fade)(y), w = W(perlin_fade)(z);
  const int_t A = W(perlin_hash)(X) + Y, AA = W(perlin_hash)(A) + Z, AB = W(perlin_hash)(A + 1) + Z;
  const int_t B = W(perlin_hash)(X + 1) + Y, BA = W(perlin_hash)(B) + Z, BB = W(perlin_hash)(B + 1) + Z;
  const real_t x1 = x - 1.0f, y1 = y - 1.0f, z1 = z - 1.0f;
  return W(perlin_lerp)(
      w,
      W(perlin_lerp)(v,
                     W(perlin_lerp)(u, W(perlin_grad)(W(perlin_hash)(AA), x, y, z),
                                    W(perlin_grad)(W(perlin_hash)(BA), x1, y, z)),
                     W(perlin_lerp)(u, W(perlin_grad)(W(perlin_hash)(AB), x, y1, z),
                                    W(perlin_grad)(W(perlin_hash)(BB), x1, y1, z))),
      W(perlin_lerp)(v,
                     W(perlin_lerp)(u, W(perlin_grad)(W(perlin_hash)(AA + 1), x, y, z1),
                                    W(perlin_grad)(W(perlin_hash)(BA + 1), x1, y, z1)),
                     W(perlin_lerp)(u, W(perlin_grad)(W(perlin_hash)(AB + 1), x, y1, z1),
                                    W(perlin_grad)(W(perlin_hash)(BB + 1), x1, y1, z1))));
}

/* Σ_{k<octaves} |noise(2^k·p)| / 2^k (2^k·p is exact in float). */
CLS_INLINE real_t W(perlin_turbulence)(vec3_t p, int octaves) {
  real_t sum = 0.0f;
  float scale = 1.0f;
  for (int k = 0; k < octaves; ++k) {
    sum += fabs(W(perlin_noise)(W(v3_scale)(p, (real_t)(scale)))) / scale;
    scale *= 2.0f;
  }
  return sum;
}

/* The pattern's t at p, then Od = (1 − t)·c0 + t·c1. */
CLS_INLINE real_t W(solid_pattern_t)(global const ClsSolid* s, vec3_t p) {
  const float f = s->frequency, a = s->turbulence;
  const vec3_t fp = W(v3_scale)(p, (real_t)(f));
  switch (s->pattern) {
    case CLS_PATTERN_MARBLE:
      return 0.5f * (1.0f + sin(f * p.x + a * W(perlin_turbulence)(fp, s->octaves)));
    case CLS_PATTERN_WOOD: {
      const real_t r = f * sqrt(p.x * p.x + p.z * p.z) + a * W(perlin_noise)(fp);
      return r - floor(r);
    }
    case CLS_PATTERN_NOISE:
      return 0.5f * (1.0f + W(perlin_noise)(fp));
    default:
      return clamp(W(perlin_turbulence)(fp, s->octaves), 0.0f, 1.0f);
  }
}

CLS_INLINE vec3_t W(solid_colour)(global const ClsSolid* s, vec3_t p) {
  const real_t t = W(solid_pattern_t)(s, p), it = 1.0f - t;
  const float3 c0 = s->c0.xyz, c1 = s->c1.xyz;
  return W(v3)(it * c0.x + t * c1.x, it * c0.y + t * c1.y, it * c0.z + t * c1.z);
}

#include "width_end.h"
