/* Shadow volumes, counted per pixel and light (SPEC §7).
 *
 * Per light and frame (host/opencl/passes/shadow_volumes.cpp runs them in
 * this order, after the raster stream and before shade):
 *   shadow_facing      each casting triangle's facing, decided once: +1 when
 *                      its winding faces the light, −1 (flipped), 0 (its plane
 *                      holds the light: skipped, with its edges);
 *   shadow_edges       each welded edge's multiplicity: the sum of its
 *                      orientations in the oriented triangles (0: dropped),
 *                      and the list of the edges left;
 *   shadow_edge_planes each canonical edge's plane through the eye, once per
 *                      edge (finite u→v, at infinity u∞→v∞, and u→u∞ per vertex);
 *   shadow_polygons    the volume, written densely: near caps (z-pass: not
 *                      the drawn ones), side quads (a triangle for a
 *                      directional light) with their multiplicity, far caps
 *                      (z-fail counted behind the points), each with its edge
 *                      planes and screen tiles;
 *   shadow_tile_depth  (once per frame) each tile's visible depth range;
 *   shadow_bin         each polygon into the tiles it may change (counted,
 *                      then, after the host's scan, shadow_scatter fills the
 *                      tiles' lists): per row of tiles the columns its edges
 *                      allow, then per tile, from the corner rays, skipped
 *                      where no ray meets it or its plane lies beyond every
 *                      visible point (z-pass) or before all of them (z-fail:
 *                      Stich, Wächter & Keller, GPU Gems 3 ch. 11), counted
 *                      once for the tile where it changes every pixel alike,
 *                      else listed; in z-pass casters drawn whole are left out;
 *   shadow_count       per pixel (shadow_count_x8: per run of 8 pixels of a
 *                      tile row), the signed count over its tile's polygons;
 *                      the light's bit of the shadow mask where it is > 0 (a
 *                      light's pass keeps the bits of ray-cast lights and of
 *                      the lights before it, and clears every other bit).
 *
 * The count is analytic along the pixel ray r(t) = o + t·d from its origin,
 * so no near or far plane can cut a volume: the ray meets a polygon iff the
 * signs of its edge planes agree (a plane through the eye and the edge, or,
 * orthographic, containing the view direction). Each canonical edge's plane
 * is computed once and a polygon that runs the edge the other way negates
 * the value after evaluating it, so two polygons sharing an edge see exactly
 * opposite values whatever the compiler fuses; a zero value is decided by
 * the sign of the plane's normal taken lexicographically — the ray moved by
 * (ε, ε², ε³) — so a ray on a shared edge or vertex is counted once. The
 * crossing is in front of the query point P iff P and o lie on opposite
 * sides of the polygon's plane; it counts −s·m, s the edge signs' common
 * value and m the multiplicity: +m entering the volume, −m leaving it.
 * z-pass sums the crossings in front of P, z-fail minus those behind it
 * (far caps at t = +∞ included). A near cap within ε (SPEC §7) of P — its
 * own triangle always — is P's own: in z-pass it is not crossed, in z-fail
 * it is, and where the ray leaves its volume there (the eye sees its unlit
 * side) that volume is discounted: the count then is the number of casters
 * the segment from P to the light crosses.
 *
 * Counts are integer sums, so the mask does not depend on the order in
 * which polygons were binned or work-items ran. Host twin:
 * tests/opencl/shadow_volume_test.cpp (the exact segment test, in double).
 */
#if SHADOW_VOLUMES
/* Setup flags of a caster whose near cap stays in the lists even where it
 * is drawn: a clipped one, and a screen door (SPEC §8), which leaves holes
 * through which a point behind its cap is seen. */
#if SCREEN_DOOR
#define CLS_CAP_LISTED_FLAGS (CLS_TRI_CLIPPED | CLS_TRI_SCREEN_DOOR)
#else
#define CLS_CAP_LISTED_FLAGS CLS_TRI_CLIPPED
#endif
#include "shadow_types.h"
#pragma OPENCL EXTENSION cl_khr_global_int32_base_atomics : enable

/* --- per light: facing and multiplicity ------------------------------ */

/* light: xyz the position (w = 1) or, directional (w = 0), the travel direction. */
CLS_INLINE float3 away_from_light(float4 light, float3 A) {
  return light.w != 0.0f ? A - light.xyz : light.xyz;
}

kernel void shadow_facing(global const ClsCaster* casters, global const float4* welded, float4 light, uint count,
                          global int* facing) {
  uint i = get_global_id(0);
  if (i >= count) return;
  ClsCaster c = casters[i];
  float3 A = welded[c.a].xyz, B = welded[c.b].xyz, C = welded[c.c].xyz;
  float toward = dot(cross(B - A, C - A), -away_from_light(light, A));
  facing[i] = toward > 0.0f ? 1 : (toward < 0.0f ? -1 : 0);
}

/* Also lists the edges whose multiplicity is not 0 (the sides) densely in
 * live[0, *live_count), a run of slots per work-group (in no fixed order),
 * so that shadow_polygons runs over those alone: a fine mesh's edges
 * nearly all cancel. */
kernel void shadow_edges(global const ClsShadowEdge* edges, global const int* incidence, global const int* facing,
                         uint count, global int* multiplicity, global uint* live, global uint* live_count) {
  local uint group_live, group_base;
  const uint e = get_global_id(0), lid = get_local_id(0);
  if (lid == 0) group_live = 0;
  barrier(CLK_LOCAL_MEM_FENCE);
  int m = 0;
  if (e < count) {
    ClsShadowEdge ed = edges[e];
    for (uint k = 0; k < ed.count; ++k) {
      int x = incidence[ed.first + k];
      int f = facing[abs(x) - 1];
      m += x > 0 ? f : -f;
    }
    multiplicity[e] = m;
  }
  const uint at = m != 0 ? atomic_inc(&group_live) : 0u;
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lid == 0) group_base = group_live ? atomic_add(live_count, group_live) : 0u;
  barrier(CLK_LOCAL_MEM_FENCE);
  if (m != 0) live[group_base + at] = e;
}

/* --- per frame and light: the edge planes ----------------------------- */

/* The plane of the edge A→B and the eye (perspective: eye-centred, value
 * n·d; orthographic: containing the view direction F, value n·o − c). */
CLS_INLINE float4 plane_finite(constant ClsFrame* frame, float3 A, float3 B) {
#if ORTHOGRAPHIC
  float3 n = cross(frame->ray_dir.xyz, B - A);
  return (float4)(n, dot(n, A));
#else
  float3 e = frame->eye.xyz;
  return (float4)(cross(A - e, B - e), 0.0f);
#endif
}

/* A→A∞, A∞ the point at infinity in direction δ */
CLS_INLINE float4 plane_to_infinity(constant ClsFrame* frame, float3 A, float3 delta) {
#if ORTHOGRAPHIC
  float3 n = cross(frame->ray_dir.xyz, delta);
  return (float4)(n, dot(n, A));
#else
  return (float4)(cross(A - frame->eye.xyz, delta), 0.0f);
#endif
}

/* A∞→B∞, the line at infinity */
CLS_INLINE float4 plane_at_infinity(constant ClsFrame* frame, float3 da, float3 db) {
#if ORTHOGRAPHIC
  return (float4)(0.0f, 0.0f, 0.0f, -dot(cross(da, db), frame->ray_dir.xyz));
#else
  return (float4)(cross(da, db), 0.0f);
#endif
}

