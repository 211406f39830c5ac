/* Per-pixel shading, eight pixels per work-item in explicit SIMD (SPEC §2, §3).
 *
 * Same contract, arguments and results as shade.cl's shade_pixels, for every
 * shading model and mixes of them (the host picks it unless --no-simd).
 * Each model runs only where one of the 8 lanes shows it: flat gathers its
 * polygons' colours, Gouraud interpolates the vertices' D and Sp (screen
 * weights per lane where the object asks), Phong evaluates the equation.
 * PoCL does not vectorise shade.cl across work-items (float3
 * values and library calls stop LLVM's loop vectoriser), so this kernel
 * does it by hand: each work-item takes 8 neighbouring pixels of a row,
 * skips them at once when all show background, else gathers each lane's
 * triangle, vertices and material and evaluates the equation on float8 —
 * one AVX register per quantity. Lanes showing background compute with
 * triangle 0 and are discarded. The math is lighting.cl's, term for term,
 * with selects where the scalar code branches; tests hold it to the same
 * reference and tolerances (tests/opencl/lighting_test.cpp, tests/app/scenes_test.cpp).
 */
#if SHADE_SIMD

typedef float8 real;
typedef int8 lanes; /* comparison results: -1 true, 0 false */
typedef struct {
  real x, y, z;
} rvec3;

CLS_INLINE rvec3 r3(real x, real y, real z) {
  rvec3 r;
  r.x = x; r.y = y; r.z = z;
  return r;
}
CLS_INLINE rvec3 r3_splat(float4 v) { return r3((real)(v.x), (real)(v.y), (real)(v.z)); }
CLS_INLINE rvec3 r3_add(rvec3 a, rvec3 b) { return r3(a.x + b.x, a.y + b.y, a.z + b.z); }
CLS_INLINE rvec3 r3_sub(rvec3 a, rvec3 b) { return r3(a.x - b.x, a.y - b.y, a.z - b.z); }
CLS_INLINE rvec3 r3_mul(rvec3 a, rvec3 b) { return r3(a.x * b.x, a.y * b.y, a.z * b.z); }
CLS_INLINE rvec3 r3_scale(rvec3 a, real s) { return r3(a.x * s, a.y * s, a.z * s); }
CLS_INLINE rvec3 r3_neg(rvec3 a) { return r3(-a.x, -a.y, -a.z); }
CLS_INLINE real r3_dot(rvec3 a, rvec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
CLS_INLINE rvec3 r3_cross(rvec3 a, rvec3 b) {
  return r3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
CLS_INLINE rvec3 r3_mad(rvec3 a, rvec3 b, real s) { return r3(a.x + b.x * s, a.y + b.y * s, a.z + b.z * s); }
CLS_INLINE rvec3 r3_select(rvec3 a, rvec3 b, lanes c) { return r3(select(a.x, b.x, c), select(a.y, b.y, c), select(a.z, b.z, c)); }
CLS_INLINE rvec3 r3_blend(rvec3 a, rvec3 b, rvec3 c, real w0, real w1, real w2) {
  return r3(w0 * a.x + w1 * b.x + w2 * c.x, w0 * a.y + w1 * b.y + w2 * c.y, w0 * a.z + w1 * b.z + w2 * c.z);
}

/* --- lighting.cl's terms on eight lanes ------------------------------- */

CLS_INLINE real poly_log2_x8(real x) {
  int8 bits = as_int8(x);
  int8 e = ((bits >> 23) & 0xff) - 127;
  real m = as_float8((bits & 0x007fffff) | 0x3f800000);
  lanes high = m > 1.41421356f;
  m = select(m, 0.5f * m, high);
  e = select(e, e + 1, high);
  real t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  real series = t * (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f))));
  return convert_float8(e) + 2.88539008f * series;
}

CLS_INLINE real poly_exp2_x8(real y) {
  y = fmin(fmax(y, -126.0f), 127.0f);
  real i = rint(y), f = (y - i) * 0.693147181f;
  real p = 1.0f + f * (1.0f + f * (0.5f + f * (1.0f / 6.0f + f * (1.0f / 24.0f + f * (1.0f / 120.0f +
           f * (1.0f / 720.0f + f * (1.0f / 5040.0f)))))));
  return p * as_float8((convert_int8(i) + 127) << 23);
}

