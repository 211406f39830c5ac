/* Ray-cast shadows ("shadow_method": "raycast", the project's extension of
 * SPEC §7): per visible pixel and raycast light, whether the segment from
 * the visible point P to the light (the ray toward −direction for a
 * directional light) meets a casting triangle at a distance from P in
 * (ε, d − ε) — the exact definition, tested against a BVH of the casting
 * triangles (host/opencl/shadow_bvh.cpp) with any-hit traversal.
 *
 * P is the point shade computes (shade.cl): the key's triangle, the pixel's
 * ray and its ray/plane barycentrics of the triangle's vertices. The
 * visible point's own triangle meets the segment only at P, at distance 0,
 * so it never shadows; it is skipped by index, which float P (a few ulps off
 * its plane) could otherwise not guarantee.
 *
 * Output: the pixel's shadow mask word with this pass's bits (ray_bits)
 * replaced and the others kept (a shadow-volume pass, SHADOW_VOLUMES, runs
 * first and writes its own lights' bits); background pixels get 0 in
 * ray_bits. Host twin: the brute-force double segment test of
 * tests/opencl/shadow_raycast_test.cpp.
 *
 * The render program's kernel is shadow_raycast_x8 (8 pixels of a row per
 * work-item, one traversal for their 8 rays); the scalar kernels below are
 * its per-lane definition and, with SHADOW_RAYCAST_VARIANTS, the variants
 * it was measured against. */
#if SHADOW_RAYCAST
#include "shadow_bvh_types.h"
#include "ray_triangle.h"

CLS_INLINE bool cls_node_box(global const ClsBvhNode* nodes, uint n, const ClsShadowRay* r, float* tnear) {
  global const ClsBvhNode* b = &nodes[n];
  return cls_ray_box(r, (float3)(b->lo_x, b->lo_y, b->lo_z), (float3)(b->hi_x, b->hi_y, b->hi_z), tnear);
}

/* The shadow ray from P toward one light, its ends ε in from P and from the
 * light; false where P lies within 2ε of a point light (nothing can lie
 * between). Shared by the opaque point's and the layers' ray casts. */
CLS_INLINE bool cls_light_ray(global const ClsLight* light, float3 P, float epsilon, ClsShadowRay* r) {
  float3 dir;
  float tmin, tmax;
  if (light->kind == CLS_LIGHT_DIRECTIONAL) {
    dir = -light->direction.xyz;
    tmin = epsilon;
    tmax = FLT_MAX;
  } else {
    dir = light->position.xyz - P;
    float dist = length(dir);
    tmin = epsilon / dist;
    tmax = 1.0f - tmin;
    if (!(tmin < tmax)) return false;
  }
  *r = cls_shadow_ray(P, dir, tmin, tmax);
  return true;
}

/* Any hit of the ray among the casters but `own`. Each inner level pushes at
 * most one child, so the stack holds the deepest path (CLS_BVH_MAX_DEPTH). */
CLS_INLINE bool cls_occluded(global const ClsBvhNode* nodes, global const ClsShadowTriangle* casters,
                             const ClsShadowRay* r, uint own, bool ordered) {
  uint stack[CLS_BVH_MAX_DEPTH];
  int sp = 0;
  uint n = 0;
  float t;
  if (!cls_node_box(nodes, 0, r, &t)) return false;
  for (;;) {
    const uint count = nodes[n].count, index = nodes[n].index;
    if (count) {
      for (uint k = index; k < index + count; ++k) {
        global const ClsShadowTriangle* c = &casters[k];
        if (c->triangle != own && cls_ray_triangle(r, c->v0.xyz, c->v1.xyz, c->v2.xyz)) return true;
      }
      if (sp == 0) return false;
      n = stack[--sp];
    } else {
      uint l = n + 1, rr = index;
      float tl, tr;
      bool hl = cls_node_box(nodes, l, r, &tl), hr = cls_node_box(nodes, rr, r, &tr);
      if (hl && hr) {
        if (ordered && tr < tl) {
          uint x = l;
          l = rr;
          rr = x;
        }
        stack[sp++] = rr;
        n = l;
      } else if (hl) {
        n = l;
      } else if (hr) {
        n = rr;
      } else {
        if (sp == 0) return false;
        n = stack[--sp];
      }
    }
  }
}

#define CLS_SHADOW_RAYCAST_PARAMS                                                                               \
  global const ulong *vis, global const float4 *positions, global const ClsTriangle *triangles,                \
      global const ClsSetup *setup, global const ClsLight *lights, constant ClsFrame *frame,                   \
      global const ClsBvhNode *nodes, uint node_count, global const ClsShadowTriangle *casters,                \
      global const uint *ray_lights, uint ray_light_count, uint ray_bits, float epsilon, global uint *mask

CLS_INLINE void cls_shadow_raycast(CLS_SHADOW_RAYCAST_PARAMS, bool ordered) {
  uint p = get_global_id(0);
  int width = frame->width;
  if (p >= (uint)(width * frame->height)) return;
#if SHADOW_VOLUMES
  uint word = mask[p] & ~ray_bits;
#else
  uint word = 0u;
#endif
  ulong key = vis[p];
  if (key != CLS_BACKGROUND_KEY && node_count > 0) {
    uint t = (uint)key;
    ClsTriangle tri = triangles[t];
    vec3_w1 P0 = v3_of_w1(positions[tri.v0]), P1 = v3_of_w1(positions[tri.v1]), P2 = v3_of_w1(positions[tri.v2]);
    vec3_w1 o, d;
    pixel_ray_w1(frame, (float)(p % (uint)width), (float)(p / (uint)width), &o, &d);
    vec3_w1 b = ray_barycentrics_w1(o, d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
    float3 P = v3_blend_w1(P0, P1, P2, b);
    for (uint k = 0; k < ray_light_count; ++k) {
      global const ClsLight* light = &lights[ray_lights[k]];
      ClsShadowRay r;
      if (!cls_light_ray(light, P, epsilon, &r)) continue;
      if (cls_occluded(nodes, casters, &r, t, ordered)) word |= 1u << CLS_LIGHT_SHADOW_BIT(light->flags);
    }
  }
  mask[p] = word;
}

/* 8 pixels of a row per work-item, their rays walking the tree together
 * (kernels/shadow_packet.h): shadow_raycast_x8, the render program's. */
#define CLS_PACKET 8
#include "shadow_packet.h"

/* The variants it was measured against (docs/performance.md "Shadows: ray
 * casting"; tests/opencl/shadow_raycast_bench_test.cpp compiles them in):
 * one pixel per work-item, left child first or nearer child first, and 16
 * pixels per work-item. */
#if SHADOW_RAYCAST_VARIANTS
kernel void shadow_raycast(CLS_SHADOW_RAYCAST_PARAMS) {
  cls_shadow_raycast(vis, positions, triangles, setup, lights, frame, nodes, node_count, casters, ray_lights,
                     ray_light_count, ray_bits, epsilon, mask, false);
}

kernel void shadow_raycast_ordered(CLS_SHADOW_RAYCAST_PARAMS) {
  cls_shadow_raycast(vis, positions, triangles, setup, lights, frame, nodes, node_count, casters, ray_lights,
                     ray_light_count, ray_bits, epsilon, mask, true);
}
#define CLS_PACKET 16
#include "shadow_packet.h"
#endif
#endif
