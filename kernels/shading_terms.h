/* The shading terms, written once for any width (SPEC §2, §3).
 *
 * Width-generic: this header is included once per width, each time after
 * `#define CLS_WIDTH 1` or `#define CLS_WIDTH 8` (kernels/lighting.cl does
 * both), as llvmpipe includes lp_rast_tri_tmp.h once per size. Every name
 * it defines goes through W(): W(power) is power_w1 at width 1 and power_w8
 * at width 8, so both instances live in one program, and a term added here
 * exists at both widths. Width 1 works on float and float3 (the vertex,
 * polygon and --no-simd pixel stages), width 8 on float8 — eight pixels per
 * work-item, one AVX register per quantity, because PoCL's implicit
 * vectoriser does not fire on float3 code and library calls (shade_x8.cl).
 *
 * The code is written in lanes: real_t (float, float8), mask_t (int, int8),
 * W(vec3) (float3, or three float8: the one type whose operations are
 * written per width). A comparison yields a mask, true being CLS_TRUE:
 * 1 for scalars and -1 (all bits) for vectors, which is what select(), &
 * and ANY()/ALL() expect at either width. Where scalar code would return
 * early, a mask says which lanes go on and select() keeps the others; the
 * exits that pay at width 8 (a whole light skipped when no lane of 8 is
 * reached) are taken with ANY(); CLS_EXITS adds the exits that pay only at
 * width 1, where a branch is cheap and skips a light's powers.
 *
 * Data access stays with the callers (a struct read at width 1, eight
 * gathered lanes at width 8: shade.cl, shade_x8.cl); what they fill is a
 * W(ClsSurface), the record the lighting reads, whose material inputs are
 * filled before the model runs so that a later stage (a texture) can
 * change them first.
 *
 * The host twin is host/reference/illumination.cpp (double), which shares
 * no code with this file; tests/opencl/lighting_test.cpp holds both widths
 * to it. Switches: see lighting.cl.
 */

#include "width_begin.h"
/* Exits that pay only at width 1 (LIGHT_CULL's cheap tests). */
#define CLS_EXITS (LIGHT_CULL && CLS_SCALAR)
/* Skips that pay only at width 8 (LIGHT_CULL: the specular power). */
#define CLS_SKIPS_W8 (LIGHT_CULL && !CLS_SCALAR)

/* --- three lanes of vectors ------------------------------------------- */

/* The one part written per width: at width 1 a float3, whose operators
 * LLVM maps to SSE within the work-item, as the scalar code always did; at
 * width 8 three float8. Both compute each component by the same
 * expression, so both widths give the same bits. */
#if CLS_WIDTH == 1
typedef float3 W(vec3);
CLS_INLINE vec3_t W(v3)(real_t x, real_t y, real_t z) { return (float3)(x, y, z); }
CLS_INLINE vec3_t W(v3_of)(float4 v) { return v.xyz; }
CLS_INLINE vec3_t W(v3_add)(vec3_t a, vec3_t b) { return a + b; }
CLS_INLINE vec3_t W(v3_sub)(vec3_t a, vec3_t b) { return a - b; }
CLS_INLINE vec3_t W(v3_mul)(vec3_t a, vec3_t b) { return a * b; }
CLS_INLINE vec3_t W(v3_scale)(vec3_t a, real_t s) { return a * s; }
CLS_INLINE vec3_t W(v3_div)(vec3_t a, real_t s) { return a / s; }
CLS_INLINE vec3_t W(v3_neg)(vec3_t a) { return -a; }
CLS_INLINE vec3_t W(v3_cross)(vec3_t a, vec3_t b) { return a.yzx * b.zxy - a.zxy * b.yzx; }
CLS_INLINE vec3_t W(v3_mad)(vec3_t a, vec3_t b, real_t s) { return a + b * s; }
CLS_INLINE vec3_t W(v3_select)(vec3_t a, vec3_t b, mask_t c) { return c ? b : a; }
CLS_INLINE vec3_t W(v3_blend)(vec3_t a, vec3_t b, vec3_t c, vec3_t w) { return w.x * a + w.y * b + w.z * c; }
#else
typedef struct {
  real_t x, y, z;
} W(vec3);

