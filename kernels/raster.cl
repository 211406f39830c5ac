/* Rasterization into the visibility buffer (SPEC §1).
 *
 * Work: one work-item per (triangle, screen tile) pair; setup.cl counted the
 * tiles of each triangle and the host turned the counts into offsets and
 * wrote each pair's triangle, so a work-item reads its triangle and tile.
 * Big triangles spread over many work-items, small ones take one: the work
 * scales with triangles and with pixels.
 *
 * Coverage: exact 64-bit edge functions on 14-bit sub-pixel fixed point, with
 * the top-left rule, so a pixel centre on a shared edge belongs to exactly one
 * triangle. Visibility: each pixel holds a 64-bit key, depth in the high
 * half and the triangle index in the low half, and keeps the smallest with
 * atomic_min: the nearest surface wins, an exact tie goes to the lower
 * triangle index (lower object, then lower face), and the result does not
 * depend on the order in which work-items run — the same image every time, on
 * any number of threads.
 *
 * Later stages read the same key: shadow-volume counters compare against its
 * depth; layer_capture (layers.cl) runs the same coverage over the
 * transparent triangles into per-pixel layers (layer_capture.h), and a
 * screen-door triangle covers only its Bayer pattern (SPEC §8).
 */
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
#pragma OPENCL EXTENSION cl_khr_int64_extended_atomics : enable
#ifndef RASTER_COVERAGE_COUNT
#define RASTER_COVERAGE_COUNT 0
#endif

#if HAS_LAYERS
/* SPEC §8: the same coverage into per-pixel layers (layer_capture.h) */
#include "layer_capture.h"
#define CLS_LAYER_TARGET_PARAM , const ClsLayerTarget* layers
#define CLS_LAYER_TARGET_ARG(x) , x
#else
#define CLS_LAYER_TARGET_PARAM
#define CLS_LAYER_TARGET_ARG(x)
#endif

#if SCREEN_DOOR_KT
/* SPEC §8 with a kt texture: the test samples kt per centre (screen_door.h) */
#include "screen_door.h"
#define CLS_DOOR_PARAM , const ClsDoorInputs* doors
#define CLS_DOOR_ARG(x) , x
#else
#define CLS_DOOR_PARAM
#define CLS_DOOR_ARG(x)
#endif

