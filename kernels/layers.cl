/* Transparent layers (SPEC §8): capture and compositing. Compiled only
 * under HAS_LAYERS (some object's material is interpolated or filtered with
 * kt > 0); an opaque-only scene's program holds none of this.
 *
 * layer_capture: the layer stream's triangle-tile pairs (the transparent
 * triangles, through the same setup and tile_offsets as the opaque ones),
 * binned by tile (layer_bin_*) and drawn one tile per work-item by
 * raster.cl's raster_pair into the k-buffer (layer_capture.h) after the
 * opaque visibility is known and before shade clears it.
 *
 * layer_composite: one work-item per pixel that has a layer (the list
 * capture made, so its cost follows the layered area, not the image). Its
 * kept layers (the nearest min(count, capacity), already sorted nearest
 * first) are each shaded by shade.cl's shade_visible — the layer's own
 * triangle, material, model, lights and depth cue at its own distance — and
 * composited from the back over the opaque colour shade wrote:
 * interpolated I = (1 − kt)·I1 + kt·I2, filtered I = I1 + kt·Ot⊙I2. Then
 * the pixel's count is reset for the next frame (only the layered pixels
 * are ever touched; a slot past the count is never read, so the slots
 * need no reset), and the frame's counters get its
 * layers and overflow. Host twin: host/reference/compositing.cpp.
 */
#if HAS_LAYERS
#include "layer_types.h"
#define CLS_MAX_LAYERS 64 /* kMaxLayers: image.max_layers is at most this */

/* The screen tile raster_pair draws the stream's pair g into. */
CLS_INLINE uint layer_pair_tile(uint g, global const ClsSetup* setup, global const uint* offsets,
                                global const uint* pair_triangle, constant ClsFrame* frame) {
  const uint t = pair_triangle[g], k = g - offsets[t];
  global const ClsSetup* s = setup + t;
  const int tx0 = s->bx0 / TILE, ty0 = s->by0 / TILE, tw = s->bx1 / TILE - tx0 + 1;
  return (uint)(ty0 + (int)(k / (uint)tw)) * (uint)frame->tiles_x + (uint)(tx0 + (int)(k % (uint)tw));
}

/* Binning the layer stream's pairs by tile, so that one work-item draws a
 * tile's pairs: a count per tile (tile_fill, zeroed by the host), its
 * exclusive scan (tile_start; tile_fill becomes each tile's write cursor),
 * each pair's index at its tile's cursor. The order within a tile is the
 * order the scatter ran in, which capture's result does not depend on. */
kernel void layer_bin_count(global const ClsSetup* setup, global const uint* offsets, global const uint* pair_triangle,
                            uint num_pairs, constant ClsFrame* frame, global uint* tile_fill) {
  const uint g = get_global_id(0);
  if (g < num_pairs) atomic_inc(&tile_fill[layer_pair_tile(g, setup, offsets, pair_triangle, frame)]);
}

kernel void layer_bin_scan(global uint* tile_fill, global uint* tile_start, uint tiles) {
  if (get_global_id(0) != 0) return; /* a few thousand additions: one work-item */
  uint sum = 0u;
  for (uint t = 0; t < tiles; ++t) {
    const uint n = tile_fill[t];
    tile_start[t] = sum;
    tile_fill[t] = sum;
    sum += n;
  }
  tile_start[tiles] = sum;
}

kernel void layer_bin_scatter(global const ClsSetup* setup, global const uint* offsets,
                              global const uint* pair_triangle, uint num_pairs, constant ClsFrame* frame,
                              global uint* tile_fill, global uint* tile_pairs) {
  const uint g = get_global_id(0);
  if (g < num_pairs) tile_pairs[atomic_inc(&tile_fill[layer_pair_tile(g, setup, offsets, pair_triangle, frame)])] = g;
}

/* One work-item per screen tile: its pairs drawn by raster.cl's raster_pair
 * into the k-buffer (layer_insert: the work-item owns the tile's pixels,
 * so no atomics, and its slots stay in its cache while it draws). */
