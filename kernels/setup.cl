/* Triangle setup: culling, near/far and guard-band clipping, snapping to
 * fixed point, bounding boxes and the count of screen tiles each triangle
 * touches (raster.cl turns counts into work). SPEC §1.
 *
 * Contract with raster.cl: setup[t].flags says whether t must be clipped
 * again there (CLS_TRI_CLIPPED: rare, the polygon is rebuilt by the same
 * code, so both see the same vertices); tile_count[t] is 0 for a triangle
 * that draws nothing. Clipping computes each new vertex from the inside
 * vertex toward the outside one, so an edge shared by two triangles is cut at
 * bit-identical points whatever their winding: watertight through the clip.
 */
#ifndef TILE
#define TILE 16
#endif
#define CLS_MAX_CLIP 9 /* 3 vertices + one per clip plane */

/* Signed distances to the six clip planes; inside where ≥ 0. */
CLS_INLINE float clip_distance(float4 c, int plane, float2 guard) {
  switch (plane) {
    case 0: return c.z + c.w;           /* near */
    case 1: return c.w - c.z;           /* far */
    case 2: return c.x + guard.x * c.w; /* guard band, left */
    case 3: return guard.x * c.w - c.x;
    case 4: return c.y + guard.y * c.w;
    default: return guard.y * c.w - c.y;
  }
}

CLS_INLINE uint outcode(float4 c, float2 guard) {
  uint code = 0;
  for (int p = 0; p < 6; ++p) code |= (clip_distance(c, p, guard) < 0.0f ? 1u : 0u) << p;
  return code;
}

/* Sutherland–Hodgman against the planes in `planes` (a bit mask). Returns the
 * vertex count of the clipped polygon in `out`. */
CLS_INLINE int clip_polygon(float4 a, float4 b, float4 c, uint planes, float2 guard, float4* out) {
  float4 buf[CLS_MAX_CLIP];
  float4* src = out;
  float4* dst = buf;
  int n = 3;
  src[0] = a; src[1] = b; src[2] = c;
  for (int p = 0; p < 6; ++p) {
    if (!(planes & (1u << p))) continue;
    int m = 0;
    for (int k = 0; k < n; ++k) {
      float4 u = src[k], v = src[(k + 1) % n];
      float du = clip_distance(u, p, guard), dv = clip_distance(v, p, guard);
      if (du >= 0.0f) dst[m++] = u;
      if ((du >= 0.0f) != (dv >= 0.0f)) {
        /* from the inside vertex toward the outside one: canonical */
        float4 in = du >= 0.0f ? u : v, ex = du >= 0.0f ? v : u;
        float din = du >= 0.0f ? du : dv, dex = du >= 0.0f ? dv : du;
        float t = din / (din - dex);
        dst[m++] = in + t * (ex - in);
      }
    }
    n = m;
    float4* tmp = src; src = dst; dst = tmp;
    if (n < 3) return 0;
  }
  if (src != out)
    for (int k = 0; k < n; ++k) out[k] = src[k];
  return n;
}

/* Screen position in fixed point: x right, y down, pixel (i, j) covers
 * [i, i+1) × [j, j+1) and is sampled at its centre. */
CLS_INLINE int2 snap(constant ClsFrame* frame, float4 c) {
  float inv_w = 1.0f / c.w;
  float x = (c.x * inv_w * 0.5f + 0.5f) * (float)frame->width;
  float y = (0.5f - c.y * inv_w * 0.5f) * (float)frame->height;
  return convert_int2_rte((float2)(x, y) * (float)CLS_SUBPIXEL_ONE);
}

/* Visibility depth (SPEC §1: nearest along the pixel's ray wins).
 *
 * Perspective: 1/dist, larger is nearer; orthographic: dist - near, smaller
 * is nearer. Both are affine in the pixel (i, j), so a triangle's depth is a
 * plane in pixel units. The plane is taken from the triangle's world-space
 * plane and the frame's pixel rays (a ray/plane intersection), not from the
 * vertices' depths at their snapped screen positions: snapping moves a
 * vertex (by up to 1/512 pixel with 8 sub-pixel bits), which at grazing
 * incidence shifts the depth by as much as two nearly coincident surfaces
 * are apart (a fold), and the kernels then picked the wrong one. The world plane has float's relative
 * precision whatever the slope, at every scene size. */

/* s->zmin, zmax: the depths of the clip-space points c[0..n) (the
 * triangle's vertices or its clipped polygon's), the bounds the plane is
 * clamped to. */
