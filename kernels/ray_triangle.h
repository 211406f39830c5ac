/* The shadow rays' float tests: the watertight ray/triangle test of Woop,
 * Benthin and Wald (JCGT 2013) and a conservative slab test for boxes (Ize,
 * "Robust BVH Ray Traversal", JCGT 2013). Host twin: the double segment test
 * of tests/opencl/shadow_raycast_test.cpp (the exact definition, SPEC §7).
 *
 * Watertight: the ray is translated to the origin, its dominant axis made z
 * and sheared onto it, so each triangle is tested in 2D by three edge
 * functions of sheared vertices. A vertex is sheared by the same operations
 * in every triangle it belongs to, and an edge's function changes sign
 * exactly when its vertices swap (a·b − c·d with contraction off), so a ray
 * through an edge shared by two triangles hits at least one of them: no
 * cracks between the casters of a mesh. An edge function that rounds to 0
 * is recomputed in double, where the device has it.
 *
 * Error: the decisions are those of the exact test on the ray as sheared,
 * i.e. on vertices moved by a few ulps of their distance from the ray's
 * origin; the hit parameter t = T/det carries a relative error of a few
 * ulps of max|A|,|B|,|C| over |det| (grazing hits, det → 0, are the least
 * certain). The test measures what this does to the mask: disagreements
 * with the double answer lie within 1e-5·D of a shadow boundary.
 *
 * Both functions compile with FP_CONTRACT off: a fused a·b − c·d is not
 * antisymmetric, and a box tested fused and unfused could disagree. */
#ifndef CLSHADE_RAY_TRIANGLE_H
#define CLSHADE_RAY_TRIANGLE_H

/* A ray o + t·d, t in (tmin, tmax), set up for the watertight test. */
typedef struct {
  float3 org;    /* the origin */
  float3 inv;    /* 1/d per component (inf where 0), for the slab test */
  int kz;        /* d's dominant axis, which the test maps to z */
  float Sx, Sy, Sz;
  float tmin, tmax;
} ClsShadowRay;

/* (kx, ky, kz) of v: a cyclic permutation, so the winding is kept. */
CLS_INLINE float3 cls_ray_permute(float3 v, int kz) { return kz == 0 ? v.yzx : (kz == 1 ? v.zxy : v); }

CLS_INLINE ClsShadowRay cls_shadow_ray(float3 o, float3 d, float tmin, float tmax) {
  ClsShadowRay r;
  float3 a = fabs(d);
  r.kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
  float3 dp = cls_ray_permute(d, r.kz);
  r.Sx = dp.x / dp.z;
  r.Sy = dp.y / dp.z;
  r.Sz = 1.0f / dp.z;
  r.org = o;
  r.inv = (float3)(1.0f) / d;
  r.tmin = tmin;
  r.tmax = tmax;
  return r;
}

/* Whether the ray meets the box within (tmin, tmax), conservatively: the far
 * distance is widened by 1 + 2γ₃ (γ₃ = 3u/(1 − 3u), u = 2^-24), which covers
 * the rounding of the reciprocal and of each slab distance. A slab with
 * 0·inf (a flat box at the origin's coordinate) gives NaN, which fmin and
 * fmax ignore: no constraint, so still conservative. *tnear: its entry. */
CLS_INLINE bool cls_ray_box(const ClsShadowRay* r, float3 lo, float3 hi, float* tnear) {
#pragma OPENCL FP_CONTRACT OFF
  float3 t0 = (lo - r->org) * r->inv, t1 = (hi - r->org) * r->inv;
  float3 tn = fmin(t0, t1), tf = fmax(t0, t1);
  float enter = fmax(fmax(tn.x, tn.y), fmax(tn.z, r->tmin));
  float leave = fmin(fmin(tf.x, tf.y), fmin(tf.z, r->tmax)) * 1.00000036f;
  *tnear = enter;
  return enter <= leave;
}

/* Whether the ray meets triangle v0 v1 v2 (either facing) at t in (tmin, tmax). */
CLS_INLINE bool cls_ray_triangle(const ClsShadowRay* r, float3 v0, float3 v1, float3 v2) {
#pragma OPENCL FP_CONTRACT OFF
  float3 A = cls_ray_permute(v0 - r->org, r->kz);
  float3 B = cls_ray_permute(v1 - r->org, r->kz);
  float3 C = cls_ray_permute(v2 - r->org, r->kz);
  float Ax = A.x - r->Sx * A.z, Ay = A.y - r->Sy * A.z;
  float Bx = B.x - r->Sx * B.z, By = B.y - r->Sy * B.z;
  float Cx = C.x - r->Sx * C.z, Cy = C.y - r->Sy * C.z;
  float U = Cx * By - Cy * Bx;
  float V = Ax * Cy - Ay * Cx;
  float W = Bx * Ay - By * Ax;
#ifdef cl_khr_fp64
  if (U == 0.0f || V == 0.0f || W == 0.0f) {
    U = (float)((double)Cx * (double)By - (double)Cy * (double)Bx);
    V = (float)((double)Ax * (double)Cy - (double)Ay * (double)Cx);
    W = (float)((double)Bx * (double)Ay - (double)By * (double)Ax);
  }
#endif
  if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return false;
  float det = U + V + W;
  if (det == 0.0f) return false; /* edge-on, or the ray along the plane */
  float T = U * (r->Sz * A.z) + V * (r->Sz * B.z) + W * (r->Sz * C.z);
  float t = T / det;
  return t > r->tmin && t < r->tmax;
}

#endif /* CLSHADE_RAY_TRIANGLE_H */
