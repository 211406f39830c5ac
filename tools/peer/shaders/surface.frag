/* Fragment stage of every surface (SPEC §2, §3), as kernels/shade.cl shades
 * a visible pixel: flat takes its polygon's colour, Gouraud interpolates D
 * and Sp (perspective-correct, or in screen space), Phong interpolates
 * position and normal, renormalises (zero length: the polygon's normal,
 * SPEC §4) and evaluates the equation. Back faces of two-sided objects
 * (gl_FrontFacing false) use the -N side. Then depth cueing at the visible
 * point's distance, and, for 8-bit frames, the output mapping and encoding
 * (scale_image frames write linear values and map in map_encode.frag). */
in vec3 f_position;
#if SHADING == SHADE_PHONG
in vec3 f_normal;
#elif SHADING == SHADE_GOURAUD
in vec3 f_D0, f_S0, f_D1, f_S1;
#if SCREEN_INTERP
noperspective in vec3 f_sD0, f_sS0, f_sD1, f_sS1;
flat in int f_crosses;
#endif
#else
flat in vec3 f_I0, f_I1;
#endif

/* Per global triangle: its polygon's normal (Phong's fallback). */
layout(std430, binding = 3) readonly buffer TriangleNormals { vec4 triangle_normal[]; };

layout(location = 0) out vec4 o_colour;

/* Transparency (SPEC §8; TRANSPARENCY from shader_source.cpp): 1, a
 * screen-door object, opaque where its Bayer threshold (b + ½)/16 is below
 * 1 − kt and absent elsewhere; 2, one depth-peeling pass over the
 * layer-making objects (tools/peer/gl_transparency.h): the fragment must lie
 * in front of the opaque surface and behind the previous peel's layer, and
 * writes its front-to-back contribution and transmittance. */
#ifndef TRANSPARENCY
#define TRANSPARENCY 0
#endif
#if TRANSPARENCY != 0
uniform float u_kt;
#endif
#if TRANSPARENCY == 1
const int BAYER[16] = int[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
#elif TRANSPARENCY == 2
uniform vec3 u_Ot;
uniform bool u_filtered;
uniform bool u_first_peel;
layout(binding = 6) uniform sampler2D u_opaque_depth;
layout(binding = 7) uniform sampler2D u_previous_depth;
layout(location = 1) out vec4 o_transmittance;
#endif

void main() {
#if TRANSPARENCY == 1
  /* gl_FragCoord counts rows from the image's top row (clip y is negated) */
  ivec2 ij = ivec2(gl_FragCoord.xy);
  if (!((float(BAYER[4 * (ij.y & 3) + (ij.x & 3)]) + 0.5) / 16.0 < 1.0 - u_kt)) discard;
#elif TRANSPARENCY == 2
  ivec2 ij = ivec2(gl_FragCoord.xy);
  float z = gl_FragCoord.z;
  if (!(z < texelFetch(u_opaque_depth, ij, 0).r)) discard;
  if (!u_first_peel && !(z > texelFetch(u_previous_depth, ij, 0).r)) discard;
#endif
  vec3 P = f_position;
  bool back = !gl_FrontFacing;
  vec3 I;
#if SHADING == SHADE_FLAT
  I = back ? f_I1 : f_I0;
#elif SHADING == SHADE_GOURAUD
  vec3 D = back ? f_D1 : f_D0, Sp = back ? f_S1 : f_S0;
#if SCREEN_INTERP
  if (f_crosses == 0) {
    D = back ? f_sD1 : f_sD0;
    Sp = back ? f_sS1 : f_sS0;
  }
#endif
  I = u_Od * D + Sp;
#else
  vec3 n = f_normal;
  float len2 = dot(n, n);
  vec3 N = len2 > 0.0 ? n * inversesqrt(len2) : triangle_normal[u_first_triangle + gl_PrimitiveID].xyz;
#if SURFACE_DETAIL
  N = apply_surface_detail(P, N); /* surface_detail.glsl: the material at P, the bumped normal */
#endif
  if (back) N = -N;
  I = surface_colour(illuminate(P, N, view_vector(P)));
#endif
#if DEPTH_CUE
  I = apply_depth_cue(I, dot(P - eye.xyz, forward.xyz));
#endif
#if TRANSPARENCY == 2
  /* front to back: C += T ⊙ contribution, T ⊙= transmittance */
  o_colour = vec4(u_filtered ? I : (1.0 - u_kt) * I, 1.0);
  o_transmittance = vec4(u_filtered ? u_kt * u_Ot : vec3(u_kt), 1.0);
#elif OUTPUT_LDR
  o_colour = map_encode(I, 1.0);
#else
  o_colour = vec4(I, 1.0);
#endif
}
