/* Probe kernels of the texturing stage: each runs one kernel-side function
 * of texture_sampling.h, texture_coords.h, bump.h or solid_noise.h on
 * arrays of inputs, so tests/opencl/texture_test.cpp can compare it with
 * the reference's twin (host/reference/, double) on thousands of random
 * cases. Built only by the tests, into a program with HAS_TEXTURING. */
#if HAS_TEXTURING

/* One texture sample per work-item: in[k] = (u, v, λ, unused), the
 * texture record textures[0] says filter and wrap; area reads its four
 * corners (s, t on level 0, absolute) from quads[4k … 4k+3]. */
kernel void probe_texture_sample(global const ClsTexture* textures, global const ClsTexLevel* levels,
                                 global const uchar* texels, global const float4* in, global const float2* quads,
                                 global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  const ClsTexture tx = textures[0];
  global const ClsTexLevel* lv = levels + tx.first_level;
  const float2 uv = in[k].xy;
  float3 c;
  if (tx.filter == CLS_FILTER_NEAREST) {
    c = tex_nearest(texels, lv[0], uv.x * (float)lv[0].width, uv.y * (float)lv[0].height, tx.wrap);
  } else if (tx.filter == CLS_FILTER_BILINEAR) {
    c = tex_level_bilinear(texels, lv[0], uv, tx.wrap);
  } else if (tx.filter == CLS_FILTER_TRILINEAR) {
    c = tex_trilinear(texels, lv, (int)tx.levels, uv, in[k].z, tx.wrap);
  } else {
    const float3 mean = tex_fetch(texels, lv[tx.levels - 1], 0, 0);
    float2 centre = 0.25f * (quads[4 * k] + quads[4 * k + 1] + quads[4 * k + 2] + quads[4 * k + 3]);
    float2 origin = floor(centre), corner[4];
    for (int q = 0; q < 4; ++q) corner[q] = quads[4 * k + q] - origin;
    c = tex_area(texels, lv[0], corner, origin, centre - origin, tx.wrap, mean);
  }
  out[k] = (float4)(c, 0.0f);
}

/* Level of detail and coordinates at a pixel: per work-item a triangle
 * (world vertices tri[3k … 3k+2], their uv tri_uv[3k … 3k+2]) and a pixel
 * pix[k]; textures[0] gives mapping and scale, object_space[0] the object.
 * out[2k] = (u, v, λ, infinite), out[2k+1] = (∂u/∂x, ∂u/∂y, ∂v/∂x, ∂v/∂y). */
kernel void probe_texture_coord(constant ClsFrame* frame, global const ClsTexture* textures,
                                global const ClsObjectSpace* object_space, global const ClsTexLevel* levels,
                                global const float4* tri, global const float2* tri_uv, global const int2* pix,
                                global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  const ClsTexture tx = textures[0];
  const float3 P0 = tri[3 * k].xyz, P1 = tri[3 * k + 1].xyz, P2 = tri[3 * k + 2].xyz;
  vec3_w1 o, d;
  const int i = pix[k].x, j = pix[k].y;
  pixel_ray_w1(frame, (float)i, (float)j, &o, &d);
  const vec3_w1 b = ray_barycentrics_w1(o, d, P0, P1, P2, 0);
  const float3 P = v3_blend_w1(P0, P1, P2, b);
  const ClsTexPixel px = tex_pixel(frame, object_space, P0, P1, P2, P, b, i, j, 0, b, (float4)(0.0f));
  const ClsTexCoord c = tex_coord(&tx, &px, object_space, tri_uv[3 * k], tri_uv[3 * k + 1], tri_uv[3 * k + 2]);
  const float lambda = c.infinite ? INFINITY : tex_lambda(c.uv_dx, c.uv_dy, levels[tx.first_level]);
  out[2 * k] = (float4)(c.uv, lambda, (float)c.infinite);
  out[2 * k + 1] = (float4)(c.uv_dx.x, c.uv_dy.x, c.uv_dx.y, c.uv_dy.y);
}