/* planes[0, E): u→v of edge e; [E, 2E): u∞→v∞; [2E, 2E + V): vertex u → u∞. */
kernel void shadow_edge_planes(global const ClsShadowEdge* edges, global const float4* welded, float4 light,
                               constant ClsFrame* frame, uint num_edges, uint num_vertices, global float4* planes) {
  uint g = get_global_id(0);
  if (g < num_edges) {
    ClsShadowEdge ed = edges[g];
    float3 U = welded[ed.u].xyz, V = welded[ed.v].xyz;
    planes[g] = plane_finite(frame, U, V);
    /* cross(U − L, V − L) as cross(U − L, V − U): the same plane without the
     * cancellation of two nearly parallel vectors when the light is far
     * (a light at 1e6 flipped pixels); a directional light's stays 0. */
    float3 dU = away_from_light(light, U);
    planes[num_edges + g] = plane_at_infinity(frame, dU, light.w != 0.0f ? V - U : dU);
  } else if (g < num_edges + num_vertices) {
    uint u = g - num_edges;
    float3 U = welded[u].xyz;
    planes[2 * num_edges + u] = plane_to_infinity(frame, U, away_from_light(light, U));
  }
}

/* --- per frame and light: the polygons --------------------------------- */

/* The tiles whose pixel centres the polygon's projection may cover, from its
 * finite vertices p[0, np) and its directions to infinity q[0, nq), and the
 * range [wlo, whi] of their clip w (perspective: the distance along the view
 * axis, whose inverse is the raster key):
 * every tile when a vertex is not in front of the eye (a central projection
 * then wraps), else the tiles of its bounding box with a pixel's margin. */
CLS_INLINE void polygon_tiles(constant ClsFrame* frame, const float3* p, int np, const float3* q, int nq,
                              ClsShadowPolygon* out, float* wlo, float* whi) {
  const float W = (float)frame->width, H = (float)frame->height;
  float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  bool all = false;
  *wlo = INFINITY;
  *whi = -INFINITY;
  for (int k = 0; k < np + nq; ++k) {
    float4 X = k < np ? (float4)(p[k], 1.0f) : (float4)(q[k - np], 0.0f);
    float cx = dot(frame->vp_row0, X), cy = dot(frame->vp_row1, X), cw = dot(frame->vp_row3, X);
    *wlo = fmin(*wlo, cw);
    *whi = fmax(*whi, cw);
#if ORTHOGRAPHIC
    if (k >= np) { /* a direction: the projection runs off the screen its way */
      float sx = cx * W, sy = -cy * H;
      if (sx > 0.0f) x1 = INFINITY;
      if (sx < 0.0f) x0 = -INFINITY;
      if (sy > 0.0f) y1 = INFINITY;
      if (sy < 0.0f) y0 = -INFINITY;
      continue;
    }
#else
    if (!(cw > 0.0f)) { all = true; break; }
#endif
    float sx = (cx / cw * 0.5f + 0.5f) * W, sy = (0.5f - cy / cw * 0.5f) * H;
    x0 = fmin(x0, sx); x1 = fmax(x1, sx); y0 = fmin(y0, sy); y1 = fmax(y1, sy);
  }
  const int last_tx = frame->tiles_x - 1, last_ty = frame->tiles_y - 1;
#if ORTHOGRAPHIC
  if (np == 0) all = true; /* a far cap: seen along every ray or none */
#endif
  if (all) {
    out->tx0 = 0; out->ty0 = 0; out->tx1 = last_tx; out->ty1 = last_ty;
    return;
  }
  /* centres i + 0.5 in [x0, x1], a pixel of margin for rounding (an eighth
   * of a pixel for caps moved 3 pixels of the 3.3 M-triangle armadillo:
   * kept at a pixel) */
  float i0 = floor(x0 - 0.5f) - 1.0f, i1 = ceil(x1 - 0.5f) + 1.0f;
  float j0 = floor(y0 - 0.5f) - 1.0f, j1 = ceil(y1 - 0.5f) + 1.0f;
  if (!(i0 <= W - 1.0f && i1 >= 0.0f && j0 <= H - 1.0f && j1 >= 0.0f)) { /* off screen (or NaN) */
    out->tx0 = 1; out->tx1 = 0; out->ty0 = 1; out->ty1 = 0;
    return;
  }
  out->tx0 = (int)fmax(i0, 0.0f) / TILE; out->tx1 = (int)fmin(i1, W - 1.0f) / TILE;
  out->ty0 = (int)fmax(j0, 0.0f) / TILE; out->ty1 = (int)fmin(j1, H - 1.0f) / TILE;
  out->tx1 = min(out->tx1, last_tx); out->ty1 = min(out->ty1, last_ty);
}

/* A near cap's edge[3] (it has 3 edges): (lo, hi, 0, 0), the keys its points
 * may have (perspective), or none known. */
#define CLS_CAP_NO_RANGE ((float4)(-INFINITY, INFINITY, 0.0f, 0.0f))

/* The oriented cap's vertices x[3] (welded ids) and, per edge x_k → x_k+1,
 * its edge index and whether it runs the canonical u→v. */
CLS_INLINE void oriented_cap(ClsCaster c, int f, uint* x, uint* e, bool* runs_uv) {
  if (f > 0) {
    x[0] = c.a; x[1] = c.b; x[2] = c.c;
    for (int k = 0; k < 3; ++k) { e[k] = (uint)abs(c.edge[k]) - 1; runs_uv[k] = c.edge[k] > 0; }
  } else { /* a, c, b: a→c, c→b, b→a reverse the original edges 2, 1, 0 */
    x[0] = c.a; x[1] = c.c; x[2] = c.b;
    for (int k = 0; k < 3; ++k) { int o = c.edge[2 - k]; e[k] = (uint)abs(o) - 1; runs_uv[k] = !(o > 0); }
  }
}

/* Item s: near cap s < C; the side of edge live[s − C], s − C < S (the
 * edges shadow_edges listed); far cap s − C − S < C (counted z-fail only). Returns CLS_BUILT_NONE where there is no polygon
 * (no weight), CLS_BUILT_LEFT_OUT for a drawn near cap with skip_drawn, and
 * CLS_BUILT_WRITE with *out filled. */