kernel void layer_capture(global const ClsSetup* setup, global const uint* offsets, global const uint* pair_triangle,
                          global const uint* tile_start, global const uint* tile_pairs, global const float4* clip,
                          global const ClsTriangle* triangles, constant ClsFrame* frame, global const ulong* vis,
                          global ulong* slots, global uint* counts, uint capacity) {
  const uint tile = get_global_id(0);
  if (tile >= (uint)(frame->tiles_x * frame->tiles_y)) return;
  const uint first = tile_start[tile], last = tile_start[tile + 1];
  ClsLayerTarget target = {vis, slots, counts, capacity, (uint)(frame->width * frame->height)};
  for (uint l = first; l < last; ++l)
    raster_pair(tile_pairs[l], setup, offsets, pair_triangle, clip, triangles, frame, 0, &target CLS_DOOR_ARG(0));
}

/* The list of layered pixels, in scan-line order: per image row, its
 * layered pixels (only tiles some pair was drawn in are looked at), an
 * exclusive scan over the rows, each row's pixels at its place. So 8
 * consecutive entries are mostly 8 neighbours of a row, which
 * layer_composite_x8 and layer_shadow_count_x8 shade together, and the
 * list walks each slot's plane in address order, which the hardware
 * prefetches (in tile order composite waited on every slot it read).
 * layer_list_count also adds the frame's counters (CLS_LS_*): a run of
 * pixels with the same number of kept layers adds to the histogram once. */
kernel void layer_list_count(constant ClsFrame* frame, global const uint* tile_start, global const uint* counts,
                             uint capacity, global uint* row_n, global uint* stats) {
  const int j = (int)get_global_id(0);
  const int width = frame->width, tiles_x = frame->tiles_x;
  if (j >= frame->height) return;
  const int t0 = (j / TILE) * tiles_x;
  uint n = 0u, layers = 0u, over_pixels = 0u, over_fragments = 0u, run = 0u, run_kept = 0u;
  for (int c = 0; c < tiles_x; ++c) {
    if (tile_start[t0 + c] == tile_start[t0 + c + 1]) continue; /* nothing drawn in that tile */
    for (int i = c * TILE; i < min(c * TILE + TILE, width); ++i) {
      const uint fragments = counts[(size_t)j * width + i];
      if (fragments == 0u) continue;
      const uint kept = min(fragments, capacity);
      ++n;
      layers += kept;
      if (fragments > capacity) ++over_pixels, over_fragments += fragments - capacity;
      if (kept != run_kept) {
        if (run) atomic_add(&stats[CLS_LS_HISTOGRAM + run_kept - 1u], run);
        run = 0u, run_kept = kept;
      }
      ++run;
    }
  }
  row_n[j] = n;
  if (n == 0u) return;
  atomic_add(&stats[CLS_LS_HISTOGRAM + run_kept - 1u], run);
  atomic_add(&stats[CLS_LS_LAYERED_PIXELS], n);
  atomic_add(&stats[CLS_LS_LAYERS], layers);
  if (over_pixels) {
    atomic_add(&stats[CLS_LS_OVERFLOW_PIXELS], over_pixels);
    atomic_add(&stats[CLS_LS_OVERFLOW_FRAGMENTS], over_fragments);
  }
}

kernel void layer_list_scan(global const uint* row_n, global uint* row_start, uint rows, global uint* pixel_count) {
  if (get_global_id(0) != 0) return; /* a thousand additions: one work-item */
  uint sum = 0u;
  for (uint j = 0; j < rows; ++j) {
    row_start[j] = sum;
    sum += row_n[j];
  }
  *pixel_count = sum;
}

kernel void layer_list_write(constant ClsFrame* frame, global const uint* tile_start, global const uint* counts,
                             global const uint* row_start, global uint* pixels) {
  const int j = (int)get_global_id(0);
  const int width = frame->width, tiles_x = frame->tiles_x;
  if (j >= frame->height) return;
  const int t0 = (j / TILE) * tiles_x;
  uint at = row_start[j];
  for (int c = 0; c < tiles_x; ++c) {
    if (tile_start[t0 + c] == tile_start[t0 + c + 1]) continue;
    for (int i = c * TILE; i < min(c * TILE + TILE, width); ++i) {
      const uint p = (uint)(j * width + i);
      if (counts[p] > 0u) pixels[at++] = p;
    }
  }
}

