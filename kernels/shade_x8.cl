/* Per-pixel shading, eight pixels per work-item in explicit SIMD (SPEC §2, §3).
 *
 * Same contract, arguments and results as shade.cl's shade_pixels, for every
 * shading model and mixes of them (the host picks it unless --no-simd), with
 * shading_terms.h's terms at width 8. Each model runs only where one of the
 * 8 lanes shows it: flat gathers its polygons' colours, Gouraud interpolates
 * the vertices' D and Sp (screen weights per lane where the object asks),
 * Phong evaluates the equation. PoCL does not vectorise shade.cl across
 * work-items (float3 values and library calls stop LLVM's loop vectoriser),
 * so this kernel does it by hand: each work-item takes 8 neighbouring pixels
 * of a row, skips them at once when all show background, else (in
 * shade_lanes_x8, which layers.cl shares) gathers each
 * lane's triangle, vertices and material and evaluates the equation on
 * float8 — one AVX register per quantity. Lanes showing background compute
 * with triangle 0 and are discarded. Tests hold both widths to the same
 * reference and tolerances (tests/opencl/lighting_test.cpp,
 * tests/app/scenes_test.cpp).
 */

/* A vector of type T whose lane k is F(k). */
#define PER_LANE(T, F) (T)(F(0), F(1), F(2), F(3), F(4), F(5), F(6), F(7))

/* Eight lanes of a float4 field gathered from per-lane indices, built in
 * registers (going through a private array and vload8 stalls on
 * store-to-load forwarding). */
CLS_INLINE vec3_w8 gather3(global const float4* base, uint8 index) {
  float4 a0 = base[index.s0], a1 = base[index.s1], a2 = base[index.s2], a3 = base[index.s3];
  float4 a4 = base[index.s4], a5 = base[index.s5], a6 = base[index.s6], a7 = base[index.s7];
  return v3_w8((float8)(a0.x, a1.x, a2.x, a3.x, a4.x, a5.x, a6.x, a7.x),
               (float8)(a0.y, a1.y, a2.y, a3.y, a4.y, a5.y, a6.y, a7.y),
               (float8)(a0.z, a1.z, a2.z, a3.z, a4.z, a5.z, a6.z, a7.z));
}

/* material fields of lane k, given global const ClsMaterial* mm[8] */
#define KA(k) mm[k]->ka
#define KD(k) mm[k]->kd
#define KS(k) mm[k]->ks
#define NE(k) mm[k]->n
#define BLINN(k) (mm[k]->specular == CLS_SPEC_BLINN ? -1 : 0)

/* The material inputs of eight lanes, lane k from materials[mat.sk]: one
 * record broadcast when all eight lanes share it (the common case), else
 * gathered per lane. */
