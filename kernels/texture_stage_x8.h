/* shade_x8's texturing stage at width 8 (SPEC §5): for a group whose
 * textured lanes all show one object, that object's colour textures are
 * mapped, given λ and filtered (nearest, bilinear, trilinear) in float8 —
 * the ray differentials, the mappings, λ, the wraps, the bilinear weights
 * and the blends, one AVX register per quantity — with only the texel
 * fetches taken lane by lane. The arithmetic is texture_lanes.h's, the
 * same functions texture_surface (width 1) calls; what texture_surface does
 * here is written again over vec3_w8 (the pixel's plane, its differentials,
 * the uv interpolation), the same expressions component by component.
 *
 * A bump map is applied at width 8 too (Phong lanes: four bilinear height
 * samples per lane, bump.h's N′ in float8), and a solid texture
 * (solid_lanes.h's noise and patterns in float8; the permutation's lookups
 * gathers).
 *
 * Groups it does not take (0 returned; the caller runs texture_surface per
 * lane): textured lanes on different objects, the area filter, screen-space
 * interpolation. The kt texture's value is returned
 * in *kt (layers use it; shade ignores it).
 */
#if HAS_TEXTURES
/* Eight lanes' texels: lane k's texel index[k] of the level starting at
 * offset[k] (a gather: one fetch per lane, decoded as tex_fetch does). */
CLS_INLINE vec3_w8 tex_gather_w8(global const uchar* texels, uint8 offset, int8 index) {
#define CLS_TEXEL_LANE(k) const float3 t##k = tex_fetch_at(texels, offset.s##k, (size_t)index.s##k)
  CLS_TEXEL_LANE(0); CLS_TEXEL_LANE(1); CLS_TEXEL_LANE(2); CLS_TEXEL_LANE(3);
  CLS_TEXEL_LANE(4); CLS_TEXEL_LANE(5); CLS_TEXEL_LANE(6); CLS_TEXEL_LANE(7);
#undef CLS_TEXEL_LANE
  return v3_w8((float8)(t0.x, t1.x, t2.x, t3.x, t4.x, t5.x, t6.x, t7.x),
               (float8)(t0.y, t1.y, t2.y, t3.y, t4.y, t5.y, t6.y, t7.y),
               (float8)(t0.z, t1.z, t2.z, t3.z, t4.z, t5.z, t6.z, t7.z));
}

/* Each lane's level of the table lv (level[k]; lanes not `live` take
 * level 0, so their fetches stay inside the texture): sizes by SPEC §5's
 * rule, W_k = max(1, ⌊W_0 / 2^k⌋), only the offsets read per lane. */
typedef struct {
  int8 width, height;
  uint8 offset;
} ClsLevels_w8;

CLS_INLINE ClsLevels_w8 tex_levels_w8(global const ClsTexLevel* lv, int8 level, int8 live) {
  level = select((int8)(0), level, live);
  const ClsTexLevel lv0 = lv[0];
  ClsLevels_w8 r;
  r.width = max((int8)(1), (int8)(lv0.width) >> level);
  r.height = max((int8)(1), (int8)(lv0.height) >> level);
  r.offset = (uint8)(lv[level.s0].offset, lv[level.s1].offset, lv[level.s2].offset, lv[level.s3].offset,
                     lv[level.s4].offset, lv[level.s5].offset, lv[level.s6].offset, lv[level.s7].offset);
  return r;
}

