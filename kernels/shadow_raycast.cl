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
 * Two traversal orders, both kernels in the program: shadow_raycast
 * (left child first, the faster: docs/performance.md "Shadows: ray
 * casting") and shadow_raycast_ordered (nearer child first). */
#if SHADOW_RAYCAST
#include "shadow_bvh_types.h"
#include "ray_triangle.h"

CLS_INLINE bool cls_node_box(global const ClsBvhNode* nodes, uint n, const ClsShadowRay* r, float* tnear) {
  global const ClsBvhNode* b = &nodes[n];
  return cls_ray_box(r, (float3)(b->lo_x, b->lo_y, b->lo_z), (float3)(b->hi_x, b->hi_y, b->hi_z), tnear);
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
        if (!(tmin < tmax)) continue; /* within 2ε of the light: nothing can lie between */
      }
      ClsShadowRay r = cls_shadow_ray(P, dir, tmin, tmax);
      if (cls_occluded(nodes, casters, &r, t, ordered)) word |= 1u << CLS_LIGHT_SHADOW_BIT(light->flags);
    }
  }
  mask[p] = word;
}

kernel void shadow_raycast(CLS_SHADOW_RAYCAST_PARAMS) {
  cls_shadow_raycast(vis, positions, triangles, setup, lights, frame, nodes, node_count, casters, ray_lights,
                     ray_light_count, ray_bits, epsilon, mask, false);
}

kernel void shadow_raycast_ordered(CLS_SHADOW_RAYCAST_PARAMS) {
  cls_shadow_raycast(vis, positions, triangles, setup, lights, frame, nodes, node_count, casters, ray_lights,
                     ray_light_count, ray_bits, epsilon, mask, true);
}
/* --- 8 pixels of a row per work-item: a packet of 8 rays, one traversal --- */

/* The lanes' rays toward one light, set up as cls_shadow_ray does per lane
 * (the same operations, so every lane decides as the scalar kernel would). */
typedef struct {
  float8 ox, oy, oz, ix, iy, iz, Sx, Sy, Sz, tmin, tmax;
  int8 kz0, kz1; /* the lane's dominant axis is x (kz0), y (kz1), else z */
} ClsShadowPacket;

/* (kx, ky, kz) per lane: cls_ray_permute at width 8. */
#define CLS_PERMUTE8(p, x, y, z, X, Y, Z)     \
  X = select(select(x, z, p->kz1), y, p->kz0); \
  Y = select(select(y, x, p->kz1), z, p->kz0); \
  Z = select(select(z, y, p->kz1), x, p->kz0)

/* Lanes whose ray meets the box (cls_ray_box per lane). */
CLS_INLINE int8 cls_packet_box(const ClsShadowPacket* p, global const ClsBvhNode* b) {
#pragma OPENCL FP_CONTRACT OFF
  float8 t0x = ((float8)(b->lo_x) - p->ox) * p->ix, t1x = ((float8)(b->hi_x) - p->ox) * p->ix;
  float8 t0y = ((float8)(b->lo_y) - p->oy) * p->iy, t1y = ((float8)(b->hi_y) - p->oy) * p->iy;
  float8 t0z = ((float8)(b->lo_z) - p->oz) * p->iz, t1z = ((float8)(b->hi_z) - p->oz) * p->iz;
  float8 enter = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), p->tmin));
  float8 leave = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmin(fmax(t0z, t1z), p->tmax)) * 1.00000036f;
  return enter <= leave;
}

/* Lanes whose ray meets the triangle: cls_ray_triangle per lane. */
CLS_INLINE int8 cls_packet_triangle(const ClsShadowPacket* p, global const ClsShadowTriangle* c) {
#pragma OPENCL FP_CONTRACT OFF
  float8 ax, ay, az, bx, by, bz, cx, cy, cz;
  {
    float8 x = (float8)(c->v0.x) - p->ox, y = (float8)(c->v0.y) - p->oy, z = (float8)(c->v0.z) - p->oz;
    CLS_PERMUTE8(p, x, y, z, ax, ay, az);
  }
  {
    float8 x = (float8)(c->v1.x) - p->ox, y = (float8)(c->v1.y) - p->oy, z = (float8)(c->v1.z) - p->oz;
    CLS_PERMUTE8(p, x, y, z, bx, by, bz);
  }
  {
    float8 x = (float8)(c->v2.x) - p->ox, y = (float8)(c->v2.y) - p->oy, z = (float8)(c->v2.z) - p->oz;
    CLS_PERMUTE8(p, x, y, z, cx, cy, cz);
  }
  float8 Ax = ax - p->Sx * az, Ay = ay - p->Sy * az;
  float8 Bx = bx - p->Sx * bz, By = by - p->Sy * bz;
  float8 Cx = cx - p->Sx * cz, Cy = cy - p->Sy * cz;
  float8 U = Cx * By - Cy * Bx;
  float8 V = Ax * Cy - Ay * Cx;
  float8 W = Bx * Ay - By * Ax;
#ifdef cl_khr_fp64
  int8 zero = (U == 0.0f) | (V == 0.0f) | (W == 0.0f);
  if (any(zero)) {
    double8 dAx = convert_double8(Ax), dAy = convert_double8(Ay), dBx = convert_double8(Bx);
    double8 dBy = convert_double8(By), dCx = convert_double8(Cx), dCy = convert_double8(Cy);
    U = select(U, convert_float8(dCx * dBy - dCy * dBx), zero);
    V = select(V, convert_float8(dAx * dCy - dAy * dCx), zero);
    W = select(W, convert_float8(dBx * dAy - dBy * dAx), zero);
  }
#endif
  int8 inside = !(((U < 0.0f) | (V < 0.0f) | (W < 0.0f)) & ((U > 0.0f) | (V > 0.0f) | (W > 0.0f)));
  float8 det = U + V + W;
  float8 T = U * (p->Sz * az) + V * (p->Sz * bz) + W * (p->Sz * cz);
  float8 t = T / select(det, (float8)(1.0f), det == 0.0f);
  return inside & (det != 0.0f) & (t > p->tmin) & (t < p->tmax);
}