CLS_INLINE void depth_range(constant ClsFrame* frame, const float4* c, int n, ClsSetup* s) {
#if ORTHOGRAPHIC
  float lo = c[0].z, hi = c[0].z; /* w = 1 */
  for (int k = 1; k < n; ++k) { lo = fmin(lo, c[k].z); hi = fmax(hi, c[k].z); }
  /* glm::ortho: row 2 of the view-projection is 2/(far - near)·forward */
  float half_range = 1.0f / length(frame->vp_row2.xyz);
  s->zmin = (lo + 1.0f) * half_range;
  s->zmax = (hi + 1.0f) * half_range;
#else
  float lo = c[0].w, hi = c[0].w; /* w = dist: 1/w is monotonic, two divisions suffice */
  for (int k = 1; k < n; ++k) { lo = fmin(lo, c[k].w); hi = fmax(hi, c[k].w); }
  s->zmin = 1.0f / hi;
  s->zmax = 1.0f / lo;
#endif
}

/* Fills s->z0, dzdx, dzdy (about the pixel (bx0, by0)) from the world
 * plane through P0 with normal n = (P1 - P0) × (P2 - P0); zmin and zmax are
 * the caller's. */
CLS_INLINE void depth_plane(constant ClsFrame* frame, float3 P0, float3 n, ClsSetup* s) {
  float fi = (float)s->bx0, fj = (float)s->by0;
#if ORTHOGRAPHIC
  /* ray O(i, j) + t·F with O on the near plane: t = n·(P0 - O) / n·F */
  float3 o = frame->ray_origin.xyz + fi * frame->ray_dx.xyz + fj * frame->ray_dy.xyz;
  float inv = 1.0f / dot(n, frame->ray_dir.xyz);
  s->z0 = dot(n, P0 - o) * inv;
  s->dzdx = -dot(n, frame->ray_dx.xyz) * inv;
  s->dzdy = -dot(n, frame->ray_dy.xyz) * inv;
#else
  /* ray eye + t·D(i, j) with D·forward = 1: 1/dist = n·D / n·(P0 - eye) */
  float3 d = frame->ray_dir.xyz + fi * frame->ray_dx.xyz + fj * frame->ray_dy.xyz;
  float inv = 1.0f / dot(n, P0 - frame->eye.xyz);
  s->z0 = dot(n, d) * inv;
  s->dzdx = dot(n, frame->ray_dx.xyz) * inv;
  s->dzdy = dot(n, frame->ray_dy.xyz) * inv;
#endif
}

/* Fills a setup record's coverage for one screen triangle; false when it
 * covers no pixel centre's area (zero area after snapping, or off the
 * image). The depth plane is depth_plane's. */
CLS_INLINE bool setup_screen_triangle(constant ClsFrame* frame, float4 c0, float4 c1, float4 c2, uint flags,
                                  ClsSetup* s) {
  int2 p0 = snap(frame, c0), p1 = snap(frame, c1), p2 = snap(frame, c2);
  long area = (long)(p1.x - p0.x) * (long)(p2.y - p0.y) - (long)(p1.y - p0.y) * (long)(p2.x - p0.x);
  if (area == 0) return false;
  if (area < 0) { /* make the winding positive: coverage does not depend on it */
    int2 tp = p1; p1 = p2; p2 = tp;
  }
  /* pixel box of the centres that can be inside: centre i+0.5 ≥ min x, so
   * i ≥ ceil(min/ONE - 0.5) */
  int minx = min(p0.x, min(p1.x, p2.x)), maxx = max(p0.x, max(p1.x, p2.x));
  int miny = min(p0.y, min(p1.y, p2.y)), maxy = max(p0.y, max(p1.y, p2.y));
  const int half_px = CLS_SUBPIXEL_ONE / 2;
  s->bx0 = max(0, (minx - half_px + CLS_SUBPIXEL_ONE - 1) >> CLS_SUBPIXEL_BITS);
  s->by0 = max(0, (miny - half_px + CLS_SUBPIXEL_ONE - 1) >> CLS_SUBPIXEL_BITS);
  s->bx1 = min(frame->width - 1, (maxx - half_px) >> CLS_SUBPIXEL_BITS);
  s->by1 = min(frame->height - 1, (maxy - half_px) >> CLS_SUBPIXEL_BITS);
  if (s->bx0 > s->bx1 || s->by0 > s->by1) return false;
  s->x0 = p0.x; s->y0 = p0.y; s->x1 = p1.x; s->y1 = p1.y; s->x2 = p2.x; s->y2 = p2.y;
  s->flags = flags;
  return true;
}

