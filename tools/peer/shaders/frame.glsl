/* What every stage of the peer sees: the scene's lights, the frame's camera
 * and depth cue (uniform blocks, filled once per frame), and the material of
 * the object being drawn (plain uniforms, set per draw). The same data as
 * the kernels' ClsLight / ClsFrame / ClsMaterial (kernels/clshade_types.h),
 * laid out std140 (tools/peer/gl_scene.h mirrors it on the host).
 *
 * Compile-time switches come from tools/peer/shader_source.cpp: NUM_LIGHTS,
 * LIGHT_ARRAY_SIZE, SPECIALISED_LIGHTS + FOR_EACH_LIGHT, SHADING, SPECULAR,
 * SCREEN_INTERP, ORTHOGRAPHIC, DEPTH_CUE, OUTPUT_LDR, MAPPING, ENCODING, and
 * LIGHT_PASS in scenes with shadowed lights. */
#define LIGHT_POINT 0
#define LIGHT_DIRECTIONAL 1
#define LIGHT_SPOT 2
#define LF_ATTENUATION 1
#define LF_CUTOFF 2
#define LF_FLAPS 4
#define LF_SHADOWED 8 /* set only in scenes with shadowed lights */

/* LIGHT_PASS: which lights a surface program sums (lighting.glsl). */
#define PASS_ALL 0
#define PASS_UNSHADOWED 1
#define PASS_ONE_LIGHT 2
#ifndef LIGHT_PASS
#define LIGHT_PASS PASS_ALL
#endif

#define SHADE_FLAT 0
#define SHADE_GOURAUD 1
#define SHADE_PHONG 2

#define SPEC_NONE 0
#define SPEC_PHONG 1
#define SPEC_BLINN 2

#define MAP_CLAMP 0
#define MAP_SCALE_PIXEL 1
#define MAP_SCALE_IMAGE 2
#define ENC_LINEAR 0
#define ENC_SRGB 1

struct Light {
  vec4 position;    /* point, spot */
  vec4 direction;   /* unit: the direction a directional light travels; a spot's axis L' */
  vec4 intensity;   /* Ip */
  vec4 attenuation; /* c1, c2, c3 */
  vec4 flap_lo;     /* flaps in world coordinates; open axes are ±FLT_MAX */
  vec4 flap_hi;
  vec4 params;      /* spot exponent p, cos(cutoff) (-2 without one), kind, flags */
};

layout(std140, binding = 0) uniform LightBlock { Light lights[LIGHT_ARRAY_SIZE]; };

layout(std140, binding = 1) uniform FrameBlock {
  mat4 view_projection; /* glm::lookAt · glm::perspective/ortho, then y negated: image row 0 is read back first */
  vec4 eye;
  vec4 forward;         /* unit, eye → target: dist = dot(P − eye, forward) */
  vec4 ortho_view;      /* V of an orthographic camera */
  vec4 ambient;         /* Ia */
  vec4 cue;             /* df, db, sf, sb */
  vec4 cue_color;       /* Idc */
};

/* The material of the object being drawn. */
uniform vec3 u_Od;
uniform vec3 u_Os;
uniform float u_ka;
uniform float u_kd;
uniform float u_ks;
uniform float u_n;
uniform bool u_two_sided;    /* cull none: back faces drawn, lit with -N */
uniform int u_first_triangle; /* the draw's first global triangle index (gl_PrimitiveID counts from 0) */

/* The material values lighting.glsl reads: the uniforms, unless
 * surface_detail.glsl (textured and solid-textured Phong surfaces) has
 * pointed them at the values it computes per fragment. */
#ifndef SURFACE_DETAIL
#define SURFACE_DETAIL 0
#endif
#ifndef DETAIL_UV_SCREEN
#define DETAIL_UV_SCREEN 0
#endif
#ifndef MAT_OD
#define MAT_OD u_Od
#define MAT_OS u_Os
#define MAT_KD u_kd
#define MAT_KS u_ks
#endif
