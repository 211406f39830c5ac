/* Texture sampling (SPEC §5), the kernels' one implementation: texel
 * fetches in the device format, the wrap modes, nearest, bilinear
 * (OpenGL's rule), trilinear over the MIP levels with λ, and the chapter's
 * area filter (the exact overlap of the pixel's quadrilateral with every
 * texel of level 0: slow, the ground truth the others are measured
 * against). Width 1: shade.cl calls it per pixel, shade_x8.cl per textured
 * lane (a texel fetch is a gather either way; docs/decisions.md).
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

/* A texel of a colour level: linear RGB. */
CLS_INLINE float3 tex_fetch(global const uchar* texels, ClsTexLevel lv, int i, int r) {
  const size_t k = (size_t)r * (size_t)lv.width + (size_t)i;
#if TEXEL_FORMAT == CLS_TEXELS_HALF
  return vload_half4(k, (global const half*)(texels + lv.offset)).xyz;
#elif TEXEL_FORMAT == CLS_TEXELS_SRGB8
  uchar4 c = ((global const uchar4*)(texels + lv.offset))[k];
  global const float* decode = (global const float*)texels; /* the exact curve at the 256 codes */
  return (float3)(decode[c.x], decode[c.y], decode[c.z]);
#else
  return ((global const float4*)(texels + lv.offset))[k].xyz;
#endif
}

/* A texel of a height map (one float per texel, never decoded). */
CLS_INLINE float height_fetch(global const uchar* texels, ClsTexLevel lv, int i, int r) {
  return ((global const float*)(texels + lv.offset))[(size_t)r * (size_t)lv.width + (size_t)i];
}

/* An integer index i (held in a float, any size) brought into [0, n − 1]:
 * repeat floor-mod n, clamp, mirror (k = i mod 2n; k < n ? k : 2n − 1 − k).
 * Exact for every finite i: indices within one period (the common case,
 * bilinear's coordinates having been shifted by whole periods) take no
 * division, others below 2^24 an integer remainder, larger ones fmod
 * (exact); fmod on every fetch made a textured frame 2× slower. */
CLS_INLINE int tex_wrap(float i, int n, uint wrap) {
#ifdef TEX_WRAP_ONLY
  wrap = TEX_WRAP_ONLY;
#endif
  if (TEX_USES_WRAP(CLS_WRAP_CLAMP) && wrap == CLS_WRAP_CLAMP) return (int)clamp(i, 0.0f, (float)(n - 1));
  const int mirror = TEX_USES_WRAP(CLS_WRAP_MIRROR) && wrap == CLS_WRAP_MIRROR;
  const int period = mirror ? 2 * n : n;
  int k;
  if (i >= 0.0f && i < (float)period) {
    k = (int)i;
  } else if (fabs(i) < 16777216.0f) {
    k = (int)i % period;
    if (k < 0) k += period;
  } else {
    float f = fmod(i, (float)period);
    if (f < 0.0f) f += (float)period;
    k = min((int)f, period - 1);
  }
  return mirror && k >= n ? 2 * n - 1 - k : k;
}

/* Nearest on one level at texel coordinates (s, t): texel ⌊s⌋, ⌊t⌋. */
CLS_INLINE float3 tex_nearest(global const uchar* texels, ClsTexLevel lv, float s, float t, uint wrap) {
  s = isfinite(s) ? s : 0.0f;
  t = isfinite(t) ? t : 0.0f;
  return tex_fetch(texels, lv, tex_wrap(floor(s), lv.width, wrap), tex_wrap(floor(t), lv.height, wrap));
}

/* A texel coordinate at least one period of the wrap (repeat: W, mirror:
 * 2W) from 0 moved by whole periods to within one (fmod is exact, and keeps
 * the sign): the same texels and weights, with the digits a huge coordinate
 * would lose in s − ½. Smaller ones stay as they are (adding a period to a
 * small negative s would round it). */
