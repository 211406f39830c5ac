/* The texturing stage's arithmetic, width-generic (kernels/shading_terms.h
 * explains the pattern; surface_textures.h includes this at width 1 and 8):
 * the computed mappings (SPEC §5) with a polynomial atan2, their Jacobians,
 * λ, the wrap modes on texel indices, the bilinear footprint and
 * trilinear's choice of levels. Width 1 serves texture_coords.h and
 * texture_sampling.h (shade.cl, shade_visible, the lanes shade_x8 takes one
 * by one), width 8 texture_stage_x8.h (shade_x8's groups whose textured
 * lanes share one object). Texel fetches stay with the callers: a fetch is
 * a gather at either width.
 *
 * Host twins: host/geometry/uv_mapping.h (the mappings, in double),
 * reftex's LOD and sampler; tests/opencl/texture_test.cpp (the mappings,
 * λ, the samplers) and texture_lanes_test.cpp (atan2 against std::atan2,
 * both widths against each other).
 */
#include "width_begin.h"

/* Two lanes of coordinates: (u, v) or their change. */
typedef struct {
  real_t x, y;
} W(vec2);

CLS_INLINE W(vec2) W(v2)(real_t x, real_t y) {
  W(vec2) r;
  r.x = x;
  r.y = y;
  return r;
}

/* atan a for a in [0, 1]: Abramowitz & Stegun 4.4.49, |error| ≤ 2e-8 rad
 * in exact arithmetic; float's rounding brings the whole atan2 to a few
 * 1e-7 rad (texture_lanes_test measures it). PoCL's atan2 and asin are
 * library calls, 38 of the textured armadillo's 138 ms. */
CLS_INLINE real_t W(atan_unit)(real_t a) {
  const real_t a2 = a * a;
  return a * (1.0f + a2 * (-0.3333314528f + a2 * (0.1999355085f + a2 * (-0.1420889944f + a2 * (0.1065626393f +
                     a2 * (-0.0752896400f + a2 * (0.0429096138f + a2 * (-0.0161657367f + a2 * 0.0028662257f))))))));
}

/* atan2(y, x) with IEEE's signs: the octant folded onto [0, 1], then
 * π/2 − r where |y| > |x|, π − r where x is negative (−0 too, so
 * atan2(±0, −0) = ±π as the library gives), the sign of y. NaN stays NaN. */
CLS_INLINE real_t W(poly_atan2)(real_t y, real_t x) {
  const real_t ax = fabs(x), ay = fabs(y), hi = fmax(ax, ay), lo = fmin(ax, ay);
  real_t r = W(atan_unit)(select((real_t)(0.0f), lo / hi, hi > 0.0f));
  r = select(r, 1.57079632679489662f - r, ay > ax);
  r = select(r, 3.14159265358979324f - r, signbit(x));
  r += 0.0f * (x + y); /* NaN in, NaN out (fmax and fmin drop a NaN) */
  return copysign(r, y);
}

#ifndef TEX_MAPPINGS
#define TEX_MAPPINGS 15
#endif
#define TEX_USES_MAPPING(m) ((TEX_MAPPINGS >> (m)) & 1)

/* SPEC §5's computed mappings at object-space p, before scale_uv and
 * offset; lo, hi the object's box. Spherical v is ½ + asin(q.y/r)/π formed
 * as ½ + atan2(q.y, ρ)/π (ρ the distance from the axis): the same angle,
 * and no loss where asin's slope is infinite, at the poles. */
CLS_INLINE W(vec2) W(computed_uv)(uint mapping, int axis, vec3_t p, float3 lo, float3 hi) {
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  const float3 ext = hi - lo, mid = 0.5f * (lo + hi);
  const real_t qx = p.x - mid.x, qy = p.y - mid.y, qz = p.z - mid.z;
  const real_t v_up = (p.y - lo.y) / ext.y;
  if (mapping == CLS_UVMAP_PLANAR) {
    if (axis == CLS_AXIS_Y) return W(v2)((p.x - lo.x) / ext.x, (hi.z - p.z) / ext.z);
    if (axis == CLS_AXIS_X) return W(v2)((hi.z - p.z) / ext.z, v_up);
    return W(v2)((p.x - lo.x) / ext.x, v_up);
  }
  const real_t u = 0.5f + W(poly_atan2)(qx, qz) * (1.0f / 6.28318530717958648f);
  if (mapping == CLS_UVMAP_CYLINDRICAL) return W(v2)(u, v_up);
  const real_t rho = sqrt(qx * qx + qz * qz);
  return W(v2)(u, 0.5f + W(poly_atan2)(qy, rho) * (1.0f / 3.14159265358979324f));
}

/* J(p)·dp: the computed mapping's change along the object-space vector dp,
 * before scale_uv; *infinite set in lanes where J is (on the axis). */
