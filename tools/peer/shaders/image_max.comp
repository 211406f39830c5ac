/* scale_image: the largest channel value of the linear image, background
 * included (SPEC §2), as kernels/output.cl's image_max: each invocation takes
 * a BLOCK×BLOCK patch, each work group reduces in shared memory, one atomic
 * max per group. Values are ≥ 0 after max(·, 0), so their float bits order
 * like unsigned integers. The host zeroes peak_bits before the dispatch. */
#define BLOCK 4
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D u_linear;
layout(std430, binding = 2) buffer Peak { uint peak_bits; };
shared float partial[256];

void main() {
  ivec2 size = textureSize(u_linear, 0);
  ivec2 base = ivec2(gl_GlobalInvocationID.xy) * BLOCK;
  float m = 0.0;
  for (int y = 0; y < BLOCK; ++y)
    for (int x = 0; x < BLOCK; ++x) {
      ivec2 p = base + ivec2(x, y);
      if (p.x < size.x && p.y < size.y) {
        vec3 v = texelFetch(u_linear, p, 0).rgb;
        m = max(m, max(v.x, max(v.y, v.z)));
      }
    }
  uint li = gl_LocalInvocationIndex;
  partial[li] = m;
  barrier();
  for (uint s = 128u; s > 0u; s >>= 1) {
    if (li < s) partial[li] = max(partial[li], partial[li + s]);
    barrier();
  }
  if (li == 0u) atomicMax(peak_bits, floatBitsToUint(partial[0]));
}
