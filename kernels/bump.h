/* Bump mapping (SPEC §6), width 1: the chapter's perturbed normal
 *   N′ = N + σ·(Bu·(N × Pv) − Bv·(N × Pu)) / |N|,  N = n̂·|Pu × Pv|,
 * σ = sign((Pu × Pv)·n̂) (+1 where it is 0), in object space, with B(u, v) = scale × the height
 * map's first channel, bilinear on level 0, and central differences one
 * texel apart: Bu = (B(u + 1/W, v) − B(u − 1/W, v))·W/2 (Bv likewise).
 * Pu, Pv are the triangle's, computed once per triangle on the host
 * (host/opencl/device_textures.cpp, bump_frames: w = 0 marks a singular uv
 * map, which keeps n̂). Since N/|N| = n̂ the sum is formed as
 * |Pu × Pv|·n̂ + σ·(Bu·(n̂ × Pv) − Bv·(n̂ × Pu)), the same vector.
 * Host twin: host/reference/bump (reftex); tests/opencl/texture_test.cpp.
 */

/* B at (u, v) */
CLS_INLINE float bump_height(const ClsTexture* tx, ClsTexLevel lv, global const uchar* texels, float2 uv) {
  return tx->bump_scale * height_bilinear(texels, lv, uv.x * (float)lv.width, uv.y * (float)lv.height, tx->wrap);
}

/* n̂ (unit, object space) perturbed at the bump map's (u, v); n̂ where the
 * map is singular or N′ vanishes. */
CLS_INLINE float3 bump_normal(const ClsTexture* tx, ClsTexLevel lv, global const uchar* texels, float2 uv, float4 Pu,
                              float4 Pv, float3 n) {
  if (Pu.w == 0.0f) return n;
  const float du = 1.0f / (float)lv.width, dv = 1.0f / (float)lv.height;
  const float Bu = (bump_height(tx, lv, texels, uv + (float2)(du, 0.0f)) -
                    bump_height(tx, lv, texels, uv - (float2)(du, 0.0f))) * ((float)lv.width * 0.5f);
  const float Bv = (bump_height(tx, lv, texels, uv + (float2)(0.0f, dv)) -
                    bump_height(tx, lv, texels, uv - (float2)(0.0f, dv))) * ((float)lv.height * 0.5f);
  const float3 c = cross(Pu.xyz, Pv.xyz);
  const float sigma = dot(c, n) >= 0.0f ? 1.0f : -1.0f; /* +1 on the fence, as the reference */
  const float3 N = length(c) * n + sigma * (Bu * cross(n, Pv.xyz) - Bv * cross(n, Pu.xyz));
  const float len2 = dot(N, N);
  return len2 > 0.0f && isfinite(len2) ? N / sqrt(len2) : n;
}