/* Lanes of `live` whose ray meets a caster but their own (`own`). */
CLS_INLINE int8 cls_packet_occluded(global const ClsBvhNode* nodes, global const ClsShadowTriangle* casters,
                                    const ClsShadowPacket* p, uint8 own, int8 live) {
  uint stack[CLS_BVH_MAX_DEPTH];
  int sp = 0;
  uint n = 0;
  int8 hit = (int8)(0);
  if (!any(live & cls_packet_box(p, &nodes[0]))) return hit;
  for (;;) {
    const uint count = nodes[n].count, index = nodes[n].index;
    if (count) {
      for (uint k = index; k < index + count; ++k) {
        int8 open = live & ~hit & (own != (uint8)(casters[k].triangle));
        if (any(open)) hit |= open & cls_packet_triangle(p, &casters[k]);
      }
      if (!any(live & ~hit) || sp == 0) return hit;
      n = stack[--sp];
    } else {
      int8 open = live & ~hit;
      bool hl = any(open & cls_packet_box(p, &nodes[n + 1])), hr = any(open & cls_packet_box(p, &nodes[index]));
      if (hl && hr) {
        stack[sp++] = index;
        n = n + 1;
      } else if (hl) {
        n = n + 1;
      } else if (hr) {
        n = index;
      } else {
        if (sp == 0) return hit;
        n = stack[--sp];
      }
    }
  }
}

kernel void shadow_raycast_x8(CLS_SHADOW_RAYCAST_PARAMS) {
  int width = frame->width, groups = (width + 7) / 8;
  uint g = get_global_id(0);
  if (g >= (uint)(groups * frame->height)) return;
  int j = (int)(g / (uint)groups), i0 = (int)(g % (uint)groups) * 8;
  int lanes = min(8, width - i0);
  uint base = (uint)(j * width + i0);
  float px[8], py[8], pz[8];
  uint own[8], word[8];
  int live[8];
  for (int k = 0; k < 8; ++k) {
    live[k] = 0;
    px[k] = py[k] = pz[k] = 0.0f;
    own[k] = 0xFFFFFFFFu;
    word[k] = 0u;
    if (k >= lanes) continue;
#if SHADOW_VOLUMES
    word[k] = mask[base + k] & ~ray_bits;
#endif
    ulong key = vis[base + k];
    if (key == CLS_BACKGROUND_KEY || node_count == 0) continue;
    uint t = (uint)key;
    ClsTriangle tri = triangles[t];
    vec3_w1 P0 = v3_of_w1(positions[tri.v0]), P1 = v3_of_w1(positions[tri.v1]), P2 = v3_of_w1(positions[tri.v2]);
    vec3_w1 o, d;
    pixel_ray_w1(frame, (float)(i0 + k), (float)j, &o, &d);
    vec3_w1 b = ray_barycentrics_w1(o, d, P0, P1, P2, (setup[t].flags & CLS_TRI_SLIVER) != 0);
    float3 P = v3_blend_w1(P0, P1, P2, b);
    px[k] = P.x;
    py[k] = P.y;
    pz[k] = P.z;
    own[k] = t;
    live[k] = -1;
  }
  int8 shown = vload8(0, live);
  if (any(shown)) {
    ClsShadowPacket pk;
    pk.ox = vload8(0, px);
    pk.oy = vload8(0, py);
    pk.oz = vload8(0, pz);
    uint8 owner = vload8(0, own);
    for (uint l = 0; l < ray_light_count; ++l) {
      global const ClsLight* light = &lights[ray_lights[l]];
      float8 dx, dy, dz;
      int8 on = shown;
      if (light->kind == CLS_LIGHT_DIRECTIONAL) {
        dx = (float8)(-light->direction.x);
        dy = (float8)(-light->direction.y);
        dz = (float8)(-light->direction.z);
        pk.tmin = (float8)(epsilon);
        pk.tmax = (float8)(FLT_MAX);
      } else {
        dx = (float8)(light->position.x) - pk.ox;
        dy = (float8)(light->position.y) - pk.oy;
        dz = (float8)(light->position.z) - pk.oz;
        float8 dist = sqrt(dx * dx + dy * dy + dz * dz);
        pk.tmin = (float8)(epsilon) / dist;
        pk.tmax = 1.0f - pk.tmin;
        on &= pk.tmin < pk.tmax;
      }
      float8 ax = fabs(dx), ay = fabs(dy), az = fabs(dz);
      pk.kz0 = (ax >= ay) & (ax >= az);
      pk.kz1 = ~pk.kz0 & (ay >= az);
      float8 X, Y, Z;
      {
        const ClsShadowPacket* p = &pk;
        CLS_PERMUTE8(p, dx, dy, dz, X, Y, Z);
      }
      pk.Sx = X / Z;
      pk.Sy = Y / Z;
      pk.Sz = 1.0f / Z;
      pk.ix = 1.0f / dx;
      pk.iy = 1.0f / dy;
      pk.iz = 1.0f / dz;
      int8 hit = cls_packet_occluded(nodes, casters, &pk, owner, on);
      if (any(hit)) {
        int h[8];
        vstore8(hit, 0, h);
        uint bit = 1u << CLS_LIGHT_SHADOW_BIT(light->flags);
        for (int k = 0; k < 8; ++k)
          if (h[k]) word[k] |= bit;
      }
    }
  }
  for (int k = 0; k < lanes; ++k) mask[base + k] = word[k];
}
#endif
