/* Texture coordinates at a pixel and their exact derivatives (SPEC §5),
 * width 1.
 *
 * ClsTexPixel is what every texture of the pixel's material shares: the
 * visible point P on its own triangle's plane, the ray differentials ∂P/∂x,
 * ∂P/∂y on that plane (pixel columns x, rows y), the gradients of the
 * barycentrics b1, b2 on the plane, the object-space point p, and for the
 * area filter where the pixel's four corner rays meet the plane.
 * tex_coord then gives one texture's (u, v) after scale_uv and offset, with
 * ∂(u, v)/∂x and ∂(u, v)/∂y: for "uv" those of the perspective-correct
 * interpolation (g·∂P/∂x), or of the screen-space one for "interpolation":
 * "screen" objects (constant per triangle); for the computed mappings the
 * chain rule J(p)·∂p/∂x with J analytic (the atan2 seam not
 * differentiated; `infinite` on the cylinder's or sphere's axis, and where
 * the plane holds the ray).
 *
 * Host twins: host/geometry/uv_mapping.h (the mappings) and the reference's
 * LOD derivatives (reftex); tests/opencl/texture_test.cpp.
 * Switches: TEX_MAPPINGS (bit mask of CLS_UVMAP_*), TEX_MAPPING_ONLY.
 */
/* TEX_MAPPINGS, TEX_USES_MAPPING: kernels/texture_lanes.h */

/* The pixel's four corners, (x, y) offsets from its centre, in order around it. */
#define CLS_CORNER_X(k) ((k) == 0 || (k) == 3 ? -0.5f : 0.5f)
#define CLS_CORNER_Y(k) ((k) < 2 ? -0.5f : 0.5f)

typedef struct {
  float3 P, p;       /* world and object-space points */
  float3 dPdx, dPdy; /* world: the point's change per pixel column and row, on the plane */
  float3 g1, g2;     /* world gradients of b1, b2 on the triangle's plane */
  float3 b;          /* the barycentrics uv is interpolated with (perspective or screen) */
  float2 db1, db2;   /* screen interpolation: ∂b1/∂(x, y), ∂b2/∂(x, y) */
  int screen;        /* uv interpolated in screen space */
  int edge_on;       /* the plane holds the ray: infinite derivatives */
#if TEX_USES_FILTER(CLS_FILTER_AREA)
  float3 corner[4]; /* the corners' points on the plane, less P (world) */
  int horizon;      /* some corner's ray misses the plane in front */
#endif
} ClsTexPixel;

CLS_INLINE float3 os_point(global const ClsObjectSpace* os, float3 P) {
  float4 q = (float4)(P, 1.0f);
  return (float3)(dot(os->to_object[0], q), dot(os->to_object[1], q), dot(os->to_object[2], q));
}
/* rows[0..2] (3×3) times v */
CLS_INLINE float3 os_apply3(global const float4* rows, float3 v) {
  return (float3)(dot(rows[0].xyz, v), dot(rows[1].xyz, v), dot(rows[2].xyz, v));
}

/* Where the ray from o along d + offset meets the plane n·(X − o) = n·w
 * (w = P0 − o), less where the ray along d does; *tc the first ray's
 * parameter. Formed as tc·(offset − d·(n·offset)/(n·d)), i.e. tc·(d +
 * offset) − t·d with tc − t = −tc·(n·offset)/(n·d) exact: the difference of
 * the two hits lost ε·|P − eye|, more than the width of a footprint seen
 * nearly edge-on (twin: texture_test's PixelCornersMatchTheReference). */
CLS_INLINE float3 plane_corner_change(float3 n, float3 d, float3 offset, float3 w, float* tc) {
  const float nd = dot(n, d);
  *tc = dot(n, w) / dot(n, d + offset);
  return *tc * (offset - d * (dot(n, offset) / nd));
}

/* The pixel (i, j) on triangle P0 P1 P2 at the point P with perspective
 * barycentrics b; `bs` and `screen_d` the screen-space weights and their
 * derivatives (db1.xy, db2.xy) where the object interpolates in screen space
 * (screen != 0). */
CLS_INLINE ClsTexPixel tex_pixel(constant ClsFrame* frame, global const ClsObjectSpace* os, float3 P0, float3 P1,
                                 float3 P2, float3 P, float3 b, int i, int j, int screen, float3 bs, float4 screen_d) {
  ClsTexPixel px;
  const float3 e1 = P1 - P0, e2 = P2 - P0, n = cross(e1, e2);
  const float nn = dot(n, n);
  px.P = P;
  px.p = os_point(os, P);
  px.g1 = cross(e2, n) / nn;
  px.g2 = cross(n, e1) / nn;
  px.screen = screen;
  px.b = screen ? bs : b;
  px.db1 = screen_d.xy;
  px.db2 = screen_d.zw;
  vec3_w1 o, d;
  pixel_ray_w1(frame, (float)i, (float)j, &o, &d);
  const float3 dx = frame->ray_dx.xyz, dy = frame->ray_dy.xyz;
  const float nd = dot(n, d);
  px.edge_on = !(fabs(nd) > 0.0f);
#if ORTHOGRAPHIC
  px.dPdx = dx - d * (dot(n, dx) / nd);
  px.dPdy = dy - d * (dot(n, dy) / nd);
#else
  const float t = dot(n, P0 - o) / nd;
  px.dPdx = t * (dx - d * (dot(n, dx) / nd));
  px.dPdy = t * (dy - d * (dot(n, dy) / nd));
#endif
  px.edge_on |= !(isfinite(px.dPdx.x) && isfinite(px.dPdx.y) && isfinite(px.dPdx.z) && isfinite(px.dPdy.x) &&
                  isfinite(px.dPdy.y) && isfinite(px.dPdy.z));
#if TEX_USES_FILTER(CLS_FILTER_AREA)
  px.horizon = px.edge_on;
  for (int k = 0; k < 4; ++k) {
    const float3 offset = dx * CLS_CORNER_X(k) + dy * CLS_CORNER_Y(k);
#if ORTHOGRAPHIC
    px.corner[k] = offset - d * (dot(n, offset) / nd); /* the common origin cancels */
#else
    float tc;
    px.corner[k] = plane_corner_change(n, d, offset, P0 - o, &tc);
    px.horizon |= !(tc > 0.0f) || !isfinite(tc);
#endif
  }
#endif
  return px;
}

