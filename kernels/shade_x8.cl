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
 * of a row, skips them at once when all show background, else gathers each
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

/* The material inputs of eight lanes, lane k from materials[mat.sk]. */
CLS_INLINE ClsMaterialInputs_w8 material_inputs_w8(global const ClsMaterial* materials, uint8 mat) {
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

#if SHADE_SIMD

kernel void shade_pixels_x8(CLS_SHADE_PARAMS) {
  const int W = frame->width, H = frame->height;
  const int per_row = (W + 7) / 8;
  const int g = (int)get_global_id(0);
  const int j = g / per_row;
  if (j >= H) return;
  const int i0 = (g % per_row) * 8, n = min(8, W - i0);
  const size_t p0 = (size_t)j * W + i0;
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
  if (!any_shown) { /* all background: the common case at the image's edges */
    for (int k = 0; k < n; ++k) {
#if SHADE_OUTPUT_LDR
      out[p0 + k] = map_encode_pixel(frame, bg.xyz);
#else
      out[p0 + k] = (float4)(bg.xyz, 0.0f);
#endif
    }
    return;
  }
#else
  (void)any_shown; /* measurement variant: such groups are shaded and discarded */
#endif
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
  pixel_ray_w8(frame, (float8)((float)i0) + (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f),
               (float8)((float)j), &o, &d);
  vec3_w8 b = ray_barycentrics_w8(o, d, P0, P1, P2, sliver);
  ClsSurface_w8 s;
  s.P = v3_blend_w8(P0, P1, P2, b);
  s.material = material_inputs_w8(materials, mat);
#if HAS_SHADOWS
  /* each lane's shadow bits (S_L, SPEC §7); background lanes are 0 */
  uint8 shadow;
  if (n == 8) {
    shadow = vload8(0, shadow_mask + p0);
  } else {
    uint lanes[8];
    for (int k = 0; k < 8; ++k) lanes[k] = k < n ? shadow_mask[p0 + k] : 0u;
    shadow = vload8(0, lanes);
  }
  s.shadow = shadow;
#endif
  vec3_w8 I = v3_of_w8((float4)(0.0f));
#if HAS_PHONG
  if (any(phong)) { /* interpolated normal, the equation per pixel */
    s.N = shading_normal_w8(gather3(normals, v0), gather3(normals, v1), gather3(normals, v2), b,
                            gather3(poly_normals, polygon), back);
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
            w = screen_barycentrics(frame, c0, c1, c2, (float2)((float)(i0 + k) + 0.5f, (float)j + 0.5f));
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
      int8 lit = gouraud & (as_int8((shadow >> k) & 1u) == 0);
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
    uint8 c = polygon * (uint)CLS_POLY_COLOUR_STRIDE + select((uint8)(0), (uint8)(1), as_uint8(back));
    vec3_w8 C = gather3(poly_colour, c);
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* the lit shadowed lights' own colours */
      int8 lit = flat & (as_int8((shadow >> k) & 1u) == 0);
      if (any(lit)) C = v3_select_w8(C, v3_add_w8(C, gather3(poly_colour, c + 2u * (1 + k))), lit);
    }
#endif
    I = v3_select_w8(I, C, flat);
  }
#endif
#if DEPTH_CUE
  I = apply_depth_cue_w8(frame, I, view_distance_w8(frame, s.P));
#endif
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