/* I1 over I2 for one layer of material m. */
CLS_INLINE float3 layer_over(ClsLayerMaterial m, float3 near, float3 behind) {
  const float kt = m.Ot_kt.w;
  if (m.mode == CLS_LAYER_FILTERED) return near + kt * (m.Ot_kt.xyz * behind);
  return (1.0f - kt) * near + kt * behind;
}

#if !SHADE_SIMD
kernel void layer_composite(global const uint* pixels, uint pixel_count, global uint* counts, global ulong* slots,
                            uint capacity, global const ClsLayerMaterial* layer_materials,
                            global const uint* layer_shadow, CLS_SHADE_INPUTS, global float4* out) {
  uint g = get_global_id(0);
  if (g >= pixel_count) return;
  const uint p = pixels[g];
  const int width = frame->width;
  const int i = (int)(p % (uint)width), j = (int)(p / (uint)width);
  const uint fragments = counts[p];
  const uint kept = min(fragments, capacity);
  const uint plane = (uint)(width * frame->height);
  /* every key first, then the shading: the slots' cache misses overlap
   * instead of waiting one by one between layers */
  uint tri[CLS_MAX_LAYERS];
  for (uint k = 0; k < kept && k < CLS_MAX_LAYERS; ++k) {
    const size_t s = CLS_LAYER_SLOT(p, k, plane);
    tri[k] = (uint)slots[s];
  }
  float3 I = out[p].xyz; /* the opaque surface's colour, or the background */
  for (uint k = min(kept, (uint)CLS_MAX_LAYERS); k-- > 0;) {
    const uint t = tri[k];
#if HAS_SHADOWS && SHADOW_WORDS > 1
    const size_t slot = CLS_LAYER_SLOT(p, k, plane); /* bits 32-63 in the second plane (CLS_SHADOW_PLANE) */
    const ulong shadow = upsample(layer_shadow[CLS_SHADOW_PLANE(capacity * plane) + slot], layer_shadow[slot]);
#elif HAS_SHADOWS
    const uint shadow = layer_shadow[CLS_LAYER_SLOT(p, k, plane)]; /* layer_shadow_count, layer_shadow_raycast */
#else
    const uint shadow = 0u;
#endif
    ClsLayerMaterial m = layer_materials[objects[triangles[t].object].material];
    float kt = m.Ot_kt.w; /* replaced by a kt texture's value at the layer's point */
    const float3 near = shade_visible(t, i, j, shadow, &kt, CLS_SHADE_INPUT_NAMES);
    m.Ot_kt.w = kt;
    I = layer_over(m, near, I);
  }
  counts[p] = 0u;
  out[p] = (float4)(I, 0.0f);
}
#endif /* !SHADE_SIMD */

#if SHADE_SIMD
/* layer_composite at width 8: a work-item takes 8 consecutive entries of the
 * list (capture appended them as it drew a tile's rows, so they are mostly
 * neighbours, over the same triangles) and walks their layers from the
 * deepest kept one to the nearest; at depth k a lane whose pixel keeps
 * fewer than k + 1 layers is masked (shade_lanes_x8's background lanes).
 * Each step shades the 8 lanes' k-th layers with shade_x8.cl's
 * shade_lanes_x8 — whose texture stage gives each lane's kt where its
 * material has a kt texture (SPEC §5) — and composites them over what lies
 * behind. The same formulas as layer_over, lane by lane. */