/* Bump: in[3k] = (n̂, u), in[3k+1] = (Pu, v), in[3k+2] = (Pv, 1, or 0 for
 * a singular map); out[k] = N′ (object space, unit). */
kernel void probe_bump_normal(global const ClsTexture* textures, global const ClsTexLevel* levels,
                              global const uchar* texels, global const float4* in, global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  const ClsTexture tx = textures[0];
  const float4 a = in[3 * k], b = in[3 * k + 1], c = in[3 * k + 2];
  const float3 n = bump_normal(&tx, levels[tx.first_level], texels, (float2)(a.w, b.w), (float4)(b.xyz, c.w),
                               (float4)(c.xyz, c.w), a.xyz);
  out[k] = (float4)(n, 0.0f);
}

/* Noise, turbulence and the solid colour at p = in[k].xyz (octaves in .w):
 * out[k] = (noise, turbulence, the solid texture solids[0]'s t, unused). */
kernel void probe_solid(global const ClsSolid* solids, global const float4* in, global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  const float3 p = in[k].xyz;
  out[k] = (float4)(perlin_noise(p), perlin_turbulence(p, (int)in[k].w), solid_pattern_t(solids, p), 0.0f);
}

/* The solid textures' point (solid_point.h) at pixel pix[k] on the plane of
 * the triangle tri[3k … 3k+2], object object_space[0]: out[3k] at width 1,
 * out[3k+1] at width 8 (work-item 8g takes cases 8g … 8g+7; count a
 * multiple of 8), out[3k+2] the float point to_object · P (os_point) it
 * replaced. */
kernel void probe_solid_point(constant ClsFrame* frame, global const ClsObjectSpace* object_space,
                              global const float4* tri, global const int2* pix, global float4* out, uint count) {
  uint k = get_global_id(0);
  if (k >= count) return;
  const float3 P0 = tri[3 * k].xyz, P1 = tri[3 * k + 1].xyz, P2 = tri[3 * k + 2].xyz;
  vec3_w1 o, d;
  pixel_ray_w1(frame, (float)pix[k].x, (float)pix[k].y, &o, &d);
  const float3 P = v3_blend_w1(P0, P1, P2, ray_barycentrics_w1(o, d, P0, P1, P2, is_sliver_w1(P0, P1, P2)));
  const float3 old = os_point(object_space, P);
  out[3 * k] = (float4)(solid_point_w1(frame, object_space, P0, P1, P2, P, (float)pix[k].x, (float)pix[k].y), 0.0f);
  out[3 * k + 2] = (float4)(old, 0.0f);
  if (k % 8 != 0) return;
  float ax[8], ay[8], az[8], bx[8], by[8], bz[8], cx[8], cy[8], cz[8], fi[8], fj[8], qx[8], qy[8], qz[8];
  for (int l = 0; l < 8; ++l) {
    const uint c = k + l;
    ax[l] = tri[3 * c].x, ay[l] = tri[3 * c].y, az[l] = tri[3 * c].z;
    bx[l] = tri[3 * c + 1].x, by[l] = tri[3 * c + 1].y, bz[l] = tri[3 * c + 1].z;
    cx[l] = tri[3 * c + 2].x, cy[l] = tri[3 * c + 2].y, cz[l] = tri[3 * c + 2].z;
    fi[l] = (float)pix[c].x, fj[l] = (float)pix[c].y;
    const float3 A = tri[3 * c].xyz, B = tri[3 * c + 1].xyz, C = tri[3 * c + 2].xyz;
    vec3_w1 lo, ld;
    pixel_ray_w1(frame, fi[l], fj[l], &lo, &ld);
    const float3 q = v3_blend_w1(A, B, C, ray_barycentrics_w1(lo, ld, A, B, C, is_sliver_w1(A, B, C)));
    qx[l] = q.x, qy[l] = q.y, qz[l] = q.z;
  }
  const vec3_w8 p = solid_point_w8(frame, object_space, v3_w8(vload8(0, ax), vload8(0, ay), vload8(0, az)),
                                   v3_w8(vload8(0, bx), vload8(0, by), vload8(0, bz)),
                                   v3_w8(vload8(0, cx), vload8(0, cy), vload8(0, cz)),
                                   v3_w8(vload8(0, qx), vload8(0, qy), vload8(0, qz)), vload8(0, fi), vload8(0, fj));
  float px[8], py[8], pz[8];
  vstore8(p.x, 0, px), vstore8(p.y, 0, py), vstore8(p.z, 0, pz);
  for (int l = 0; l < 8; ++l) out[3 * (k + l) + 1] = (float4)(px[l], py[l], pz[l], 0.0f);
}

