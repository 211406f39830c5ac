/* The chapter's illumination equation (SPEC §2), one function per term, in
 * float. The host twin is host/reference/illumination.cpp (double).
 *
 * Compile-time switches (set by host/opencl/specialisation.cpp):
 *   POW_METHOD       how x^n is computed for specular and spot exponents
 *   HAS_SPECULAR     some material has ks > 0
 *   HAS_PHONG_SPEC / HAS_BLINN_SPEC   which specular models occur
 *   ORTHOGRAPHIC     V is constant
 *   SPECIALISED_LIGHTS  light kinds and flags are compile-time constants
 *   LIGHT_CULL       cheap tests first: a light that cannot reach the point
 *                    skips the spot and specular powers (same results)
 *   HAS_LIGHT_THRESHOLD / LIGHT_THRESHOLD   skip a light whose contribution's
 *                    bound is below LIGHT_THRESHOLD (approximate)
 *   DOUBLE_ACCUMULATION  D and S summed in double (needs cl_khr_fp64)
 */
#ifndef POW_METHOD
#define POW_METHOD 4
#endif
#define POW_BUILTIN 0 /* pow(): PoCL's is correct for all x, and slow */
#define POW_POWR 1    /* powr(): x ≥ 0 only, which is all we need */
#define POW_EXP2_LOG2 2 /* exp2(n·log2 x): a few ulp for x in (0, 1] */
#define POW_NATIVE 3  /* native_powr(): full precision on PoCL 3.1 */
#define POW_POLY 4    /* our own log2/exp2 polynomials: inlined, no library calls */
#define POW_SQUARING 5 /* integer n < 2^16 by binary exponentiation, else POW_POLY */
#ifndef LIGHT_CULL
#define LIGHT_CULL 1
#endif
#ifndef HAS_LIGHT_THRESHOLD
#define HAS_LIGHT_THRESHOLD 0
#endif
#ifndef DOUBLE_ACCUMULATION
#define DOUBLE_ACCUMULATION 0
#endif

/* log2 x for a normal x > 0: x = 2^e·m with m in [√½, √2), then
 * log2 m = (2/ln 2)·atanh(t), t = (m-1)/(m+1), |t| ≤ 0.172, four odd terms:
 * truncation below 4e-8. */
CLS_INLINE float poly_log2(float x) {
  int bits = as_int(x);
  int e = ((bits >> 23) & 0xff) - 127;
  float m = as_float((bits & 0x007fffff) | 0x3f800000); /* [1, 2) */
  if (m > 1.41421356f) {
    m *= 0.5f;
    e += 1;
  }
  float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  float series = t * (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f))));
  return (float)e + 2.88539008f * series; /* 2/ln 2 */
}

/* 2^y for y ≤ 0 (all that x^n with x ≤ 1 needs; also fine up to 127):
 * y = i + f with f in [-½, ½], 2^f by its Taylor series to degree 7
 * (truncation below 3e-9), 2^i put into the exponent bits. */
CLS_INLINE float poly_exp2(float y) {
  if (y < -126.0f) return 0.0f;
  float i = rint(y), f = (y - i) * 0.693147181f; /* f·ln 2 */
  float p = 1.0f + f * (1.0f + f * (0.5f + f * (1.0f / 6.0f + f * (1.0f / 24.0f + f * (1.0f / 120.0f +
            f * (1.0f / 720.0f + f * (1.0f / 5040.0f)))))));
  return p * as_float(((int)i + 127) << 23);
}

/* Largest exponent POW_SQUARING takes by squaring: 16 bits, 16 steps. */
#define CLS_SQUARING_LIMIT 65536.0f

/* x^n for x in [0, 1], n ≥ 0, with x^0 = 1 (also 0^0) as SPEC §2 says. */
CLS_INLINE float power(float x, float n) {
  if (n == 0.0f) return 1.0f;
  if (!(x > 0.0f)) return 0.0f;
#if POW_METHOD == POW_SQUARING
  if (n < CLS_SQUARING_LIMIT && n == rint(n)) {
    /* binary exponentiation over the bits of n, lowest first: about
     * log2 n squarings; relative error about n·2^-24 (each squaring doubles
     * the relative error of what it squares) */
    uint e = (uint)n;
    float r = 1.0f, b = x;
    for (;;) {
      if (e & 1u) r *= b;
      e >>= 1;
      if (e == 0u) break;
      b *= b;
    }
    return r;
  }
  return poly_exp2(n * poly_log2(x));
#elif POW_METHOD == POW_BUILTIN
  return pow(x, n);
#elif POW_METHOD == POW_POWR
  return powr(x, n);
#elif POW_METHOD == POW_NATIVE
  return native_powr(x, n);
#elif POW_METHOD == POW_POLY
  return poly_exp2(n * poly_log2(x));
#else
  return exp2(n * log2(x));
#endif
}

