/* Depth peeling's accumulation (tools/peer/gl_transparency.h), front to
 * back: with C the colour so far and T the transmittance so far (1 at the
 * start), one peeled layer adds T ⊙ its contribution and multiplies T by its
 * transmittance. FINAL: the opaque colour behind everything, C + T ⊙ opaque.
 * This is SPEC §8's recursion from the back, unrolled from the front:
 * interpolated layers contribute (1 − kt)·I and pass kt, filtered ones
 * contribute I and pass kt·Ot. */
layout(binding = 0) uniform sampler2D u_C;
layout(binding = 1) uniform sampler2D u_T;
layout(binding = 2) uniform sampler2D u_layer; /* FINAL: the opaque colour */
layout(binding = 3) uniform sampler2D u_layer_transmittance;
layout(location = 0) out vec4 o_C;
#if !FINAL
layout(location = 1) out vec4 o_T;
#endif

void main() {
  ivec2 ij = ivec2(gl_FragCoord.xy);
  vec3 C = texelFetch(u_C, ij, 0).rgb, T = texelFetch(u_T, ij, 0).rgb, L = texelFetch(u_layer, ij, 0).rgb;
#if FINAL
  o_C = vec4(C + T * L, 1.0);
#else
  o_C = vec4(C + T * L, 1.0);
  o_T = vec4(T * texelFetch(u_layer_transmittance, ij, 0).rgb, 1.0);
#endif
}