#define CLS_BUILT_NONE 0
#define CLS_BUILT_LEFT_OUT 1
#define CLS_BUILT_WRITE 2
CLS_INLINE int build_polygon(global const ClsCaster* casters, global const int* facing,
                              global const ClsShadowEdge* edges, global const int* multiplicity,
                              global const float4* welded, global const float4* planes, float4 light,
                              constant ClsFrame* frame, uint num_casters, uint num_edges, uint num_vertices,
                              global const uint* live, uint num_sides, global const uint* tile_count,
                              global const ClsSetup* setup, uint s, uint skip_drawn, ClsShadowPolygon* out) {
  ClsShadowPolygon q;
  float3 p[3], dirs[3];
  const bool directional = light.w == 0.0f;
  if (s < num_casters || s >= num_casters + num_sides) { /* a cap */
    const bool far = s >= num_casters;
    const uint i = far ? s - num_casters - num_sides : s;
    ClsCaster c = casters[i];
    int f = facing[i];
    if (f == 0) return CLS_BUILT_NONE;
    const bool drawn = !far && tile_count[c.triangle] > 0 && !(setup[c.triangle].flags & CLS_CAP_LISTED_FLAGS);
    if (drawn && skip_drawn) return CLS_BUILT_LEFT_OUT;
    uint x[3], e[3];
    bool runs[3];
    oriented_cap(c, f, x, e, runs);
    for (int k = 0; k < 3; ++k) p[k] = welded[x[k]].xyz;
    q.triangle = c.triangle;
    q.source = i;
    q.weight = 1;
    if (!far) {
      uint flips = 0;
      for (int k = 0; k < 3; ++k) {
        q.edge[k] = planes[e[k]];
        flips |= (runs[k] ? 0u : 1u) << (8 + k);
      }
      float3 n = cross(p[1] - p[0], p[2] - p[0]);
      q.normal = (float4)(n, length(n));
      q.anchor = (float4)(p[0], 1.0f);
      q.flags = CLS_SVP_NEAR | (3u << 2) | flips | (f < 0 ? CLS_SVP_FLIPPED : 0u) | (drawn ? CLS_SVP_DRAWN : 0u);
      float wlo, whi;
      polygon_tiles(frame, p, 3, dirs, 0, &q, &wlo, &whi);
      q.edge[3] = CLS_CAP_NO_RANGE;
#if !ORTHOGRAPHIC
      /* its points' keys (1/distance along the view axis, affine in the point
       * before the inverse) lie between its vertices': depth bounds for the
       * cap itself, not only its plane over a tile */
      if (wlo > 0.0f) q.edge[3] = (float4)(1.0f / whi, 1.0f / wlo, 0.0f, 0.0f);
#endif
    } else {
      /* (x0∞, x2∞, x1∞): its edges reverse the cap's edges 2, 1, 0, at infinity */
      for (int k = 0; k < 3; ++k) dirs[k] = away_from_light(light, p[k]);
      /* [d0, d2, d1] = [d0, p2 − p0, p1 − p0] for a point light (no cancellation
       * when it is far); a directional light's far cap is a point (det 0). */
      float det = directional ? 0.0f : dot(dirs[0], cross(p[2] - p[0], p[1] - p[0]));
      if (det == 0.0f) return CLS_BUILT_NONE;
      uint flips = 0;
      for (int k = 0; k < 3; ++k) {
        q.edge[k] = planes[num_edges + e[2 - k]];
        flips |= (runs[2 - k] ? 1u : 0u) << (8 + k);
      }
      q.edge[3] = (float4)(0.0f);
      q.normal = (float4)(0.0f);
      q.anchor = (float4)(0.0f);
      q.flags = CLS_SVP_FAR | (3u << 2) | flips | (det > 0.0f ? CLS_SVP_FAR_POSITIVE : 0u) |
                (f < 0 ? CLS_SVP_FLIPPED : 0u);
      float3 d3[3] = {dirs[0], dirs[2], dirs[1]};
      float wlo, whi;
      polygon_tiles(frame, p, 0, d3, 3, &q, &wlo, &whi);
    }
  } else { /* the side of edge u < v, wound (v, u, u∞, v∞): it cancels u→v in the caps */
    const uint e = live[s - num_casters];
    int m = multiplicity[e];
    if (m == 0) return CLS_BUILT_NONE;
    ClsShadowEdge ed = edges[e];
    float3 U = welded[ed.u].xyz, V = welded[ed.v].xyz;
    float3 dU = away_from_light(light, U), dV = away_from_light(light, V);
    q.edge[0] = planes[e];                        /* v→u */
    q.edge[1] = planes[2 * num_edges + ed.u];     /* u→u∞ */
    if (directional) {                            /* (v, u, δ∞) */
      q.edge[2] = planes[2 * num_edges + ed.v];   /* δ∞→v: v→v∞ reversed */
      q.edge[3] = (float4)(0.0f);
      q.flags = CLS_SVP_SIDE | (3u << 2) | (1u << 8) | (1u << 10);
    } else {
      q.edge[2] = planes[num_edges + e];          /* u∞→v∞ */
      q.edge[3] = planes[2 * num_edges + ed.v];   /* v∞→v */
      q.flags = CLS_SVP_SIDE | (4u << 2) | (1u << 8) | (1u << 11);
    }
    float3 n = cross(U - V, dU);
    q.normal = (float4)(n, length(n));
    q.anchor = (float4)(U, 1.0f);
    q.weight = m;
    q.triangle = 0xFFFFFFFFu;
    q.source = e;
    p[0] = U; p[1] = V;
    dirs[0] = dU; dirs[1] = dV;
    float wlo, whi;
    polygon_tiles(frame, p, 2, dirs, directional ? 1 : 2, &q, &wlo, &whi);
  }
  *out = q;
  return CLS_BUILT_WRITE;
}

/* The frame's polygons, written densely: each work-group reserves one run of
 * slots for its polygons (so their order varies from run to run; the counts
 * do not). emitted[1]: the slots written; emitted[2]: the polygons with a
 * weight, those left out included (the report's); emitted[0] is
 * shadow_edges' count of sides. skip_drawn (z-pass): a
 * near cap drawn whole is left out, since shadow_count takes it from the
 * point's triangle (own_cap_count) and no visible point lies behind it. */
