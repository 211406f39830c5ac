/* Polygon stage: constant (flat) shading, SPEC §3 — the equation once per
 * original polygon, at its centroid with its Newell normal, V from the
 * centroid. colour[2p] is the front side, colour[2p+1] the back (-N) side of
 * two-sided objects. Host twin: the reference's flat path. */
#if HAS_FLAT
kernel void light_polygons(global const float4* centroids, global const float4* poly_normals,
                           global const uint* polygon_object, global const ClsObject* objects,
                           global const ClsMaterial* materials, global const ClsLight* lights,
                           constant ClsFrame* frame, global float4* colour, uint count) {
  uint p = get_global_id(0);
  if (p >= count) return;
  ClsObject obj = objects[polygon_object[p]];
  if (obj.shading != CLS_SHADE_FLAT) return;
  ClsSurface_w1 s = surface_at_w1(frame, centroids[p], poly_normals[p], &materials[obj.material]);
  global float4* out = colour + CLS_POLY_COLOUR_STRIDE * p;
  const int sides = (obj.flags & CLS_OBJ_TWO_SIDED) ? 2 : 1;
  for (int side = 0; side < sides; ++side) {
    if (side == 1) s.N = v3_neg_w1(s.N);
#if FLAT_SPLIT
    /* D and Sp = Os ⊙ S: shade multiplies D by the pixel's Od */
    LightSum_w1 sum = illuminate_w1(lights, frame, &s);
    out[2 * side] = float4_of_w1(sum.D);
    out[2 * side + 1] = float4_of_w1(v3_mul_w1(s.material.Os, sum.S));
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* each shadowed light's own D_L, Sp_L */
      LightSum_w1 own = illuminate_shadowed_w1(lights, frame, &s, k);
      out[2 * (2 * (1 + k) + side)] = float4_of_w1(own.D);
      out[2 * (2 * (1 + k) + side) + 1] = float4_of_w1(v3_mul_w1(s.material.Os, own.S));
    }
#endif
#else
    out[side] = float4_of_w1(surface_colour_w1(illuminate_w1(lights, frame, &s), &s.material));
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) /* each shadowed light's own colour */
      out[2 * (1 + k) + side] =
          float4_of_w1(surface_colour_w1(illuminate_shadowed_w1(lights, frame, &s, k), &s.material));
#endif
#endif
  }
}
#endif
