/* Vertex stage: each vertex to clip space, and Gouraud's per-vertex lighting
 * (SPEC §3: D and Sp at the vertex, interpolated later by shade.cl).
 * Host twin: the reference evaluates gouraud_terms at each vertex. */

CLS_INLINE float4 to_clip(constant ClsFrame* frame, float3 p) {
  float4 q = (float4)(p, 1.0f);
  return (float4)(dot(frame->vp_row0, q), dot(frame->vp_row1, q), dot(frame->vp_row2, q), dot(frame->vp_row3, q));
}

kernel void transform_vertices(global const float4* positions, constant ClsFrame* frame, global float4* clip,
                               uint count) {
  uint v = get_global_id(0);
  if (v >= count) return;
  clip[v] = to_clip(frame, positions[v].xyz);
}

#if HAS_GOURAUD
/* lit[4v..4v+3] = D, Sp for the front side, then for the back side (-N) of
 * two-sided objects. Vertices of other objects are skipped. */
kernel void light_vertices(global const float4* positions, global const float4* normals,
                           global const uint* vertex_object, global const ClsObject* objects,
                           global const ClsMaterial* materials, global const ClsLight* lights,
                           constant ClsFrame* frame, global float4* lit, uint count) {
  uint v = get_global_id(0);
  if (v >= count) return;
  ClsObject obj = objects[vertex_object[v]];
  if (obj.shading != CLS_SHADE_GOURAUD) return;
  ClsSurface_w1 s = surface_at_w1(frame, positions[v], normals[v], &materials[obj.material]);
  global float4* out = lit + CLS_VERTEX_LIT_STRIDE * v;
  const int sides = (obj.flags & CLS_OBJ_TWO_SIDED) ? 2 : 1;
  for (int side = 0; side < sides; ++side) {
    if (side == 1) s.N = v3_neg_w1(s.N);
    LightSum_w1 sum = illuminate_w1(lights, frame, &s);
    out[2 * side + 0] = float4_of_w1(sum.D);
    out[2 * side + 1] = float4_of_w1(v3_mul_w1(s.material.Os, sum.S));
#if HAS_SHADOWS
    for (uint k = 0; k < SHADOWED_LIGHTS; ++k) { /* D_L, Sp_L of each shadowed light */
      LightSum_w1 own = illuminate_shadowed_w1(lights, frame, &s, k);
      out[4 * (1 + k) + 2 * side + 0] = float4_of_w1(own.D);
      out[4 * (1 + k) + 2 * side + 1] = float4_of_w1(v3_mul_w1(s.material.Os, own.S));
    }
#endif
  }
}
#endif