#if SCREEN_DOOR
/* SPEC §8's Bayer matrix B[j mod 4][i mod 4], row-major */
constant uchar cls_bayer[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
#endif

/* Depth bits that order like "nearer is smaller" as unsigned integers. */
CLS_INLINE uint depth_key_bits(float z) {
#if ORTHOGRAPHIC
  return as_uint(fmax(z, 0.0f));
#else
  return 0xFFFFFFFFu - as_uint(fmax(z, 0.0f)); /* z = 1/dist: larger is nearer */
#endif
}

/* Top-left rule as a bias: a centre exactly on the edge a→b counts only for
 * a left edge (dy < 0 with y down) or a top edge (dy == 0, dx > 0). */
CLS_INLINE long edge_bias(int ax, int ay, int bx, int by) {
  int dx = bx - ax, dy = by - ay;
  return (dy < 0 || (dy == 0 && dx > 0)) ? 0 : 1;
}

/* Edge function of a→b at pixel centre (px, py), fixed point; > 0 inside. */
CLS_INLINE long edge_at(int ax, int ay, int bx, int by, long px, long py) {
  return (long)(bx - ax) * (py - ay) - (long)(by - ay) * (px - ax);
}

/* Covers the centres of s's triangle in the pixel rectangle [x0, x1] ×
 * [y0, y1]; the depth comes from `plane` (s itself, or for a clipped
 * triangle's fan the whole triangle's record). */
CLS_INLINE void raster_rect(const ClsSetup* s, const ClsSetup* plane, int x0, int y0, int x1, int y1, uint tri,
                        int width, global ulong* vis CLS_LAYER_TARGET_PARAM CLS_DOOR_PARAM) {
  const long one = CLS_SUBPIXEL_ONE, half_px = CLS_SUBPIXEL_ONE / 2;
  long px0 = (long)x0 * one + half_px, py = (long)y0 * one + half_px;
  long e0r = edge_at(s->x1, s->y1, s->x2, s->y2, px0, py) - edge_bias(s->x1, s->y1, s->x2, s->y2);
  long e1r = edge_at(s->x2, s->y2, s->x0, s->y0, px0, py) - edge_bias(s->x2, s->y2, s->x0, s->y0);
  long e2r = edge_at(s->x0, s->y0, s->x1, s->y1, px0, py) - edge_bias(s->x0, s->y0, s->x1, s->y1);
  /* steps: +1 pixel in x changes E by -dy·one, +1 in y by +dx·one */
  long e0x = -(long)(s->y2 - s->y1) * one, e0y = (long)(s->x2 - s->x1) * one;
  long e1x = -(long)(s->y0 - s->y2) * one, e1y = (long)(s->x0 - s->x2) * one;
  long e2x = -(long)(s->y1 - s->y0) * one, e2y = (long)(s->x1 - s->x0) * one;
  const float dzdx = plane->dzdx, zmin = plane->zmin, zmax = plane->zmax;
#if SCREEN_DOOR
  /* a screen-door triangle draws where b < cover (SPEC §8: (b + ½)/16 < 1 − kt) */
  const uint cover = (plane->flags & CLS_TRI_SCREEN_DOOR) ? CLS_DOOR_COVER(plane->flags) : 16u;
#if SCREEN_DOOR_KT
  /* a door with a kt texture: drawn by door_raster alone (with `doors`), its
   * kt sampled at each covered centre; (b + ½)/16 < 1 − kt as the SPEC says */
  const int textured = cover == CLS_DOOR_TEXTURED;
  if (textured != (doors != 0)) return;
#endif
#endif
  for (int j = y0; j <= y1; ++j) {
    long e0 = e0r, e1 = e1r, e2 = e2r;
    float zrow = plane->z0 + plane->dzdy * (float)(j - plane->by0);
    global ulong* row = vis + (size_t)j * width;
    for (int i = x0; i <= x1; ++i) {
#if SCREEN_DOOR_KT
      if ((e0 | e1 | e2) >= 0 &&
          (textured ? ((float)cls_bayer[((j & 3) << 2) | (i & 3)] + 0.5f) / 16.0f <
                          1.0f - door_kt_at(doors, tri, plane->flags, i, j)
                    : cls_bayer[((j & 3) << 2) | (i & 3)] < cover)) {
#elif SCREEN_DOOR
      if ((e0 | e1 | e2) >= 0 && cls_bayer[((j & 3) << 2) | (i & 3)] < cover) {
#else
      if ((e0 | e1 | e2) >= 0) { /* all three non-negative */
#endif
        /* clamped: an ill-conditioned (nearly edge-on) plane stays within its triangle's depths */
        float z = clamp(zrow + dzdx * (float)(i - plane->bx0), zmin, zmax);
#if RASTER_COVERAGE_COUNT
        atom_inc(&row[i]); /* tests: how many triangles cover each centre */
#else
        ulong key = ((ulong)depth_key_bits(z) << 32) | (ulong)tri;
#if HAS_LAYERS
        if (layers) layer_insert(layers, (size_t)j * width + i, key); else
#endif
        if (key < row[i]) atom_min(&row[i], key);
#endif
      }
      e0 += e0x; e1 += e1x; e2 += e2x;
    }
    e0r += e0y; e1r += e1y; e2r += e2y;
  }
}

/* The screen tile of a triangle's k-th pair: setup counted its tiles row by
 * row over its box. */
CLS_INLINE int2 pair_tile(const ClsSetup* s, uint k) {
  int tx0 = s->bx0 / TILE, ty0 = s->by0 / TILE, tw = s->bx1 / TILE - tx0 + 1;
  return (int2)(tx0 + (int)(k % (uint)tw), ty0 + (int)(k / (uint)tw));
}

/* Pair g of the stream: its triangle's centres in its tile, into vis (or,
 * with a layer target, into that target's layers). */
CLS_INLINE void raster_pair(uint g, global const ClsSetup* setup, global const uint* offsets,
                            global const uint* pair_triangle, global const float4* clip,
                            global const ClsTriangle* triangles, constant ClsFrame* frame,
                            global ulong* vis CLS_LAYER_TARGET_PARAM CLS_DOOR_PARAM) {
  /* the triangle whose range of pairs holds g (the host's scan wrote it) */
  uint t = pair_triangle[g], k = g - offsets[t];
  ClsSetup s = setup[t];
  int2 tile = pair_tile(&s, k);
  int tx = tile.x, ty = tile.y;
  int rx0 = max(s.bx0, tx * TILE), ry0 = max(s.by0, ty * TILE);
  int rx1 = min(s.bx1, tx * TILE + TILE - 1), ry1 = min(s.by1, ty * TILE + TILE - 1);
  int width = frame->width;
  if (!(s.flags & CLS_TRI_CLIPPED)) {
    raster_rect(&s, &s, rx0, ry0, rx1, ry1, t, width, vis CLS_LAYER_TARGET_ARG(layers) CLS_DOOR_ARG(doors));
    return;
  }
  /* rare: rebuild the clipped polygon exactly as setup did, draw its fan */
  ClsTriangle tri = triangles[t];
  float4 c0 = clip[tri.v0], c1 = clip[tri.v1], c2 = clip[tri.v2];
  float2 guard = frame->guard.xy;
  float4 poly[CLS_MAX_CLIP];
  int n = clip_polygon(c0, c1, c2, outcode(c0, guard) | outcode(c1, guard) | outcode(c2, guard), guard, poly);
  for (int f = 1; f + 1 < n; ++f) {
    ClsSetup sub;
    if (!setup_screen_triangle(frame, poly[0], poly[f], poly[f + 1], s.flags, &sub)) continue;
    int ax0 = max(rx0, sub.bx0), ay0 = max(ry0, sub.by0), ax1 = min(rx1, sub.bx1), ay1 = min(ry1, sub.by1);
    if (ax0 <= ax1 && ay0 <= ay1)
      raster_rect(&sub, &s, ax0, ay0, ax1, ay1, t, width, vis CLS_LAYER_TARGET_ARG(layers) CLS_DOOR_ARG(doors));
  }
}

/* The tile record (CLS_TILE_DRAWN): a tile some pair falls in gets this
 * frame's stamp, so shade and the clear skip the others without reading
 * their keys, and no one ever has to reset the record. Marked per pair, not
 * per covered centre: a marked tile may still show only background (its keys
 * say so), an unmarked one certainly does. Every writer stores the same
 * value; the read first keeps the atomic off the common path. */
kernel void raster_tiles(global const ClsSetup* setup, global const uint* offsets, global const uint* pair_triangle,
                         uint num_pairs, global const float4* clip, global const ClsTriangle* triangles,
                         constant ClsFrame* frame, global ulong* vis, global uint* tile_drawn, uint stamp) {
  uint g = get_global_id(0);
  if (g >= num_pairs) return;
  uint t = pair_triangle[g];
  ClsSetup s = setup[t];
  int2 tile = pair_tile(&s, g - offsets[t]);
  global uint* mark = tile_drawn + CLS_TILE_INDEX(frame->width, TILE, tile.x, tile.y);
  if (*mark != stamp) atomic_xchg(mark, stamp);
  raster_pair(g, setup, offsets, pair_triangle, clip, triangles, frame, vis CLS_LAYER_TARGET_ARG(0) CLS_DOOR_ARG(0));
}

/* vis ← background (0 when counting coverage) in every tile the previous
 * frame marked with `drawn` (the only ones raster, door_raster and details can
 * have left keys in), or everywhere when `drawn` is 0 (the first frame). One
 * work-item per pixel. */
kernel void clear_visibility(global ulong* vis, uint count, global const uint* tile_drawn, uint drawn,
                             constant ClsFrame* frame) {
  uint p = get_global_id(0);
  if (p >= count) return;
  if (drawn != 0u) {
    uint w = (uint)frame->width;
    if (tile_drawn[CLS_TILE_INDEX(w, (uint)TILE, (p % w) / TILE, (p / w) / TILE)] != drawn) return;
  }
#if RASTER_COVERAGE_COUNT
  vis[p] = 0;
#else
  vis[p] = CLS_BACKGROUND_KEY;
#endif
}