CLS_INLINE W(vec2) W(computed_uv_change)(uint mapping, int axis, vec3_t p, float3 lo, float3 hi, vec3_t dp,
                                         mask_t* infinite) {
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  const float3 ext = hi - lo, mid = 0.5f * (lo + hi);
  const real_t qx = p.x - mid.x, qy = p.y - mid.y, qz = p.z - mid.z;
  const real_t dv_up = dp.y / ext.y;
  if (mapping == CLS_UVMAP_PLANAR) {
    if (axis == CLS_AXIS_Y) return W(v2)(dp.x / ext.x, -dp.z / ext.z);
    if (axis == CLS_AXIS_X) return W(v2)(-dp.z / ext.z, dv_up);
    return W(v2)(dp.x / ext.x, dv_up);
  }
  const real_t rho2 = qx * qx + qz * qz; /* distance² from the axis */
  *infinite |= !(rho2 > 0.0f);
  const real_t du = (qz * dp.x - qx * dp.z) / (6.28318530717958648f * rho2);
  if (mapping == CLS_UVMAP_CYLINDRICAL) return W(v2)(du, dv_up);
  /* v = ½ + asin(q.y/r)/π: dv = (r²·dq.y − q.y·(q·dq)) / (π·ρ·r²) */
  const real_t r2 = rho2 + qy * qy, q_dp = qx * dp.x + qy * dp.y + qz * dp.z;
  return W(v2)(du, (r2 * dp.y - qy * q_dp) / (3.14159265358979324f * sqrt(rho2) * r2));
}

/* The computed mapping's change from p to p + dp, before scale_uv, formed
 * without either end's (u, v): their difference in float keeps only
 * ulp(v) of it (1.2e-4 texels at v ≈ 0.9 on 2048 texels), as much as a
 * long thin area footprint's width. u: the angle from (q.z, q.x) to
 * (q'.z, q'.x) as atan2 of their cross and dot products (within ±½: across
 * the atan2 seam the short way); spherical v: the same in the (ρ, q.y)
 * plane, with ρ' − ρ = (ρ'² − ρ²)/(ρ' + ρ). The cross products come from dp
 * itself, so the error is ε relative to |dp|, not to |q|. */
CLS_INLINE W(vec2) W(computed_uv_delta)(uint mapping, int axis, vec3_t p, float3 lo, float3 hi, vec3_t dp) {
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  const float3 ext = hi - lo, mid = 0.5f * (lo + hi);
  if (mapping == CLS_UVMAP_PLANAR) { /* linear: the change is J·dp */
    if (axis == CLS_AXIS_Y) return W(v2)(dp.x / ext.x, -dp.z / ext.z);
    if (axis == CLS_AXIS_X) return W(v2)(-dp.z / ext.z, dp.y / ext.y);
    return W(v2)(dp.x / ext.x, dp.y / ext.y);
  }
  const real_t qx = p.x - mid.x, qy = p.y - mid.y, qz = p.z - mid.z;
  const real_t qx1 = qx + dp.x, qz1 = qz + dp.z;
  const real_t du = W(poly_atan2)(qz * dp.x - qx * dp.z, qz * qz1 + qx * qx1) * (1.0f / 6.28318530717958648f);
  if (mapping == CLS_UVMAP_CYLINDRICAL) return W(v2)(du, dp.y / ext.y);
  const real_t rho = sqrt(qx * qx + qz * qz), rho1 = sqrt(qx1 * qx1 + qz1 * qz1), rho_sum = rho + rho1;
  const real_t drho = select((real_t)(0.0f),
                             (2.0f * (qx * dp.x + qz * dp.z) + dp.x * dp.x + dp.z * dp.z) / rho_sum, rho_sum > 0.0f);
  const real_t qy1 = qy + dp.y;
  return W(v2)(du, W(poly_atan2)(rho * dp.y - qy * drho, rho * rho1 + qy * qy1) * (1.0f / 3.14159265358979324f));
}

/* λ = log2 ρ, ρ = max(√(s_x² + t_x²), √(s_y² + t_y²)) in level-0 texels
 * (size: its width and height); +∞ where they are not finite. log2 ρ =
 * ½·log2 ρ² by shading_terms.h's polynomial (4e-8) for a normal ρ², the
 * library's log2 otherwise (0, denormals: λ → −∞ or very negative). */
CLS_INLINE real_t W(tex_lambda)(W(vec2) uv_dx, W(vec2) uv_dy, float2 size) {
  const real_t sxx = uv_dx.x * size.x, sxy = uv_dx.y * size.y, syx = uv_dy.x * size.x, syy = uv_dy.y * size.y;
  const real_t rho2 = fmax(sxx * sxx + sxy * sxy, syx * syx + syy * syy);
  real_t r = 0.5f * W(poly_log2)(fmax(rho2, FLT_MIN));
  const mask_t tiny = !(rho2 >= FLT_MIN);
  if (ANY(tiny)) r = select(r, 0.5f * log2(rho2), tiny);
  return select(r, (real_t)(INFINITY), !isfinite(rho2));
}