/* Bilinear on each lane's level at (u, v): tex_bilinear's weights and sums. */
CLS_INLINE vec3_w8 tex_bilinear_w8(global const uchar* texels, ClsLevels_w8 lv, vec2_w8 uv, uint wrap, int8 live) {
  const Bilinear_w8 f =
      tex_bilinear_footprint_w8(lv.width, lv.height, uv.x * convert_float8(lv.width), uv.y * convert_float8(lv.height), wrap);
  const int8 z = (int8)(0);
  const int8 r0 = select(z, f.r0 * lv.width, live), r1 = select(z, f.r1 * lv.width, live);
  const int8 i0 = select(z, f.i0, live), i1 = select(z, f.i1, live);
  const vec3_w8 c00 = tex_gather_w8(texels, lv.offset, r0 + i0), c10 = tex_gather_w8(texels, lv.offset, r0 + i1);
  const vec3_w8 c01 = tex_gather_w8(texels, lv.offset, r1 + i0), c11 = tex_gather_w8(texels, lv.offset, r1 + i1);
  const float8 a = f.a, ia = 1.0f - f.a, b = f.b, ib = 1.0f - f.b;
  const vec3_w8 bottom = v3_add_w8(v3_scale_w8(c00, ia), v3_scale_w8(c10, a));
  const vec3_w8 top = v3_add_w8(v3_scale_w8(c01, ia), v3_scale_w8(c11, a));
  return v3_add_w8(v3_scale_w8(bottom, ib), v3_scale_w8(top, b));
}

/* One colour texture at eight lanes' coordinates c (∂ in dx, dy; λ = +∞ in
 * lanes `infinite`), filtered as it asks. */
CLS_INLINE vec3_w8 texture_colour_w8(const ClsTexture* tx, global const ClsTexLevel* tex_levels,
                                     global const uchar* texels, vec2_w8 uv, vec2_w8 dx, vec2_w8 dy, int8 infinite,
                                     int8 live) {
  global const ClsTexLevel* lv = tex_levels + tx->first_level;
  uint filter = tx->filter;
#ifdef TEX_FILTER_ONLY
  filter = TEX_FILTER_ONLY;
#endif
  const int8 zero = (int8)(0);
  if (TEX_USES_FILTER(CLS_FILTER_NEAREST) && filter == CLS_FILTER_NEAREST) {
    const ClsTexLevel lv0 = lv[0];
    float8 s = uv.x * (float)lv0.width, t = uv.y * (float)lv0.height;
    s = select((float8)(0.0f), s, isfinite(s));
    t = select((float8)(0.0f), t, isfinite(t));
    const int8 i = tex_wrap_w8(floor(s), (int8)(lv0.width), tx->wrap);
    const int8 r = tex_wrap_w8(floor(t), (int8)(lv0.height), tx->wrap);
    return tex_gather_w8(texels, (uint8)(lv0.offset), select(zero, r * lv0.width + i, live));
  }
  if (TEX_USES_FILTER(CLS_FILTER_BILINEAR) && filter == CLS_FILTER_BILINEAR)
    return tex_bilinear_w8(texels, tex_levels_w8(lv, zero, live), uv, tx->wrap, live);
  const ClsTexLevel lv0 = lv[0];
  float8 lambda = tex_lambda_w8(dx, dy, (float2)((float)lv0.width, (float)lv0.height));
  lambda = select(lambda, (float8)(INFINITY), infinite);
  float8 f;
  int8 blend;
  const int8 k0 = tex_trilinear_level_w8(lambda, (int)tx->levels - 1, &f, &blend);
  const vec3_w8 a = tex_bilinear_w8(texels, tex_levels_w8(lv, k0, live), uv, tx->wrap, live);
  blend &= live;
  if (!any(blend)) return a;
  const vec3_w8 b = tex_bilinear_w8(texels, tex_levels_w8(lv, k0 + 1, blend), uv, tx->wrap, blend);
  const float8 g = 1.0f - f;
  return v3_select_w8(a, v3_add_w8(v3_scale_w8(a, g), v3_scale_w8(b, f)), blend);
}

#endif /* HAS_TEXTURES */

/* (x, y) of a float2 field gathered from per-lane indices. */
CLS_INLINE vec2_w8 gather2_w8(global const float2* base, uint8 index) {
  float2 a0 = base[index.s0], a1 = base[index.s1], a2 = base[index.s2], a3 = base[index.s3];
  float2 a4 = base[index.s4], a5 = base[index.s5], a6 = base[index.s6], a7 = base[index.s7];
  return v2_w8((float8)(a0.x, a1.x, a2.x, a3.x, a4.x, a5.x, a6.x, a7.x),
               (float8)(a0.y, a1.y, a2.y, a3.y, a4.y, a5.y, a6.y, a7.y));
}

