/* Screen doors with a kt texture (SPEC §5, §8): door_raster draws them.
 *
 * A screen door decides visibility (opaque where it draws), so its Bayer
 * test must be made where raster decides coverage, before everything that
 * reads the visibility keys (layer capture in front of them, the shadow
 * passes' depth ranges, details, shade). With a kt texture the test needs
 * kt at each covered centre: door_raster runs raster.cl's raster_pair over
 * the opaque stream's pairs whose triangle is such a door (raster_tiles
 * leaves them out), and raster_rect asks door_kt_at for each centre its
 * edges cover. Compiled only with SCREEN_DOOR_KT. Host twin:
 * host/reference/renderer.cpp's raster (SurfaceDetail::kt_at).
 */
#if SCREEN_DOOR_KT

/* The texturing stage at the centre's visible point: the pixel's ray
 * through the triangle's plane, as shade_visible computes it; only the kt
 * it gives is kept. */
CLS_INLINE float door_kt_at(const ClsDoorInputs* d, uint t, uint setup_flags, int i, int j) {
  const ClsTriangle tri = d->triangles[t];
  const ClsObject obj = d->objects[tri.object];
  const float3 P0 = d->positions[tri.v0].xyz, P1 = d->positions[tri.v1].xyz, P2 = d->positions[tri.v2].xyz;
  float3 o, dir;
  pixel_ray_w1(d->frame, (float)i, (float)j, &o, &dir);
  const float3 b = ray_barycentrics_w1(o, dir, P0, P1, P2, (setup_flags & CLS_TRI_SLIVER) != 0);
  ClsMaterialInputs_w1 m = {0};
  float kt = 0.0f;
  float3 N = (float3)(0.0f); /* no normal is asked for */
  texture_surface(&m, &kt, &N, 0, t, tri, obj, P0, P1, P2, v3_blend_w1(P0, P1, P2, b), b, i, j, d->frame, d->clip,
                  d->normals, d->poly_normals, d->object_space, d->material_textures, d->textures, d->tex_levels,
                  d->texels, d->solids, d->bump_frames, d->uvs);
  return kt;
}

/* The opaque stream's pairs whose triangle is a textured door, into vis. */
kernel void door_raster(global const ClsSetup* setup, global const uint* offsets, global const uint* pair_triangle,
                        uint num_pairs, global const float4* clip, global const ClsTriangle* triangles,
                        constant ClsFrame* frame, global ulong* vis, global const float4* positions,
                        global const float4* normals, global const ClsObject* objects,
                        global const float4* poly_normals CLS_TEX_INPUTS) {
  uint g = get_global_id(0);
  if (g >= num_pairs) return;
  const uint flags = setup[pair_triangle[g]].flags;
  if (!(flags & CLS_TRI_SCREEN_DOOR) || CLS_DOOR_COVER(flags) != CLS_DOOR_TEXTURED) return;
  const ClsDoorInputs d = {positions, normals, clip, triangles, objects, poly_normals, frame, object_space,
                           material_textures, textures, tex_levels, texels, solids, bump_frames, uvs};
  raster_pair(g, setup, offsets, pair_triangle, clip, triangles, frame, vis CLS_LAYER_TARGET_ARG(0), &d);
}

#endif /* SCREEN_DOOR_KT */