kernel void layer_composite_x8(global const uint* pixels, uint pixel_count, global uint* counts, global ulong* slots,
                               uint capacity, global const ClsLayerMaterial* layer_materials,
                               global const uint* layer_shadow, CLS_SHADE_INPUTS, global float4* out) {
  const uint first = (uint)get_global_id(0) * 8u;
  if (first >= pixel_count) return;
  const uint n = min(8u, pixel_count - first);
  const int width = frame->width;
  const uint plane = (uint)(width * frame->height);
  uint p[8], kept[8], deepest = 0u;
  int pi[8], pj[8];
  float bx[8], by[8], bz[8];
  for (uint k = 0; k < 8u; ++k) {
    p[k] = pixels[first + (k < n ? k : 0u)]; /* lanes past the list repeat its first pixel, with no layers */
    pi[k] = (int)(p[k] % (uint)width), pj[k] = (int)(p[k] / (uint)width);
    const uint fragments = k < n ? counts[p[k]] : 0u;
    kept[k] = min(min(fragments, capacity), (uint)CLS_MAX_LAYERS);
    deepest = max(deepest, kept[k]);
    const float4 behind = out[p[k]]; /* the opaque surface's colour, or the background */
    bx[k] = behind.x, by[k] = behind.y, bz[k] = behind.z;
    if (k < n) counts[p[k]] = 0u;
  }
  /* every key first, then the shading: the slots' cache misses overlap
   * instead of each step waiting for its own (they were a quarter of the
   * pass's time when read step by step) */
  uint keys[CLS_MAX_LAYERS][8];
  for (uint depth = 0; depth < deepest; ++depth)
    for (uint k = 0; k < 8u; ++k) {
      const size_t s = CLS_LAYER_SLOT(p[k], depth, plane);
      keys[depth][k] = depth < kept[k] ? (uint)slots[s] : 0u;
    }
  vec3_w8 I = v3_w8(vload8(0, bx), vload8(0, by), vload8(0, bz));
  const int8 lane_i = vload8(0, pi), lane_j = vload8(0, pj);
  for (uint depth = deepest; depth-- > 0u;) {
#if SHADOW_WORDS > 1
    uint tri[8];
    ulong shadow[8];
#else
    uint tri[8], shadow[8];
#endif
    int background[8], filtered[8];
    float kt[8], otx[8], oty[8], otz[8];
    for (uint k = 0; k < 8u; ++k) {
      const int has = depth < kept[k];
      background[k] = has ? 0 : -1;
      tri[k] = keys[depth][k];
#if HAS_SHADOWS && SHADOW_WORDS > 1
      const size_t slot = CLS_LAYER_SLOT(p[k], depth, plane); /* bits 32-63 in the second plane (CLS_SHADOW_PLANE) */
      shadow[k] = has ? upsample(layer_shadow[CLS_SHADOW_PLANE(capacity * plane) + slot], layer_shadow[slot]) : 0ul;
#elif HAS_SHADOWS
      shadow[k] = has ? layer_shadow[CLS_LAYER_SLOT(p[k], depth, plane)] : 0u; /* layer_shadow_count, _raycast */
#else
      shadow[k] = 0u;
#endif
      const ClsLayerMaterial m = layer_materials[objects[triangles[tri[k]].object].material];
      kt[k] = m.Ot_kt.w, otx[k] = m.Ot_kt.x, oty[k] = m.Ot_kt.y, otz[k] = m.Ot_kt.z;
      filtered[k] = m.mode == CLS_LAYER_FILTERED ? -1 : 0;
    }
    float8 t = vload8(0, kt);
    const vec3_w8 near = shade_lanes_x8(tri, background, lane_i, lane_j, vload8(0, shadow), &t, CLS_SHADE_INPUT_NAMES);
    /* interpolated (1 − kt)·I1 + kt·I2; filtered I1 + kt·Ot⊙I2 */
    const float8 keep = 1.0f - t;
    const vec3_w8 mixed = v3_w8(keep * near.x + t * I.x, keep * near.y + t * I.y, keep * near.z + t * I.z);
    const vec3_w8 tinted = v3_w8(near.x + t * (vload8(0, otx) * I.x), near.y + t * (vload8(0, oty) * I.y),
                                 near.z + t * (vload8(0, otz) * I.z));
    I = v3_select_w8(I, v3_select_w8(mixed, tinted, vload8(0, filtered)), ~vload8(0, background));
  }
  float ix[8], iy[8], iz[8];
  vstore8(I.x, 0, ix);
  vstore8(I.y, 0, iy);
  vstore8(I.z, 0, iz);
  for (uint k = 0; k < n; ++k) out[p[k]] = (float4)(ix[k], iy[k], iz[k], 0.0f);
}
#endif /* SHADE_SIMD */

