/* Layouts of the detail polygons' pass (SPEC §6), shared by the host
 * (host/opencl/detail_copies.h) and kernels/details.cl. Include after
 * clshade_types.h.
 *
 * A pixel whose visible triangle's polygon carries details and whose visible
 * point lies inside one of them gets its visibility key's triangle replaced
 * by that triangle's copy for the detail: the same vertices (copied, so that
 * light_vertices lights them with the detail's material), its own object
 * (the base's with the detail's material, CLS_OBJ_DETAIL_COPY) and polygon
 * (the base's centroid and normal, lit by light_polygons with the detail's
 * material). Shade then draws the copy exactly as it would draw the base. */
#ifndef CLSHADE_DETAIL_TYPES_H
#define CLSHADE_DETAIL_TYPES_H

/* A base polygon with details: its world-space 2D frame (a point P of the
 * plane is ((P − origin)·axis_u, (P − origin)·axis_v)), its detail triangles
 * [first_triangle, +triangle_count) in list order (the last containing the
 * point wins), and its copies: the copy of its drawn triangle b for slot s
 * (its s-th distinct detail) is first_copy + s·base_count + (b − first_base). */
typedef struct CLS_ALIGN16 {
  cls_float4 origin, axis_u, axis_v; /* xyz */
  cls_uint first_triangle, triangle_count;
  cls_uint first_base, base_count;
  cls_uint first_copy;
  cls_uint pad0, pad1, pad2;
} ClsDetailFace;

/* A detail triangle in its face's frame, edges inclusive, either winding;
 * its corners' box first, which rejects most points with four comparisons. */
typedef struct CLS_ALIGN16 {
  cls_float4 box; /* lo.x, lo.y, hi.x, hi.y */
  cls_float4 ab;  /* a.x, a.y, b.x, b.y */
  float cx, cy;
  cls_uint slot; /* its detail's slot on this face */
  cls_uint pad;
} ClsDetailTriangle;

#endif /* CLSHADE_DETAIL_TYPES_H */