/* Layout check of the texturing records as the kernel compiler sees them. */
kernel void probe_texture_layout(global uint* out) {
  out[0] = sizeof(ClsTexLevel);
  out[1] = sizeof(ClsTexture);
  out[2] = sizeof(ClsMaterialTextures);
  out[3] = sizeof(ClsSolid);
  out[4] = sizeof(ClsObjectSpace);
  out[5] = __builtin_offsetof(ClsTexture, mapping);
  out[6] = __builtin_offsetof(ClsTexture, bump_scale);
  out[7] = __builtin_offsetof(ClsMaterialTextures, bump);
  out[8] = __builtin_offsetof(ClsSolid, octaves);
  out[9] = __builtin_offsetof(ClsObjectSpace, box_lo);
}

/* texture_lanes.h at both widths: per work-item 8 cases (count a multiple
 * of 8). in[k] = (y, x, p.x, p.y), in2[k] = (p.z, mapping, axis, unused)
 * with the box of object_space[0]; out[k] = (atan2 width 1, width 8,
 * u, v width 1), out2[k] = (u, v width 8, unused, unused). */
kernel void probe_texture_lanes(global const ClsObjectSpace* object_space, global const float4* in,
                                global const float4* in2, global float4* out, global float4* out2, uint count) {
  const uint g = get_global_id(0), k0 = 8 * g;
  if (k0 >= count) return;
  const float3 lo = object_space->box_lo.xyz, hi = object_space->box_hi.xyz;
  float y[8], x[8], px[8], py[8], pz[8];
  for (int k = 0; k < 8; ++k) {
    const float4 a = in[k0 + k], b = in2[k0 + k];
    y[k] = a.x, x[k] = a.y, px[k] = a.z, py[k] = a.w, pz[k] = b.x;
  }
  const uint mapping = (uint)in2[k0].y; /* one mapping per group of 8 */
  const int axis = (int)in2[k0].z;
  const float8 a8 = poly_atan2_w8(vload8(0, y), vload8(0, x));
  const vec2_w8 uv8 = computed_uv_w8(mapping, axis, v3_w8(vload8(0, px), vload8(0, py), vload8(0, pz)), lo, hi);
  float a8s[8], u8[8], v8[8];
  vstore8(a8, 0, a8s), vstore8(uv8.x, 0, u8), vstore8(uv8.y, 0, v8);
  for (int k = 0; k < 8; ++k) {
    const vec2_w1 uv1 = computed_uv_w1(mapping, axis, (float3)(px[k], py[k], pz[k]), lo, hi);
    out[k0 + k] = (float4)(poly_atan2_w1(y[k], x[k]), a8s[k], uv1.x, uv1.y);
    out2[k0 + k] = (float4)(u8[k], v8[k], 0.0f, 0.0f);
  }
}

/* computed_uv_delta at both widths beside the difference of two
 * computed_uv (what tex_corner_change formed before): per work-item 8
 * cases (count a multiple of 8, one mapping and axis per 8) with the box of
 * object_space[0]. in[k] = (p, mapping), in2[k] = (dp, axis); out[k] =
 * (Δu, Δv width 1, Δu, Δv width 8), out2[k] = (Δu, Δv by difference, 0, 0). */