/* Light-source attenuation: fatt = min(1, 1/(c1 + c2·d + c3·d²)). */
CLS_INLINE float attenuation(float4 c, float d) {
  float den = c.x + d * (c.y + d * c.z);
  return den > 0.0f ? fmin(1.0f, 1.0f / den) : 1.0f;
}

/* Warn's spotlight: (cos γ)^p = max(-L·L', 0)^p, cut by the cone and flaps. */
CLS_INLINE float warn_spot(global const ClsLight* light, uint flags, float3 P, float3 L) {
  float cos_gamma = -dot(L, light->direction.xyz);
  if ((flags & CLS_LF_CUTOFF) && cos_gamma < light->cos_cutoff) return 0.0f;
  if (flags & CLS_LF_FLAPS) {
    if (any(isless(P, light->flap_lo.xyz)) || any(isgreater(P, light->flap_hi.xyz))) return 0.0f;
  }
  return power(fmax(cos_gamma, 0.0f), light->exponent);
}

/* The spot's cheap tests, before its power (LIGHT_CULL): 0 outside the cone
 * or the flaps, and behind the reflector when p > 0 (0^p = 0). */
CLS_INLINE bool spot_reaches(global const ClsLight* light, uint flags, float3 P, float cos_gamma) {
  if ((flags & CLS_LF_CUTOFF) && cos_gamma < light->cos_cutoff) return false;
  if (flags & CLS_LF_FLAPS) {
    if (any(isless(P, light->flap_lo.xyz)) || any(isgreater(P, light->flap_hi.xyz))) return false;
  }
  return light->exponent == 0.0f || cos_gamma > 0.0f;
}

#if HAS_LIGHT_THRESHOLD
/* The approximate skip: with N·L ≤ 1 and spec ≤ 1, a light adds at most
 * bound·max(Ip)·(kd·max(Od) + ks·max(Os)) to any channel of I, where bound
 * is fatt times the spot factor or a bound of it. material_bound is the
 * last factor (material_threshold_bound). */
CLS_INLINE bool above_threshold(float bound, global const ClsLight* light, float material_bound) {
  float4 Ip = light->intensity;
  return bound * (fmax(fmax(Ip.x, Ip.y), Ip.z) * material_bound) >= LIGHT_THRESHOLD;
}
/* A bound of the spot factor max(cos γ, 0)^p before its power: cos γ for p ≥ 1, else 1. */
CLS_INLINE float spot_bound(global const ClsLight* light, float cos_gamma) {
  return light->exponent >= 1.0f ? fmax(cos_gamma, 0.0f) : 1.0f;
}
CLS_INLINE float material_threshold_bound(global const ClsMaterial* m) {
  return m->kd * fmax(fmax(m->Od.x, m->Od.y), m->Od.z) + m->ks * fmax(fmax(m->Os.x, m->Os.y), m->Os.z);
}
#endif

/* Phong: (R·V)^n with R = 2N(N·L) - L. */
CLS_INLINE float phong_specular(float3 N, float3 L, float3 V, float NoL, float n) {
  float3 R = 2.0f * NoL * N - L;
  return power(fmax(dot(R, V), 0.0f), n);
}

/* Blinn: (N·H)^n with H = (L+V)/|L+V|; 0 when L = -V. */
CLS_INLINE float blinn_specular(float3 N, float3 L, float3 V, float n) {
  float3 H = L + V;
  float len2 = dot(H, H);
  if (!(len2 > 0.0f)) return 0.0f;
  return power(fmax(dot(N, H) * rsqrt(len2), 0.0f), n);
}

/* What one evaluation of the equation sums: I = Od ⊙ D + Os ⊙ S, with
 * D = Ia·ka + Σ spot·fatt·Ip·kd·(N·L) and S = Σ spot·fatt·Ip·ks·spec. */
