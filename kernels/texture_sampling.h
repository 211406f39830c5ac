/* Texture sampling (SPEC §5), the kernels' one implementation: texel
 * fetches in the device format, the wrap modes, nearest, bilinear
 * (OpenGL's rule), trilinear over the MIP levels with λ, and the chapter's
 * area filter (the exact overlap of the pixel's quadrilateral with every
 * texel of level 0: slow, the ground truth the others are measured
 * against). Width 1: shade.cl calls it per pixel, shade_x8.cl for lanes it
 * takes one by one; its arithmetic is texture_lanes.h's, which
 * texture_stage_x8.h calls at width 8 (docs/decisions.md).
 *
 * Host twins: host/reference/texture_sampler (reftex, double) and the
 * pyramid of host/opencl/device_textures.cpp; tests/opencl/texture_test.cpp
 * holds them together. Switches (host/opencl/specialisation.cpp):
 *   TEXEL_FORMAT  CLS_TEXELS_FLOAT, _HALF or _SRGB8 (colour textures)
 *   TEX_FILTERS, TEX_WRAPS  bit masks of the CLS_FILTER_* / CLS_WRAP_* the
 *                 scene uses; TEX_FILTER_ONLY / TEX_WRAP_ONLY when it uses one
 */
#ifndef TEXEL_FORMAT
#define TEXEL_FORMAT CLS_TEXELS_FLOAT
#endif
#ifndef TEX_FILTERS
#define TEX_FILTERS 15
#endif
#ifndef TEX_WRAPS
#define TEX_WRAPS 7
#endif
#define TEX_USES_FILTER(f) ((TEX_FILTERS >> (f)) & 1)
#define TEX_USES_WRAP(w) ((TEX_WRAPS >> (w)) & 1)
/* The area filter's work per pixel is bounded: a footprint over more texels
 * than this takes the texture's mean, as one reaching the horizon does. */
#define CLS_AREA_MAX_TEXELS (1 << 20)

/* Texel k of the colour level whose first byte is `offset`: linear RGB. */
CLS_INLINE float3 tex_fetch_at(global const uchar* texels, uint offset, size_t k) {
#if TEXEL_FORMAT == CLS_TEXELS_HALF
  return vload_half4(k, (global const half*)(texels + offset)).xyz;
#elif TEXEL_FORMAT == CLS_TEXELS_SRGB8
  uchar4 c = ((global const uchar4*)(texels + offset))[k];
  global const float* decode = (global const float*)texels; /* the exact curve at the 256 codes */
  return (float3)(decode[c.x], decode[c.y], decode[c.z]);
#else
  return ((global const float4*)(texels + offset))[k].xyz;
#endif
}

/* A texel of a colour level: linear RGB. */
CLS_INLINE float3 tex_fetch(global const uchar* texels, ClsTexLevel lv, int i, int r) {
  return tex_fetch_at(texels, lv.offset, (size_t)r * (size_t)lv.width + (size_t)i);
}

/* A texel of a height map (one float per texel, never decoded). */
CLS_INLINE float height_fetch(global const uchar* texels, ClsTexLevel lv, int i, int r) {
  return ((global const float*)(texels + lv.offset))[(size_t)r * (size_t)lv.width + (size_t)i];
}

/* The arithmetic both widths share: kernels/texture_lanes.h. */
#define CLS_WIDTH 1
#include "texture_lanes.h"
#define CLS_WIDTH 8
#include "texture_lanes.h"

CLS_INLINE int tex_wrap(float i, int n, uint wrap) { return tex_wrap_w1(i, n, wrap); }
CLS_INLINE float tex_period_shift(float x, int n, uint wrap) { return tex_period_shift_w1(x, n, wrap); }

/* Nearest on one level at texel coordinates (s, t): texel ⌊s⌋, ⌊t⌋. */
CLS_INLINE float3 tex_nearest(global const uchar* texels, ClsTexLevel lv, float s, float t, uint wrap) {
  s = isfinite(s) ? s : 0.0f;
  t = isfinite(t) ? t : 0.0f;
  return tex_fetch(texels, lv, tex_wrap(floor(s), lv.width, wrap), tex_wrap(floor(t), lv.height, wrap));
}

typedef Bilinear_w1 ClsBilinear;
CLS_INLINE ClsBilinear tex_bilinear_footprint(ClsTexLevel lv, float s, float t, uint wrap) {
  return tex_bilinear_footprint_w1(lv.width, lv.height, s, t, wrap);
}