CLS_INLINE int tiles_of(const ClsSetup* s) {
  return ((s->bx1 / TILE) - (s->bx0 / TILE) + 1) * ((s->by1 / TILE) - (s->by0 / TILE) + 1);
}

/* Front-facing as the reference decides it: world-space winding (n as in
 * depth_plane) seen from the eye (or along the orthographic view direction). */
CLS_INLINE bool is_front_facing(constant ClsFrame* frame, float3 P0, float3 n) {
#if ORTHOGRAPHIC
  return dot(n, frame->ortho_view.xyz) > 0.0f;
#else
  return dot(n, frame->eye.xyz - P0) > 0.0f;
#endif
}

/* The tiles raster draws t in: none for a detail's copy of its base triangle
 * (SPEC §6, details.cl), which is set up like the base, for shade, but never
 * drawn. */
CLS_INLINE uint tiles_to_draw(global const ClsObject* objects, ClsTriangle tri, const ClsSetup* s) {
#if HAS_DETAILS
  if (objects[tri.object].flags & CLS_OBJ_DETAIL_COPY) return 0u;
#else
  (void)objects;
  (void)tri;
#endif
  return (uint)tiles_of(s);
}

kernel void setup_triangles(global const float4* clip, global const float4* positions,
                            global const ClsTriangle* triangles, global const ClsObject* objects,
                            constant ClsFrame* frame, global ClsSetup* setup, global uint* tile_count,
                            uint count) {
  uint t = get_global_id(0);
  if (t >= count) return;
  ClsTriangle tri = triangles[t];
  tile_count[t] = 0;
  uint flags = 0;
  float3 P0 = positions[tri.v0].xyz;
  float3 normal = cross(positions[tri.v1].xyz - P0, positions[tri.v2].xyz - P0);
  if (is_sliver_w1(P0, positions[tri.v1].xyz, positions[tri.v2].xyz)) flags |= CLS_TRI_SLIVER;
#if HAS_LAYERS || SCREEN_DOOR
  { /* SPEC §8: each stream's objects say what it leaves out and which draw a screen door */
    const uint object_flags = objects[tri.object].flags;
    if (object_flags & CLS_OBJ_NO_RASTER) return;
    if (object_flags & CLS_OBJ_SCREEN_DOOR)
      flags |= CLS_TRI_SCREEN_DOOR | (object_flags & (31u << CLS_DOOR_SHIFT));
  }
#endif
  if (!is_front_facing(frame, P0, normal)) {
    if (!(objects[tri.object].flags & CLS_OBJ_TWO_SIDED)) return; /* back-face culling */
    flags |= CLS_TRI_BACK;
  }
  float4 c0 = clip[tri.v0], c1 = clip[tri.v1], c2 = clip[tri.v2];
  float2 guard = frame->guard.xy;
  uint o0 = outcode(c0, guard), o1 = outcode(c1, guard), o2 = outcode(c2, guard);
  if (o0 & o1 & o2) return; /* wholly outside one plane */
  ClsSetup s;
  if ((o0 | o1 | o2) == 0) {
    if (!setup_screen_triangle(frame, c0, c1, c2, flags, &s)) return;
    float4 c[3] = {c0, c1, c2};
    depth_range(frame, c, 3, &s);
    depth_plane(frame, P0, normal, &s);
    setup[t] = s;
    tile_count[t] = tiles_to_draw(objects, tri, &s);
    return;
  }
  /* Crosses a plane: clip now for the bounding box; raster.cl clips again. */
  float4 poly[CLS_MAX_CLIP];
  int n = clip_polygon(c0, c1, c2, o0 | o1 | o2, guard, poly);
  int bx0 = INT_MAX, by0 = INT_MAX, bx1 = -1, by1 = -1;
  for (int k = 1; k + 1 < n; ++k) {
    if (!setup_screen_triangle(frame, poly[0], poly[k], poly[k + 1], flags, &s)) continue;
    bx0 = min(bx0, s.bx0); by0 = min(by0, s.by0); bx1 = max(bx1, s.bx1); by1 = max(by1, s.by1);
  }
  if (bx1 < 0) return;
  s.bx0 = bx0; s.by0 = by0; s.bx1 = bx1; s.by1 = by1;
  s.flags = flags | CLS_TRI_CLIPPED;
  /* one plane for the whole polygon (raster.cl draws its fan with it) */
  depth_range(frame, poly, n, &s);
  depth_plane(frame, P0, normal, &s);
  setup[t] = s;
  tile_count[t] = tiles_to_draw(objects, tri, &s);
}