typedef struct {
  float3 D;
  float3 S;
} LightSum;

/* The running sums: float, or double with DOUBLE_ACCUMULATION (each term is
 * a float product Ip·(k·x) of two floats, exact in double, then one double
 * rounding per addition). */
#if DOUBLE_ACCUMULATION
typedef struct {
  double3 D, S;
} LightAcc;
#define CLS_ACC_ADD(sum, Ip, k) (sum) += convert_double3(Ip) * (double)(k)
#define CLS_ACC_AMBIENT(Ia, ka) (convert_double3(Ia) * (double)(ka))
#define CLS_ACC_ZERO ((double3)(0.0))
#define CLS_ACC_RESULT(sum) convert_float3(sum)
#else
typedef LightSum LightAcc;
#define CLS_ACC_ADD(sum, Ip, k) (sum) += (Ip) * (k)
#define CLS_ACC_AMBIENT(Ia, ka) ((Ia) * (ka))
#define CLS_ACC_ZERO ((float3)(0.0f))
#define CLS_ACC_RESULT(sum) (sum)
#endif

CLS_INLINE LightAcc light_sum_ambient(float3 Ia, float ka) {
  LightAcc s;
  s.D = CLS_ACC_AMBIENT(Ia, ka);
  s.S = CLS_ACC_ZERO;
  return s;
}

/* The specular term of one light and the additions, once the light's
 * weight spot·fatt is known and N·L > 0. */
CLS_INLINE void add_light(LightAcc* acc, global const ClsLight* light, float weight, float3 N, float3 L, float3 V,
                          float NoL, global const ClsMaterial* m) {
  float3 Ip = light->intensity.xyz * weight;
  CLS_ACC_ADD(acc->D, Ip, m->kd * NoL);
#if HAS_SPECULAR
  float spec;
#if HAS_PHONG_SPEC && HAS_BLINN_SPEC
  spec = m->specular == CLS_SPEC_BLINN ? blinn_specular(N, L, V, m->n) : phong_specular(N, L, V, NoL, m->n);
#elif HAS_BLINN_SPEC
  spec = blinn_specular(N, L, V, m->n);
#else
  spec = phong_specular(N, L, V, NoL, m->n);
#endif
  CLS_ACC_ADD(acc->S, Ip, m->ks * spec);
#endif
}

/* One light's diffuse and specular contribution. kind and flags are
 * compile-time constants in a specialised kernel, so the unused branches
 * vanish. material_bound: material_threshold_bound(m) (used only with
 * HAS_LIGHT_THRESHOLD). */
#if LIGHT_CULL
/* The cheap tests that can make the contribution zero come first — d = 0,
 * N·L ≤ 0, the cone, the flaps, behind a spot with p > 0 —, then
 * attenuation, the spot power, the specular power. Every value is computed
 * by the same expression as in the order below, so the results are the
 * same bit for bit (tests/app/scenes_test.cpp). */
CLS_INLINE void accumulate_light(LightAcc* acc, global const ClsLight* light, uint kind, uint flags,
                                 float3 P, float3 N, float3 V, global const ClsMaterial* m, float material_bound) {
  float3 L;
  float weight = 1.0f, d = 0.0f, cos_gamma = 0.0f;
  if (kind == CLS_LIGHT_DIRECTIONAL) {
    L = -light->direction.xyz;
  } else {
    float3 to_light = light->position.xyz - P;
    float d2 = dot(to_light, to_light);
    if (!(d2 > 0.0f)) return; /* the light is at the shaded point */
    d = sqrt(d2);
    L = to_light / d;
  }
  float NoL = dot(N, L);
  if (!(NoL > 0.0f)) return; /* Lambert's max(N·L, 0); spec is 0 there too */
  if (kind == CLS_LIGHT_SPOT) {
    cos_gamma = -dot(L, light->direction.xyz);
    if (!spot_reaches(light, flags, P, cos_gamma)) return;
  }
  if (kind != CLS_LIGHT_DIRECTIONAL && (flags & CLS_LF_ATTENUATION)) weight = attenuation(light->attenuation, d);
  if (kind == CLS_LIGHT_SPOT) {
#if HAS_LIGHT_THRESHOLD
    if (!above_threshold(weight * spot_bound(light, cos_gamma), light, material_bound)) return;
#endif
    weight *= power(fmax(cos_gamma, 0.0f), light->exponent);
  }
  if (weight == 0.0f) return;
#if HAS_LIGHT_THRESHOLD
  if (!above_threshold(weight, light, material_bound)) return;
#endif
  add_light(acc, light, weight, N, L, V, NoL, m);
}
#else
/* The order before LIGHT_CULL (kept to measure what it saves): attenuation
 * and the spot factor first, N·L after. */