CLS_INLINE float tex_period_shift(float x, int n, uint wrap) {
#ifdef TEX_WRAP_ONLY
  wrap = TEX_WRAP_ONLY;
#endif
  if (wrap == CLS_WRAP_CLAMP) return x;
  const float period = (wrap == CLS_WRAP_MIRROR ? 2.0f : 1.0f) * (float)n;
  if (fabs(x) >= period) x = fmod(x, period); /* rare: a branch, not a select */
  return x;
}

/* The four texels around (s − ½, t − ½) and their weights (OpenGL's rule). */
typedef struct {
  int i0, i1, r0, r1;
  float a, b; /* weights of i1 and r1 */
} ClsBilinear;

CLS_INLINE ClsBilinear tex_bilinear_footprint(ClsTexLevel lv, float s, float t, uint wrap) {
  s = tex_period_shift(isfinite(s) ? s : 0.0f, lv.width, wrap);
  t = tex_period_shift(isfinite(t) ? t : 0.0f, lv.height, wrap);
  const float x = s - 0.5f, y = t - 0.5f, fx = floor(x), fy = floor(y);
  ClsBilinear f;
  f.a = x - fx;
  f.b = y - fy;
  f.i0 = tex_wrap(fx, lv.width, wrap);
  f.i1 = tex_wrap(fx + 1.0f, lv.width, wrap);
  f.r0 = tex_wrap(fy, lv.height, wrap);
  f.r1 = tex_wrap(fy + 1.0f, lv.height, wrap);
  return f;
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

/* λ = log2 ρ, ρ = max(√(s_x² + t_x²), √(s_y² + t_y²)) in level-0 texels;
 * uv_dx = ∂(u, v)/∂x, uv_dy = ∂(u, v)/∂y. +∞ where they are not finite. */
CLS_INLINE float tex_lambda(float2 uv_dx, float2 uv_dy, ClsTexLevel lv0) {
  const float2 size = (float2)((float)lv0.width, (float)lv0.height);
  const float2 sx = uv_dx * size, sy = uv_dy * size;
  const float rho2 = fmax(dot(sx, sx), dot(sy, sy));
  /* log2 ρ = ½·log2 ρ² by shading_terms.h's polynomial (4e-8) for a normal ρ²;
   * the library's log2 otherwise (0, denormals: λ → −∞ or very negative) */
  if (!isfinite(rho2)) return INFINITY;
  return rho2 >= FLT_MIN ? 0.5f * poly_log2_w1(rho2) : 0.5f * log2(rho2);
}

/* Bilinear on level k at texture coordinates (u, v): (s, t) = (u·W_k, v·H_k). */
CLS_INLINE float3 tex_level_bilinear(global const uchar* texels, ClsTexLevel lv, float2 uv, uint wrap) {
  return tex_bilinear(texels, lv, uv.x * (float)lv.width, uv.y * (float)lv.height, wrap);
}

/* Trilinear: λ ≤ 0 bilinear on level 0; λ ≥ L bilinear on L; else levels
 * ⌊λ⌋ and ⌊λ⌋ + 1 blended by λ − ⌊λ⌋. `lv` points at the image's level 0. */
CLS_INLINE float3 tex_trilinear(global const uchar* texels, global const ClsTexLevel* lv, int levels, float2 uv,
                                float lambda, uint wrap) {
  const int L = levels - 1;
  if (isnan(lambda)) lambda = INFINITY; /* as the reference: a NaN λ is +∞ */
  if (!(lambda > 0.0f)) return tex_level_bilinear(texels, lv[0], uv, wrap);
  if (lambda >= (float)L) return tex_level_bilinear(texels, lv[L], uv, wrap);
  const float k = floor(lambda), f = lambda - k;
  const int k0 = (int)k;
  float3 a = tex_level_bilinear(texels, lv[k0], uv, wrap), b = tex_level_bilinear(texels, lv[k0 + 1], uv, wrap);
  return (1.0f - f) * a + f * b;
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