CLS_INLINE ClsMaterialInputs_w8 material_inputs_w8(global const ClsMaterial* materials, uint8 mat) {
  if (all(mat == (uint8)(mat.s0))) {
    global const ClsMaterial* m1 = materials + mat.s0;
    ClsMaterialInputs_w8 m;
    m.ka = (float8)(m1->ka);
    m.kd = (float8)(m1->kd);
    m.ks = (float8)(m1->ks);
    m.n = (float8)(m1->n);
    m.blinn = (int8)(m1->specular == CLS_SPEC_BLINN ? -1 : 0);
    m.Od = v3_of_w8(m1->Od);
    m.Os = v3_of_w8(m1->Os);
    return m;
  }
  global const ClsMaterial* mm[8] = {materials + mat.s0, materials + mat.s1, materials + mat.s2, materials + mat.s3,
                                     materials + mat.s4, materials + mat.s5, materials + mat.s6, materials + mat.s7};
  ClsMaterialInputs_w8 m;
  m.ka = PER_LANE(float8, KA);
  m.kd = PER_LANE(float8, KD);
  m.ks = PER_LANE(float8, KS);
  m.n = PER_LANE(float8, NE);
  m.blinn = PER_LANE(int8, BLINN);
  m.Od = gather3((global const float4*)materials + 0, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
  m.Os = gather3((global const float4*)materials + 1, mat * (uint)(sizeof(ClsMaterial) / sizeof(float4)));
  return m;
}

#if SHADE_SIMD && HAS_TEXTURING
#include "texture_stage_x8.h"
#endif

#if HAS_SHADOWS
/* One shadow plane's words for the first n of 8 pixels from p0 (0 past the
 * row's end). */
CLS_INLINE uint8 shadow_lanes(global const uint* plane, size_t p0, int n) {
  if (n == 8) return vload8(0, plane + p0);
  uint lanes[8];
  for (int k = 0; k < 8; ++k) lanes[k] = k < n ? plane[p0 + k] : 0u;
  return vload8(0, lanes);
}
#endif

#if SHADE_SIMD

/* The shading of eight lanes, each its own visible point: lane k shows
 * triangle tri[k] at pixel (pi.sk, pj.sk) with shadow bits shadow.sk (S_L,
 * SPEC §7), unless background[k] is -1 (0 where shown; such a lane
 * computes with triangle 0 and its colour is to be discarded). Everything from the gathers to depth
 * cueing; the caller reads the keys and the shadow words and writes the
 * colours. *kt: each lane's kt in, replaced where its material has a kt
 * texture (SPEC §5) — the layers' compositing needs it, shade ignores it.
 * shade_pixels_x8 calls it for 8 pixels of a row, layers.cl's
 * layer_composite_x8 for 8 listed pixels' layers. */
CLS_INLINE vec3_w8 shade_lanes_x8(const uint* tri, const int* background, int8 pi, int8 pj, cls_shadow_w8 shadow, float8* kt,
                                  CLS_SHADE_INPUTS) {
  /* per-lane pixel coordinates, for the per-lane paths (texturing, screen weights) */
  int ii[8], jj[8];
  vstore8(pi, 0, ii);
  vstore8(pj, 0, jj);
  /* gather each lane's triangle, vertices, material (vectors built in registers) */
#define BG_LANE(k) background[k]
#define TRI(k) (triangles + tri[k])
#define V0(k) TRI(k)->v0
#define V1(k) TRI(k)->v1
#define V2(k) TRI(k)->v2
#define POLY(k) TRI(k)->polygon
#define MAT(k) objects[TRI(k)->object].material
#define MODEL(k) (int)objects[TRI(k)->object].shading
#define OBJ_FLAGS(k) (int)objects[TRI(k)->object].flags
#define TRI_FLAGS(k) setup[tri[k]].flags
  uint8 v0 = PER_LANE(uint8, V0), v1 = PER_LANE(uint8, V1), v2 = PER_LANE(uint8, V2);
  uint8 polygon = PER_LANE(uint8, POLY), mat = PER_LANE(uint8, MAT);
  uint8 tri_flags = PER_LANE(uint8, TRI_FLAGS);
  int8 back = as_int8(tri_flags & CLS_TRI_BACK) != 0, sliver = as_int8(tri_flags & CLS_TRI_SLIVER) != 0;
  int8 shown = ~PER_LANE(int8, BG_LANE);
  /* Each lane's model; a model no shown lane uses costs nothing below. */
  int8 model = PER_LANE(int8, MODEL);
  int8 flat = shown & (model == CLS_SHADE_FLAT), gouraud = shown & (model == CLS_SHADE_GOURAUD);
  int8 phong = shown & (model == CLS_SHADE_PHONG);
  vec3_w8 P0 = gather3(positions, v0), P1 = gather3(positions, v1), P2 = gather3(positions, v2);
  /* each lane's ray, then the ray/plane barycentrics */
  vec3_w8 o, d;
  pixel_ray_w8(frame, convert_float8(pi), convert_float8(pj), &o, &d);
  vec3_w8 b = ray_barycentrics_w8(o, d, P0, P1, P2, sliver);
  ClsSurface_w8 s;
  s.P = v3_blend_w8(P0, P1, P2, b);
  s.material = material_inputs_w8(materials, mat);
#if HAS_TEXTURING
  /* The texturing stage: at width 8 (texture_stage_x8.h) where the
   * textured lanes show one object and it takes the group, else
   * surface_textures.h once per textured lane (docs/decisions.md). */
  int8 bumped = (int8)(0);
  vec3_w8 bumped_N = v3_of_w8((float4)(0.0f));
  {
    int textured[8], any_textured = 0, one_object = 1;
    uint object = 0;
    for (int k = 0; k < 8; ++k) {
      const uint ob = triangles[tri[k]].object;
      textured[k] = !background[k] && material_textures[objects[ob].material].any ? -1 : 0;
      if (textured[k] && !any_textured) object = ob;
      one_object &= !textured[k] || ob == object;
      any_textured |= textured[k];
    }
#define TEXTURED(k) textured[k]
    if (any_textured && one_object &&
        texture_surface_w8(&s.material, kt, &bumped, &bumped_N, PER_LANE(int8, TEXTURED), phong, object,
                           objects[object].material, tri, v0, v1, v2, polygon, P0, P1, P2, s.P, b, o, d,
                           convert_float8(pi), convert_float8(pj), frame,
                           objects, normals, poly_normals CLS_TEX_INPUT_NAMES))
      any_textured = 0; /* done at width 8 */
#undef TEXTURED
    if (any_textured) {
      float odx[8], ody[8], odz[8], osx[8], osy[8], osz[8], kd[8], ks[8], px[8], py[8], pz[8], bx[8], by[8], bz[8];
      float nx[8], ny[8], nz[8];
      int bl[8];
      float kt_lane[8];
      vstore8(*kt, 0, kt_lane);
      vstore8(s.material.Od.x, 0, odx), vstore8(s.material.Od.y, 0, ody), vstore8(s.material.Od.z, 0, odz);
      vstore8(s.material.Os.x, 0, osx), vstore8(s.material.Os.y, 0, osy), vstore8(s.material.Os.z, 0, osz);
      vstore8(s.material.kd, 0, kd), vstore8(s.material.ks, 0, ks);
      vstore8(s.P.x, 0, px), vstore8(s.P.y, 0, py), vstore8(s.P.z, 0, pz);
      vstore8(b.x, 0, bx), vstore8(b.y, 0, by), vstore8(b.z, 0, bz);
      for (int k = 0; k < 8; ++k) {
        bl[k] = 0;
        nx[k] = ny[k] = nz[k] = 0.0f;
        if (!textured[k]) continue;
        const ClsTriangle t = triangles[tri[k]];
        const ClsObject ob = objects[t.object];
        ClsMaterialInputs_w1 m = material_inputs_w1(materials + ob.material);
        m.Od = (float3)(odx[k], ody[k], odz[k]);
        m.Os = (float3)(osx[k], osy[k], osz[k]);
        float3 N = (float3)(0.0f);
        bl[k] = texture_surface(&m, &kt_lane[k], &N, ob.shading == CLS_SHADE_PHONG, tri[k], t, ob, positions[t.v0].xyz,
                                positions[t.v1].xyz, positions[t.v2].xyz, (float3)(px[k], py[k], pz[k]),
                                (float3)(bx[k], by[k], bz[k]), ii[k], jj[k], frame, clip, normals,
                                poly_normals CLS_TEX_INPUT_NAMES) ? -1 : 0;
        odx[k] = m.Od.x, ody[k] = m.Od.y, odz[k] = m.Od.z;
        osx[k] = m.Os.x, osy[k] = m.Os.y, osz[k] = m.Os.z;
        kd[k] = m.kd, ks[k] = m.ks;
        nx[k] = N.x, ny[k] = N.y, nz[k] = N.z;
      }
      s.material.Od = v3_w8(vload8(0, odx), vload8(0, ody), vload8(0, odz));
      s.material.Os = v3_w8(vload8(0, osx), vload8(0, osy), vload8(0, osz));
      s.material.kd = vload8(0, kd);
      s.material.ks = vload8(0, ks);
      bumped = vload8(0, bl);
      bumped_N = v3_w8(vload8(0, nx), vload8(0, ny), vload8(0, nz));
      *kt = vload8(0, kt_lane);
    }
  }
#endif
#if HAS_SHADOWS
  s.shadow = shadow;
#else
  (void)shadow;
#endif
  vec3_w8 I = v3_of_w8((float4)(0.0f));
#if HAS_PHONG
  if (any(phong)) { /* interpolated normal, the equation per pixel */
    vec3_w8 N0 = gather3(normals, v0), N1 = gather3(normals, v1), N2 = gather3(normals, v2);
    /* the face normals only where an interpolated normal is zero (rare) */
    vec3_w8 face = any(normal_degenerate_w8(N0, N1, N2, b)) ? gather3(poly_normals, polygon) : N0;
    s.N = shading_normal_w8(N0, N1, N2, b, face, back);
#if HAS_BUMP
    s.N = v3_select_w8(s.N, v3_select_w8(bumped_N, v3_neg_w8(bumped_N), back), bumped);
#endif
    s.V = view_vector_w8(frame, s.P);
    I = v3_select_w8(I, surface_colour_w8(illuminate_w8(lights, frame, &s), &s.material), phong);
  }
#endif
#if HAS_GOURAUD
  if (any(gouraud)) { /* D and Sp lit at the vertices, interpolated */
    vec3_w8 w = b;
#if HAS_SCREEN_INTERP
    /* the chapter's affine screen-space weights, for lanes whose object asks
     * and whose triangle does not cross near or far (shade.cl's rule) */
    int8 want = gouraud & ((PER_LANE(int8, OBJ_FLAGS) & (int)CLS_OBJ_SCREEN_INTERP) != 0);
    if (any(want)) {
      int want_lane[8], use[8];
      float w_lane[8][3];
      vstore8(want, 0, want_lane);
      for (int k = 0; k < 8; ++k) {
        float3 w = (float3)(0.0f);
        use[k] = 0;
        if (want_lane[k]) {
          ClsTriangle t = triangles[tri[k]];
          float4 c0 = clip[t.v0], c1 = clip[t.v1], c2 = clip[t.v2];
          if (!(crosses_depth_range(c0) || crosses_depth_range(c1) || crosses_depth_range(c2))) {
            w = screen_barycentrics(frame, c0, c1, c2, (float2)((float)ii[k] + 0.5f, (float)jj[k] + 0.5f));
            use[k] = -1;
          }
        }
        w_lane[k][0] = w.x; w_lane[k][1] = w.y; w_lane[k][2] = w.z;
      }
#define USE(k) use[k]
#define W0(k) w_lane[k][0]
#define W1(k) w_lane[k][1]
#define W2(k) w_lane[k][2]
      w = v3_select_w8(w, v3_w8(PER_LANE(float8, W0), PER_LANE(float8, W1), PER_LANE(float8, W2)),
                       PER_LANE(int8, USE));
    }
#endif
    uint8 side = select((uint8)(0), (uint8)(2), as_uint8(back));
    const uint stride = CLS_VERTEX_LIT_STRIDE;
    uint8 l0 = v0 * stride + side, l1 = v1 * stride + side, l2 = v2 * stride + side;
    vec3_w8 D = v3_blend_w8(gather3(vertex_lit, l0), gather3(vertex_lit, l1), gather3(vertex_lit, l2), w);
    vec3_w8 Sp = v3_blend_w8(gather3(vertex_lit, l0 + 1u), gather3(vertex_lit, l1 + 1u), gather3(vertex_lit, l2 + 1u), w);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* the lit shadowed lights' own D_L, Sp_L */
      int8 lit = gouraud & CLS_SHADOW_CLEAR_W8(shadow, k);
      if (!any(lit)) continue;
      uint o = 4 * (1 + k);
      vec3_w8 Dk = v3_blend_w8(gather3(vertex_lit, l0 + o), gather3(vertex_lit, l1 + o), gather3(vertex_lit, l2 + o), w);
      vec3_w8 Sk = v3_blend_w8(gather3(vertex_lit, l0 + o + 1u), gather3(vertex_lit, l1 + o + 1u),
                               gather3(vertex_lit, l2 + o + 1u), w);
      D = v3_select_w8(D, v3_add_w8(D, Dk), lit);
      Sp = v3_select_w8(Sp, v3_add_w8(Sp, Sk), lit);
    }
#endif
    I = v3_select_w8(I, gouraud_colour_w8(D, Sp, &s.material), gouraud);
  }
#endif
#if HAS_FLAT
  if (any(flat)) { /* the polygon's colour, lit once at its centroid */
    uint8 c = polygon * (uint)CLS_POLY_COLOUR_STRIDE + select((uint8)(0), (uint8)(CLS_POLY_TERMS), as_uint8(back));
#if FLAT_SPLIT
    /* D and Sp of the polygon, the pixel's Od (a texture or solid texture) */
    vec3_w8 D = gather3(poly_colour, c), Sp = gather3(poly_colour, c + 1u);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* the lit shadowed lights' own D_L, Sp_L */
      int8 lit = flat & CLS_SHADOW_CLEAR_W8(shadow, k);
      if (!any(lit)) continue;
      uint o = 2 * CLS_POLY_TERMS * (1 + k);
      D = v3_select_w8(D, v3_add_w8(D, gather3(poly_colour, c + o)), lit);
      Sp = v3_select_w8(Sp, v3_add_w8(Sp, gather3(poly_colour, c + o + 1u)), lit);
    }
#endif
    vec3_w8 C = gouraud_colour_w8(D, Sp, &s.material);
#else
    vec3_w8 C = gather3(poly_colour, c);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* the lit shadowed lights' own colours */
      int8 lit = flat & CLS_SHADOW_CLEAR_W8(shadow, k);
      if (any(lit)) C = v3_select_w8(C, v3_add_w8(C, gather3(poly_colour, c + 2u * (1 + k))), lit);
    }