CLS_INLINE void accumulate_light(LightAcc* acc, global const ClsLight* light, uint kind, uint flags,
                                 float3 P, float3 N, float3 V, global const ClsMaterial* m, float material_bound) {
  float3 L;
  float weight = 1.0f;
  if (kind == CLS_LIGHT_DIRECTIONAL) {
    L = -light->direction.xyz;
  } else {
    float3 to_light = light->position.xyz - P;
    float d2 = dot(to_light, to_light);
    if (!(d2 > 0.0f)) return; /* the light is at the shaded point */
    float d = sqrt(d2);
    L = to_light / d;
    if (flags & CLS_LF_ATTENUATION) weight = attenuation(light->attenuation, d);
    if (kind == CLS_LIGHT_SPOT) {
#if HAS_LIGHT_THRESHOLD
      if (!above_threshold(weight * spot_bound(light, -dot(L, light->direction.xyz)), light, material_bound)) return;
#endif
      weight *= warn_spot(light, flags, P, L);
    }
  }
  float NoL = dot(N, L);
  if (!(NoL > 0.0f) || weight == 0.0f) return; /* Lambert's max(N·L, 0); spec is 0 there too */
#if HAS_LIGHT_THRESHOLD
  if (!above_threshold(weight, light, material_bound)) return;
#endif
  add_light(acc, light, weight, N, L, V, NoL, m);
}
#endif

/* The sum over the scene's lights. Specialised: one call per light with its
 * kind and flags as constants (FOR_EACH_LIGHT and LIGHT_KIND_i / LIGHT_FLAGS_i
 * come from the host). Generic: a loop reading them from the light records. */
CLS_INLINE LightSum illuminate(global const ClsLight* lights, constant ClsFrame* frame, float3 P, float3 N,
                           float3 V, global const ClsMaterial* m) {
  LightAcc acc = light_sum_ambient(frame->ambient.xyz, m->ka);
#if HAS_LIGHT_THRESHOLD
  const float mb = material_threshold_bound(m);
#else
  const float mb = 0.0f;
#endif
#if SPECIALISED_LIGHTS
#define CLS_ACCUMULATE(i) accumulate_light(&acc, &lights[i], LIGHT_KIND_##i, LIGHT_FLAGS_##i, P, N, V, m, mb);
  FOR_EACH_LIGHT(CLS_ACCUMULATE)
#undef CLS_ACCUMULATE
#else
  for (uint i = 0; i < frame->num_lights; ++i)
    accumulate_light(&acc, &lights[i], lights[i].kind, lights[i].flags, P, N, V, m, mb);
#endif
  LightSum s;
  s.D = CLS_ACC_RESULT(acc.D);
  s.S = CLS_ACC_RESULT(acc.S);
  return s;
}

CLS_INLINE float3 surface_colour(LightSum s, global const ClsMaterial* m) {
  return m->Od.xyz * s.D + m->Os.xyz * s.S;
}

/* Depth cueing: I' = s·I + (1 - s)·Idc, s from the front/back planes. */
CLS_INLINE float depth_cue_factor(float4 cue, float dist) {
  if (dist <= cue.x) return cue.z;
  if (dist >= cue.y) return cue.w;
  return cue.z + (dist - cue.x) * (cue.w - cue.z) / (cue.y - cue.x);
}

CLS_INLINE float3 apply_depth_cue(constant ClsFrame* frame, float3 I, float dist) {
  float s = depth_cue_factor(frame->cue, dist);
  return s * I + (1.0f - s) * frame->cue_color.xyz;
}

/* V at P: toward the eye, or the constant direction of an orthographic camera. */
CLS_INLINE float3 view_vector(constant ClsFrame* frame, float3 P) {
#if ORTHOGRAPHIC
  return frame->ortho_view.xyz;
#else
  return normalize(frame->eye.xyz - P);
#endif
}