/* x^n, x in [0, 1], n ≥ 0, x^0 = 1 */
CLS_INLINE real power_x8(real x, real n) {
#if POW_METHOD == POW_POLY
  real r = poly_exp2_x8(n * poly_log2_x8(fmax(x, FLT_MIN)));
#elif POW_METHOD == POW_SQUARING
  /* lighting.cl's power: lanes with an integer n < 2^16 by binary
   * exponentiation (the loop runs over the bits of the largest), the
   * others by the polynomials */
  lanes squared = (n < CLS_SQUARING_LIMIT) & (n == rint(n));
  uint8 e = convert_uint8(select((real)(0.0f), n, squared));
  real r = (real)(1.0f), b = x;
  for (;;) {
    r = select(r, r * b, as_int8(e & 1u) != 0);
    e >>= 1;
    if (!any(e != 0u)) break;
    b *= b;
  }
  if (!all(squared)) r = select(poly_exp2_x8(n * poly_log2_x8(fmax(x, FLT_MIN))), r, squared);
#elif POW_METHOD == POW_BUILTIN
  real r = pow(x, n);
#elif POW_METHOD == POW_POWR
  real r = powr(x, n);
#elif POW_METHOD == POW_NATIVE
  real r = native_powr(x, n);
#else
  real r = exp2(n * log2(fmax(x, FLT_MIN)));
#endif
  r = select((real)(0.0f), r, x > 0.0f);
  return select(r, (real)(1.0f), n == 0.0f);
}

typedef struct {
  rvec3 Od, Os;
  real ka, kd, ks, n;
  lanes blinn;
} MatX8;

/* The sums one evaluation returns (float) ... */
typedef struct {
  rvec3 D, S;
} LightSumX8;

/* ... and the running sums: float, or double8 with DOUBLE_ACCUMULATION
 * (lighting.cl's LightAcc on eight lanes). */
#if DOUBLE_ACCUMULATION
typedef struct {
  double8 x, y, z;
} avec3;
CLS_INLINE avec3 a3_mad(avec3 a, rvec3 b, real s) {
  double8 k = convert_double8(s);
  avec3 r;
  r.x = a.x + convert_double8(b.x) * k;
  r.y = a.y + convert_double8(b.y) * k;
  r.z = a.z + convert_double8(b.z) * k;
  return r;
}
CLS_INLINE avec3 a3_ambient(float4 Ia, real ka) {
  double8 k = convert_double8(ka);
  avec3 r;
  r.x = (double)Ia.x * k;
  r.y = (double)Ia.y * k;
  r.z = (double)Ia.z * k;
  return r;
}
CLS_INLINE avec3 a3_zero(void) {
  avec3 r;
  r.x = r.y = r.z = (double8)(0.0);
  return r;
}
CLS_INLINE rvec3 a3_result(avec3 a) { return r3(convert_float8(a.x), convert_float8(a.y), convert_float8(a.z)); }
#else
typedef rvec3 avec3;
#define a3_mad r3_mad
#define a3_ambient(Ia, ka) r3_scale(r3_splat(Ia), (ka))
#define a3_zero() r3((real)(0.0f), (real)(0.0f), (real)(0.0f))
#define a3_result(a) (a)
#endif

typedef struct {
  avec3 D, S;
} LightAccX8;

/* lighting.cl's spot_reaches on eight lanes */
CLS_INLINE lanes spot_reaches_x8(global const ClsLight* light, uint flags, rvec3 P, real cos_gamma) {
  lanes inside = (lanes)(-1);
  if (flags & CLS_LF_CUTOFF) inside = cos_gamma >= light->cos_cutoff;
  if (flags & CLS_LF_FLAPS) {
    float4 lo = light->flap_lo, hi = light->flap_hi;
    inside &= (P.x >= lo.x) & (P.x <= hi.x) & (P.y >= lo.y) & (P.y <= hi.y) & (P.z >= lo.z) & (P.z <= hi.z);
  }
  if (light->exponent > 0.0f) inside &= cos_gamma > 0.0f;
  return inside;
}