/* rows[0..2] (3×3, the same in every lane) times v */
CLS_INLINE vec3_w8 os_apply3_w8(global const float4* rows, vec3_w8 v) {
  const float4 r0 = rows[0], r1 = rows[1], r2 = rows[2];
  return v3_w8(r0.x * v.x + r0.y * v.y + r0.z * v.z, r1.x * v.x + r1.y * v.y + r1.z * v.z,
               r2.x * v.x + r2.y * v.y + r2.z * v.z);
}

/* What every texture of the group's material shares (tex_pixel's fields):
 * per lane the object-space point and its change per pixel column and row,
 * the barycentrics, and for "uv" the vertices' uv and the barycentrics'
 * change along ∂P/∂x, ∂P/∂y. */
typedef struct {
  vec3_w8 p, dpdx, dpdy, b;
  int8 edge_on;
#if TEX_USES_MAPPING(CLS_UVMAP_UV)
  vec2_w8 uv0, uv1, uv2, duv1, duv2;
  float8 g1x, g2x, g1y, g2y;
#endif
} ClsTexPixel_w8;

CLS_INLINE ClsTexPixel_w8 tex_pixel_w8(constant ClsFrame* frame, global const ClsObjectSpace* os,
                                       global const float2* uvs, uint8 v0, uint8 v1, uint8 v2, vec3_w8 P0,
                                       vec3_w8 P1, vec3_w8 P2, vec3_w8 P, vec3_w8 b, vec3_w8 o, vec3_w8 d) {
  ClsTexPixel_w8 px;
  const vec3_w8 e1 = v3_sub_w8(P1, P0), e2 = v3_sub_w8(P2, P0), n = v3_cross_w8(e1, e2);
  const vec3_w8 dx = v3_of_w8(frame->ray_dx), dy = v3_of_w8(frame->ray_dy);
  const float8 nd = v3_dot_w8(n, d);
  px.edge_on = !(fabs(nd) > 0.0f);
  vec3_w8 dPdx = v3_sub_w8(dx, v3_scale_w8(d, v3_dot_w8(n, dx) / nd));
  vec3_w8 dPdy = v3_sub_w8(dy, v3_scale_w8(d, v3_dot_w8(n, dy) / nd));
#if !ORTHOGRAPHIC
  const float8 t = v3_dot_w8(n, v3_sub_w8(P0, o)) / nd;
  dPdx = v3_scale_w8(dPdx, t);
  dPdy = v3_scale_w8(dPdy, t);
#else
  (void)o;
#endif
  px.edge_on |= !(isfinite(dPdx.x) & isfinite(dPdx.y) & isfinite(dPdx.z) & isfinite(dPdy.x) & isfinite(dPdy.y) &
                  isfinite(dPdy.z));
  const float4 r0 = os->to_object[0], r1 = os->to_object[1], r2 = os->to_object[2];
  px.p = v3_w8(r0.x * P.x + r0.y * P.y + r0.z * P.z + r0.w, r1.x * P.x + r1.y * P.y + r1.z * P.z + r1.w,
               r2.x * P.x + r2.y * P.y + r2.z * P.z + r2.w);
  px.dpdx = os_apply3_w8(os->to_object, dPdx);
  px.dpdy = os_apply3_w8(os->to_object, dPdy);
  px.b = b;
#if TEX_USES_MAPPING(CLS_UVMAP_UV)
  const float8 nn = v3_dot_w8(n, n);
  const vec3_w8 g1 = v3_div_w8(v3_cross_w8(e2, n), nn), g2 = v3_div_w8(v3_cross_w8(n, e1), nn);
  px.uv0 = gather2_w8(uvs, v0), px.uv1 = gather2_w8(uvs, v1), px.uv2 = gather2_w8(uvs, v2);
  px.duv1 = v2_w8(px.uv1.x - px.uv0.x, px.uv1.y - px.uv0.y);
  px.duv2 = v2_w8(px.uv2.x - px.uv0.x, px.uv2.y - px.uv0.y);
  px.g1x = v3_dot_w8(g1, dPdx), px.g2x = v3_dot_w8(g2, dPdx);
  px.g1y = v3_dot_w8(g1, dPdy), px.g2y = v3_dot_w8(g2, dPdy);
#else
  (void)uvs, (void)v0, (void)v1, (void)v2;
#endif
  return px;
}