CLS_INLINE vec3_t W(v3)(real_t x, real_t y, real_t z) {
  vec3_t r;
  r.x = x;
  r.y = y;
  r.z = z;
  return r;
}
/* xyz of a float4, the same in every lane */
CLS_INLINE vec3_t W(v3_of)(float4 v) { return W(v3)((real_t)(v.x), (real_t)(v.y), (real_t)(v.z)); }
CLS_INLINE vec3_t W(v3_add)(vec3_t a, vec3_t b) { return W(v3)(a.x + b.x, a.y + b.y, a.z + b.z); }
CLS_INLINE vec3_t W(v3_sub)(vec3_t a, vec3_t b) { return W(v3)(a.x - b.x, a.y - b.y, a.z - b.z); }
CLS_INLINE vec3_t W(v3_mul)(vec3_t a, vec3_t b) { return W(v3)(a.x * b.x, a.y * b.y, a.z * b.z); }
CLS_INLINE vec3_t W(v3_scale)(vec3_t a, real_t s) { return W(v3)(a.x * s, a.y * s, a.z * s); }
CLS_INLINE vec3_t W(v3_div)(vec3_t a, real_t s) { return W(v3)(a.x / s, a.y / s, a.z / s); }
CLS_INLINE vec3_t W(v3_neg)(vec3_t a) { return W(v3)(-a.x, -a.y, -a.z); }
CLS_INLINE vec3_t W(v3_cross)(vec3_t a, vec3_t b) {
  return W(v3)(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* a + b·s */
CLS_INLINE vec3_t W(v3_mad)(vec3_t a, vec3_t b, real_t s) { return W(v3)(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
/* b where c, else a */
CLS_INLINE vec3_t W(v3_select)(vec3_t a, vec3_t b, mask_t c) {
  return W(v3)(select(a.x, b.x, c), select(a.y, b.y, c), select(a.z, b.z, c));
}
/* w0·a + w1·b + w2·c */
CLS_INLINE vec3_t W(v3_blend)(vec3_t a, vec3_t b, vec3_t c, vec3_t w) {
  return W(v3)(w.x * a.x + w.y * b.x + w.z * c.x, w.x * a.y + w.y * b.y + w.z * c.y,
               w.x * a.z + w.y * b.z + w.z * c.z);
}
#endif
CLS_INLINE real_t W(v3_dot)(vec3_t a, vec3_t b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/* a/|a|; a zero vector gives NaN (callers test it first) */
CLS_INLINE vec3_t W(v3_normalize)(vec3_t a) { return W(v3_div)(a, sqrt(W(v3_dot)(a, a))); }
CLS_INLINE real_t W(v3_max)(vec3_t a) { return fmax(fmax(a.x, a.y), a.z); }

/* --- x^n --------------------------------------------------------------- */

/* log2 x for a normal x > 0: x = 2^e·m with m in [√½, √2), then
 * log2 m = (2/ln 2)·atanh(t), t = (m-1)/(m+1), |t| ≤ 0.172, four odd terms:
 * truncation below 4e-8. */
CLS_INLINE real_t W(poly_log2)(real_t x) {
  int_t bits = AS_INT(x);
  int_t e = ((bits >> 23) & 0xff) - 127;
  real_t m = AS_REAL((bits & 0x007fffff) | 0x3f800000); /* [1, 2) */
  mask_t high = m > 1.41421356f;
  m = select(m, 0.5f * m, high);
  e = select(e, e + 1, high);
  real_t t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  real_t series = t * (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f))));
  return CONVERT_REAL(e) + 2.88539008f * series; /* 2/ln 2 */
}

/* 2^y for y ≤ 127 (x^n with x ≤ 1 needs y ≤ 0): y = i + f with f in
 * [-½, ½], 2^f by its Taylor series to degree 7 (truncation below 3e-9),
 * 2^i put into the exponent bits; 0 below -126, where 2^y is no longer a
 * normal float. */
CLS_INLINE real_t W(poly_exp2)(real_t y) {
  real_t yc = fmin(fmax(y, -126.0f), 127.0f);
  real_t i = rint(yc), f = (yc - i) * 0.693147181f; /* f·ln 2 */
  real_t p = 1.0f + f * (1.0f + f * (0.5f + f * (1.0f / 6.0f + f * (1.0f / 24.0f + f * (1.0f / 120.0f +
             f * (1.0f / 720.0f + f * (1.0f / 5040.0f)))))));
  return select(p * AS_REAL((CONVERT_INT(i) + 127) << 23), (real_t)(0.0f), y < -126.0f);
}

/* x^n for x in [0, 1], n ≥ 0, with x^0 = 1 (also 0^0) as SPEC §2 says.
 * At width 1 the two special cases branch: R·V ≤ 0 is common at vertices
 * and polygons, and computing the polynomials there anyway made those
 * stages 30% slower (armadillo 1080p, Gouraud and flat). */
CLS_INLINE real_t W(power)(real_t x, real_t n) {
  if (CLS_SCALAR && ALL(n == 0.0f)) return (real_t)(1.0f);
  if (CLS_SCALAR && !ANY(x > 0.0f)) return (real_t)(0.0f);
#if POW_METHOD == POW_POLY
  real_t r = W(poly_exp2)(n * W(poly_log2)(fmax(x, FLT_MIN)));
#elif POW_METHOD == POW_SQUARING
  /* lanes with an integer n < 2^16 by binary exponentiation over the bits of
   * n, lowest first (the loop runs over the bits of the largest): about
   * log2 n squarings, relative error about n·2^-24 (each squaring doubles
   * the relative error of what it squares); the others by the polynomials */
  mask_t squared = (n < CLS_SQUARING_LIMIT) & (n == rint(n));
  uint_t e = CONVERT_UINT(select((real_t)(0.0f), n, squared));
  real_t r = (real_t)(1.0f), b = x;
  for (;;) {
    r = select(r, r * b, (e & 1u) != 0u);
    e >>= 1;
    if (!ANY(e != 0u)) break;
    b *= b;
  }
  if (!ALL(squared)) r = select(W(poly_exp2)(n * W(poly_log2)(fmax(x, FLT_MIN))), r, squared);
#elif POW_METHOD == POW_BUILTIN
  real_t r = pow(x, n);
#elif POW_METHOD == POW_POWR
  real_t r = powr(x, n);
#elif POW_METHOD == POW_NATIVE
  real_t r = native_powr(x, n);
#else
  real_t r = exp2(n * log2(fmax(x, FLT_MIN)));
#endif
  r = select((real_t)(0.0f), r, x > 0.0f);
  return select(r, (real_t)(1.0f), n == 0.0f);
}

/* --- the surface record ---------------------------------------------- */

/* What the shading model reads of the material, filled from ClsMaterial
 * before the model runs (a texture lookup may overwrite Od first). */
typedef struct {
  vec3_t Od, Os;               /* diffuse and specular colours */
  real_t ka, kd, ks, n;        /* ambient, diffuse, specular coefficients; specular exponent */
  mask_t blinn;                /* specular model: CLS_TRUE for Blinn, 0 for Phong */
} W(ClsMaterialInputs);

/* The point being shaded, as the lighting sees it (pbrt's SurfaceInteraction).
 * Fields of later features (object-space position, uv and its screen
 * derivatives, Pu and Pv, layer, shadow counts) go here beside these. */
typedef struct {
  vec3_t P;                       /* world-space position */
  vec3_t N;                       /* unit normal, toward the viewer's side for back faces of two-sided objects */
  vec3_t V;                       /* unit vector toward the eye */
  W(ClsMaterialInputs) material;
#if HAS_SHADOWS
  W(cls_shadow) shadow;           /* bit k: in shadow for the k-th shadowed light (S_L = 0), SPEC §7 */
#endif
} W(ClsSurface);

/* --- the illumination equation --------------------------------------- */

/* Light-source attenuation: fatt = min(1, 1/(c1 + c2·d + c3·d²)), 1 where
 * the denominator is not positive. */
CLS_INLINE real_t W(attenuation)(float4 c, real_t d) {
  real_t den = c.x + d * (c.y + d * c.z);
  return select((real_t)(1.0f), fmin(1.0f, 1.0f / den), den > 0.0f);
}

/* Warn's spotlight cut: inside the cone and the flaps. */
CLS_INLINE mask_t W(spot_inside)(global const ClsLight* light, uint flags, vec3_t P, real_t cos_gamma) {
  mask_t inside = (mask_t)(CLS_TRUE);
  if (flags & CLS_LF_CUTOFF) inside = cos_gamma >= light->cos_cutoff;
  if (flags & CLS_LF_FLAPS) {
    float4 lo = light->flap_lo, hi = light->flap_hi;
    inside &= (P.x >= lo.x) & (P.x <= hi.x) & (P.y >= lo.y) & (P.y <= hi.y) & (P.z >= lo.z) & (P.z <= hi.z);
  }
  return inside;
}

/* The spot's cheap tests, before its power (LIGHT_CULL): its factor is 0
 * outside the cone or the flaps, and behind the reflector when p > 0 (0^p = 0). */
CLS_INLINE mask_t W(spot_reaches)(global const ClsLight* light, uint flags, vec3_t P, real_t cos_gamma) {
  mask_t inside = W(spot_inside)(light, flags, P, cos_gamma);
  if (light->exponent > 0.0f) inside &= cos_gamma > 0.0f;
  return inside;
}

#if HAS_LIGHT_THRESHOLD
/* The approximate skip: with N·L ≤ 1 and spec ≤ 1, a light adds at most
 * bound·max(Ip)·(kd·max(Od) + ks·max(Os)) to any channel of I, where bound
 * is fatt times the spot factor or a bound of it. material_bound is the
 * last factor (material_threshold_bound). */
CLS_INLINE mask_t W(above_threshold)(real_t bound, global const ClsLight* light, real_t material_bound) {
  float4 Ip = light->intensity;
  return bound * (fmax(fmax(Ip.x, Ip.y), Ip.z) * material_bound) >= LIGHT_THRESHOLD;
}
/* A bound of the spot factor max(cos γ, 0)^p before its power: cos γ for p ≥ 1, else 1. */
CLS_INLINE real_t W(spot_bound)(global const ClsLight* light, real_t cos_gamma) {
  return light->exponent >= 1.0f ? fmax(cos_gamma, 0.0f) : (real_t)(1.0f);
}
CLS_INLINE real_t W(material_threshold_bound)(const W(ClsMaterialInputs)* m) {
  return m->kd * W(v3_max)(m->Od) + m->ks * W(v3_max)(m->Os);
}
#endif

/* Phong: (R·V)^n with R = 2N(N·L) - L. `used`: the lanes whose value is
 * added (the others add 0·spec, exactly +0). With LIGHT_CULL at width 8,
 * when no used lane has R·V > 0 (x^n is 0 there, n ≠ 0) the power is
 * skipped: the same sums bit for bit (LightCullTwin), fewer powers
 * (docs/performance.md, "Shading throughput"). */
CLS_INLINE real_t W(phong_specular)(vec3_t N, vec3_t L, vec3_t V, real_t NoL, real_t n, mask_t used) {
  vec3_t R = W(v3_sub)(W(v3_scale)(N, 2.0f * NoL), L);
  real_t RoV = fmax(W(v3_dot)(R, V), 0.0f);
  if (CLS_SKIPS_W8 && !ANY(used & ((RoV > 0.0f) | (n == 0.0f)))) return (real_t)(0.0f);
  return W(power)(RoV, n);
}

/* Blinn: (N·H)^n with H = (L+V)/|L+V|; 0 when L = -V. */
CLS_INLINE real_t W(blinn_specular)(vec3_t N, vec3_t L, vec3_t V, real_t n) {
  vec3_t H = W(v3_add)(L, V);
  real_t len2 = W(v3_dot)(H, H);
  mask_t defined = len2 > 0.0f;
  real_t spec = W(power)(fmax(W(v3_dot)(N, H) / sqrt(select((real_t)(1.0f), len2, defined)), 0.0f), n);
  return select((real_t)(0.0f), spec, defined);
}

/* What one evaluation of the equation sums: I = Od ⊙ D + Os ⊙ S, with
 * D = Ia·ka + Σ spot·fatt·Ip·kd·(N·L) and S = Σ spot·fatt·Ip·ks·spec. */
typedef struct {
  vec3_t D, S;
} W(LightSum);

/* The running sums: float, or double with DOUBLE_ACCUMULATION (each term is
 * a float product Ip·(k·x) of two floats, exact in double, then one double
 * rounding per addition). */
#if DOUBLE_ACCUMULATION
typedef struct {
  acc_real_t x, y, z;
} W(acc3);
/* a + b·s */
CLS_INLINE W(acc3) W(acc_mad)(W(acc3) a, vec3_t b, real_t s) {
  acc_real_t k = CONVERT_ACC(s);
  a.x = a.x + CONVERT_ACC(b.x) * k;
  a.y = a.y + CONVERT_ACC(b.y) * k;
  a.z = a.z + CONVERT_ACC(b.z) * k;
  return a;
}
CLS_INLINE W(acc3) W(acc_ambient)(float4 Ia, real_t ka) {
  acc_real_t k = CONVERT_ACC(ka);
  W(acc3) r;
  r.x = (double)Ia.x * k;
  r.y = (double)Ia.y * k;
  r.z = (double)Ia.z * k;
  return r;
}
CLS_INLINE W(acc3) W(acc_zero)(void) {
  W(acc3) r;
  r.x = r.y = r.z = (acc_real_t)(0.0);
  return r;
}
CLS_INLINE vec3_t W(acc_result)(W(acc3) a) { return W(v3)(CONVERT_REAL(a.x), CONVERT_REAL(a.y), CONVERT_REAL(a.z)); }
#else
typedef vec3_t W(acc3);
CLS_INLINE W(acc3) W(acc_mad)(W(acc3) a, vec3_t b, real_t s) { return W(v3_mad)(a, b, s); }
CLS_INLINE W(acc3) W(acc_ambient)(float4 Ia, real_t ka) { return W(v3_scale)(W(v3_of)(Ia), ka); }
CLS_INLINE W(acc3) W(acc_zero)(void) { return W(v3_of)((float4)(0.0f)); }
CLS_INLINE vec3_t W(acc_result)(W(acc3) a) { return a; }
#endif

typedef struct {
  W(acc3) D, S;
} W(LightAcc);

/* One light's diffuse and specular contribution at the surface. kind and
 * flags are compile-time constants in a specialised kernel, so the unused
 * branches vanish. With LIGHT_CULL the cheap tests that can make a lane's
 * contribution zero (d = 0, N·L ≤ 0, cone, flaps, behind a spot with p > 0,
 * the threshold) come first: at width 1 each exits; at width 8 only spots
 * that may leave part of the scene dark (CLS_LF_CULL) exit when no lane of
 * 8 is reached — their cone, flaps and back often leave all 8 dark. For the
 * other lights the exit cost more than it saved in every scene measured at
 * width 8 (a branch splits the unrolled lights into blocks the compiler
 * schedules apart: docs/performance.md, "Skipping work"), so they stay branch-free, and a
 * lane that is not reached adds exactly +0. Every value is computed by the
 * same expression with or without LIGHT_CULL, so the results are the same
 * bit for bit (tests/opencl/lighting_test.cpp LightCullTwin). material_bound:
 * material_threshold_bound (used only with HAS_LIGHT_THRESHOLD). */
CLS_INLINE void W(accumulate_light)(W(LightAcc)* acc, global const ClsLight* light, uint kind, uint flags,
                                    const W(ClsSurface)* s, real_t material_bound) {
  const W(ClsMaterialInputs)* m = &s->material;
  vec3_t L;
  real_t weight = (real_t)(1.0f), d = (real_t)(0.0f), cos_gamma = (real_t)(0.0f);
  mask_t reaches = (mask_t)(CLS_TRUE);
#if HAS_SHADOWS
  /* S_L (SPEC §7): nothing where the point is in this light's shadow; a
   * light whose shadow covers every lane is skipped at either width (the
   * lanes would add exactly +0) */
  if (flags & CLS_LF_SHADOW) {
#if SHADOW_WORDS > 1
    reaches = CONVERT_INT((s->shadow >> (uint)CLS_LIGHT_SHADOW_BIT(flags)) & 1ul) == 0;
#else
    reaches = AS_INT((s->shadow >> (uint)CLS_LIGHT_SHADOW_BIT(flags)) & 1u) == 0;
#endif
    if (!ANY(reaches)) return;
  }
#endif
  if (kind == CLS_LIGHT_DIRECTIONAL) {
    L = W(v3_neg)(W(v3_of)(light->direction));
  } else {
    vec3_t to_light = W(v3_sub)(W(v3_of)(light->position), s->P);
    real_t d2 = W(v3_dot)(to_light, to_light);
    reaches &= d2 > 0.0f; /* a light at the shaded point contributes nothing */
    if (CLS_EXITS && !ANY(reaches)) return;
    d = sqrt(select((real_t)(1.0f), d2, reaches));
    L = W(v3_scale)(to_light, 1.0f / d);
  }
  real_t NoL = W(v3_dot)(s->N, L);
  reaches &= NoL > 0.0f; /* Lambert's max(N·L, 0); spec is 0 there too */
  if (CLS_EXITS && !ANY(reaches)) return;
  if (kind == CLS_LIGHT_SPOT) cos_gamma = -W(v3_dot)(L, W(v3_of)(light->direction));
#if CLS_WIDTH == 1
  const bool cull = LIGHT_CULL && kind == CLS_LIGHT_SPOT; /* every spot's tests exit at width 1 */
#else
  const bool cull = LIGHT_CULL && kind == CLS_LIGHT_SPOT && (flags & CLS_LF_CULL);
#endif
  if (cull) {
    reaches &= W(spot_reaches)(light, flags, s->P, cos_gamma);
    if (!ANY(reaches)) return;
  }
  if (kind != CLS_LIGHT_DIRECTIONAL) {
    if (flags & CLS_LF_ATTENUATION) weight = W(attenuation)(light->attenuation, d);
    if (kind == CLS_LIGHT_SPOT) { /* Warn: max(-L·L', 0)^p, cut by cone and flaps */
#if HAS_LIGHT_THRESHOLD
      reaches &= W(above_threshold)(weight * W(spot_bound)(light, cos_gamma), light, material_bound);
#if LIGHT_CULL
      if (!ANY(reaches)) return;
#endif
#endif
      real_t spot = W(power)(fmax(cos_gamma, 0.0f), (real_t)(light->exponent));
      if (!cull) spot = select((real_t)(0.0f), spot, W(spot_inside)(light, flags, s->P, cos_gamma));
      weight *= spot;
    }
  }
  if (CLS_EXITS && ALL(weight == 0.0f)) return;
#if HAS_LIGHT_THRESHOLD
  reaches &= W(above_threshold)(weight, light, material_bound);
#if LIGHT_CULL
  if (!ANY(reaches)) return;
#endif
#endif
  vec3_t Ip = W(v3_scale)(W(v3_of)(light->intensity), select((real_t)(0.0f), weight, reaches));
  acc->D = W(acc_mad)(acc->D, Ip, m->kd * NoL);
#if HAS_SPECULAR
  real_t spec;
#if HAS_PHONG_SPEC && HAS_BLINN_SPEC
  /* width 1 computes one of the two, width 8 both and selects per lane */
  spec = m->blinn ? W(blinn_specular)(s->N, L, s->V, m->n) : W(phong_specular)(s->N, L, s->V, NoL, m->n, reaches);
#elif HAS_BLINN_SPEC
  spec = W(blinn_specular)(s->N, L, s->V, m->n);
#else
  spec = W(phong_specular)(s->N, L, s->V, NoL, m->n, reaches);
#endif
  acc->S = W(acc_mad)(acc->S, Ip, m->ks * spec);
#endif
}

/* The sum over the scene's lights. Specialised: one call per light with its
 * kind and flags as constants (FOR_EACH_LIGHT and LIGHT_KIND_i / LIGHT_FLAGS_i
 * come from the host). Generic: a loop reading them from the light records. */
CLS_INLINE W(LightSum) W(illuminate)(global const ClsLight* lights, constant ClsFrame* frame, const W(ClsSurface)* s) {
  W(LightAcc) acc;
  acc.D = W(acc_ambient)(frame->ambient, s->material.ka);
  acc.S = W(acc_zero)();
#if HAS_LIGHT_THRESHOLD
  const real_t mb = W(material_threshold_bound)(&s->material);
#else
  const real_t mb = (real_t)(0.0f);
#endif
#if SPECIALISED_LIGHTS
#define CLS_ACCUMULATE(i) W(accumulate_light)(&acc, &lights[i], LIGHT_KIND_##i, LIGHT_FLAGS_##i, s, mb);
  FOR_EACH_LIGHT(CLS_ACCUMULATE)
#undef CLS_ACCUMULATE
#else
  for (uint i = 0; i < frame->num_lights; ++i) W(accumulate_light)(&acc, &lights[i], lights[i].kind, lights[i].flags, s, mb);
#endif
  W(LightSum) r;
  r.D = W(acc_result)(acc.D);
  r.S = W(acc_result)(acc.S);
  return r;
}

#if HAS_SHADOWS
/* One shadowed light's own terms (the one with mask bit `bit`), as if lit,
 * without the ambient term: Gouraud's D_L, Sp_L at a vertex and flat's
 * colour per light (SPEC §3), which the pixel's S_L then multiplies. */
CLS_INLINE W(LightSum) W(illuminate_shadowed)(global const ClsLight* lights, constant ClsFrame* frame,
                                              const W(ClsSurface)* in, uint bit) {
  W(ClsSurface) s = *in;
  s.shadow = (W(cls_shadow))(0u);
  W(LightAcc) acc;
  acc.D = W(acc_zero)();
  acc.S = W(acc_zero)();
#if HAS_LIGHT_THRESHOLD
  const real_t mb = W(material_threshold_bound)(&s.material);
#else
  const real_t mb = (real_t)(0.0f);
#endif
#define CLS_IS_SHADOWED(f) (((f) & CLS_LF_SHADOW) && CLS_LIGHT_SHADOW_BIT(f) == bit)
#if SPECIALISED_LIGHTS
#define CLS_ACCUMULATE(i) \
  if (CLS_IS_SHADOWED(LIGHT_FLAGS_##i)) W(accumulate_light)(&acc, &lights[i], LIGHT_KIND_##i, LIGHT_FLAGS_##i, &s, mb);
  FOR_EACH_LIGHT(CLS_ACCUMULATE)
#undef CLS_ACCUMULATE
#else
  for (uint i = 0; i < frame->num_lights; ++i)
    if (CLS_IS_SHADOWED(lights[i].flags)) W(accumulate_light)(&acc, &lights[i], lights[i].kind, lights[i].flags, &s, mb);
#endif
#undef CLS_IS_SHADOWED
  W(LightSum) r;
  r.D = W(acc_result)(acc.D);
  r.S = W(acc_result)(acc.S);
  return r;
}
#endif

/* I = Od ⊙ D + Os ⊙ S: Phong per pixel, flat per polygon. */
CLS_INLINE vec3_t W(surface_colour)(W(LightSum) sum, const W(ClsMaterialInputs)* m) {
  return W(v3_add)(W(v3_mul)(m->Od, sum.D), W(v3_mul)(m->Os, sum.S));
}

/* Gouraud: D and Sp = Os ⊙ S lit at the vertices, interpolated, then
 * I = Od ⊙ D + Sp at the pixel. */
CLS_INLINE vec3_t W(gouraud_colour)(vec3_t D, vec3_t Sp, const W(ClsMaterialInputs)* m) {
  return W(v3_add)(W(v3_mul)(m->Od, D), Sp);
}

/* --- the geometry around the point ----------------------------------- */

/* V at P: toward the eye, or the constant direction of an orthographic camera. */
CLS_INLINE vec3_t W(view_vector)(constant ClsFrame* frame, vec3_t P) {
#if ORTHOGRAPHIC
  return W(v3_of)(frame->ortho_view);
#else
  return W(v3_normalize)(W(v3_sub)(W(v3_of)(frame->eye), P));
#endif
}

/* The ray through pixel (i, j), o + t·d. */
CLS_INLINE void W(pixel_ray)(constant ClsFrame* frame, real_t fi, real_t fj, vec3_t* o, vec3_t* d) {
#if ORTHOGRAPHIC
  *o = W(v3_add)(W(v3_add)(W(v3_of)(frame->ray_origin), W(v3_scale)(W(v3_of)(frame->ray_dx), fi)),
                 W(v3_scale)(W(v3_of)(frame->ray_dy), fj));
  *d = W(v3_of)(frame->ray_dir);
#else
  *o = W(v3_of)(frame->ray_origin);
  *d = W(v3_add)(W(v3_add)(W(v3_of)(frame->ray_dir), W(v3_scale)(W(v3_of)(frame->ray_dx), fi)),
                 W(v3_scale)(W(v3_of)(frame->ray_dy), fj));
#endif
}

/* A sliver's plane is not resolved in float: its normal's error grows like
 * ε·L/h (L its longest edge, h its height), so the ray/plane point can land
 * far off the triangle. Where h/L is below about CLS_SLIVER_RATIO
 * (clshade_types.h) the point is taken on the longest edge instead, the one
 * nearest the ray: within h of the true point. The test compares the largest
 * component of the edge cross product (L·h, within √3) with L², which cannot
 * overflow where the coordinates' squares do not. Setup decides it once per
 * triangle (CLS_TRI_SLIVER); shade reads the flag. */
CLS_INLINE mask_t W(is_sliver)(vec3_t P0, vec3_t P1, vec3_t P2) {
  vec3_t e1 = W(v3_sub)(P1, P0), e2 = W(v3_sub)(P2, P0), e3 = W(v3_sub)(P2, P1), n = W(v3_cross)(e1, e2);
  real_t longest = fmax(W(v3_dot)(e1, e1), fmax(W(v3_dot)(e2, e2), W(v3_dot)(e3, e3)));
  return fmax(fmax(fabs(n.x), fabs(n.y)), fabs(n.z)) < CLS_SLIVER_RATIO * longest;
}

/* Barycentrics of the point of the longest edge of P0 P1 P2 nearest the ray. */
CLS_INLINE vec3_t W(edge_barycentrics)(vec3_t o, vec3_t d, vec3_t P0, vec3_t P1, vec3_t P2) {
  vec3_t e1 = W(v3_sub)(P1, P0), e2 = W(v3_sub)(P2, P0), e3 = W(v3_sub)(P2, P1);
  real_t l1 = W(v3_dot)(e1, e1), l2 = W(v3_dot)(e2, e2), l3 = W(v3_dot)(e3, e3);
  mask_t on1 = (l1 >= l2) & (l1 >= l3);                /* P0 → P1 */
  mask_t on2 = (on1 == 0) & (l2 >= l3);                /* P0 → P2 */
  mask_t on3 = (on1 == 0) & (on2 == 0);                /* P1 → P2 */
  vec3_t A = W(v3_select)(P0, P1, on3);
  vec3_t u = W(v3_select)(W(v3_select)(e3, e2, on2), e1, on1);
  /* the point A + t·u nearest the ray: t minimises |w⊥ + t·u⊥|², with ⊥ the
   * parts across the ray (better conditioned than a·c − b² when the ray
   * nearly follows the edge) */
  vec3_t dn = W(v3_normalize)(d);
  vec3_t w = W(v3_sub)(A, o);
  vec3_t u_across = W(v3_mad)(u, dn, -W(v3_dot)(u, dn)), w_across = W(v3_mad)(w, dn, -W(v3_dot)(w, dn));
  real_t den = W(v3_dot)(u_across, u_across);
  mask_t parallel = !(den > 0.0f);
  real_t t = select(-W(v3_dot)(u_across, w_across) / select(den, (real_t)(1.0f), parallel), (real_t)(0.5f), parallel);
  t = clamp(t, 0.0f, 1.0f);
  real_t zero = (real_t)(0.0f), one_t = 1.0f - t;
  return W(v3)(select(one_t, zero, on3), select(select(zero, one_t, on3), t, on1), select(zero, t, on1 == 0));
}

/* Barycentrics (b0, b1, b2) as (x, y, z) of the point where the ray o + t·d
 * meets the plane of P0 P1 P2 (Möller–Trumbore without the inside test);
 * (⅓, ⅓, ⅓) for a ray in the plane (edge-on: any point); where `sliver`
 * (W(is_sliver), CLS_TRI_SLIVER) from the longest edge instead (above). */
CLS_INLINE vec3_t W(ray_barycentrics)(vec3_t o, vec3_t d, vec3_t P0, vec3_t P1, vec3_t P2, mask_t sliver) {
  vec3_t e1 = W(v3_sub)(P1, P0), e2 = W(v3_sub)(P2, P0);
  vec3_t pv = W(v3_cross)(d, e2);
  real_t det = W(v3_dot)(e1, pv);
  mask_t edge_on = det == 0.0f;
  real_t inv = 1.0f / select(det, (real_t)(1.0f), edge_on);
  vec3_t tv = W(v3_sub)(o, P0);
  real_t b1 = select(W(v3_dot)(tv, pv) * inv, (real_t)(1.0f / 3.0f), edge_on);
  real_t b2 = select(W(v3_dot)(d, W(v3_cross)(tv, e1)) * inv, (real_t)(1.0f / 3.0f), edge_on);
  vec3_t bary = W(v3)(1.0f - b1 - b2, b1, b2);
  if (ANY(sliver)) bary = W(v3_select)(bary, W(edge_barycentrics)(o, d, P0, P1, P2), sliver);
  return bary;
}

/* Lanes whose interpolated normal is zero, where W(shading_normal) takes the
 * face normal: a caller that gathers the face normals per lane (shade_x8.cl)
 * does so only when one lane needs them. */
CLS_INLINE mask_t W(normal_degenerate)(vec3_t N0, vec3_t N1, vec3_t N2, vec3_t b) {
  vec3_t n = W(v3_blend)(N0, N1, N2, b);
  return !(W(v3_dot)(n, n) > 0.0f);
}

/* Phong's normal: the vertex normals interpolated and normalised; a zero
 * interpolated normal falls back to the face normal (SPEC §4); -N on back
 * faces. */
CLS_INLINE vec3_t W(shading_normal)(vec3_t N0, vec3_t N1, vec3_t N2, vec3_t b, vec3_t face, mask_t back) {
  vec3_t n = W(v3_blend)(N0, N1, N2, b);
  real_t len2 = W(v3_dot)(n, n);
  mask_t valid = len2 > 0.0f;
  vec3_t N = W(v3_select)(face, W(v3_div)(n, sqrt(select((real_t)(1.0f), len2, valid))), valid);
  return W(v3_select)(N, W(v3_neg)(N), back);
}

/* --- after the equation ---------------------------------------------- */

/* The distance depth cueing uses: (P - eye)·forward. */
CLS_INLINE real_t W(view_distance)(constant ClsFrame* frame, vec3_t P) {
  return W(v3_dot)(W(v3_sub)(P, W(v3_of)(frame->eye)), W(v3_of)(frame->forward));
}

/* Depth cueing: I' = s·I + (1 - s)·Idc, s from the front/back planes. */
CLS_INLINE real_t W(depth_cue_factor)(float4 cue, real_t dist) {
  real_t between = cue.z + (dist - cue.x) * (cue.w - cue.z) / (cue.y - cue.x);
  return select(select(between, (real_t)(cue.w), dist >= cue.y), (real_t)(cue.z), dist <= cue.x);
}

CLS_INLINE vec3_t W(apply_depth_cue)(constant ClsFrame* frame, vec3_t I, real_t dist) {
  real_t s = W(depth_cue_factor)(frame->cue, dist);
  return W(v3_add)(W(v3_scale)(I, s), W(v3_scale)(W(v3_of)(frame->cue_color), 1.0f - s));
}

/* The sRGB curve on [0, 1], v^(1/2.4) by the polynomials above: the
 * library's exp2/log2 made shade 16% slower on encoding_srgb at 1080p
 * (8-wide), for no 8-bit value that differs in the twin test. */
CLS_INLINE real_t W(srgb_encode)(real_t v) {
  real_t curve = 1.055f * W(poly_exp2)(W(poly_log2)(fmax(v, FLT_MIN)) * (1.0f / 2.4f)) - 0.055f;
  return select(curve, 12.92f * v, v <= 0.0031308f);
}

/* round(255·v), half up as the host does */
CLS_INLINE uint_t W(quantise)(real_t v) { return CONVERT_UINT(v * 255.0f + 0.5f); }

/* SPEC §2 output mapping per pixel (clamp or scale_pixel; scale_image comes
 * with frame->output_scale), then the encoding and 8 bits: RGBA8 packed with
 * R in the low byte, alpha 255. Host twin: host/image/image.cpp
 * apply_mapping + encode_8bit. */
CLS_INLINE uint_t W(map_encode)(constant ClsFrame* frame, vec3_t I) {
#if MAPPING == CLS_MAP_SCALE_PIXEL
  real_t peak = W(v3_max)(I);
  I = W(v3_div)(I, select((real_t)(1.0f), peak, peak > 1.0f));
#elif MAPPING == CLS_MAP_SCALE_IMAGE
  I = W(v3_scale)(I, (real_t)(frame->output_scale));
#endif
  I = W(v3)(clamp(I.x, 0.0f, 1.0f), clamp(I.y, 0.0f, 1.0f), clamp(I.z, 0.0f, 1.0f));
#if ENCODING == CLS_ENC_SRGB
  I = W(v3)(W(srgb_encode)(I.x), W(srgb_encode)(I.y), W(srgb_encode)(I.z));
#endif
  return W(quantise)(I.x) | (W(quantise)(I.y) << 8) | (W(quantise)(I.z) << 16) | (uint_t)(0xff000000u);
}

#undef CLS_EXITS
#undef CLS_SKIPS_W8
#include "width_end.h"