#if HAS_LIGHT_THRESHOLD
/* lighting.cl's above_threshold, spot_bound, material_threshold_bound on eight lanes */
CLS_INLINE lanes above_threshold_x8(real bound, global const ClsLight* light, real material_bound) {
  float4 Ip = light->intensity;
  return bound * (fmax(fmax(Ip.x, Ip.y), Ip.z) * material_bound) >= LIGHT_THRESHOLD;
}
CLS_INLINE real spot_bound_x8(global const ClsLight* light, real cos_gamma) {
  return light->exponent >= 1.0f ? fmax(cos_gamma, 0.0f) : (real)(1.0f);
}
CLS_INLINE real material_threshold_bound_x8(const MatX8* m) {
  return m->kd * fmax(fmax(m->Od.x, m->Od.y), m->Od.z) + m->ks * fmax(fmax(m->Os.x, m->Os.y), m->Os.z);
}
#endif

/* One light on eight lanes: lighting.cl's accumulate_light with selects
 * where it returns early. With LIGHT_CULL the cheap tests that can make a
 * lane's contribution zero (d = 0, N·L ≤ 0, cone, flaps, behind a spot with
 * p > 0, and the threshold) come first, and when no lane passes the rest
 * (spot power, specular power, sums) is skipped; lanes that pass compute
 * every value by the same expressions as without, so the results are the
 * same bit for bit (a lane that does not pass adds exactly +0 there). */
CLS_INLINE void accumulate_light_x8(LightAccX8* acc, global const ClsLight* light, uint kind, uint flags, rvec3 P,
                                    rvec3 N, rvec3 V, const MatX8* m, real material_bound) {
  rvec3 L;
  real weight = (real)(1.0f), d = (real)(0.0f), cos_gamma = (real)(0.0f);
  lanes reaches = (lanes)(-1);
  if (kind == CLS_LIGHT_DIRECTIONAL) {
    L = r3_neg(r3_splat(light->direction));
  } else {
    rvec3 to_light = r3_sub(r3_splat(light->position), P);
    real d2 = r3_dot(to_light, to_light);
    reaches = d2 > 0.0f; /* a light at the shaded point contributes nothing */
    real inv_d = 1.0f / sqrt(select((real)(1.0f), d2, reaches));
    L = r3_scale(to_light, inv_d);
    d = d2 * inv_d;
  }
  real NoL = r3_dot(N, L);
  if (kind == CLS_LIGHT_SPOT) cos_gamma = -r3_dot(L, r3_splat(light->direction));
  reaches &= NoL > 0.0f; /* Lambert's max(N·L, 0); spec is 0 there too */
  /* Only spots that may leave a part of the scene dark (CLS_LF_CULL) exit
   * here: their cone, flaps and back often leave all 8 lanes dark. For the
   * other lights (N·L ≤ 0 on all 8 lanes alone, or a spot that contains the
   * whole scene) the exit cost more than it saved in every scene measured —
   * a branch splits the unrolled lights into blocks the compiler schedules
   * apart (README "Skipping work") — so they stay branch-free, in the order
   * without LIGHT_CULL. */
  const bool cull = LIGHT_CULL && kind == CLS_LIGHT_SPOT && (flags & CLS_LF_CULL);
  if (cull) {
    reaches &= spot_reaches_x8(light, flags, P, cos_gamma);
    if (!any(reaches)) return;
  }
  if (kind != CLS_LIGHT_DIRECTIONAL) {
    if (flags & CLS_LF_ATTENUATION) {
      /* fatt = min(1, 1/(c1 + c2·d + c3·d²)); 1/0 = ∞ gives 1 */
      float4 c = light->attenuation;
      weight = fmin(1.0f, 1.0f / (c.x + d * (c.y + d * c.z)));
    }
    if (kind == CLS_LIGHT_SPOT) { /* Warn: max(-L·L', 0)^p, cut by cone and flaps */
#if HAS_LIGHT_THRESHOLD
      reaches &= above_threshold_x8(weight * spot_bound_x8(light, cos_gamma), light, material_bound);
#if LIGHT_CULL
      if (!any(reaches)) return;
#endif
#endif
      real s = power_x8(fmax(cos_gamma, 0.0f), (real)(light->exponent));
      if (!cull) {
        if (flags & CLS_LF_CUTOFF) s = select(s, (real)(0.0f), cos_gamma < light->cos_cutoff);
        if (flags & CLS_LF_FLAPS) {
          float4 lo = light->flap_lo, hi = light->flap_hi;
          lanes inside = (P.x >= lo.x) & (P.x <= hi.x) & (P.y >= lo.y) & (P.y <= hi.y) & (P.z >= lo.z) & (P.z <= hi.z);
          s = select((real)(0.0f), s, inside);
        }
      }
      weight *= s;
    }
  }
#if HAS_LIGHT_THRESHOLD
  reaches &= above_threshold_x8(weight, light, material_bound);
#if LIGHT_CULL
  if (!any(reaches)) return;
#endif
#endif
  real w = select((real)(0.0f), weight, reaches);
  rvec3 Ip = r3_scale(r3_splat(light->intensity), w);
  acc->D = a3_mad(acc->D, Ip, m->kd * NoL);
#if HAS_SPECULAR
  real spec;
#if HAS_PHONG_SPEC
  /* Phong: (R·V)^n, R = 2N(N·L) - L */
  rvec3 R = r3_sub(r3_scale(N, 2.0f * NoL), L);
  real phong = power_x8(fmax(r3_dot(R, V), 0.0f), m->n);
  spec = phong;
#endif
#if HAS_BLINN_SPEC
  /* Blinn: (N·H)^n, H = (L+V)/|L+V|, 0 when L = -V */
  rvec3 H = r3_add(L, V);
  real len2 = r3_dot(H, H);
  real blinn = power_x8(fmax(r3_dot(N, H) / sqrt(select((real)(1.0f), len2, len2 > 0.0f)), 0.0f), m->n);
  blinn = select((real)(0.0f), blinn, len2 > 0.0f);
#if HAS_PHONG_SPEC
  spec = select(phong, blinn, m->blinn);
#else
  spec = blinn;
#endif
#endif
  acc->S = a3_mad(acc->S, Ip, m->ks * spec);
#endif
}

