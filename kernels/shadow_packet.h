/* A packet of CLS_PACKET (8 or 16) rays, one per pixel of a row, walking
 * the shadow BVH together: included by kernels/shadow_raycast.cl once per
 * width after `#define CLS_PACKET n` (the pattern of shading_terms.h);
 * every name goes through PK(), PK(shadow_raycast) being shadow_raycast_x8
 * or _x16. Each lane decides exactly as cls_ray_box and cls_ray_triangle
 * (ray_triangle.h) do for its ray, so every width gives the scalar
 * kernels' mask bit for bit (tests/opencl/shadow_raycast_bench_test.cpp).
 */
#if CLS_PACKET == 8
#define PK(name) name##_x8
#define pfloat float8
#define pint int8
#define puint uint8
#define pdouble double8
#define PVLOAD vload8
#define PVSTORE vstore8
#define PCONVERT_FLOAT convert_float8
#define PCONVERT_DOUBLE convert_double8
#elif CLS_PACKET == 16
#define PK(name) name##_x16
#define pfloat float16
#define pint int16
#define puint uint16
#define pdouble double16
#define PVLOAD vload16
#define PVSTORE vstore16
#define PCONVERT_FLOAT convert_float16
#define PCONVERT_DOUBLE convert_double16
#else
#error "CLS_PACKET must be 8 or 16"
#endif

/* The lanes' rays toward one light, set up as cls_shadow_ray does per lane
 * (the same operations, so every lane decides as the scalar kernel would). */
typedef struct {
  pfloat ox, oy, oz, ix, iy, iz, Sx, Sy, Sz, tmin, tmax;
  pint kz0, kz1; /* the lane's dominant axis is x (kz0), y (kz1), else z */
} PK(ClsShadowPacket);

/* (kx, ky, kz) per lane: cls_ray_permute at any width. */
#ifndef CLS_PACKET_PERMUTE
#define CLS_PACKET_PERMUTE(p, x, y, z, X, Y, Z)     \
  X = select(select(x, z, p->kz1), y, p->kz0); \
  Y = select(select(y, x, p->kz1), z, p->kz0); \
  Z = select(select(z, y, p->kz1), x, p->kz0)
#endif

/* Lanes whose ray meets the box (cls_ray_box per lane). */
CLS_INLINE pint PK(cls_packet_box)(const PK(ClsShadowPacket)* p, global const ClsBvhNode* b) {
#pragma OPENCL FP_CONTRACT OFF
  pfloat t0x = ((pfloat)(b->lo_x) - p->ox) * p->ix, t1x = ((pfloat)(b->hi_x) - p->ox) * p->ix;
  pfloat t0y = ((pfloat)(b->lo_y) - p->oy) * p->iy, t1y = ((pfloat)(b->hi_y) - p->oy) * p->iy;
  pfloat t0z = ((pfloat)(b->lo_z) - p->oz) * p->iz, t1z = ((pfloat)(b->hi_z) - p->oz) * p->iz;
  pfloat enter = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), p->tmin));
  pfloat leave = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmin(fmax(t0z, t1z), p->tmax)) * 1.00000036f;
  return enter <= leave;
}

/* Lanes whose ray meets the triangle: cls_ray_triangle per lane. */
CLS_INLINE pint PK(cls_packet_triangle)(const PK(ClsShadowPacket)* p, global const ClsShadowTriangle* c) {
#pragma OPENCL FP_CONTRACT OFF
  pfloat ax, ay, az, bx, by, bz, cx, cy, cz;
  {
    pfloat x = (pfloat)(c->v0.x) - p->ox, y = (pfloat)(c->v0.y) - p->oy, z = (pfloat)(c->v0.z) - p->oz;
    CLS_PACKET_PERMUTE(p, x, y, z, ax, ay, az);
  }
  {
    pfloat x = (pfloat)(c->v1.x) - p->ox, y = (pfloat)(c->v1.y) - p->oy, z = (pfloat)(c->v1.z) - p->oz;
    CLS_PACKET_PERMUTE(p, x, y, z, bx, by, bz);
  }
  {
    pfloat x = (pfloat)(c->v2.x) - p->ox, y = (pfloat)(c->v2.y) - p->oy, z = (pfloat)(c->v2.z) - p->oz;
    CLS_PACKET_PERMUTE(p, x, y, z, cx, cy, cz);
  }
  pfloat Ax = ax - p->Sx * az, Ay = ay - p->Sy * az;
  pfloat Bx = bx - p->Sx * bz, By = by - p->Sy * bz;
  pfloat Cx = cx - p->Sx * cz, Cy = cy - p->Sy * cz;
  pfloat U = Cx * By - Cy * Bx;
  pfloat V = Ax * Cy - Ay * Cx;
  pfloat W = Bx * Ay - By * Ax;
#ifdef cl_khr_fp64
  pint zero = (U == 0.0f) | (V == 0.0f) | (W == 0.0f);
  if (any(zero)) {
    pdouble dAx = PCONVERT_DOUBLE(Ax), dAy = PCONVERT_DOUBLE(Ay), dBx = PCONVERT_DOUBLE(Bx);
    pdouble dBy = PCONVERT_DOUBLE(By), dCx = PCONVERT_DOUBLE(Cx), dCy = PCONVERT_DOUBLE(Cy);
    U = select(U, PCONVERT_FLOAT(dCx * dBy - dCy * dBx), zero);
    V = select(V, PCONVERT_FLOAT(dAx * dCy - dAy * dCx), zero);
    W = select(W, PCONVERT_FLOAT(dBx * dAy - dBy * dAx), zero);
  }
#endif
  pint inside = !(((U < 0.0f) | (V < 0.0f) | (W < 0.0f)) & ((U > 0.0f) | (V > 0.0f) | (W > 0.0f)));
  pfloat det = U + V + W;
  pfloat T = U * (p->Sz * az) + V * (p->Sz * bz) + W * (p->Sz * cz);
  pfloat t = T / select(det, (pfloat)(1.0f), det == 0.0f);
  return inside & (det != 0.0f) & (t > p->tmin) & (t < p->tmax);
}

