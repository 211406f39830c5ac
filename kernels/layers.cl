/* Transparent layers (SPEC §8): capture and compositing. Compiled only
 * under HAS_LAYERS (some object's material is interpolated or filtered with
 * kt > 0); an opaque-only scene's program holds none of this.
 *
 * layer_capture: the layer stream's triangle-tile pairs (the transparent
 * triangles, through the same setup and tile_offsets as the opaque ones),
 * drawn by raster.cl's raster_pair into the k-buffer (layer_capture.h)
 * after the opaque visibility is known and before shade clears it.
 *
 * layer_composite: one work-item per pixel that has a layer (the list
 * capture made, so its cost follows the layered area, not the image). Its
 * kept layers (the nearest min(count, capacity), already sorted nearest
 * first) are each shaded by shade.cl's shade_visible — the layer's own
 * triangle, material, model, lights and depth cue at its own distance — and
 * composited from the back over the opaque colour shade wrote:
 * interpolated I = (1 − kt)·I1 + kt·I2, filtered I = I1 + kt·Ot⊙I2. Then
 * the pixel's count and slots are reset for the next frame (only the
 * layered pixels are ever touched), and the frame's counters get its
 * layers and overflow. Host twin: host/reference/compositing.cpp.
 */
#if HAS_LAYERS

kernel void layer_capture(global const ClsSetup* setup, global const uint* offsets, global const uint* pair_triangle,
                          uint num_pairs, global const float4* clip, global const ClsTriangle* triangles,
                          constant ClsFrame* frame, global const ulong* vis, global ulong* slots,
                          global uint* counts, global uint* pixels, global uint* pixel_count, uint capacity) {
  uint g = get_global_id(0);
  if (g >= num_pairs) return;
  ClsLayerTarget target = {vis, slots, counts, pixels, pixel_count, capacity};
  raster_pair(g, setup, offsets, pair_triangle, clip, triangles, frame, 0, &target);
}

/* I1 over I2 for one layer of material m. */
CLS_INLINE float3 layer_over(ClsLayerMaterial m, float3 near, float3 behind) {
  const float kt = m.Ot_kt.w;
  if (m.mode == CLS_LAYER_FILTERED) return near + kt * (m.Ot_kt.xyz * behind);
  return (1.0f - kt) * near + kt * behind;
}

kernel void layer_composite(global const uint* pixels, uint pixel_count, global uint* counts, global ulong* slots,
                            uint capacity, global const ClsLayerMaterial* layer_materials, global uint* stats,
                            CLS_SHADE_INPUTS, global float4* out) {
  uint g = get_global_id(0);
  if (g >= pixel_count) return;
  const uint p = pixels[g];
  const int width = frame->width;
  const int i = (int)(p % (uint)width), j = (int)(p / (uint)width);
  const uint fragments = counts[p];
  const uint kept = min(fragments, capacity);
  global ulong* slot = slots + (size_t)p * capacity;
  float3 I = out[p].xyz; /* the opaque surface's colour, or the background */
  for (uint k = kept; k-- > 0;) {
    const uint t = (uint)slot[k];
    slot[k] = CLS_BACKGROUND_KEY;
    const float3 near = shade_visible(t, i, j, 0u, CLS_SHADE_INPUT_NAMES);
    I = layer_over(layer_materials[objects[triangles[t].object].material], near, I);
  }
  counts[p] = 0u;
  out[p] = (float4)(I, 0.0f);
  atomic_inc(&stats[CLS_LS_LAYERED_PIXELS]);
  atomic_add(&stats[CLS_LS_LAYERS], kept);
  atomic_inc(&stats[CLS_LS_HISTOGRAM + kept - 1u]);
  if (fragments > capacity) {
    atomic_inc(&stats[CLS_LS_OVERFLOW_PIXELS]);
    atomic_add(&stats[CLS_LS_OVERFLOW_FRAGMENTS], fragments - capacity);
  }
}

#endif /* HAS_LAYERS */