CLS_INLINE LightSumX8 illuminate_x8(global const ClsLight* lights, constant ClsFrame* frame, rvec3 P, rvec3 N,
                                    rvec3 V, const MatX8* m) {
  LightAccX8 acc;
  acc.D = a3_ambient(frame->ambient, m->ka);
  acc.S = a3_zero();
#if HAS_LIGHT_THRESHOLD
  const real mb = material_threshold_bound_x8(m);
#else
  const real mb = (real)(0.0f);
#endif
#if SPECIALISED_LIGHTS
#define CLS_ACCUMULATE_X8(i) accumulate_light_x8(&acc, &lights[i], LIGHT_KIND_##i, LIGHT_FLAGS_##i, P, N, V, m, mb);
  FOR_EACH_LIGHT(CLS_ACCUMULATE_X8)
#undef CLS_ACCUMULATE_X8
#else
  for (uint i = 0; i < frame->num_lights; ++i)
    accumulate_light_x8(&acc, &lights[i], lights[i].kind, lights[i].flags, P, N, V, m, mb);
#endif
  LightSumX8 s;
  s.D = a3_result(acc.D);
  s.S = a3_result(acc.S);
  return s;
}

/* output.cl's map_encode_pixel on eight lanes: mapping, encoding, round
 * half up, packed RGBA8 (R in the low byte) */
CLS_INLINE uint8 quantise_x8(real v) { return convert_uint8(v * 255.0f + 0.5f); }

CLS_INLINE real srgb_encode_x8(real v) {
  real p = 1.055f * poly_exp2_x8(poly_log2_x8(fmax(v, FLT_MIN)) * (1.0f / 2.4f)) - 0.055f;
  return select(p, 12.92f * v, v <= 0.0031308f);
}