/* One texture's coordinates at the pixel. */
typedef struct {
  float2 uv;           /* after scale_uv and offset */
  float2 uv_dx, uv_dy; /* ∂(u, v)/∂x, ∂(u, v)/∂y */
  int infinite;        /* λ = +∞ */
} ClsTexCoord;

CLS_INLINE int tex_axis(const ClsTexture* tx, global const ClsObjectSpace* os) {
  return tx->axis >= 0 ? tx->axis : (int)os->box_lo.w;
}

/* SPEC §5's computed mappings at object-space p, before scale_uv and offset
 * (texture_lanes.h: one implementation for both widths). */
CLS_INLINE float2 computed_uv(uint mapping, int axis, float3 p, float3 lo, float3 hi) {
  const vec2_w1 uv = computed_uv_w1(mapping, axis, p, lo, hi);
  return (float2)(uv.x, uv.y);
}

/* J(p)·dp: the computed mapping's change along the object-space vector dp,
 * before scale_uv; `*infinite` where J is. */
CLS_INLINE float2 computed_uv_change(uint mapping, int axis, float3 p, float3 lo, float3 hi, float3 dp, int* infinite) {
  const vec2_w1 duv = computed_uv_change_w1(mapping, axis, p, lo, hi, dp, infinite);
  return (float2)(duv.x, duv.y);
}

/* The mesh-uv interpolation's change for a world-space change dP on the plane. */
CLS_INLINE float2 mesh_uv_change(const ClsTexPixel* px, float2 uv0, float2 uv1, float2 uv2, float3 dP) {
  return (uv1 - uv0) * dot(px->g1, dP) + (uv2 - uv0) * dot(px->g2, dP);
}

CLS_INLINE ClsTexCoord tex_coord(const ClsTexture* tx, const ClsTexPixel* px, global const ClsObjectSpace* os,
                                 float2 uv0, float2 uv1, float2 uv2) {
  ClsTexCoord c;
  c.infinite = px->edge_on;
  uint mapping = tx->mapping;
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  if (TEX_USES_MAPPING(CLS_UVMAP_UV) && mapping == CLS_UVMAP_UV) {
    c.uv = px->b.x * uv0 + px->b.y * uv1 + px->b.z * uv2;
    if (px->screen) {
      c.uv_dx = (uv1 - uv0) * px->db1.x + (uv2 - uv0) * px->db2.x;
      c.uv_dy = (uv1 - uv0) * px->db1.y + (uv2 - uv0) * px->db2.y;
      c.infinite = 0;
    } else {
      c.uv_dx = mesh_uv_change(px, uv0, uv1, uv2, px->dPdx);
      c.uv_dy = mesh_uv_change(px, uv0, uv1, uv2, px->dPdy);
    }
  } else {
    const float3 lo = os->box_lo.xyz, hi = os->box_hi.xyz;
    const int axis = tex_axis(tx, os);
    c.uv = computed_uv(mapping, axis, px->p, lo, hi);
    c.uv_dx = computed_uv_change(mapping, axis, px->p, lo, hi, os_apply3(os->to_object, px->dPdx), &c.infinite);
    c.uv_dy = computed_uv_change(mapping, axis, px->p, lo, hi, os_apply3(os->to_object, px->dPdy), &c.infinite);
  }
  const float2 scale = tx->scale_offset.xy;
  c.uv = c.uv * scale + tx->scale_offset.zw;
  c.uv_dx *= scale;
  c.uv_dy *= scale;
  return c;
}

#if TEX_USES_FILTER(CLS_FILTER_AREA)
/* Corner k's (u, v) less the centre's, after scale_uv: through the plane
 * for "uv" (a projective map: straight edges), affine for screen
 * interpolation, the computed mappings' change to the corner's point
 * without cancellation (computed_uv_delta; u within ½ across the seam). */
CLS_INLINE float2 tex_corner_change(const ClsTexture* tx, const ClsTexPixel* px, global const ClsObjectSpace* os,
                                    float2 uv0, float2 uv1, float2 uv2, const ClsTexCoord* c, int k) {
  float2 duv;
  uint mapping = tx->mapping;
#ifdef TEX_MAPPING_ONLY
  mapping = TEX_MAPPING_ONLY;
#endif
  const float2 scale = tx->scale_offset.xy;
  if (TEX_USES_MAPPING(CLS_UVMAP_UV) && mapping == CLS_UVMAP_UV) {
    if (px->screen) return c->uv_dx * CLS_CORNER_X(k) + c->uv_dy * CLS_CORNER_Y(k); /* already scaled */
    duv = mesh_uv_change(px, uv0, uv1, uv2, px->corner[k]);
  } else {
    const float3 lo = os->box_lo.xyz, hi = os->box_hi.xyz;
    const int axis = tex_axis(tx, os);
    const vec2_w1 d = computed_uv_delta_w1(mapping, axis, px->p, lo, hi, os_apply3(os->to_object, px->corner[k]));
    duv = (float2)(d.x, d.y);
  }
  return duv * scale;
}
#endif