kernel void shadow_polygons(global const ClsCaster* casters, global const int* facing,
                            global const ClsShadowEdge* edges, global const int* multiplicity,
                            global const float4* welded, global const float4* planes, float4 light,
                            constant ClsFrame* frame, uint num_casters, uint num_edges, uint num_vertices,
                            global const uint* live, uint num_sides, uint count, global const uint* tile_count,
                            global const ClsSetup* setup, uint skip_drawn, global uint* emitted,
                            global ClsShadowPolygon* polygons) {
  local uint group_slots, group_live, group_base;
  const uint s = get_global_id(0), lid = get_local_id(0);
  if (lid == 0) {
    group_slots = 0;
    group_live = 0;
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  ClsShadowPolygon q;
  const int built = s < count ? build_polygon(casters, facing, edges, multiplicity, welded, planes, light, frame,
                                              num_casters, num_edges, num_vertices, live, num_sides, tile_count,
                                              setup, s, skip_drawn, &q)
                              : CLS_BUILT_NONE;
  const bool weighted = built != CLS_BUILT_NONE, emit = built == CLS_BUILT_WRITE;
  uint at = 0;
  if (weighted) atomic_inc(&group_live);
  if (emit) at = atomic_inc(&group_slots);
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lid == 0) {
    group_base = group_slots ? atomic_add(&emitted[1], group_slots) : 0u;
    if (group_live) atomic_add(&emitted[2], group_live);
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  if (emit) polygons[group_base + at] = q;
}

/* --- per frame: the tiles' depth ranges -------------------------------- */

/* A raster key's depth (raster.cl depth_key_bits inverted). */
CLS_INLINE float key_depth(ulong key) {
  uint hi = (uint)(key >> 32);
#if ORTHOGRAPHIC
  return as_float(hi);
#else
  return as_float(0xFFFFFFFFu - hi);
#endif
}

#if HAS_LAYERS
#include "layer_types.h" /* CLS_LAYER_SLOT */
/* With transparent layers (SPEC §8) the range spans their depths too: each
 * layer's point is counted over the same lists (layers.cl). A pixel's kept
 * layers are sorted, so the first and the last bound them all. */
#define CLS_TILE_DEPTH_LAYER_PARAMS \
  , global const ulong *layer_slots, global const uint *layer_counts, uint layer_capacity
#else
#define CLS_TILE_DEPTH_LAYER_PARAMS
#endif
/* Each tile's range and, where the tile's runs of 8 fit the list entries'
 * run bits (row_groups: TILE 8 or 16), each run's: per tile 2·CLS_TILE_RUNS
 * floats, the runs' lo then their hi, each run h's TILE rows together (so
 * row_groups loads a run's rows as one vector). */
#define CLS_TILE_RUNS (TILE * TILE / 8)
#if TILE == 8 || TILE == 16
#define CLS_RUN_DEPTHS 1
#else
#define CLS_RUN_DEPTHS 0
#endif
kernel void shadow_tile_depth(global const ulong* vis, constant ClsFrame* frame, global ClsTileDepth* depth,
                              global float* run_depth CLS_TILE_DEPTH_LAYER_PARAMS) {
  uint t = get_global_id(0);
  const int tiles_x = frame->tiles_x, width = frame->width, height = frame->height;
  if (t >= (uint)(tiles_x * frame->tiles_y)) return;
  int x0 = (int)(t % (uint)tiles_x) * TILE, y0 = (int)(t / (uint)tiles_x) * TILE;
  float lo = INFINITY, hi = -INFINITY;
  for (int j = y0; j < y0 + TILE; ++j)
    for (int h = 0; h < TILE / 8; ++h) {
      float rlo = INFINITY, rhi = -INFINITY;
      for (int i = x0 + 8 * h; j < height && i < min(width, x0 + 8 * h + 8); ++i) {
        ulong key = vis[(size_t)j * width + i];
#if HAS_LAYERS
        const size_t p = (size_t)j * width + i;
        const uint kept = min(layer_counts[p], layer_capacity);
        if (kept > 0u) {
          const float z0 = key_depth(layer_slots[CLS_LAYER_SLOT(p, 0u, width * height)]);
          const float z1 = key_depth(layer_slots[CLS_LAYER_SLOT(p, kept - 1u, width * height)]);
          rlo = fmin(rlo, fmin(z0, z1));
          rhi = fmax(rhi, fmax(z0, z1));
        }
#endif
        if (key == CLS_BACKGROUND_KEY) continue;
        float z = key_depth(key);
        rlo = fmin(rlo, z);
        rhi = fmax(rhi, z);
      }
#if CLS_RUN_DEPTHS
      global float* runs = run_depth + (size_t)t * (2 * CLS_TILE_RUNS) + h * TILE + (j - y0);
      runs[0] = rlo;
      runs[CLS_TILE_RUNS] = rhi;
#endif
      lo = fmin(lo, rlo);
      hi = fmax(hi, rhi);
    }
  depth[t].lo = lo;
  depth[t].hi = hi;
}

/* --- per frame and light: binning -------------------------------------- */

/* What a polygon does to a tile's pixels, judged at the four corner pixels'
 * rays (edge values and depth in key units — 1/dist in perspective, the
 * distance in orthographic — are affine over the tile's rays, so their
 * extremes lie at corners), with margins for rounding and SPEC §7's ε:
 * nothing (no ray of the tile meets it, or, by the tile's depth range, it
 * lies beyond every visible point in z-pass or before all of them in
 * z-fail: Stich, Wächter & Keller's depth-bounds test), the same count for
 * every pixel (every ray meets it, on the counted side of every visible
 * point), or a count per pixel. */
#define CLS_TILE_NONE 0
#define CLS_TILE_CONSTANT 1
#define CLS_TILE_PIXELS 2
#define CLS_TILE_CULLED 3 /* met by some ray, but beyond (z-pass) or before (z-fail) every visible point */

/* A polygon's edge values and plane depth as affine functions of the pixel
 * (i, j): v = a + b·i + c·j, computed once per polygon for its tiles. */
typedef struct {
  float ea[4], eb[4], ec[4], em[4]; /* edges (flipped as the polygon runs them) and a generous rounding margin */
  float za, zb, zc;                 /* the plane's depth in key units (perspective) or along the ray (orthographic) */
  float g;                          /* perspective: n·(A − eye), the side of the eye */
  float zcap_lo, zcap_hi;           /* near caps: the keys of its own points (CLS_CAP_NO_RANGE: all) */
  bool depth_known;
} ClsPolygonScreen;

CLS_INLINE void polygon_screen(constant ClsFrame* frame, global const ClsShadowPolygon* q, ClsPolygonScreen* ps) {
  const uint flags = q->flags, edges = CLS_SVP_EDGES(flags);
  for (uint e = 0; e < edges; ++e) {
    float4 pl = q->edge[e];
    if (CLS_SVP_FLIP(flags, e)) pl = -pl;
#if ORTHOGRAPHIC
    ps->ea[e] = dot(pl.xyz, frame->ray_origin.xyz) - pl.w;
#else
    ps->ea[e] = dot(pl.xyz, frame->ray_dir.xyz);
#endif
    ps->eb[e] = dot(pl.xyz, frame->ray_dx.xyz);
    ps->ec[e] = dot(pl.xyz, frame->ray_dy.xyz);
    /* 1e-5 of the terms' sizes: far above the float rounding of either form
     * (about 1e-7 of them), far below a pixel */
    float size = fabs(ps->ea[e]) + fabs(ps->eb[e]) * (float)frame->width + fabs(ps->ec[e]) * (float)frame->height;
#if ORTHOGRAPHIC
    size += (fabs(pl.x) + fabs(pl.y) + fabs(pl.z)) * length(frame->ray_origin.xyz) + fabs(pl.w);
#endif
    ps->em[e] = 1e-5f * size;
  }
  const float4 cap = CLS_SVP_KIND(flags) == CLS_SVP_NEAR ? q->edge[3] : CLS_CAP_NO_RANGE;
  ps->zcap_lo = cap.x;
  ps->zcap_hi = cap.y;
  const float3 n = q->normal.xyz, A = q->anchor.xyz;
#if ORTHOGRAPHIC
  const float nf = dot(n, frame->ray_dir.xyz);
  ps->depth_known = nf != 0.0f;
  const float inv = ps->depth_known ? 1.0f / nf : 0.0f;
  ps->za = dot(n, A - frame->ray_origin.xyz) * inv;
  ps->zb = -dot(n, frame->ray_dx.xyz) * inv;
  ps->zc = -dot(n, frame->ray_dy.xyz) * inv;
  ps->g = 0.0f;
#else
  ps->g = dot(n, A - frame->eye.xyz);
  ps->depth_known = ps->g != 0.0f;
  const float inv = ps->depth_known ? 1.0f / ps->g : 0.0f;
  ps->za = dot(n, frame->ray_dir.xyz) * inv; /* 1/dist of the plane; ≤ 0: behind the eye or never */
  ps->zb = dot(n, frame->ray_dx.xyz) * inv;
  ps->zc = dot(n, frame->ray_dy.xyz) * inv;
#endif
}

/* Whether the polygon's plane, between depths zlo and zhi (key units) over
 * some pixels, lies beyond every visible point of `td` (z-pass culls it)
 * or before all of them (z-fail culls it), with margins for rounding and
 * SPEC §7's ε. */
/* A macro, so that row_groups runs it on a vector of rows. */
#if ORTHOGRAPHIC
#define CLS_DEPTH_SIDES(zlo, zhi, lo, hi, eps, beyond_all, before_all)          \
  do {                                                                          \
    (beyond_all) = (zlo) > (hi) + (1e-4f * fabs(hi) + 2.0f * (eps));            \
    (before_all) = (zhi) < (lo) - (1e-4f * fabs(lo) + 2.0f * (eps));            \
  } while (0)
#else
/* nearer is larger: beyond every visible point, before all of them */
#define CLS_DEPTH_SIDES(zlo, zhi, lo, hi, eps, beyond_all, before_all)          \
  do {                                                                          \
    (beyond_all) = (zhi) < (lo) * (1.0f - 1e-4f) - (eps) * (lo) * (lo);         \
    (before_all) = (zlo) > (hi) * (1.0f + 1e-4f) + (eps) * (hi) * (hi);         \
  } while (0)
#endif

CLS_INLINE int classify_tile(constant ClsFrame* frame, global const ClsShadowPolygon* q, const ClsPolygonScreen* ps,
                             int tx, int ty, ClsTileDepth td, uint zfail, uint cull, float eps,
                             int* constant_count) {
  const float i0 = (float)(tx * TILE), i1 = (float)min(frame->width - 1, tx * TILE + TILE - 1);
  const float j0 = (float)(ty * TILE), j1 = (float)min(frame->height - 1, ty * TILE + TILE - 1);
  const uint flags = q->flags, edges = CLS_SVP_EDGES(flags);
  /* edges: some edge ≤ 0 at every corner rules out s = +1, some ≥ 0 s = −1;
   * all beyond the margin at every corner, the same way: every ray meets it */
  bool can_pos = true, can_neg = true, all_pos = true, all_neg = true;
  for (uint e = 0; e < edges; ++e) {
    const float a = ps->ea[e], b = ps->eb[e], c = ps->ec[e], m = ps->em[e];
    const float hi = a + fmax(b * i0, b * i1) + fmax(c * j0, c * j1);
    const float lo = a + fmin(b * i0, b * i1) + fmin(c * j0, c * j1);
    can_pos = can_pos && hi >= -m;
    can_neg = can_neg && lo <= m;
    all_pos = all_pos && lo > m;
    all_neg = all_neg && hi < -m;
  }
  if (!can_pos && !can_neg) return CLS_TILE_NONE;
  const bool full = all_pos || all_neg;
  const int s = all_pos ? 1 : -1;
  const uint kind = CLS_SVP_KIND(flags);
  if (kind == CLS_SVP_FAR) { /* at t = +∞: behind every point (z-fail only) */
    if (!full) return CLS_TILE_PIXELS;
    if ((s > 0) != ((flags & CLS_SVP_FAR_POSITIVE) != 0)) return CLS_TILE_NONE;
    *constant_count = s * q->weight; /* −c */
    return CLS_TILE_CONSTANT;
  }
  if (!ps->depth_known) return CLS_TILE_PIXELS;
  const float zhi = fmin(ps->za + fmax(ps->zb * i0, ps->zb * i1) + fmax(ps->zc * j0, ps->zc * j1), ps->zcap_hi);
  const float zlo_plane = ps->za + fmin(ps->zb * i0, ps->zb * i1) + fmin(ps->zc * j0, ps->zc * j1);
  const float zlo = fmax(zlo_plane, ps->zcap_lo);
  bool beyond_all, before_all;
  CLS_DEPTH_SIDES(zlo, zhi, td.lo, td.hi, eps, beyond_all, before_all);
  const bool in_front_of_origin = zlo_plane > 0.0f;
  if (cull && (zfail ? before_all : beyond_all)) return CLS_TILE_CULLED;
  if (!full) return CLS_TILE_PIXELS;
  /* every ray meets it: at t > 0 where s agrees with the side of the origin */
  if (zfail ? (beyond_all && in_front_of_origin) : (before_all && in_front_of_origin)) {
#if ORTHOGRAPHIC
    const float3 n = q->normal.xyz, A = q->anchor.xyz;
    bool ahead = true;
    for (int k = 0; k < 4; ++k) {
      float3 o = frame->ray_origin.xyz + (k & 1 ? i1 : i0) * frame->ray_dx.xyz + (k >> 1 ? j1 : j0) * frame->ray_dy.xyz;
      ahead = ahead && (s > 0 ? dot(n, A - o) > 0.0f : dot(n, A - o) < 0.0f);
    }
#else
    const bool ahead = s > 0 ? ps->g > 0.0f : ps->g < 0.0f;
#endif
    if (!ahead) return CLS_TILE_PIXELS; /* rounding disagrees with the depths: leave it to the pixels */
    const int c = -s * q->weight;
    *constant_count = zfail ? -c : c;
    return CLS_TILE_CONSTANT;
  }
  return CLS_TILE_PIXELS;
}

/* Which runs of 8 pixels of a tile's rows (bit row·TILE/8 + run, for
 * shadow_count_x8) some ray of which may meet the polygon, by the same
 * generous margins as the tile's own test, and, with depth culling, whose
 * own depth range does not rule it out as the tile's does (a tile across a
 * silhouette spans near and far points; most of its runs hold only one of
 * them); all bits where a tile has more than 32 runs. A tile's rows are one
 * vector (float16 for TILE 16, float8 for TILE 8), one run at a time. */
#if CLS_RUN_DEPTHS
#if TILE == 16
#define ROWS_F float16
#define ROWS_I int16
#define ROWS_U uint16
#define ROWS_LOAD vload16
#define ROWS_IOTA (float16)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f, 11.0f, 12.0f, 13.0f, 14.0f, 15.0f)
#define ROWS_BITS (uint16)(0u, 2u, 4u, 6u, 8u, 10u, 12u, 14u, 16u, 18u, 20u, 22u, 24u, 26u, 28u, 30u) /* row · TILE/8 */
#else
#define ROWS_F float8
#define ROWS_I int8
#define ROWS_U uint8
#define ROWS_LOAD vload8
#define ROWS_IOTA (float8)(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f)
#define ROWS_BITS (uint8)(0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u)
#endif
CLS_INLINE uint or_lanes(ROWS_U v) {
#if TILE == 16
  const uint8 v8 = v.lo | v.hi;
#else
  const uint8 v8 = v;
#endif
  const uint4 v4 = v8.lo | v8.hi;
  const uint2 v2 = v4.lo | v4.hi;
  return v2.x | v2.y;
}
#endif

CLS_INLINE uint row_groups(const ClsPolygonScreen* ps, uint edges, int tx, int ty, global const float* run_depth,
                           uint zfail, uint cull, float eps) {
#if CLS_RUN_DEPTHS
  const ROWS_F J = (float)(ty * TILE) + ROWS_IOTA;
  uint groups = 0;
  for (int h = 0; h < TILE / 8; ++h) {
    const float i0 = (float)(tx * TILE + 8 * h), i1 = i0 + 7.0f;
    ROWS_I can_pos = (ROWS_I)(-1), can_neg = (ROWS_I)(-1);
    for (uint e = 0; e < edges; ++e) {
      const ROWS_F a = ps->ea[e] + ps->ec[e] * J;
      const float b = ps->eb[e], m = ps->em[e];
      can_pos &= a + fmax(b * i0, b * i1) >= -m;
      can_neg &= a + fmin(b * i0, b * i1) <= m;
    }
    const ROWS_F lo = ROWS_LOAD(0, run_depth + h * TILE), hi = ROWS_LOAD(0, run_depth + CLS_TILE_RUNS + h * TILE);
    ROWS_I ok = (can_pos | can_neg) & (lo <= hi); /* a run of background only: no lane counts */
    if (cull && ps->depth_known) {
      const ROWS_F za = ps->za + ps->zc * J;
      const ROWS_F zhi = fmin(za + fmax(ps->zb * i0, ps->zb * i1), ps->zcap_hi);
      const ROWS_F zlo = fmax(za + fmin(ps->zb * i0, ps->zb * i1), ps->zcap_lo);
      ROWS_I beyond_all, before_all;
      CLS_DEPTH_SIDES(zlo, zhi, lo, hi, eps, beyond_all, before_all);
      ok &= ~(zfail ? before_all : beyond_all);
    }
    groups |= or_lanes(select((ROWS_U)(0u), (ROWS_U)(1u) << (ROWS_BITS + (uint)h), ok));
  }
  return groups;
#else
  return 0xFFFFFFFFu;
#endif
}

/* A work-group's per-pixel pairs are staged in local memory and written
 * as one run of slots (one global atomic per group instead of one per
 * pair: on a 2-core CPU the shared counter's cache line bounced between
 * the cores, about a fifth of shadow_bin at 3.3 M casters); a group that
 * stages more writes the rest one slot at a time. */
#define CLS_BIN_STAGE 256
/* Its work-items' pair counts are summed by the first item from a local
 * array, not by local atomics (each a locked instruction, a tenth of the
 * kernel): items past the array (a work-group larger than the host's 64)
 * add theirs atomically. */
#define CLS_BIN_GROUP 64

/* One polygon's tiles (shadow_bin's body); returns its pair counts
 * (CLS_SVS_PAIRS, _KEPT, _MET, _CONSTANT). */
CLS_INLINE uint4 bin_polygon(global const ClsShadowPolygon* polygons, uint s, global const ClsTileDepth* tile_depth,
                            global const float* run_depth, constant ClsFrame* frame, uint zfail, uint cull,
                            uint spans_on, float eps, global uint* tile_count, global int* tile_constant,
                            global uint4* pairs_out, uint capacity, global uint* stats, local uint* staged,
                            local uint4* stage) {
  global const ClsShadowPolygon* q = polygons + s;
  if (!zfail && (q->flags & CLS_SVP_DRAWN)) return (uint4)(0u); /* shadow_polygons left it out already */
  const int tx0 = q->tx0, tx1 = q->tx1, ty0 = q->ty0, ty1 = q->ty1;
  if (tx0 > tx1 || ty0 > ty1) return (uint4)(0u); /* no tile (off screen, or a cap between pixel centres) */
  const int tiles_x = frame->tiles_x;
  /* The edges as affine functions of the pixel (i, j), to find in each row
   * of tiles the columns some ray of which may meet the polygon (a long
   * sliver's bounding box holds many more): for edge signs all +1, every
   * edge's maximum over the tile must reach −M, for all −1 its minimum +M,
   * and each is monotonic in the column. M is twice classify_tile's margin
   * m: the spans must hold every tile classify_tile's float test admits,
   * and the extra m (1e-5 of the edge's terms, in tiles m/|b·T|) is far
   * above the rounding of the bound and its division (about 1e-7 of them),
   * so each bound is then rounded inward to whole columns (ceil for the
   * first, floor for the last; rounding outward kept about one tile too
   * many at each end of a sliver's span). classify_tile then decides each
   * tile of the spans. */
  const uint edges = CLS_SVP_EDGES(q->flags);
  ClsPolygonScreen ps;
  polygon_screen(frame, q, &ps);
  uint pairs = 0, met = 0, kept = 0, whole = 0;
  const float T = (float)TILE;
  for (int ty = ty0; ty <= ty1; ++ty) {
    const float j0 = (float)(ty * TILE), j1 = j0 + T - 1.0f;
    float plo = (float)tx0, phi = (float)tx1, nlo = (float)tx0, nhi = (float)tx1; /* s = +1, s = −1 */
    /* A box one or two tiles wide: the spans' divisions cost more than
     * classify_tile on a tile they would leave out (it says NONE there:
     * the spans hold every tile it admits), so the box's columns are taken
     * as they are (only the CLS_SVS_PAIRS statistic sees the difference). */
    const uint span_edges = spans_on && tx1 - tx0 >= 2 ? edges : 0u;
    for (uint e = 0; e < span_edges; ++e) {
      const float a = ps.ea[e], b = ps.eb[e], M = 2.0f * ps.em[e];
      const float rmax = a + fmax(ps.ec[e] * j0, ps.ec[e] * j1), rmin = a + fmin(ps.ec[e] * j0, ps.ec[e] * j1);
      /* max over the tile ≥ −M: b > 0: rmax + b·(T·tx + T − 1) ≥ −M; b < 0: rmax + b·T·tx ≥ −M */
      if (b > 0.0f) plo = fmax(plo, ceil((-M - rmax - b * (T - 1.0f)) / (b * T)));
      else if (b < 0.0f) phi = fmin(phi, floor((-M - rmax) / (b * T)));
      else if (rmax < -M) phi = -1.0f;
      /* min over the tile ≤ M: b > 0: rmin + b·T·tx ≤ M; b < 0: rmin + b·(T·tx + T − 1) ≤ M */
      if (b > 0.0f) nhi = fmin(nhi, floor((M - rmin) / (b * T)));
      else if (b < 0.0f) nlo = fmax(nlo, ceil((M - rmin - b * (T - 1.0f)) / (b * T)));
      else if (rmin > M) nhi = -1.0f;
    }
    /* the union of the two spans, as one or two column ranges */
    int spans[4] = {(int)fmax(plo, (float)tx0), (int)fmin(phi, (float)tx1), (int)fmax(nlo, (float)tx0),
                    (int)fmin(nhi, (float)tx1)};
    if (!(plo <= phi)) { spans[0] = 1; spans[1] = 0; }
    if (!(nlo <= nhi)) { spans[2] = 1; spans[3] = 0; }
    if (!spans_on) { /* every tile of the box (tests: the spans hold every tile met) */
      spans[0] = tx0; spans[1] = tx1; spans[2] = 1; spans[3] = 0;
    }
    if (spans[0] <= spans[1] && spans[2] <= spans[3] && spans[2] <= spans[1] + 1 && spans[0] <= spans[3] + 1) {
      spans[0] = min(spans[0], spans[2]); spans[1] = max(spans[1], spans[3]);
      spans[2] = 1; spans[3] = 0;
    }
    for (int sp = 0; sp < 4; sp += 2)
      for (int tx = spans[sp]; tx <= spans[sp + 1]; ++tx) {
        uint t = (uint)(ty * tiles_x + tx);
        ClsTileDepth td = tile_depth[t];
        if (td.lo > td.hi) continue; /* background only */
        ++pairs;
        int constant_count = 0;
        int what = classify_tile(frame, q, &ps, tx, ty, td, zfail, cull, eps, &constant_count);
        if (what == CLS_TILE_NONE) continue;
        ++met;
        if (what == CLS_TILE_CULLED) continue;
        ++kept;
        if (what == CLS_TILE_CONSTANT) {
          ++whole;
          atomic_add(&tile_constant[t], constant_count);
        } else {
          atomic_inc(&tile_count[t]);
          const uint4 pair = (uint4)(t, s, row_groups(&ps, edges, tx, ty, run_depth + (size_t)t * (2 * CLS_TILE_RUNS), zfail, cull, eps), 0u);
          const uint at = atomic_inc(staged);
          if (at < CLS_BIN_STAGE) {
            stage[at] = pair;
          } else {
            uint slot = atomic_inc(&stats[CLS_SVS_SLOTS]);
            if (slot < capacity) pairs_out[slot] = pair;
          }
        }
      }
  }
  return (uint4)(pairs, kept, met, whole);
}

/* Counts each tile's per-pixel polygons (tile_count) and writes each such
 * (tile, polygon) pair to `pairs` (while there is room: the host grows it and
 * runs this again when stats[CLS_SVS_SLOTS] exceeds `capacity`), sums the
 * polygons that change every pixel of a tile alike into tile_constant, and
 * counts the light's pairs (stats: CLS_SVS_*). In z-pass a drawn near cap is
 * left out (CLS_SVP_DRAWN). */
kernel void shadow_bin(global const ClsShadowPolygon* polygons, uint count, global const ClsTileDepth* tile_depth,
                       global const float* run_depth, constant ClsFrame* frame, uint zfail, uint cull,
                       uint spans_on, float eps, global uint* tile_count,
                       global int* tile_constant, global uint4* pairs_out, uint capacity, global uint* stats) {
  local uint staged, group_base, sums[4];
  local uint4 stage[CLS_BIN_STAGE], part[CLS_BIN_GROUP];
  const uint s = get_global_id(0), lid = get_local_id(0), size = get_local_size(0);
  if (lid == 0) {
    staged = 0;
    sums[0] = sums[1] = sums[2] = sums[3] = 0;
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  const uint4 mine = s < count ? bin_polygon(polygons, s, tile_depth, run_depth, frame, zfail, cull, spans_on, eps,
                                             tile_count, tile_constant, pairs_out, capacity, stats, &staged, stage)
                                 : (uint4)(0u);
  if (lid < CLS_BIN_GROUP) {
    part[lid] = mine;
  } else if (mine.x) {
    atomic_add(&sums[0], mine.x);
    atomic_add(&sums[1], mine.y);
    atomic_add(&sums[2], mine.z);
    atomic_add(&sums[3], mine.w);
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  const uint n = min(staged, (uint)CLS_BIN_STAGE);
  if (lid == 0) {
    group_base = n ? atomic_add(&stats[CLS_SVS_SLOTS], n) : 0u;
    uint4 sum = (uint4)(sums[0], sums[1], sums[2], sums[3]);
    for (uint k = 0; k < min(size, (uint)CLS_BIN_GROUP); ++k) sum += part[k];
    if (sum.x) {
      atomic_add(&stats[CLS_SVS_PAIRS], sum.x);
      atomic_add(&stats[CLS_SVS_KEPT], sum.y);
      atomic_add(&stats[CLS_SVS_MET], sum.z);
      atomic_add(&stats[CLS_SVS_CONSTANT], sum.w);
    }
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint k = lid; k < n; k += size)
    if (group_base + k < capacity) pairs_out[group_base + k] = stage[k];
}

/* Each (tile, polygon) pair into its tile's list at tile_offset[tile] + a
 * slot (tile_fill, zero before). The order within a list varies from run to
 * run; the integer counts do not. */
kernel void shadow_scatter(global const uint4* pairs, uint count, global const uint* tile_offset,
                           global uint* tile_fill, global uint* tile_list, global uint* tile_groups) {
  uint g = get_global_id(0);
  if (g >= count) return;
  uint4 p = pairs[g];
  uint at = tile_offset[p.x] + atomic_inc(&tile_fill[p.x]);
  tile_list[at] = p.y;
  tile_groups[at] = p.z;
}

/* --- per pixel: the count ---------------------------------------------- */

/* The sign of an edge plane's value at the ray (r, w), negated where the
 * polygon runs the edge the other way; 0 only for a degenerate plane. */
CLS_INLINE int edge_sign(float4 plane, uint flip, float3 r, float w) {
  float v = dot(plane.xyz, r) - plane.w * w;
  float3 n = plane.xyz;
  if (flip) { v = -v; n = -n; }
  if (v != 0.0f) return v > 0.0f ? 1 : -1;
  /* on the plane: the ray moved by (ε, ε², ε³) */
  if (n.x != 0.0f) return n.x > 0.0f ? 1 : -1;
  if (n.y != 0.0f) return n.y > 0.0f ? 1 : -1;
  if (n.z != 0.0f) return n.z > 0.0f ? 1 : -1;
  return 0;
}

/* SPEC §7's count along the ray o + t·d for the query point P on draw
 * triangle `own`, over the polygons list[first, last): z-pass (zfail = 0)
 * sums the crossings in front of P, z-fail minus those behind it. P in
 * shadow where it is > 0. A function of the ray, the point and its
 * triangle only, so a transparent layer (§8) calls it once with its own
 * point and triangle over the same lists. */
/* What a polygon the ray meets (its edges' common sign s) adds to the count
 * at the query point P on draw triangle `own`. */
CLS_INLINE int crossing_count(global const ClsShadowPolygon* q, int s, float3 o, float3 P, uint own, uint zfail,
                              float eps) {
  const uint flags = q->flags;
  const int c = -s * q->weight; /* +m entering, −m leaving */
  const uint kind = CLS_SVP_KIND(flags);
  if (kind == CLS_SVP_FAR) /* at t = +∞ where s agrees with det[δ]; behind every P */
    return zfail && (s > 0) == ((flags & CLS_SVP_FAR_POSITIVE) != 0) ? -c : 0;
  const float3 n = q->normal.xyz, A = q->anchor.xyz;
  const float g = dot(n, A - o);
  if (!(s > 0 ? g > 0.0f : g < 0.0f)) return 0; /* the line meets it behind the origin */
  const float fP = dot(n, P - A);
  if (kind == CLS_SVP_NEAR && (q->triangle == own || fabs(fP) <= eps * q->normal.w))
    /* P's own cap: z-pass does not cross it, z-fail does; a volume the ray
     * leaves at P is P's own, discounted */
    return zfail ? -max(c, 0) : min(c, 0);
  const bool front = fP != 0.0f && ((fP > 0.0f) == (s > 0));
  return front != (zfail != 0) ? (zfail ? -c : c) : 0;
}

/* The crossing tests' ray as a homogeneous direction (r, w): a pixel ray's
 * origin with w = 1 under an orthographic camera (parallel rays, their
 * origins differ), its direction with w = 0 in perspective (one origin). Used
 * here and by the layers' counts (layers.cl). */
#if ORTHOGRAPHIC
#define CLS_CROSSING_W 1.0f
#define CLS_CROSSING_RAY(o, d) (o)
#else
#define CLS_CROSSING_W 0.0f
#define CLS_CROSSING_RAY(o, d) (d)
#endif

/* SPEC §7's count along the ray o + t·d for the query point P on draw
 * triangle `own`, over the polygons list[first, last): z-pass (zfail = 0)
 * sums the crossings in front of P, z-fail minus those behind it. P in
 * shadow where it is > 0 (with the tile's whole-tile count and, in z-pass,
 * own_cap_count added). A function of the ray, the point and its triangle
 * only, so a transparent layer (§8) calls it once with its own point and
 * triangle over the same lists. */
CLS_INLINE int shadow_volume_count(float3 o, float3 d, float3 P, uint own, global const ClsShadowPolygon* polygons,
                                   global const uint* list, uint first, uint last, uint zfail, float eps) {
  const float3 r = CLS_CROSSING_RAY(o, d);
  const float w = CLS_CROSSING_W;
  int count = 0;
  for (uint k = first; k < last; ++k) {
    global const ClsShadowPolygon* q = polygons + list[k];
    const uint flags = q->flags;
    const uint edges = CLS_SVP_EDGES(flags);
    int s = edge_sign(q->edge[0], CLS_SVP_FLIP(flags, 0), r, w);
    if (s == 0) continue;
    bool hit = true;
    for (uint e = 1; e < edges && hit; ++e) hit = edge_sign(q->edge[e], CLS_SVP_FLIP(flags, e), r, w) == s;
    if (hit) count += crossing_count(q, s, o, P, own, zfail, eps);
  }
  return count;
}

/* z-pass: the own cap of a point on a drawn caster (left out of the lists):
 * −1 where the eye sees its unlit side (the point's own volume, discounted). */
CLS_INLINE int own_cap_count(constant ClsFrame* frame, global const ClsCaster* casters, global const int* facing,
                             global const float4* welded, int caster, float3 o) {
  if (caster < 0) return 0;
  const int f = facing[caster];
  if (f == 0) return 0;
  ClsCaster c = casters[caster];
  float3 A = welded[c.a].xyz, B = welded[f > 0 ? c.b : c.c].xyz, C = welded[f > 0 ? c.c : c.b].xyz;
  float g = dot(cross(B - A, C - A), A - o); /* > 0: the eye on the unlit side */
  return g > 0.0f ? -1 : 0;
}

kernel void shadow_count(global const ulong* vis, global const float4* positions, global const ClsTriangle* triangles,
                         global const ClsSetup* setup, constant ClsFrame* frame,
                         global const ClsShadowPolygon* polygons, global const uint* tile_offset,
                         global const uint* tile_list, global const int* tile_constant,
                         global const int* triangle_caster, global const ClsCaster* casters,
                         global const int* facing, global const float4* welded, uint zfail, float eps, uint bit,
                         uint keep, global uint* mask) {
  /* tile-major: a work-group's pixels share a tile and its list */
  const uint g = get_global_id(0), per_tile = TILE * TILE;
  const uint tile = g / per_tile, k = g % per_tile;
  const int tiles_x = frame->tiles_x, width = frame->width;
  if (tile >= (uint)(tiles_x * frame->tiles_y)) return;
  const int i = (int)(tile % (uint)tiles_x) * TILE + (int)(k % TILE);
  const int j = (int)(tile / (uint)tiles_x) * TILE + (int)(k / TILE);
  if (i >= width || j >= frame->height) return;
  const size_t p = (size_t)j * width + i;
  uint m = mask[p] & keep; /* the bits other passes own, and earlier lights' */
  const ulong key = vis[p];
  const uint first = tile_offset[tile], last = tile_offset[tile + 1];
  const int constant_count = tile_constant[tile];
  if (key != CLS_BACKGROUND_KEY) {
    /* the visible point exactly as shade computes it */
    const uint t = (uint)key;
    ClsTriangle tri = triangles[t];
    float3 P0 = positions[tri.v0].xyz, P1 = positions[tri.v1].xyz, P2 = positions[tri.v2].xyz;
    float3 o, d;
    pixel_ray_w1(frame, (float)i, (float)j, &o, &d);
    float3 b = ray_barycentrics_w1(o, d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
    float3 P = v3_blend_w1(P0, P1, P2, b);
    int count = constant_count + shadow_volume_count(o, d, P, t, polygons, tile_list, first, last, zfail, eps);
    if (!zfail && !(setup[t].flags & CLS_CAP_LISTED_FLAGS))
      count += own_cap_count(frame, casters, facing, welded, triangle_caster[t], o);
    if (count > 0) m |= 1u << bit;
  }
  mask[p] = m;
}

#if TILE % 8 == 0
/* The sign of an edge plane's value at eight rays (one lane each), as
 * edge_sign; lanes are int8 with −1 for true. */
CLS_INLINE int8 edge_sign_x8(float4 plane, uint flip, float8 rx, float8 ry, float8 rz, float w) {
  float8 v = plane.x * rx + plane.y * ry + plane.z * rz - plane.w * w;
  float3 n = plane.xyz;
  if (flip) { v = -v; n = -n; }
  const int tie = n.x != 0.0f ? (n.x > 0.0f ? 1 : -1)
                              : n.y != 0.0f ? (n.y > 0.0f ? 1 : -1) : n.z != 0.0f ? (n.z > 0.0f ? 1 : -1) : 0;
  return select(select((int8)(tie), (int8)(-1), v < 0.0f), (int8)(1), v > 0.0f);
}

/* crossing_count for eight lanes at once (hit: the lanes whose rays meet
 * the polygon, −1; s: their common edge sign). The dot products are the
 * scalar ones written out with contraction off, which is what dot() is on
 * PoCL, so every lane gets crossing_count's value bit for bit (tested
 * against shadow_count). */
CLS_INLINE int8 crossing_count_x8(global const ClsShadowPolygon* q, int8 s, int8 hit, float8 OX, float8 OY,
                                  float8 OZ, float8 PX, float8 PY, float8 PZ, uint8 own, uint zfail, float eps) {
#pragma OPENCL FP_CONTRACT OFF
  const uint flags = q->flags;
  const int8 c = -s * q->weight; /* +m entering, −m leaving */
  const int8 positive = s > 0;
  const uint kind = CLS_SVP_KIND(flags);
  if (kind == CLS_SVP_FAR) { /* at t = +∞ where s agrees with det[δ]; behind every P */
    if (!zfail) return (int8)(0);
    const int8 far_positive = (int8)((flags & CLS_SVP_FAR_POSITIVE) != 0 ? -1 : 0);
    return select((int8)(0), -c, hit & (positive == far_positive));
  }
  const float3 n = q->normal.xyz, A = q->anchor.xyz;
  const float8 g = n.x * (A.x - OX) + n.y * (A.y - OY) + n.z * (A.z - OZ);
  /* the line meets it in front of the origin */
  const int8 live = hit & select(g < 0.0f, g > 0.0f, positive);
  if (!any(live)) return (int8)(0);
  const float8 fP = n.x * (PX - A.x) + n.y * (PY - A.y) + n.z * (PZ - A.z);
  /* P's own cap: z-pass does not cross it, z-fail does; a volume the ray
   * leaves at P is P's own, discounted */
  const int8 own_cap = kind == CLS_SVP_NEAR ? (((uint8)(q->triangle) == own) | (fabs(fP) <= eps * q->normal.w))
                                            : (int8)(0);
  const int8 own_value = zfail ? -max(c, (int8)(0)) : min(c, (int8)(0));
  const int8 front = (fP != 0.0f) & ((fP > 0.0f) == positive);
  const int8 crossed = zfail ? select(-c, (int8)(0), front) : select((int8)(0), c, front);
  return select((int8)(0), select(crossed, own_value, own_cap), live);
}

/* shadow_count for 8 pixels of a tile's row per work-item: the polygons'
 * edges are tested on all 8 rays at once and most polygons of a list miss
 * all 8, so a list is read once per 8 pixels; the lanes a polygon meets go
 * on through crossing_count as in shadow_volume_count. Same arguments and
 * the same mask as shadow_count (tested). */
kernel void shadow_count_x8(global const ulong* vis, global const float4* positions,
                            global const ClsTriangle* triangles, global const ClsSetup* setup,
                            constant ClsFrame* frame, global const ClsShadowPolygon* polygons,
                            global const uint* tile_offset, global const uint* tile_list,
                            global const uint* tile_groups,
                            global const int* tile_constant, global const int* triangle_caster,
                            global const ClsCaster* casters, global const int* facing, global const float4* welded,
                            uint zfail, float eps, uint bit, uint keep, global uint* mask) {
  const uint g = get_global_id(0), per_tile = TILE * TILE / 8;
  const uint tile = g / per_tile, k = g % per_tile;
  const int tiles_x = frame->tiles_x, width = frame->width;
  if (tile >= (uint)(tiles_x * frame->tiles_y)) return;
  const int i0 = (int)(tile % (uint)tiles_x) * TILE + (int)(k % (TILE / 8)) * 8;
  const int j = (int)(tile / (uint)tiles_x) * TILE + (int)(k / (TILE / 8));
  if (i0 >= width || j >= frame->height) return;
  const uint first = tile_offset[tile], last = tile_offset[tile + 1];
  const int constant_count = tile_constant[tile];
  float ox[8], oy[8], oz[8], px[8], py[8], pz[8];
  uint own[8];
  int count[8];
  float rx[8], ry[8], rz[8];
  int live[8];
  for (int l = 0; l < 8; ++l) {
    const int i = i0 + l;
    live[l] = 0;
    count[l] = 0;
    own[l] = 0xFFFFFFFFu;
    ox[l] = oy[l] = oz[l] = px[l] = py[l] = pz[l] = 0.0f;
    rx[l] = ry[l] = rz[l] = 0.0f;
    if (i >= width) continue;
    const ulong key = vis[(size_t)j * width + i];
    if (key == CLS_BACKGROUND_KEY) continue;
    const uint t = (uint)key;
    ClsTriangle tri = triangles[t];
    float3 P0 = positions[tri.v0].xyz, P1 = positions[tri.v1].xyz, P2 = positions[tri.v2].xyz;
    float3 o, d;
    pixel_ray_w1(frame, (float)i, (float)j, &o, &d);
    float3 b = ray_barycentrics_w1(o, d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
    float3 P = v3_blend_w1(P0, P1, P2, b);
    ox[l] = o.x; oy[l] = o.y; oz[l] = o.z;
    px[l] = P.x; py[l] = P.y; pz[l] = P.z;
    own[l] = t;
    live[l] = -1;
    count[l] = constant_count;
    if (!zfail && !(setup[t].flags & CLS_CAP_LISTED_FLAGS))
      count[l] += own_cap_count(frame, casters, facing, welded, triangle_caster[t], o);
    const float3 r = CLS_CROSSING_RAY(o, d);
    rx[l] = r.x; ry[l] = r.y; rz[l] = r.z;
  }
  const float w = CLS_CROSSING_W;
  const float8 RX = vload8(0, rx), RY = vload8(0, ry), RZ = vload8(0, rz);
  const float8 OX = vload8(0, ox), OY = vload8(0, oy), OZ = vload8(0, oz);
  const float8 PX = vload8(0, px), PY = vload8(0, py), PZ = vload8(0, pz);
  const uint8 OWN = vload8(0, own);
  const int8 LIVE = vload8(0, live);
  int8 COUNT = vload8(0, count);
  const uint group = 1u << (k & 31u); /* this work-item's run of 8 (row_groups) */
  for (uint n = first; n < last; ++n) {
    if (!(tile_groups[n] & group)) continue;
    global const ClsShadowPolygon* q = polygons + tile_list[n];
    const uint flags = q->flags, edges = CLS_SVP_EDGES(flags);
    const int8 s = edge_sign_x8(q->edge[0], CLS_SVP_FLIP(flags, 0), RX, RY, RZ, w);
    int8 hit = LIVE & (s != 0);
    for (uint e = 1; e < edges && any(hit); ++e)
      hit &= edge_sign_x8(q->edge[e], CLS_SVP_FLIP(flags, e), RX, RY, RZ, w) == s;
    if (!any(hit)) continue;
    COUNT += crossing_count_x8(q, s, hit, OX, OY, OZ, PX, PY, PZ, OWN, zfail, eps);
  }
  vstore8(COUNT, 0, count);
  for (int l = 0; l < 8 && i0 + l < width; ++l) {
    const size_t p = (size_t)j * width + i0 + l;
    mask[p] = (mask[p] & keep) | (live[l] && count[l] > 0 ? 1u << bit : 0u);
  }
}
#endif

#endif /* SHADOW_VOLUMES */