CLS_INLINE float3 tex_bilinear(global const uchar* texels, ClsTexLevel lv, float s, float t, uint wrap) {
  ClsBilinear f = tex_bilinear_footprint(lv, s, t, wrap);
  float3 bottom = (1.0f - f.a) * tex_fetch(texels, lv, f.i0, f.r0) + f.a * tex_fetch(texels, lv, f.i1, f.r0);
  float3 top = (1.0f - f.a) * tex_fetch(texels, lv, f.i0, f.r1) + f.a * tex_fetch(texels, lv, f.i1, f.r1);
  return (1.0f - f.b) * bottom + f.b * top;
}

CLS_INLINE float height_bilinear(global const uchar* texels, ClsTexLevel lv, float s, float t, uint wrap) {
  ClsBilinear f = tex_bilinear_footprint(lv, s, t, wrap);
  float bottom = (1.0f - f.a) * height_fetch(texels, lv, f.i0, f.r0) + f.a * height_fetch(texels, lv, f.i1, f.r0);
  float top = (1.0f - f.a) * height_fetch(texels, lv, f.i0, f.r1) + f.a * height_fetch(texels, lv, f.i1, f.r1);
  return (1.0f - f.b) * bottom + f.b * top;
}

/* λ at level 0 from ∂(u, v)/∂x, ∂(u, v)/∂y (texture_lanes.h). */
CLS_INLINE float tex_lambda(float2 uv_dx, float2 uv_dy, ClsTexLevel lv0) {
  return tex_lambda_w1(v2_w1(uv_dx.x, uv_dx.y), v2_w1(uv_dy.x, uv_dy.y), (float2)((float)lv0.width, (float)lv0.height));
}

/* Bilinear on level k at texture coordinates (u, v): (s, t) = (u·W_k, v·H_k). */
CLS_INLINE float3 tex_level_bilinear(global const uchar* texels, ClsTexLevel lv, float2 uv, uint wrap) {
  return tex_bilinear(texels, lv, uv.x * (float)lv.width, uv.y * (float)lv.height, wrap);
}

/* Trilinear: λ ≤ 0 bilinear on level 0; λ ≥ L bilinear on L; else levels
 * ⌊λ⌋ and ⌊λ⌋ + 1 blended by λ − ⌊λ⌋. `lv` points at the image's level 0. */
CLS_INLINE float3 tex_trilinear(global const uchar* texels, global const ClsTexLevel* lv, int levels, float2 uv,
                                float lambda, uint wrap) {
  float f;
  int blend;
  const int k0 = tex_trilinear_level_w1(lambda, levels - 1, &f, &blend);
  const float3 a = tex_level_bilinear(texels, lv[k0], uv, wrap);
  if (!blend) return a;
  return (1.0f - f) * a + f * tex_level_bilinear(texels, lv[k0 + 1], uv, wrap);
}

#if TEX_USES_FILTER(CLS_FILTER_AREA)
/* Sutherland–Hodgman against one half-plane, q[axis]·side ≥ c·side
 * (side ±1): the clipped polygon's area is exact for any simple polygon
 * clipped by a convex region. Returns the new vertex count (≤ n + 1). */
CLS_INLINE int area_clip(const float2* in, int n, float2* out, int axis, float c, float side) {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    float2 a = in[k], b = in[(k + 1) % n];
    float da = side * ((axis ? a.y : a.x) - c), db = side * ((axis ? b.y : b.x) - c);
    if (da >= 0.0f) out[m++] = a;
    if ((da >= 0.0f) != (db >= 0.0f)) {
      float t = da / (da - db);
      float2 p = a + t * (b - a);
      if (axis) p.y = c; else p.x = c; /* exactly on the line */
      out[m++] = p;
    }
  }
  return m;
}

/* Twice the signed area (shoelace). */
CLS_INLINE float area_twice(const float2* q, int n) {
  float a = 0.0f;
  for (int k = 0; k < n; ++k) {
    float2 p = q[k], r = q[(k + 1) % n];
    a += p.x * r.y - r.x * p.y;
  }
  return a;
}

/* The integral of level 0 over the polygon q[0 … n−1] (n ≤ 4), weighted by
 * its winding number, times 2: every texel row, then every texel of it,
 * clipped exactly. */