#endif
#endif
    I = v3_select_w8(I, C, flat);
  }
#endif
#if DEPTH_CUE
  I = apply_depth_cue_w8(frame, I, view_distance_w8(frame, s.P));
#endif
  return I;
}

/* n ≤ 8 background pixels from p0 on: the colour encoded once, one store of 8. */
CLS_INLINE void store_background_x8(constant ClsFrame* frame, CLS_SHADE_OUTPUT, size_t p0, int n) {
  float4 bg = frame->background;
#if SHADE_OUTPUT_LDR
  uint c = as_uint(map_encode_pixel(frame, bg.xyz));
  if (n == 8) {
    vstore8((uint8)(c), 0, (global uint*)(out + p0));
    return;
  }
  for (int k = 0; k < n; ++k) ((global uint*)out)[p0 + k] = c;
#else
  for (int k = 0; k < n; ++k) out[p0 + k] = (float4)(bg.xyz, 0.0f);
#endif
}

/* tile_drawn, drawn: raster's tile record and this frame's stamp. */
kernel void shade_pixels_x8(CLS_SHADE_PARAMS, global const uint* tile_drawn, uint drawn) {
  const int W = frame->width, H = frame->height;
  const int per_row = (W + 7) / 8;
  const int g = (int)get_global_id(0);
  const int j = g / per_row;
  if (j >= H) return;
  const int i0 = (g % per_row) * 8, n = min(8, W - i0);
  const size_t p0 = (size_t)j * W + i0;
#if SKIP_BACKGROUND
  /* no pair fell in the tile (or tiles) of these 8 pixels: background, and
   * their keys, background too, are not even read (86 % of the dragon's) */
  if (tile_drawn[CLS_TILE_INDEX(W, TILE, i0 / TILE, j / TILE)] != drawn &&
      tile_drawn[CLS_TILE_INDEX(W, TILE, (i0 + n - 1) / TILE, j / TILE)] != drawn) {
    store_background_x8(frame, out, p0, n);
    return;
  }
#endif
  uint tri[8];
  int any_shown = 0, background[8];
  for (int k = 0; k < 8; ++k) {
    ulong key = k < n ? vis[p0 + k] : CLS_BACKGROUND_KEY;
    background[k] = key == CLS_BACKGROUND_KEY ? -1 : 0;
    tri[k] = background[k] ? 0u : (uint)key;
    any_shown |= ~background[k];
#if SHADE_CLEARS_VISIBILITY
    /* only where something was drawn: background keys stay as they are,
     * which spares most of the buffer's write traffic (16 MB at 1080p) */
    if (!background[k]) vis[p0 + k] = CLS_BACKGROUND_KEY;
#endif
  }
  float4 bg = frame->background;
#if SKIP_BACKGROUND
  if (!any_shown) { /* all background: the common case in a drawn tile too */
    store_background_x8(frame, out, p0, n);
    return;
  }
#else
  (void)any_shown; /* measurement variant: such groups are shaded and discarded */
#endif
#if HAS_SHADOWS
  /* each lane's shadow bits (S_L, SPEC §7); background lanes are 0 */
  uint8 shadow = shadow_lanes(shadow_mask, p0, n);
#if SHADOW_WORDS > 1
  /* bits 32-63 from the second plane (CLS_SHADOW_PLANE) */
  global const uint* hi = shadow_mask + CLS_SHADOW_PLANE((uint)(frame->width * frame->height));
  uint8 shadow_hi = shadow_lanes(hi, p0, n);
  const ulong8 shadow_word = upsample(shadow_hi, shadow);
#define CLS_LANES_SHADOW shadow_word
#endif
#else
  uint8 shadow = (uint8)(0);
#endif
  float8 kt = (float8)(0.0f); /* the kt textures' values: unused by an opaque pixel */
  const int8 lane = (int8)(0, 1, 2, 3, 4, 5, 6, 7);
#ifndef CLS_LANES_SHADOW
#define CLS_LANES_SHADOW shadow
#endif
  vec3_w8 I = shade_lanes_x8(tri, background, (int8)(i0) + lane, (int8)(j), CLS_LANES_SHADOW, &kt, CLS_SHADE_INPUT_NAMES);
#undef CLS_LANES_SHADOW
  I = v3_select_w8(I, v3_of_w8(bg), PER_LANE(int8, BG_LANE));
#if SHADE_OUTPUT_LDR
  uint8 rgba = map_encode_w8(frame, I);
  if (n == 8) {
    vstore8(rgba, 0, (global uint*)(out + p0));
  } else {
    uint packed[8];
    vstore8(rgba, 0, packed);
    for (int k = 0; k < n; ++k) ((global uint*)out)[p0 + k] = packed[k];
  }
#else
  float ix[8], iy[8], iz[8];
  vstore8(I.x, 0, ix);
  vstore8(I.y, 0, iy);
  vstore8(I.z, 0, iz);
  for (int k = 0; k < n; ++k) out[p0 + k] = (float4)(ix[k], iy[k], iz[k], 0.0f);
#endif
}

#endif /* SHADE_SIMD */