/* One texture's (u, v) after scale_uv and offset, and ∂(u, v)/∂x, ∂y
 * (*infinite: lanes where λ = +∞), as tex_coord gives them. */
CLS_INLINE vec2_w8 tex_coord_w8(const ClsTexture* tx, const ClsTexPixel_w8* px, global const ClsObjectSpace* os,
                                vec2_w8* uv_dx, vec2_w8* uv_dy, int8* infinite) {
  uint mapping = tx->mapping;
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  vec2_w8 uv;
  *infinite = px->edge_on;
  if (TEX_USES_MAPPING(CLS_UVMAP_UV) && mapping == CLS_UVMAP_UV) {
#if TEX_USES_MAPPING(CLS_UVMAP_UV)
    const vec3_w8 b = px->b;
    const vec2_w8 uv0 = px->uv0, uv1 = px->uv1, uv2 = px->uv2;
    uv = v2_w8(b.x * uv0.x + b.y * uv1.x + b.z * uv2.x, b.x * uv0.y + b.y * uv1.y + b.z * uv2.y);
    *uv_dx = v2_w8(px->duv1.x * px->g1x + px->duv2.x * px->g2x, px->duv1.y * px->g1x + px->duv2.y * px->g2x);
    *uv_dy = v2_w8(px->duv1.x * px->g1y + px->duv2.x * px->g2y, px->duv1.y * px->g1y + px->duv2.y * px->g2y);
#endif
  } else {
    const float3 lo = os->box_lo.xyz, hi = os->box_hi.xyz;
    const int axis = tx->axis >= 0 ? tx->axis : (int)os->box_lo.w;
    uv = computed_uv_w8(mapping, axis, px->p, lo, hi);
    *uv_dx = computed_uv_change_w8(mapping, axis, px->p, lo, hi, px->dpdx, infinite);
    *uv_dy = computed_uv_change_w8(mapping, axis, px->p, lo, hi, px->dpdy, infinite);
  }
  const float4 so = tx->scale_offset;
  *uv_dx = v2_w8(uv_dx->x * so.x, uv_dx->y * so.y);
  *uv_dy = v2_w8(uv_dy->x * so.x, uv_dy->y * so.y);
  return v2_w8(uv.x * so.x + so.z, uv.y * so.y + so.w);
}

#if HAS_BUMP
/* B at eight lanes' (u, v): bump_height's bilinear on level 0 of a height
 * map (one float per texel). */
CLS_INLINE float8 bump_height_w8(const ClsTexture* tx, ClsTexLevel lv, global const uchar* texels, vec2_w8 uv,
                                 int8 live) {
  const int8 w = (int8)(lv.width), h = (int8)(lv.height), z = (int8)(0);
  const Bilinear_w8 f = tex_bilinear_footprint_w8(w, h, uv.x * (float)lv.width, uv.y * (float)lv.height, tx->wrap);
  const int8 r0 = select(z, f.r0 * lv.width, live), r1 = select(z, f.r1 * lv.width, live);
  const int8 i0 = select(z, f.i0, live), i1 = select(z, f.i1, live);
  global const float* heights = (global const float*)(texels + lv.offset);
#define CLS_HEIGHT(index) \
  (float8)(heights[index.s0], heights[index.s1], heights[index.s2], heights[index.s3], heights[index.s4], \
           heights[index.s5], heights[index.s6], heights[index.s7])
  const int8 k00 = r0 + i0, k10 = r0 + i1, k01 = r1 + i0, k11 = r1 + i1;
  const float8 bottom = (1.0f - f.a) * CLS_HEIGHT(k00) + f.a * CLS_HEIGHT(k10);
  const float8 top = (1.0f - f.a) * CLS_HEIGHT(k01) + f.a * CLS_HEIGHT(k11);
#undef CLS_HEIGHT
  return tx->bump_scale * ((1.0f - f.b) * bottom + f.b * top);
}