kernel void probe_uv_delta(global const ClsObjectSpace* object_space, global const float4* in,
                           global const float4* in2, global float4* out, global float4* out2, uint count) {
  const uint g = get_global_id(0), k0 = 8 * g;
  if (k0 >= count) return;
  const float3 lo = object_space->box_lo.xyz, hi = object_space->box_hi.xyz;
  float p[3][8], dp[3][8];
  for (int k = 0; k < 8; ++k) {
    const float4 a = in[k0 + k], b = in2[k0 + k];
    p[0][k] = a.x, p[1][k] = a.y, p[2][k] = a.z, dp[0][k] = b.x, dp[1][k] = b.y, dp[2][k] = b.z;
  }
  const uint mapping = (uint)in[k0].w;
  const int axis = (int)in2[k0].w;
  const vec2_w8 d8 = computed_uv_delta_w8(mapping, axis, v3_w8(vload8(0, p[0]), vload8(0, p[1]), vload8(0, p[2])), lo,
                                          hi, v3_w8(vload8(0, dp[0]), vload8(0, dp[1]), vload8(0, dp[2])));
  float u8[8], v8[8];
  vstore8(d8.x, 0, u8), vstore8(d8.y, 0, v8);
  for (int k = 0; k < 8; ++k) {
    const float3 pk = (float3)(p[0][k], p[1][k], p[2][k]), dk = (float3)(dp[0][k], dp[1][k], dp[2][k]);
    const vec2_w1 d1 = computed_uv_delta_w1(mapping, axis, pk, lo, hi, dk);
    const vec2_w1 a = computed_uv_w1(mapping, axis, pk + dk, lo, hi), b = computed_uv_w1(mapping, axis, pk, lo, hi);
    float2 diff = (float2)(a.x - b.x, a.y - b.y);
    if (mapping != CLS_UVMAP_PLANAR) diff.x -= rint(diff.x);
    out[k0 + k] = (float4)(d1.x, d1.y, u8[k], v8[k]);
    out2[k0 + k] = (float4)(diff, 0.0f, 0.0f);
  }
}

/* plane_corner_change: in[4k … 4k+3] = n, d, offset, w (xyz);
 * out[k] = (the change, tc). */
kernel void probe_plane_corner(global const float4* in, global float4* out, uint count) {
  const uint k = get_global_id(0);
  if (k >= count) return;
  float tc;
  const float3 c = plane_corner_change(in[4 * k].xyz, in[4 * k + 1].xyz, in[4 * k + 2].xyz, in[4 * k + 3].xyz, &tc);
  out[k] = (float4)(c, tc);
}

/* solid_lanes.h at width 8 beside width 1: per work-item 8 points in[8g …
 * 8g+7] (xyz) with solids[0]; out[k] = (noise, turbulence with in[k].w
 * octaves, t, Od.x) at width 8, out2[k] the same at width 1. */
kernel void probe_solid_lanes(global const ClsSolid* solids, global const float4* in, global float4* out,
                              global float4* out2, uint count) {
  const uint g = get_global_id(0), k0 = 8 * g;
  if (k0 >= count) return;
  float x[8], y[8], z[8];
  for (int k = 0; k < 8; ++k) x[k] = in[k0 + k].x, y[k] = in[k0 + k].y, z[k] = in[k0 + k].z;
  const vec3_w8 p = v3_w8(vload8(0, x), vload8(0, y), vload8(0, z));
  const int octaves = (int)in[k0].w;
  float n[8], tu[8], t[8], c[8];
  vstore8(perlin_noise_w8(p), 0, n);
  vstore8(perlin_turbulence_w8(p, octaves), 0, tu);
  vstore8(solid_pattern_t_w8(solids, p), 0, t);
  vstore8(solid_colour_w8(solids, p).x, 0, c);
  for (int k = 0; k < 8; ++k) {
    const float3 q = (float3)(x[k], y[k], z[k]);
    out[k0 + k] = (float4)(n[k], tu[k], t[k], c[k]);
    out2[k0 + k] = (float4)(perlin_noise(q), perlin_turbulence(q, octaves), solid_pattern_t(solids, q),
                            solid_colour(solids, q).x);
  }
}

#endif
