/* The chapter's illumination equation (SPEC §2), one function per term, in
 * float: kernels/shading_terms.h, included here at width 1 (power_w1,
 * illuminate_w1, ...: the vertex, polygon and per-pixel stages) and width 8
 * (power_w8, ...: shade_x8.cl). The host twin is
 * host/reference/illumination.cpp (double).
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
 *   HAS_SHADOWS / SHADOWED_LIGHTS  lights with shadows: S_L from the mask
 *   FLAT_SPLIT       flat polygons store D and Sp (textured flat objects)
 *   HAS_TEXTURING (HAS_TEXTURES, HAS_BUMP, HAS_SOLID)  kernels/surface_textures.h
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
/* HAS_SHADOWS: some light casts shadows; SHADOWED_LIGHTS of them, each with
 * its bit of the per-pixel shadow mask (CLS_LIGHT_SHADOW_BIT). */
#ifndef HAS_SHADOWS
#define HAS_SHADOWS 0
#endif
#ifndef SHADOWED_LIGHTS
#define SHADOWED_LIGHTS 0
#endif
/* SHADOW_WORDS 2 (33-64 shadowed lights): a point's shadow bits are a ulong
 * (the two planes of CLS_SHADOW_PLANE joined); else the 32-bit word of
 * before, so such scenes compile to the same code. */
#ifndef SHADOW_WORDS
#define SHADOW_WORDS 1
#endif
#if SHADOW_WORDS > 1
#define cls_shadow_w1 ulong
#define cls_shadow_w8 ulong8
#define CLS_SHADOW_ALL (~0ul)
/* lanes of an 8-wide shadow word whose bit k is clear, as an int8 mask */
#define CLS_SHADOW_CLEAR_W8(word, k) (convert_int8((word >> k) & 1ul) == 0)
#else
#define cls_shadow_w1 uint
#define cls_shadow_w8 uint8
#define CLS_SHADOW_ALL 0xffffffffu
#define CLS_SHADOW_CLEAR_W8(word, k) (as_int8((word >> k) & 1u) == 0) /* identifiers only: the text of before */
#endif
/* Gouraud's and flat shading's stored terms (SPEC §3): the sum of the
 * unshadowed lights (with the ambient term) first, then each shadowed
 * light's own, which the pixel's S_L multiplies. Per vertex: D, Sp front;
 * D, Sp back; per polygon: front, back colour. */
#define CLS_VERTEX_LIT_STRIDE (4 * (1 + SHADOWED_LIGHTS))
/* FLAT_SPLIT (a flat object's material has an Od texture or a solid
 * texture): each polygon entry holds D and Sp instead of one colour, and
 * shade forms Od ⊙ D + Sp with the pixel's Od (docs/decisions.md). */
#ifndef FLAT_SPLIT
#define FLAT_SPLIT 0
#endif
#define CLS_POLY_TERMS (FLAT_SPLIT ? 2 : 1)
#define CLS_POLY_COLOUR_STRIDE (2 * (1 + SHADOWED_LIGHTS) * CLS_POLY_TERMS)

/* Largest exponent POW_SQUARING takes by squaring: 16 bits, 16 steps. */
#define CLS_SQUARING_LIMIT 65536.0f

#define CLS_WIDTH 1
#include "shading_terms.h"
#define CLS_WIDTH 8
#include "shading_terms.h"

/* A material's inputs at width 1 (shade_x8.cl gathers eight). */
CLS_INLINE ClsMaterialInputs_w1 material_inputs_w1(global const ClsMaterial* m) {
  ClsMaterialInputs_w1 r;
  r.Od = v3_of_w1(m->Od);
  r.Os = v3_of_w1(m->Os);
  r.ka = m->ka;
  r.kd = m->kd;
  r.ks = m->ks;
  r.n = m->n;
  r.blinn = m->specular == CLS_SPEC_BLINN;
  return r;
}

/* The surface record at width 1 for a point with its normal, V from the
 * camera, material inputs filled (the vertex and polygon stages). */
CLS_INLINE ClsSurface_w1 surface_at_w1(constant ClsFrame* frame, float4 P, float4 N, global const ClsMaterial* m) {
  ClsSurface_w1 s;
  s.P = v3_of_w1(P);
  s.N = v3_of_w1(N);
  s.V = view_vector_w1(frame, s.P);
  s.material = material_inputs_w1(m);
#if HAS_SHADOWS
  s.shadow = CLS_SHADOW_ALL; /* the stored sums leave the shadowed lights out: each has its own terms */
#endif
  return s;
}

/* xyz, 0 */
CLS_INLINE float4 float4_of_w1(vec3_w1 v) { return (float4)(v.x, v.y, v.z, 0.0f); }