/* bump_normal at width 8: n̂ (unit, object space) perturbed at the bump
 * map's (u, v); n̂ in lanes whose uv map is singular (Pu.w = 0) or whose N′
 * vanishes. */
CLS_INLINE vec3_w8 bump_normal_w8(const ClsTexture* tx, ClsTexLevel lv, global const uchar* texels, vec2_w8 uv,
                                  vec3_w8 Pu, vec3_w8 Pv, int8 singular, vec3_w8 n, int8 live) {
  const float du = 1.0f / (float)lv.width, dv = 1.0f / (float)lv.height;
  const float8 Bu = (bump_height_w8(tx, lv, texels, v2_w8(uv.x + du, uv.y), live) -
                     bump_height_w8(tx, lv, texels, v2_w8(uv.x - du, uv.y), live)) * ((float)lv.width * 0.5f);
  const float8 Bv = (bump_height_w8(tx, lv, texels, v2_w8(uv.x, uv.y + dv), live) -
                     bump_height_w8(tx, lv, texels, v2_w8(uv.x, uv.y - dv), live)) * ((float)lv.height * 0.5f);
  const vec3_w8 c = v3_cross_w8(Pu, Pv);
  const float8 sigma = select((float8)(-1.0f), (float8)(1.0f), v3_dot_w8(c, n) >= 0.0f);
  const vec3_w8 N = v3_add_w8(v3_scale_w8(n, sqrt(v3_dot_w8(c, c))),
                              v3_scale_w8(v3_sub_w8(v3_scale_w8(v3_cross_w8(n, Pv), Bu), v3_scale_w8(v3_cross_w8(n, Pu), Bv)),
                                          sigma));
  const float8 len2 = v3_dot_w8(N, N);
  const int8 ok = (len2 > 0.0f) & isfinite(len2) & !singular;
  return v3_select_w8(n, v3_div_w8(N, sqrt(select((float8)(1.0f), len2, ok))), ok);
}
#endif

/* The stage for the lanes `textured`, all showing `object` (material
 * `material`), at the visible points P (perspective barycentrics b on the
 * triangles tri[k]: vertices v0 v1 v2, corners P0 P1 P2, polygons
 * `polygon`) seen along the rays o + t·d of the pixels (fi, fj). Changes m's Od, Os, kd, ks in
 * those lanes, sets *kt where there is a kt texture, and with a bump map
 * sets *bumped in the lanes `phong` and *N there to the perturbed world
 * normal (front side); 0 (nothing changed) for a group it does not take. */
