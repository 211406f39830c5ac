/* The shadow rays' BVH as the host builds it (host/opencl/shadow_bvh.cpp)
 * and kernels/shadow_raycast.cl walks it: layouts only, compiled by both.
 *
 * Nodes are flattened depth first: an inner node's left child is the next
 * node, its right child `index`; a leaf (count > 0) holds the triangles
 * [index, index + count) of the reordered caster array. Bounds are floats
 * over the floats the kernel tests (each vertex rounded once, as the scene's
 * positions are), so they contain their triangles exactly. */
#ifndef CLSHADE_SHADOW_BVH_TYPES_H
#define CLSHADE_SHADOW_BVH_TYPES_H

typedef struct CLS_ALIGN16 {
  float lo_x, lo_y, lo_z;
  cls_uint index; /* inner: right child; leaf: first triangle */
  float hi_x, hi_y, hi_z;
  cls_uint count; /* triangles of a leaf; 0 for an inner node */
} ClsBvhNode;

/* A casting triangle, its vertices copied (no indirection in the inner loop). */
typedef struct CLS_ALIGN16 {
  cls_float4 v0, v1, v2; /* xyz */
  cls_uint triangle;     /* its index in the scene's triangles (the visible point's own is skipped) */
  cls_uint pad0, pad1, pad2;
} ClsShadowTriangle;

/* Deepest tree the builder makes (it makes a leaf below), and so the
 * traversal stack's size: each level pushes at most one node. */
#define CLS_BVH_MAX_DEPTH 48

#endif /* CLSHADE_SHADOW_BVH_TYPES_H */
