/* The solid textures' object-space point p (SPEC §6), width-generic
 * (solid_noise.h's pattern: included at width 1 and 8 by
 * surface_textures.h; kernels/width_begin.h).
 *
 * Why not p = to_object · P with P the float ray/plane point: seen within a
 * few degrees of edge-on, P lies ~½ε·|P − eye|/|cos θ| from the exact point
 * along the ray (the float ray's direction and o − P0 round to ε·|P − eye|
 * across the ray, the plane turns that into 1/|cos θ| along it), and marble
 * at f = 8 changes by up to 90 per object unit there: 5 values of the
 * bench's 1080p marble were 2 levels off. Here the ray is the frame's exact
 * one (each constant its float plus the float of what that dropped,
 * ClsFrame's *_lo), the hit on the plane of the triangle's float corners
 * is found in double, and world → object uses inverse(M) the same way
 * (ClsObjectSpace::to_object_lo): what is left is the corners' own rounding
 * (ulp/2 of the world coordinates, ÷ |cos θ| along the ray) and p's final
 * rounding to float. It costs the bench's marble frame about 8 ms of CPU
 * time in 48 (docs/performance.md); taking it only where |cos θ| < ¼ saved
 * 1.5 of those 8 (within the noise) and left the float point's ~10/|cos θ|
 * ulps elsewhere, so it runs at every solid-textured pixel. Slivers
 * (W(is_sliver)) and planes holding the ray keep the float point, as the
 * visible point does.
 *
 * Both widths compute the same double expressions lane by lane, so they
 * give the same bits (texture_test's SolidPointIsTheExactHitPoint checks
 * both against the host's exact point and each other). Without
 * cl_khr_fp64 the float point is used.
 */
#include "width_begin.h"


#ifdef cl_khr_fp64
/* A double 3-vector at this width. */
typedef struct {
  acc_real_t x, y, z;
} W(dvec3);

CLS_INLINE W(dvec3) W(dv3)(acc_real_t x, acc_real_t y, acc_real_t z) {
  W(dvec3) r = {x, y, z};
  return r;
}
CLS_INLINE W(dvec3) W(dv3_of)(vec3_t v) { return W(dv3)(CONVERT_ACC(v.x), CONVERT_ACC(v.y), CONVERT_ACC(v.z)); }
/* A frame constant: its float plus the float of its rounding error. */
CLS_INLINE W(dvec3) W(dv3_exact)(float4 hi, float4 lo) {
  return W(dv3)((acc_real_t)((double)hi.x + (double)lo.x), (acc_real_t)((double)hi.y + (double)lo.y),
                (acc_real_t)((double)hi.z + (double)lo.z));
}
CLS_INLINE W(dvec3) W(dv3_sub)(W(dvec3) a, W(dvec3) b) { return W(dv3)(a.x - b.x, a.y - b.y, a.z - b.z); }
CLS_INLINE W(dvec3) W(dv3_mad)(W(dvec3) a, acc_real_t s, W(dvec3) b) {
  return W(dv3)(a.x * s + b.x, a.y * s + b.y, a.z * s + b.z);
}
CLS_INLINE acc_real_t W(dv3_dot)(W(dvec3) a, W(dvec3) b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
CLS_INLINE W(dvec3) W(dv3_cross)(W(dvec3) a, W(dvec3) b) {
  return W(dv3)(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* Row k of inverse(M) (3×4) in double, applied to (X, 1). */
CLS_INLINE acc_real_t W(dv3_row)(global const ClsObjectSpace* os, int k, W(dvec3) X) {
  const float4 hi = os->to_object[k], lo = os->to_object_lo[k];
  return X.x * ((double)hi.x + (double)lo.x) + X.y * ((double)hi.y + (double)lo.y) +
         X.z * ((double)hi.z + (double)lo.z) + ((double)hi.w + (double)lo.w);
}
#endif

/* p at pixel (fi, fj) (column, row) on the plane of P0 P1 P2, whose float
 * visible point is P; the float to_object · P where the triangle is a
 * sliver, the plane holds the ray, or the device has no double. */
CLS_INLINE vec3_t W(solid_point)(constant ClsFrame* frame, global const ClsObjectSpace* os, vec3_t P0, vec3_t P1,
                                 vec3_t P2, vec3_t P, real_t fi, real_t fj) {
  /* to_object · P, by the same expression at both widths (os_point's dot()
   * at width 1 may round differently from width 8's multiply-adds) */
  const float4 r0 = os->to_object[0], r1 = os->to_object[1], r2 = os->to_object[2];
  const vec3_t fallback = W(v3)(r0.x * P.x + r0.y * P.y + r0.z * P.z + r0.w, r1.x * P.x + r1.y * P.y + r1.z * P.z + r1.w,
                                r2.x * P.x + r2.y * P.y + r2.z * P.z + r2.w);
#ifdef cl_khr_fp64
  const acc_real_t di = CONVERT_ACC(fi), dj = CONVERT_ACC(fj);
  const W(dvec3) dx = W(dv3_exact)(frame->ray_dx, frame->ray_dx_lo), dy = W(dv3_exact)(frame->ray_dy, frame->ray_dy_lo);
  W(dvec3) o = W(dv3_exact)(frame->ray_origin, frame->ray_origin_lo), d = W(dv3_exact)(frame->ray_dir, frame->ray_dir_lo);
#if ORTHOGRAPHIC
  o = W(dv3_mad)(dy, dj, W(dv3_mad)(dx, di, o));
#else
  d = W(dv3_mad)(dy, dj, W(dv3_mad)(dx, di, d));
#endif
  const W(dvec3) A = W(dv3_of)(P0);
  const W(dvec3) n = W(dv3_cross)(W(dv3_sub)(W(dv3_of)(P1), A), W(dv3_sub)(W(dv3_of)(P2), A));
  const acc_real_t nd = W(dv3_dot)(n, d);
  const acc_real_t t = W(dv3_dot)(n, W(dv3_sub)(A, o)) / nd;
  const W(dvec3) X = W(dv3_mad)(d, t, o);
  const vec3_t p = W(v3)(CONVERT_REAL(W(dv3_row)(os, 0, X)), CONVERT_REAL(W(dv3_row)(os, 1, X)),
                         CONVERT_REAL(W(dv3_row)(os, 2, X)));
  const mask_t ok = CONVERT_INT(fabs(nd) > 0.0) & (isfinite(p.x) & isfinite(p.y) & isfinite(p.z)) &
                    !W(is_sliver)(P0, P1, P2);
  return W(v3_select)(fallback, p, ok);
#else
  (void)frame, (void)P0, (void)P1, (void)P2, (void)fi, (void)fj;
  return fallback;
#endif
}

#include "width_end.h"