CLS_INLINE int texture_surface_w8(ClsMaterialInputs_w8* m, float8* kt, int8* bumped, vec3_w8* N, int8 textured,
                                  int8 phong, uint object, uint material, const uint* tri, uint8 v0, uint8 v1,
                                  uint8 v2, uint8 polygon, vec3_w8 P0, vec3_w8 P1, vec3_w8 P2, vec3_w8 P, vec3_w8 b,
                                  vec3_w8 o, vec3_w8 d, float8 fi, float8 fj, constant ClsFrame* frame, global const ClsObject* objects,
                                  global const float4* normals, global const float4* poly_normals CLS_TEX_INPUTS) {
  global const ClsMaterialTextures* mt = material_textures + material;
#if HAS_SCREEN_INTERP
  if (objects[object].flags & CLS_OBJ_SCREEN_INTERP) return 0;
#else
  (void)objects;
#endif
#if TEX_USES_FILTER(CLS_FILTER_AREA)
  for (int k = 0; k < CLS_TARGETS; ++k)
    if (mt->texture[k] >= 0 && textures[mt->texture[k]].filter == CLS_FILTER_AREA) return 0;
#endif
  global const ClsObjectSpace* os = object_space + object;
  const ClsTexPixel_w8 px = tex_pixel_w8(frame, os, uvs, v0, v1, v2, P0, P1, P2, P, b, o, d);
#if HAS_SOLID
  /* before the textures, as texture_surface: an Od texture overrides it */
  if (mt->solid >= 0)
    m->Od = v3_select_w8(
        m->Od, solid_colour_w8(solids + mt->solid, solid_point_w8(frame, os, P0, P1, P2, P, fi, fj)), textured);
#endif
#if HAS_TEXTURES
  for (int target = 0; target < CLS_TARGETS; ++target) {
    if (mt->texture[target] < 0) continue;
    const ClsTexture tx = textures[mt->texture[target]];
    vec2_w8 uv_dx, uv_dy;
    int8 infinite;
    const vec2_w8 uv = tex_coord_w8(&tx, &px, os, &uv_dx, &uv_dy, &infinite);
    const vec3_w8 c = texture_colour_w8(&tx, tex_levels, texels, uv, uv_dx, uv_dy, infinite, textured);
    if (target == CLS_TARGET_OD) m->Od = v3_select_w8(m->Od, c, textured);
    if (target == CLS_TARGET_OS) m->Os = v3_select_w8(m->Os, c, textured);
    if (target == CLS_TARGET_KD) m->kd = select(m->kd, c.x, textured);
    if (target == CLS_TARGET_KS) m->ks = select(m->ks, c.x, textured);
    if (target == CLS_TARGET_KT) *kt = select(*kt, clamp(c.x, 0.0f, 1.0f), textured);
  }
#else
  (void)kt, (void)m;
#endif
#if HAS_BUMP
  const int8 live = textured & phong;
  if (mt->bump >= 0 && any(live)) {
    const ClsTexture tx = textures[mt->bump];
    vec2_w8 uv_dx, uv_dy;
    int8 infinite;
    const vec2_w8 uv = tex_coord_w8(&tx, &px, os, &uv_dx, &uv_dy, &infinite);
    /* n̂: the vertex normals brought back to object space (Mᵀ·n, each
     * renormalised), interpolated and renormalised, as texture_surface */
    global const float4* to_obj = os->normal_to_object;
    const vec3_w8 n0 = gather3(normals, v0), n1 = gather3(normals, v1), n2 = gather3(normals, v2);
    const vec3_w8 face = gather3(poly_normals, polygon);
    const int8 front = (int8)(0);
    const vec3_w8 n = shading_normal_w8(v3_normalize_w8(os_apply3_w8(to_obj, n0)), v3_normalize_w8(os_apply3_w8(to_obj, n1)),
                                        v3_normalize_w8(os_apply3_w8(to_obj, n2)), b,
                                        v3_normalize_w8(os_apply3_w8(to_obj, face)), front);
    const vec3_w8 n_world = shading_normal_w8(n0, n1, n2, b, face, front);
    const uint8 t2 = 2 * (uint8)(tri[0], tri[1], tri[2], tri[3], tri[4], tri[5], tri[6], tri[7]);
    const vec3_w8 Pu = gather3(bump_frames, t2), Pv = gather3(bump_frames, t2 + 1u);
#define CLS_PU_W(k) bump_frames[t2.s##k].w
    const float8 pu_w = (float8)(CLS_PU_W(0), CLS_PU_W(1), CLS_PU_W(2), CLS_PU_W(3), CLS_PU_W(4), CLS_PU_W(5),
                                 CLS_PU_W(6), CLS_PU_W(7));
#undef CLS_PU_W
    const vec3_w8 nb = bump_normal_w8(&tx, tex_levels[tx.first_level], texels, uv, Pu, Pv, pu_w == 0.0f, n, live);
    const vec3_w8 w = os_apply3_w8(os->normal_to_world, nb);
    const float8 len2 = v3_dot_w8(w, w);
    const int8 ok = (len2 > 0.0f) & isfinite(len2);
    *N = v3_select_w8(*N, v3_select_w8(n_world, v3_div_w8(w, sqrt(select((float8)(1.0f), len2, ok))), ok), live);
    *bumped |= live;
  }
#else
  (void)bumped, (void)N, (void)phong, (void)tri, (void)polygon, (void)normals, (void)poly_normals;
#endif
  return 1;
}