#endif /* HAS_LAYERS */

/* --- shadows per layer (SPEC §7 at each layer's own point) ------------- */
#if HAS_LAYERS && HAS_SHADOWS

/* The layer's point exactly as shade_visible computes it. */
CLS_INLINE float3 layer_point(global const float4* positions, global const ClsTriangle* triangles,
                              global const ClsSetup* setup, constant ClsFrame* frame, uint t, int i, int j,
                              float3* o, float3* d) {
  ClsTriangle tri = triangles[t];
  float3 P0 = positions[tri.v0].xyz, P1 = positions[tri.v1].xyz, P2 = positions[tri.v2].xyz;
  pixel_ray_w1(frame, (float)i, (float)j, o, d);
  float3 b = ray_barycentrics_w1(*o, *d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
  return v3_blend_w1(P0, P1, P2, b);
}

#if SHADOW_VOLUMES

/* One volume light's bit for every kept layer of the listed pixels, over the
 * lists shadow_bin made for that light (the tiles' depth ranges spanned the
 * layers): shadow_volume_count's sum for each layer's point, with the edge
 * tests — a function of the pixel's ray alone — done once per polygon for
 * all the pixel's layers. A layer's triangle is never drawn by the opaque
 * stream, so its own caps are in the lists and crossing_count discounts
 * them: no own_cap_count. Bits outside `keep` and this light's are cleared,
 * as shadow_count does for the opaque point. */
kernel void layer_shadow_count(global const uint* pixels, uint pixel_count, global const uint* counts,
                               global const ulong* slots, uint capacity, global const float4* positions,
                               global const ClsTriangle* triangles, global const ClsSetup* setup,
                               constant ClsFrame* frame, global const ClsShadowPolygon* polygons,
                               global const uint* tile_offset, global const uint* tile_list,
                               global const int* tile_constant, uint zfail, float eps, uint bit, uint keep,
                               global uint* layer_shadow) {
  uint g = get_global_id(0);
  if (g >= pixel_count) return;
  const uint p = pixels[g];
  const int width = frame->width;
  const int i = (int)(p % (uint)width), j = (int)(p / (uint)width);
  const uint tile = (uint)(j / TILE) * (uint)frame->tiles_x + (uint)(i / TILE);
  const uint first = tile_offset[tile], last = tile_offset[tile + 1];
  const uint kept = min(min(counts[p], capacity), (uint)CLS_MAX_LAYERS);
  float3 P[CLS_MAX_LAYERS];
  uint own[CLS_MAX_LAYERS];
  int count[CLS_MAX_LAYERS];
  float3 o, d;
  for (uint k = 0; k < kept; ++k) {
    own[k] = (uint)slots[CLS_LAYER_SLOT(p, k, width * frame->height)];
    P[k] = layer_point(positions, triangles, setup, frame, own[k], i, j, &o, &d);
    count[k] = tile_constant[tile];
  }
  const float3 r = CLS_CROSSING_RAY(o, d);
  const float w = CLS_CROSSING_W;
  for (uint l = first; l < last; ++l) { /* shadow_volume_count's loop, for every layer at once */
    global const ClsShadowPolygon* q = polygons + tile_list[l];
    const uint flags = q->flags;
    const uint edges = CLS_SVP_EDGES(flags);
    int sgn = edge_sign(q->edge[0], CLS_SVP_FLIP(flags, 0), r, w);
    if (sgn == 0) continue;
    bool hit = true;
    for (uint e = 1; e < edges && hit; ++e) hit = edge_sign(q->edge[e], CLS_SVP_FLIP(flags, e), r, w) == sgn;
    if (!hit) continue;
    for (uint k = 0; k < kept; ++k) count[k] += crossing_count(q, sgn, o, P[k], own[k], zfail, eps);
  }
  for (uint k = 0; k < kept; ++k) {
    const size_t s = CLS_LAYER_SLOT(p, k, width * frame->height);
    layer_shadow[s] = (layer_shadow[s] & keep) | (count[k] > 0 ? 1u << bit : 0u);
  }
}

#if TILE % 8 == 0
/* layer_shadow_count for 8 consecutive entries of the list per work-item
 * (the host's choice where shadow_count is 8-wide): the lanes sharing a
 * tile walk its list once, each polygon's edges tested on their 8 rays at
 * once by shadow_volumes.cl's edge_sign_x8 (most polygons miss all of
 * them; those whose row_groups leave out every lane's run of 8 are not
 * even read: row_groups is conservative), and each lane the polygon meets
 * adds crossing_count to every one of its layers, as layer_shadow_count
 * does: the same integer sums, so the same bits (the glass armadillo's
 * 8-bit frame is the one-pixel kernel's, byte for byte). The
 * list is in capture's order, so the 8 entries mostly share one tile;
 * those that do not take another turn with theirs. */
kernel void layer_shadow_count_x8(global const uint* pixels, uint pixel_count, global const uint* counts,
                                  global const ulong* slots, uint capacity, global const float4* positions,
                                  global const ClsTriangle* triangles, global const ClsSetup* setup,
                                  constant ClsFrame* frame, global const ClsShadowPolygon* polygons,
                                  global const uint* tile_offset, global const uint* tile_list,
                                  global const uint* tile_groups, global const int* tile_constant, uint zfail,
                                  float eps, uint bit, uint keep, global uint* layer_shadow) {
  const uint first_entry = (uint)get_global_id(0) * 8u;
  if (first_entry >= pixel_count) return;
  const uint n = min(8u, pixel_count - first_entry);
  const int width = frame->width;
  const uint plane = (uint)(width * frame->height);
  uint p[8], tile[8], kept[8], pending = 0u;
  float3 o[8];
  float rx[8], ry[8], rz[8];
  float3 P[8][CLS_MAX_LAYERS];
  uint own[8][CLS_MAX_LAYERS];
  int count[8][CLS_MAX_LAYERS];
  for (uint l = 0; l < 8u; ++l) {
    p[l] = pixels[first_entry + (l < n ? l : 0u)];
    const int i = (int)(p[l] % (uint)width), j = (int)(p[l] / (uint)width);
    tile[l] = (uint)(j / TILE) * (uint)frame->tiles_x + (uint)(i / TILE);
    kept[l] = l < n ? min(min(counts[p[l]], capacity), (uint)CLS_MAX_LAYERS) : 0u;
    if (kept[l] > 0u) pending |= 1u << l;
    float3 d = (float3)(0.0f);
    o[l] = (float3)(0.0f);
    const int constant_count = tile_constant[tile[l]];
    for (uint k = 0; k < kept[l]; ++k) {
      own[l][k] = (uint)slots[CLS_LAYER_SLOT(p[l], k, plane)];
      P[l][k] = layer_point(positions, triangles, setup, frame, own[l][k], i, j, &o[l], &d);
      count[l][k] = constant_count;
    }
    const float3 r = CLS_CROSSING_RAY(o[l], d);
    rx[l] = r.x, ry[l] = r.y, rz[l] = r.z;
  }
  const float w = CLS_CROSSING_W;
  const float8 RX = vload8(0, rx), RY = vload8(0, ry), RZ = vload8(0, rz);
  while (pending) { /* one turn per distinct tile among the lanes */
    const uint t = tile[31u - clz(pending & (0u - pending))];
    int live[8];
    for (uint l = 0; l < 8u; ++l) {
      live[l] = ((pending >> l) & 1u) && tile[l] == t ? -1 : 0;
      if (live[l]) pending &= ~(1u << l);
    }
    const int8 LIVE = vload8(0, live);
    uint groups = 0u; /* the runs of 8 (row_groups' bits) the live lanes lie in */
    for (uint l = 0; l < 8u; ++l)
      if (live[l]) {
        const uint i = p[l] % (uint)width, j = p[l] / (uint)width;
        groups |= 1u << (((j % TILE) * (TILE / 8) + (i % TILE) / 8) & 31u);
      }
    const uint last = tile_offset[t + 1];
    for (uint e0 = tile_offset[t]; e0 < last; ++e0) {
      if (!(tile_groups[e0] & groups)) continue; /* no ray of the lanes' runs can meet it */
      global const ClsShadowPolygon* q = polygons + tile_list[e0];
      const uint flags = q->flags, edges = CLS_SVP_EDGES(flags);
      const int8 sgn = edge_sign_x8(q->edge[0], CLS_SVP_FLIP(flags, 0), RX, RY, RZ, w);
      int8 hit = LIVE & (sgn != 0);
      for (uint e = 1; e < edges && any(hit); ++e)
        hit &= edge_sign_x8(q->edge[e], CLS_SVP_FLIP(flags, e), RX, RY, RZ, w) == sgn;
      if (!any(hit)) continue;
      int sl[8], hl[8];
      vstore8(sgn, 0, sl);
      vstore8(hit, 0, hl);
      for (uint l = 0; l < 8u; ++l)
        if (hl[l])
          for (uint k = 0; k < kept[l]; ++k) count[l][k] += crossing_count(q, sl[l], o[l], P[l][k], own[l][k], zfail, eps);
    }
  }
  for (uint l = 0; l < n; ++l)
    for (uint k = 0; k < kept[l]; ++k) {
      const size_t s = CLS_LAYER_SLOT(p[l], k, plane);
      layer_shadow[s] = (layer_shadow[s] & keep) | (count[l][k] > 0 ? 1u << bit : 0u);
    }
}
#endif /* TILE % 8 == 0 */
#endif

#if SHADOW_RAYCAST
/* The ray-cast lights' bits for every kept layer of the listed pixels: the
 * exact definition (shadow_raycast.cl's cls_occluded) from the layer's own
 * point, its own triangle skipped; a volume pass's bits kept. */
kernel void layer_shadow_raycast(global const uint* pixels, uint pixel_count, global const uint* counts,
                                 global const ulong* slots, uint capacity, global const float4* positions,
                                 global const ClsTriangle* triangles, global const ClsSetup* setup,
                                 global const ClsLight* lights, constant ClsFrame* frame,
                                 global const ClsBvhNode* nodes, uint node_count,
                                 global const ClsShadowTriangle* casters, global const uint* ray_lights,
                                 uint ray_light_count, uint ray_bits, float epsilon, global uint* layer_shadow) {
  uint g = get_global_id(0);
  if (g >= pixel_count) return;
  const uint p = pixels[g];
  const int width = frame->width;
  const int i = (int)(p % (uint)width), j = (int)(p / (uint)width);
  const uint kept = min(counts[p], capacity);
  for (uint k = 0; k < kept; ++k) {
    const size_t s = CLS_LAYER_SLOT(p, k, width * frame->height);
    const uint t = (uint)slots[s];
#if SHADOW_VOLUMES
    uint word = layer_shadow[s] & ~ray_bits;
#else
    uint word = 0u;
#endif
    float3 o, d;
    float3 P = layer_point(positions, triangles, setup, frame, t, i, j, &o, &d);
    for (uint l = 0; l < ray_light_count && node_count > 0; ++l) {
      global const ClsLight* light = &lights[ray_lights[l]];
      ClsShadowRay r;
      if (!cls_light_ray(light, P, epsilon, &r)) continue;
      if (cls_occluded(nodes, casters, &r, t, false)) word |= 1u << CLS_LIGHT_SHADOW_BIT(light->flags);
    }
    layer_shadow[s] = word;
  }
}
#endif

#endif /* HAS_LAYERS && HAS_SHADOWS */
