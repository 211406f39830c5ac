/* Layouts of the shadow-volume passes (SPEC §7), shared by the host
 * (host/opencl/shadow_geometry.h, passes/shadow_volumes.cpp) and
 * kernels/shadow_volumes.cl. Include after clshade_types.h. */
#ifndef CLSHADE_SHADOW_TYPES_H
#define CLSHADE_SHADOW_TYPES_H

/* A casting triangle: its welded vertices (indices into the welded
 * positions, so that copies of a vertex split at creases or uv seams are one
 * vertex here) and its draw triangle. */
typedef struct CLS_ALIGN16 {
  cls_uint a, b, c;
  cls_uint triangle;
  /* its edges in a, b, c order (a→b, b→c, c→a): edge index + 1, negated
   * where this triangle runs the edge from its higher welded vertex (v→u) */
  cls_int edge[3];
  cls_uint pad;
} ClsCaster;

/* An edge of the casters, u < v (welded ids); incidence[first, first+count)
 * lists the casters using it as caster + 1, negated where the caster runs it
 * v→u. Its multiplicity for a light is the sum of those signs times each
 * caster's facing. */
typedef struct CLS_ALIGN16 {
  cls_uint u, v;
  cls_uint first, count;
} ClsShadowEdge;

/* Polygon kinds of a shadow volume. */
#define CLS_SVP_NEAR 0u /* an oriented casting triangle (near cap) */
#define CLS_SVP_SIDE 1u /* an edge extruded away from the light (a quad; a triangle for a directional light) */
#define CLS_SVP_FAR 2u  /* a near cap projected to infinity (point and spot lights, z-fail only) */

/* flags: kind (bits 0-1), edge count (bits 2-4), per-edge flip bits (8-11),
 * far caps: the sign of det[δ1, δ2, δ3] (bit 12: the ray meets it at t = +∞
 * where its edge signs equal this), caps: CLS_SVP_FLIPPED (bit 13). */
#define CLS_SVP_KIND(f) ((f) & 3u)
#define CLS_SVP_EDGES(f) (((f) >> 2) & 7u)
#define CLS_SVP_FLIP(f, k) (((f) >> (8 + (k))) & 1u)
#define CLS_SVP_FAR_POSITIVE 4096u
#define CLS_SVP_FLIPPED 8192u /* caps: the caster faced away from the light and was flipped */
/* near caps: the caster is drawn whole (setup kept it and clipped nothing),
 * so no visible point lies behind it: in z-pass it can only be a point's own
 * cap, which shadow_count takes from the point's triangle instead */
#define CLS_SVP_DRAWN 16384u

/* One shadow polygon for one light and frame. Its edges are planes through
 * the eye (orthographic: containing the view direction), each computed once
 * per canonical edge (the same bits in every polygon that shares it) and
 * negated where the polygon runs it the other way, so a ray on a shared edge
 * gets exactly opposite values in the two polygons. */
typedef struct CLS_ALIGN16 {
  cls_float4 edge[4];  /* (n, c): value n·r − c·w, r = d, w = 0 (perspective) or r = o, w = 1 (orthographic);
                        * a near cap's edge[3] (it has 3): (lo, hi, 0, 0), its points' raster keys (CLS_CAP_NO_RANGE) */
  cls_float4 normal;   /* xyz: the outward (winding) normal; w: its length */
  cls_float4 anchor;   /* xyz: a point of its plane */
  cls_int weight;      /* the multiplicity; 0: no polygon */
  cls_uint flags;      /* CLS_SVP_* */
  cls_uint triangle;   /* near and far caps: the caster's draw triangle; sides: 0xFFFFFFFF */
  cls_uint source;     /* the caster (caps) or edge (sides) it came from */
  cls_int tx0, ty0, tx1, ty1; /* the screen tiles it may cover; tx0 > tx1: none */
} ClsShadowPolygon;

/* Per tile: the visible depth range in raster key units (perspective 1/dist,
 * orthographic distance from the near plane); lo > hi: only background. */
typedef struct {
  float lo, hi;
} ClsTileDepth;

/* Counters of one light's binning, for the report. */
#define CLS_SVS_PAIRS 0    /* polygon-tile pairs over non-empty tiles (in each tile row's span) */
#define CLS_SVS_KEPT 1     /* of those, the pairs counted: some ray of the tile meets the polygon, not depth-culled */
#define CLS_SVS_POLYGONS 2 /* unused: shadow_polygons counts the polygons with a weight (its emitted[1]) */
#define CLS_SVS_MET 3      /* pairs where some ray of the tile meets the polygon (before depth culling) */
#define CLS_SVS_CONSTANT 4 /* kept pairs that change every pixel of the tile alike (no per-pixel work) */
#define CLS_SVS_SLOTS 5    /* per-pixel pairs written to the pair buffer (shadow_bin → shadow_scatter) */
#define CLS_SVS_COUNT 6

#endif /* CLSHADE_SHADOW_TYPES_H */