CLS_INLINE uint8 map_encode_x8(constant ClsFrame* frame, rvec3 I) {
#if MAPPING == CLS_MAP_SCALE_PIXEL
  real peak = fmax(I.x, fmax(I.y, I.z));
  I = r3_scale(I, select((real)(1.0f), 1.0f / peak, peak > 1.0f));
#elif MAPPING == CLS_MAP_SCALE_IMAGE
  I = r3_scale(I, (real)(frame->output_scale));
#endif
  I = r3(clamp(I.x, 0.0f, 1.0f), clamp(I.y, 0.0f, 1.0f), clamp(I.z, 0.0f, 1.0f));
#if ENCODING == CLS_ENC_SRGB
  I = r3(srgb_encode_x8(I.x), srgb_encode_x8(I.y), srgb_encode_x8(I.z));
#endif
  return quantise_x8(I.x) | (quantise_x8(I.y) << 8) | (quantise_x8(I.z) << 16) | (uint8)(0xff000000u);
}

/* --- the kernel -------------------------------------------------------- */

/* A vector of type T whose lane k is F(k). */
#define PER_LANE(T, F) (T)(F(0), F(1), F(2), F(3), F(4), F(5), F(6), F(7))
/* material fields of lane k, given global const ClsMaterial* mm[8] */
#define KA(k) mm[k]->ka
#define KD(k) mm[k]->kd
#define KS(k) mm[k]->ks
#define NE(k) mm[k]->n
#define BLINN(k) (mm[k]->specular == CLS_SPEC_BLINN ? -1 : 0)

/* Eight lanes of a float4 field gathered from per-lane indices, built in
 * registers (going through a private array and vload8 stalls on
 * store-to-load forwarding). */
CLS_INLINE rvec3 gather3(global const float4* base, uint8 index) {
  float4 a0 = base[index.s0], a1 = base[index.s1], a2 = base[index.s2], a3 = base[index.s3];
  float4 a4 = base[index.s4], a5 = base[index.s5], a6 = base[index.s6], a7 = base[index.s7];
  return r3((real)(a0.x, a1.x, a2.x, a3.x, a4.x, a5.x, a6.x, a7.x), (real)(a0.y, a1.y, a2.y, a3.y, a4.y, a5.y, a6.y, a7.y),
            (real)(a0.z, a1.z, a2.z, a3.z, a4.z, a5.z, a6.z, a7.z));
}

