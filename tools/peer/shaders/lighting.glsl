/* The chapter's illumination equation (SPEC §2), term by term as
 * kernels/lighting.cl computes it, in GLSL. Desktop GLSL floats are IEEE
 * single precision (highp) everywhere. The one deliberate difference: powers
 * use GLSL's pow(), as an OpenGL programmer would write them (llvmpipe
 * evaluates it as exp2(n·log2 x) with its own polynomials); the kernels use
 * their own inlined polynomials. */

/* x^n for x in [0, 1], n ≥ 0, with x^0 = 1 (also 0^0): GLSL leaves pow(0, n)
 * undefined for n ≤ 0, so both edges are spelt out, as SPEC §2 demands. */
float power(float x, float n) {
  if (n == 0.0) return 1.0;
  if (!(x > 0.0)) return 0.0;
  return pow(x, n);
}

/* fatt = min(1, 1/(c1 + c2·d + c3·d²)); a zero denominator gives 1. */
float attenuation(vec4 c, float d) {
  float den = c.x + d * (c.y + d * c.z);
  return den > 0.0 ? min(1.0, 1.0 / den) : 1.0;
}

/* Warn: max(-L·L', 0)^p, 0 outside the cone (cos γ < cos δ) or the flaps. */
float warn_spot(int i, int flags, vec3 P, vec3 L) {
  float cos_gamma = -dot(L, lights[i].direction.xyz);
  if ((flags & LF_CUTOFF) != 0 && cos_gamma < lights[i].params.y) return 0.0;
  if ((flags & LF_FLAPS) != 0) {
    if (any(lessThan(P, lights[i].flap_lo.xyz)) || any(greaterThan(P, lights[i].flap_hi.xyz))) return 0.0;
  }
  return power(max(cos_gamma, 0.0), lights[i].params.x);
}

/* Phong: (R·V)^n with R = 2N(N·L) - L. */
float phong_specular(vec3 N, vec3 L, vec3 V, float NoL, float n) {
  vec3 R = 2.0 * NoL * N - L;
  return power(max(dot(R, V), 0.0), n);
}

/* Blinn: (N·H)^n with H = (L+V)/|L+V|; 0 when L = -V. */
float blinn_specular(vec3 N, vec3 L, vec3 V, float n) {
  vec3 H = L + V;
  float len2 = dot(H, H);
  if (!(len2 > 0.0)) return 0.0;
  return power(max(dot(N, H) * inversesqrt(len2), 0.0), n);
}

/* I = Od ⊙ D + Os ⊙ S, with D = Ia·ka + Σ spot·fatt·Ip·kd·(N·L) and
 * S = Σ spot·fatt·Ip·ks·spec (Gouraud interpolates D and Os ⊙ S, SPEC §3). */
struct LightSum {
  vec3 D;
  vec3 S;
};

/* One light. kind and flags are literals in a specialised shader, so the
 * compiler drops the branches a light does not use. */
void accumulate_light(inout LightSum acc, int i, int kind, int flags, vec3 P, vec3 N, vec3 V) {
  vec3 L;
  float weight = 1.0;
  if (kind == LIGHT_DIRECTIONAL) {
    L = -lights[i].direction.xyz;
  } else {
    vec3 to_light = lights[i].position.xyz - P;
    float d2 = dot(to_light, to_light);
    if (!(d2 > 0.0)) return; /* the light is at the shaded point */
    float d = sqrt(d2);
    L = to_light / d;
    if ((flags & LF_ATTENUATION) != 0) weight = attenuation(lights[i].attenuation, d);
    if (kind == LIGHT_SPOT) weight *= warn_spot(i, flags, P, L);
  }
  float NoL = dot(N, L);
  if (!(NoL > 0.0) || weight == 0.0) return; /* Lambert's max(N·L, 0); no highlight there either */
  vec3 Ip = lights[i].intensity.xyz * weight;
  acc.D += Ip * (MAT_KD * NoL);
#if SPECULAR == SPEC_PHONG
  acc.S += Ip * (MAT_KS * phong_specular(N, L, V, NoL, u_n));
#elif SPECULAR == SPEC_BLINN
  acc.S += Ip * (MAT_KS * blinn_specular(N, L, V, u_n));
#endif
}

/* The lights of this program's pass (LIGHT_PASS, frame.glsl): all of them
 * and the ambient term (scenes without shadows, one pass); or, with shadowed
 * lights, the ambient term and the unshadowed lights (the first pass), or
 * one shadowed light alone (its pass, drawn where its stencil is 0).
 * FOR_EACH_LIGHT lists the pass's lights; the run-time loop skips the
 * shadowed ones in the first pass. */
LightSum illuminate(vec3 P, vec3 N, vec3 V) {
#if LIGHT_PASS == PASS_ONE_LIGHT
  LightSum acc = LightSum(vec3(0.0), vec3(0.0));
#else
  LightSum acc = LightSum(ambient.xyz * u_ka, vec3(0.0));
#endif
#if SPECIALISED_LIGHTS
#define ACCUMULATE(i, kind, flags) accumulate_light(acc, i, kind, flags, P, N, V);
  FOR_EACH_LIGHT(ACCUMULATE)
#else
  for (int i = 0; i < NUM_LIGHTS; ++i) {
#if LIGHT_PASS == PASS_UNSHADOWED
    if ((int(lights[i].params.w) & LF_SHADOWED) != 0) continue;
#endif
    accumulate_light(acc, i, int(lights[i].params.z), int(lights[i].params.w), P, N, V);
  }
#endif
  return acc;
}

vec3 surface_colour(LightSum s) { return MAT_OD * s.D + MAT_OS * s.S; }

/* V at P: toward the eye, or the constant direction of an orthographic camera. */
vec3 view_vector(vec3 P) {
#if ORTHOGRAPHIC
  return ortho_view.xyz;
#else
  return normalize(eye.xyz - P);
#endif
}

/* Depth cueing: I' = s·I + (1 - s)·Idc (df = db is a step at df). */
float depth_cue_factor(float dist) {
  if (dist <= cue.x) return cue.z;
  if (dist >= cue.y) return cue.w;
  return cue.z + (dist - cue.x) * (cue.w - cue.z) / (cue.y - cue.x);
}

/* A shadowed light's pass adds s·I_L only: the cue colour's share comes once,
 * with the first pass, so the passes sum to s·I + (1 - s)·Idc. */
vec3 apply_depth_cue(vec3 I, float dist) {
  float s = depth_cue_factor(dist);
#if LIGHT_PASS == PASS_ONE_LIGHT
  return s * I;
#else
  return s * I + (1.0 - s) * cue_color.xyz;
#endif
}
