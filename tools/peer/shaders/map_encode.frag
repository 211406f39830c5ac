/* scale_image frames: every pixel of the linear image divided by the image's
 * largest channel value when that exceeds 1 (image_max.comp), then clamped
 * and encoded. Same pixel grid as the surfaces: gl_FragCoord addresses the
 * linear texel. */
layout(binding = 0) uniform sampler2D u_linear;
layout(std430, binding = 2) readonly buffer Peak { uint peak_bits; };
layout(location = 0) out vec4 o_colour;

void main() {
  vec3 I = texelFetch(u_linear, ivec2(gl_FragCoord.xy), 0).rgb;
  float peak = uintBitsToFloat(peak_bits);
  o_colour = map_encode(I, peak > 1.0 ? 1.0 / peak : 1.0);
}
