/* Layer capture (SPEC §8): what raster_rect does with a transparent
 * fragment. Included by raster.cl under HAS_LAYERS.
 *
 * A fixed-capacity k-buffer per pixel (capacity = image.max_layers) of
 * 64-bit keys (depth bits << 32 | triangle, the visibility key), filled by
 * layer_capture (layers.cl) one screen tile per work-item: the work-item
 * that draws a tile's pairs owns its pixels, so an insertion is plain
 * loads and stores — no atomics, and the tile's slots stay in its cache.
 * Each key in front of the opaque surface is counted and inserted in
 * order among the `min(count, capacity)` kept ones; once the list is full
 * the largest falls off. Keys are distinct at a pixel (a triangle covers a
 * centre once), so the slots end up holding the `capacity` smallest keys
 * in ascending order — the nearest layers sorted by (depth, triangle),
 * SPEC §1's tie order — whatever order the tile's pairs were drawn in.
 * `counts` holds every fragment in front of the opaque surface (kept or
 * not: the overflow). Host twin: host/reference/layer_lists.cpp (sort,
 * then keep). */
#ifndef CLSHADE_LAYER_CAPTURE_H
#define CLSHADE_LAYER_CAPTURE_H
#include "layer_types.h"

typedef struct {
  global const ulong* opaque; /* vis: the nearest opaque key per pixel, background where none */
  global ulong* slots;        /* capacity keys per pixel (CLS_LAYER_SLOT); the first min(count, capacity) hold keys */
  global uint* counts;        /* fragments in front of the opaque surface, per pixel */
  uint capacity;
  uint plane;                 /* the image's pixel count */
} ClsLayerTarget;

/* Only the work-item that owns pixel p's tile calls this. */
CLS_INLINE void layer_insert(const ClsLayerTarget* L, size_t p, ulong key) {
  /* in front of the opaque surface; an exact depth tie goes by triangle
   * order, as between opaque surfaces (the low bits) */
  if (key >= L->opaque[p]) return;
  const uint before = L->counts[p];
  L->counts[p] = before + 1u;
  global ulong* slot = L->slots + p;
  const size_t stride = L->plane;
  uint k = min(before, L->capacity); /* the kept keys before this one */
  if (k == L->capacity) {             /* full: the largest of the kept and this one falls off */
    if (key > slot[(size_t)(k - 1u) * stride]) return;
    --k;
  }
  for (; k > 0u; --k) { /* shift the larger kept keys one slot deeper */
    const ulong prev = slot[(size_t)(k - 1u) * stride];
    if (prev < key) break;
    slot[(size_t)k * stride] = prev;
  }
  slot[(size_t)k * stride] = key;
}

#endif /* CLSHADE_LAYER_CAPTURE_H */