CLS_INLINE float3 tex_area_sum(global const uchar* texels, ClsTexLevel lv, const float2* q, int n, float2 origin,
                               uint wrap) {
  float2 lo = q[0], hi = q[0];
  for (int k = 1; k < n; ++k) {
    lo = fmin(lo, q[k]);
    hi = fmax(hi, q[k]);
  }
  float3 sum = (float3)(0.0f);
  float2 strip_a[16], strip[16], cell_a[16], cell[16]; /* a quadrilateral crosses a line at most 4 times */
  for (float r = floor(lo.y); r <= floor(hi.y); r += 1.0f) {
    int m = area_clip(q, n, strip_a, 1, r, 1.0f);
    m = area_clip(strip_a, m, strip, 1, r + 1.0f, -1.0f);
    if (m < 3) continue;
    float c_lo = strip[0].x, c_hi = strip[0].x;
    for (int k = 1; k < m; ++k) {
      c_lo = fmin(c_lo, strip[k].x);
      c_hi = fmax(c_hi, strip[k].x);
    }
    const int row = tex_wrap(origin.y + r, lv.height, wrap);
    for (float i = floor(c_lo); i <= floor(c_hi); i += 1.0f) {
      int c = area_clip(strip, m, cell_a, 0, i, 1.0f);
      c = area_clip(cell_a, c, cell, 0, i + 1.0f, -1.0f);
      if (c < 3) continue;
      sum += area_twice(cell, c) * tex_fetch(texels, lv, tex_wrap(origin.x + i, lv.width, wrap), row);
    }
  }
  return sum;
}

CLS_INLINE float area_orient(float2 a, float2 b, float2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/* Whether segments ab and cd cross (each strictly on either side of the
 * other's line); *x the crossing. */
CLS_INLINE int area_crossing(float2 a, float2 b, float2 c, float2 d, float2* x) {
  const float oc = area_orient(a, b, c), od = area_orient(a, b, d);
  const float oa = area_orient(c, d, a), ob = area_orient(c, d, b);
  if (!(oc * od < 0.0f && oa * ob < 0.0f)) return 0;
  *x = c + (d - c) * (oc / (oc - od));
  return 1;
}

/* The area filter on level 0: `corner` holds the quadrilateral's corners in
 * (s, t) relative to the integer point `origin` (so small footprints keep
 * their digits); every texel counts with the area of its overlap, divided by
 * the quadrilateral's (either winding). A self-intersecting quadrilateral
 * (two opposite edges cross) is its two triangles, each counted positively,
 * as the reference does (reference/texture_sampler.h). A footprint with no
 * area takes the texel under its centre `centre`; one over more than
 * CLS_AREA_MAX_TEXELS texels the texture's mean, `mean` (the last level). */
CLS_INLINE float3 tex_area(global const uchar* texels, ClsTexLevel lv, const float2* corner, float2 origin,
                           float2 centre, uint wrap, float3 mean) {
  float2 lo = fmin(fmin(corner[0], corner[1]), fmin(corner[2], corner[3]));
  float2 hi = fmax(fmax(corner[0], corner[1]), fmax(corner[2], corner[3]));
  float2 part[2][4], x;
  int n[2] = {4, 0};
  if (area_crossing(corner[0], corner[1], corner[2], corner[3], &x)) {
    part[0][0] = corner[0], part[0][1] = x, part[0][2] = corner[3];
    part[1][0] = x, part[1][1] = corner[1], part[1][2] = corner[2];
    n[0] = n[1] = 3;
  } else if (area_crossing(corner[1], corner[2], corner[3], corner[0], &x)) {
    part[0][0] = corner[0], part[0][1] = corner[1], part[0][2] = x;
    part[1][0] = x, part[1][1] = corner[2], part[1][2] = corner[3];
    n[0] = n[1] = 3;
  } else {
    for (int k = 0; k < 4; ++k) part[0][k] = corner[k];
  }
  const float a0 = area_twice(part[0], n[0]), a1 = n[1] ? area_twice(part[1], n[1]) : 0.0f;
  const float total = fabs(a0) + fabs(a1);
  if (!isfinite(total)) return mean;
  origin = (float2)(tex_period_shift(origin.x, lv.width, wrap), tex_period_shift(origin.y, lv.height, wrap));
  if (!(total > 0.0f))
    return tex_fetch(texels, lv, tex_wrap(origin.x + floor(centre.x), lv.width, wrap),
                     tex_wrap(origin.y + floor(centre.y), lv.height, wrap));
  const float r_lo = floor(lo.y), r_hi = floor(hi.y), i_lo = floor(lo.x), i_hi = floor(hi.x);
  if ((r_hi - r_lo + 1.0f) * (i_hi - i_lo + 1.0f) > (float)CLS_AREA_MAX_TEXELS) return mean;
  float3 sum = sign(a0) * tex_area_sum(texels, lv, part[0], n[0], origin, wrap);
  if (n[1]) sum += sign(a1) * tex_area_sum(texels, lv, part[1], n[1], origin, wrap);
  return sum / total;
}
#endif