/* Lanes of `live` whose ray meets a caster but their own (`own`). */
CLS_INLINE pint PK(cls_packet_occluded)(global const ClsBvhNode* nodes, global const ClsShadowTriangle* casters,
                                    const PK(ClsShadowPacket)* p, puint own, pint live) {
  uint stack[CLS_BVH_MAX_DEPTH];
  int sp = 0;
  uint n = 0;
  pint hit = (pint)(0);
  if (!any(live & PK(cls_packet_box)(p, &nodes[0]))) return hit;
  for (;;) {
    const uint count = nodes[n].count, index = nodes[n].index;
    if (count) {
      for (uint k = index; k < index + count; ++k) {
        pint open = live & ~hit & (own != (puint)(casters[k].triangle));
        if (any(open)) hit |= open & PK(cls_packet_triangle)(p, &casters[k]);
      }
      if (!any(live & ~hit) || sp == 0) return hit;
      n = stack[--sp];
    } else {
      pint open = live & ~hit;
      bool hl = any(open & PK(cls_packet_box)(p, &nodes[n + 1])), hr = any(open & PK(cls_packet_box)(p, &nodes[index]));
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

kernel void PK(shadow_raycast)(CLS_SHADOW_RAYCAST_PARAMS) {
  int width = frame->width, groups = (width + CLS_PACKET - 1) / CLS_PACKET;
  uint g = get_global_id(0);
  if (g >= (uint)(groups * frame->height)) return;
  int j = (int)(g / (uint)groups), i0 = (int)(g % (uint)groups) * CLS_PACKET;
  int lanes = min(CLS_PACKET, width - i0);
  uint base = (uint)(j * width + i0);
  float px[CLS_PACKET], py[CLS_PACKET], pz[CLS_PACKET];
  uint own[CLS_PACKET], word[CLS_PACKET];
  int live[CLS_PACKET];
  for (int k = 0; k < CLS_PACKET; ++k) {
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
  pint shown = PVLOAD(0, live);
  if (any(shown)) {
    PK(ClsShadowPacket) pk;
    pk.ox = PVLOAD(0, px);
    pk.oy = PVLOAD(0, py);
    pk.oz = PVLOAD(0, pz);
    puint owner = PVLOAD(0, own);
    for (uint l = 0; l < ray_light_count; ++l) {
      global const ClsLight* light = &lights[ray_lights[l]];
      pfloat dx, dy, dz;
      pint on = shown;
      if (light->kind == CLS_LIGHT_DIRECTIONAL) {
        dx = (pfloat)(-light->direction.x);
        dy = (pfloat)(-light->direction.y);
        dz = (pfloat)(-light->direction.z);
        pk.tmin = (pfloat)(epsilon);
        pk.tmax = (pfloat)(FLT_MAX);
      } else {
        dx = (pfloat)(light->position.x) - pk.ox;
        dy = (pfloat)(light->position.y) - pk.oy;
        dz = (pfloat)(light->position.z) - pk.oz;
        pfloat dist = sqrt(dx * dx + dy * dy + dz * dz);
        pk.tmin = (pfloat)(epsilon) / dist;
        pk.tmax = 1.0f - pk.tmin;
        on &= pk.tmin < pk.tmax;
      }
      pfloat ax = fabs(dx), ay = fabs(dy), az = fabs(dz);
      pk.kz0 = (ax >= ay) & (ax >= az);
      pk.kz1 = ~pk.kz0 & (ay >= az);
      pfloat X, Y, Z;
      {
        const PK(ClsShadowPacket)* p = &pk;
        CLS_PACKET_PERMUTE(p, dx, dy, dz, X, Y, Z);
      }
      pk.Sx = X / Z;
      pk.Sy = Y / Z;
      pk.Sz = 1.0f / Z;
      pk.ix = 1.0f / dx;
      pk.iy = 1.0f / dy;
      pk.iz = 1.0f / dz;
      pint hit = PK(cls_packet_occluded)(nodes, casters, &pk, owner, on);
      if (any(hit)) {
        int h[CLS_PACKET];
        PVSTORE(hit, 0, h);
        uint bit = 1u << CLS_LIGHT_SHADOW_BIT(light->flags);
        for (int k = 0; k < CLS_PACKET; ++k)
          if (h[k]) word[k] |= bit;
      }
    }
  }
  for (int k = 0; k < lanes; ++k) mask[base + k] = word[k];
}

#undef PK
#undef pfloat
#undef pint
#undef puint
#undef pdouble
#undef PVLOAD
#undef PVSTORE
#undef PCONVERT_FLOAT
#undef PCONVERT_DOUBLE
#undef CLS_PACKET