/* An integer index i (held in a float, any size) brought into [0, n − 1]
 * (n per lane: each lane's level): repeat floor-mod n, clamp, mirror
 * (k = i mod 2n; k < n ? k : 2n − 1 − k). Exact for every finite i
 * (i is integer-valued: a floor); fmod on every fetch made a textured
 * frame 2× slower. */
CLS_INLINE int_t W(tex_wrap)(real_t i, int_t n, uint wrap) {
#ifdef TEX_WRAP_ONLY
  wrap = TEX_WRAP_ONLY;
#endif
  if (TEX_USES_WRAP(CLS_WRAP_CLAMP) && wrap == CLS_WRAP_CLAMP) return CONVERT_INT(clamp(i, (real_t)(0.0f), CONVERT_REAL(n - 1)));
  const int mirror = TEX_USES_WRAP(CLS_WRAP_MIRROR) && wrap == CLS_WRAP_MIRROR;
  const int_t period = mirror ? 2 * n : n;
  const real_t fperiod = CONVERT_REAL(period);
  /* within one period either side (bilinear's neighbours, the last
   * levels' few texels): one addition; farther, below 2^24, an integer
   * remainder (a division per lane at width 8); beyond that, fmod */
  const mask_t inside = i >= 0.0f && i < fperiod, near = i >= -fperiod && i < 2.0f * fperiod;
  const int_t kn = CONVERT_INT(select((real_t)(0.0f), i, near));
  int_t k = select(kn, select(kn - period, kn + period, kn < 0), !inside);
  if (!ALL(near)) {
    const mask_t small = fabs(i) < 16777216.0f;
    int_t r = CONVERT_INT(select((real_t)(0.0f), i, small)) % period;
    r = select(r, r + period, r < 0);
    if (!ALL(near | small)) {
      real_t f = fmod(select((real_t)(0.0f), i, !small), fperiod);
      f = select(f, f + fperiod, f < 0.0f);
      r = select(r, min(CONVERT_INT(f), period - 1), !small);
    }
    k = select(r, k, near);
  }
  return mirror ? select(k, 2 * n - 1 - k, k >= n) : k;
}

/* A texel coordinate at least one period of the wrap (repeat: W, mirror:
 * 2W) from 0 moved by whole periods to within one (fmod is exact, and keeps
 * the sign): the same texels and weights, with the digits a huge coordinate
 * would lose in s − ½. Smaller ones stay as they are (adding a period to a
 * small negative s would round it). */
CLS_INLINE real_t W(tex_period_shift)(real_t x, int_t n, uint wrap) {
#ifdef TEX_WRAP_ONLY
  wrap = TEX_WRAP_ONLY;
#endif
  if (wrap == CLS_WRAP_CLAMP) return x;
  const real_t period = (wrap == CLS_WRAP_MIRROR ? 2.0f : 1.0f) * CONVERT_REAL(n);
  const mask_t far = fabs(x) >= period;
  if (ANY(far)) x = select(x, fmod(x, period), far); /* rare: a branch, not a select */
  return x;
}

/* The four texels around (s − ½, t − ½) of a level of size (w, h), and
 * their weights (OpenGL's rule). */
typedef struct {
  int_t i0, i1, r0, r1;
  real_t a, b; /* weights of i1 and r1 */
} W(Bilinear);

CLS_INLINE W(Bilinear) W(tex_bilinear_footprint)(int_t w, int_t h, real_t s, real_t t, uint wrap) {
  s = W(tex_period_shift)(select((real_t)(0.0f), s, isfinite(s)), w, wrap);
  t = W(tex_period_shift)(select((real_t)(0.0f), t, isfinite(t)), h, wrap);
  const real_t x = s - 0.5f, y = t - 0.5f, fx = floor(x), fy = floor(y);
  W(Bilinear) f;
  f.a = x - fx;
  f.b = y - fy;
  f.i0 = W(tex_wrap)(fx, w, wrap);
  f.i1 = W(tex_wrap)(fx + 1.0f, w, wrap);
  f.r0 = W(tex_wrap)(fy, h, wrap);
  f.r1 = W(tex_wrap)(fy + 1.0f, h, wrap);
  return f;
}

/* Trilinear's levels for λ over levels 0 … L: λ ≤ 0 level 0 alone, λ ≥ L
 * level L alone, else ⌊λ⌋ and ⌊λ⌋ + 1 blended by λ − ⌊λ⌋ (*f; `blend`
 * the lanes that blend). A NaN λ is +∞, as the reference has it. */
CLS_INLINE int_t W(tex_trilinear_level)(real_t lambda, int L, real_t* f, mask_t* blend) {
  lambda = select(lambda, (real_t)(INFINITY), isnan(lambda));
  const real_t k = floor(clamp(lambda, 0.0f, (float)L));
  *blend = lambda > 0.0f && lambda < (float)L;
  *f = select((real_t)(0.0f), lambda - k, *blend);
  return CONVERT_INT(k);
}

#include "width_end.h"