kernel void shade_pixels_x8(CLS_SHADE_PARAMS) {
  const int W = frame->width, H = frame->height;
  const int per_row = (W + 7) / 8;
  const int g = (int)get_global_id(0);
  const int j = g / per_row;
  if (j >= H) return;
  const int i0 = (g % per_row) * 8, n = min(8, W - i0);
  const size_t p0 = (size_t)j * W + i0;
  uint tri[8];
  int any_shown = 0, background[8];
  for (int k = 0; k < 8; ++k) {
    ulong key = k < n ? vis[p0 + k] : CLS_BACKGROUND_KEY;
    background[k] = key == CLS_BACKGROUND_KEY ? -1 : 0;
    tri[k] = background[k] ? 0u : (uint)key;
    any_shown |= ~background[k];
#if SHADE_CLEARS_VISIBILITY
    /* only where something was drawn: background keys stay as they are,
     * which spares most of the buffer's write traffic (16 MB at 1080p) */
    if (!background[k]) vis[p0 + k] = CLS_BACKGROUND_KEY;
#endif
  }
  float4 bg = frame->background;
#if SKIP_BACKGROUND
  if (!any_shown) { /* all background: the common case at the image's edges */
    for (int k = 0; k < n; ++k) {
#if SHADE_OUTPUT_LDR
      out[p0 + k] = map_encode_pixel(frame, bg.xyz);
#else
      out[p0 + k] = (float4)(bg.xyz, 0.0f);
#endif
    }
    return;
  }
#else
  (void)any_shown; /* measurement variant: such groups are shaded and discarded */
#endif
  /* gather each lane's triangle, vertices, material (vectors built in registers) */
#define BG_LANE(k) background[k]
#define TRI(k) (triangles + tri[k])
#define V0(k) TRI(k)->v0
#define V1(k) TRI(k)->v1
#define V2(k) TRI(k)->v2
#define POLY(k) TRI(k)->polygon
#define MAT(k) objects[TRI(k)->object].material
#define MODEL(k) (int)objects[TRI(k)->object].shading
#define OBJ_FLAGS(k) (int)objects[TRI(k)->object].flags
#define BACK(k) ((setup[tri[k]].flags & CLS_TRI_BACK) ? -1 : 0)
  uint8 v0 = PER_LANE(uint8, V0), v1 = PER_LANE(uint8, V1), v2 = PER_LANE(uint8, V2);
  uint8 polygon = PER_LANE(uint8, POLY), mat = PER_LANE(uint8, MAT);
  lanes back = PER_LANE(int8, BACK);
  lanes shown = ~PER_LANE(int8, BG_LANE);
  /* Each lane's model; a model no shown lane uses costs nothing below. */
  int8 model = PER_LANE(int8, MODEL);
  lanes flat = shown & (model == CLS_SHADE_FLAT), gouraud = shown & (model == CLS_SHADE_GOURAUD);
  lanes phong = shown & (model == CLS_SHADE_PHONG);
  rvec3 P0 = gather3(positions, v0), P1 = gather3(positions, v1), P2 = gather3(positions, v2);
  MatX8 m;
  {
    global const ClsMaterial* mm[8] = {materials + mat.s0, materials + mat.s1, materials + mat.s2, materials + mat.s3,
                                       materials + mat.s4, materials + mat.s5, materials + mat.s6, materials + mat.s7};
    m.ka = PER_LANE(real, KA); m.kd = PER_LANE(real, KD); m.ks = PER_LANE(real, KS); m.n = PER_LANE(real, NE);
    m.blinn = PER_LANE(int8, BLINN);
    m.Od = gather3((global const float4*)materials + 0, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
    m.Os = gather3((global const float4*)materials + 1, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
  }
  /* each lane's ray, then the ray/plane barycentrics (shade.cl's ray_barycentrics) */
  real fi = (real)((float)i0) + (real)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  real fj = (real)((float)j);
#if ORTHOGRAPHIC
  rvec3 o = r3_add(r3_add(r3_splat(frame->ray_origin), r3_scale(r3_splat(frame->ray_dx), fi)),
                   r3_scale(r3_splat(frame->ray_dy), fj));
  rvec3 d = r3_splat(frame->ray_dir);
#else
  rvec3 o = r3_splat(frame->ray_origin);
  rvec3 d = r3_add(r3_add(r3_splat(frame->ray_dir), r3_scale(r3_splat(frame->ray_dx), fi)),
                   r3_scale(r3_splat(frame->ray_dy), fj));
#endif
  rvec3 e1 = r3_sub(P1, P0), e2 = r3_sub(P2, P0);
  rvec3 pv = r3_cross(d, e2);
  real det = r3_dot(e1, pv);
  lanes edge_on = det == 0.0f;
  real inv = 1.0f / select(det, (real)(1.0f), edge_on);
  rvec3 tv = r3_sub(o, P0);
  real b1 = select(r3_dot(tv, pv) * inv, (real)(1.0f / 3.0f), edge_on);
  real b2 = select(r3_dot(d, r3_cross(tv, e1)) * inv, (real)(1.0f / 3.0f), edge_on);
  real b0 = 1.0f - b1 - b2;
  rvec3 P = r3_blend(P0, P1, P2, b0, b1, b2);
  rvec3 I = r3((real)(0.0f), (real)(0.0f), (real)(0.0f));
#if HAS_PHONG
  if (any(phong)) { /* interpolated normal, the equation per pixel */
    rvec3 N0 = gather3(normals, v0), N1 = gather3(normals, v1), N2 = gather3(normals, v2);
    rvec3 Nface = gather3(poly_normals, polygon);
    rvec3 nrm = r3_blend(N0, N1, N2, b0, b1, b2);
    real len2 = r3_dot(nrm, nrm);
    /* SPEC §4: a zero interpolated normal falls back to the face normal */
    rvec3 N = r3_select(Nface, r3_scale(nrm, 1.0f / sqrt(select((real)(1.0f), len2, len2 > 0.0f))), len2 > 0.0f);
    N = r3_select(N, r3_neg(N), back);
#if ORTHOGRAPHIC
    rvec3 V = r3_splat(frame->ortho_view);
#else
    rvec3 toe = r3_sub(r3_splat(frame->eye), P);
    rvec3 V = r3_scale(toe, 1.0f / sqrt(r3_dot(toe, toe)));
#endif
    LightSumX8 s = illuminate_x8(lights, frame, P, N, V, &m);
    I = r3_select(I, r3_add(r3_mul(m.Od, s.D), r3_mul(m.Os, s.S)), phong);
  }
#endif
#if HAS_GOURAUD
  if (any(gouraud)) { /* D and Sp lit at the vertices, interpolated */
    real w0 = b0, w1 = b1, w2 = b2;
#if HAS_SCREEN_INTERP
    /* the chapter's affine screen-space weights, for lanes whose object asks
     * and whose triangle does not cross near or far (shade.cl's rule) */
    lanes want = gouraud & ((PER_LANE(int8, OBJ_FLAGS) & (int)CLS_OBJ_SCREEN_INTERP) != 0);
    if (any(want)) {
      int want_lane[8], use[8];
      float w_lane[8][3];
      vstore8(want, 0, want_lane);
      for (int k = 0; k < 8; ++k) {
        float3 w = (float3)(0.0f);
        use[k] = 0;
        if (want_lane[k]) {
          ClsTriangle t = triangles[tri[k]];
          float4 c0 = clip[t.v0], c1 = clip[t.v1], c2 = clip[t.v2];
          if (!(crosses_depth_range(c0) || crosses_depth_range(c1) || crosses_depth_range(c2))) {
            w = screen_barycentrics(frame, c0, c1, c2, (float2)((float)(i0 + k) + 0.5f, (float)j + 0.5f));
            use[k] = -1;
          }
        }
        w_lane[k][0] = w.x; w_lane[k][1] = w.y; w_lane[k][2] = w.z;
      }
#define USE(k) use[k]
#define W0(k) w_lane[k][0]
#define W1(k) w_lane[k][1]
#define W2(k) w_lane[k][2]
      lanes screen = PER_LANE(int8, USE);
      w0 = select(w0, PER_LANE(real, W0), screen);
      w1 = select(w1, PER_LANE(real, W1), screen);
      w2 = select(w2, PER_LANE(real, W2), screen);
    }
#endif
    uint8 side = select((uint8)(0), (uint8)(2), as_uint8(back));
    uint8 l0 = v0 * 4u + side, l1 = v1 * 4u + side, l2 = v2 * 4u + side;
    rvec3 D = r3_blend(gather3(vertex_lit, l0), gather3(vertex_lit, l1), gather3(vertex_lit, l2), w0, w1, w2);
    rvec3 Sp = r3_blend(gather3(vertex_lit, l0 + 1u), gather3(vertex_lit, l1 + 1u), gather3(vertex_lit, l2 + 1u),
                        w0, w1, w2);
    I = r3_select(I, r3_add(r3_mul(m.Od, D), Sp), gouraud);
  }
#endif
#if HAS_FLAT
  if (any(flat)) /* the polygon's colour, lit once at its centroid */
    I = r3_select(I, gather3(poly_colour, polygon * 2u + select((uint8)(0), (uint8)(1), as_uint8(back))), flat);
#endif
#if DEPTH_CUE
  {
    float4 cue = frame->cue;
    real dist = r3_dot(r3_sub(P, r3_splat(frame->eye)), r3_splat(frame->forward));
    real between = cue.z + (dist - cue.x) * (cue.w - cue.z) / (cue.y - cue.x);
    real f = select(select(between, (real)(cue.w), dist >= cue.y), (real)(cue.z), dist <= cue.x);
    I = r3_add(r3_scale(I, f), r3_scale(r3_splat(frame->cue_color), 1.0f - f));
  }
#endif
  I = r3_select(I, r3_splat(bg), PER_LANE(int8, BG_LANE));
#if SHADE_OUTPUT_LDR
  uint8 rgba = map_encode_x8(frame, I);
  if (n == 8) {
    vstore8(rgba, 0, (global uint*)(out + p0));
  } else {
    uint packed[8];
    vstore8(rgba, 0, packed);
    for (int k = 0; k < n; ++k) ((global uint*)out)[p0 + k] = packed[k];
  }
#else
  float ix[8], iy[8], iz[8];
  vstore8(I.x, 0, ix);
  vstore8(I.y, 0, iy);
  vstore8(I.z, 0, iz);
  for (int k = 0; k < n; ++k) out[p0 + k] = (float4)(ix[k], iy[k], iz[k], 0.0f);
#endif
}

#endif /* SHADE_SIMD */
