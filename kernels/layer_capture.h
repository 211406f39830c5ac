/* Layer capture (SPEC §8): what raster_rect does with a transparent
 * fragment. Included by raster.cl under HAS_LAYERS.
 *
 * A fixed-capacity k-buffer per pixel (capacity = image.max_layers), filled
 * with an atomic-min cascade over 64-bit keys (depth bits << 32 | triangle,
 * the visibility key): each slot keeps the smaller of what it held and what
 * arrives and passes the larger on. Slots only decrease, every key is kept
 * or falls off the end, so once all fragments are in, the slots hold the
 * `capacity` smallest keys in ascending order — the nearest layers sorted by
 * (depth, triangle), SPEC §1's tie order — whatever order they arrived in,
 * on any number of threads. `counts` holds every fragment in front of the
 * opaque surface (kept or not: the overflow), and the first fragment of a
 * pixel appends it to `pixels`, the list layer_composite works through.
 * Host twin: host/reference/layer_lists.cpp (sort, then keep). */
#ifndef CLSHADE_LAYER_CAPTURE_H
#define CLSHADE_LAYER_CAPTURE_H
#include "layer_types.h"

typedef struct {
  global const ulong* opaque; /* vis: the nearest opaque key per pixel, background where none */
  global ulong* slots;        /* capacity keys per pixel (CLS_LAYER_SLOT); CLS_BACKGROUND_KEY where empty */
  global uint* counts;        /* fragments in front of the opaque surface, per pixel */
  global uint* pixels;        /* the pixels with a layer, in no particular order */
  global uint* pixel_count;   /* how many of them */
  uint capacity;
  uint plane;                 /* the image's pixel count */
} ClsLayerTarget;

CLS_INLINE void layer_insert(const ClsLayerTarget* L, size_t p, ulong key) {
  /* in front of the opaque surface; an exact depth tie goes by triangle
   * order, as between opaque surfaces (the low bits) */
  if (key >= L->opaque[p]) return;
  if (atomic_inc(&L->counts[p]) == 0u) L->pixels[atomic_inc(L->pixel_count)] = (uint)p;
  for (uint k = 0; k < L->capacity; ++k) {
    global ulong* slot = L->slots + CLS_LAYER_SLOT(p, k, L->plane);
    /* a plain read first: a slot only decreases, so a value already below
     * the key means the slot keeps it and the key moves on unchanged */
    if (*slot < key) continue;
    ulong prev = atom_min(slot, key);
    if (prev == CLS_BACKGROUND_KEY) return; /* an empty slot took it */
    key = max(prev, key);
  }
}

#endif /* CLSHADE_LAYER_CAPTURE_H */
