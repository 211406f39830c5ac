/* Vertex stage of every surface (SPEC §1, §3): world → clip space, and the
 * per-vertex work of each shading model, as kernels/vertex_stage.cl and
 * kernels/polygon_stage.cl do it:
 *   flat     each corner carries its polygon's Newell normal and centroid
 *            (non-indexed vertices); the equation is evaluated at the
 *            centroid, both sides for two-sided objects, into flat varyings;
 *   gouraud  D and Os ⊙ S at the vertex (both sides for two-sided objects);
 *   phong    the vertex normal, for the fragment stage.
 * The world position goes on to the fragment stage for depth cueing (and
 * Phong's equation). */
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;   /* flat: the polygon's normal */
layout(location = 2) in vec3 a_centroid; /* flat only */
layout(location = 3) in vec2 a_uv;       /* the mesh's texture coordinates (smooth objects) */

#if SCREEN_INTERP
/* a geometry shader follows and adds the screen-space copies */
#define V_POSITION g_position
#define V_D0 g_D0
#define V_S0 g_S0
#define V_D1 g_D1
#define V_S1 g_S1
#else
#define V_POSITION f_position
#define V_D0 f_D0
#define V_S0 f_S0
#define V_D1 f_D1
#define V_S1 f_S1
#endif

/* The same clip position in every program that draws a surface (the frame's
 * and the untimed visibility pass), so they cover the same pixels. */
invariant gl_Position;
out vec3 V_POSITION;
#if SHADING == SHADE_PHONG
out vec3 f_normal;
#if SURFACE_DETAIL && DETAIL_UV_SCREEN
noperspective out vec2 f_uv; /* "interpolation": "screen" (triangles through the near plane too) */
#elif SURFACE_DETAIL
out vec2 f_uv;
#endif
#elif SHADING == SHADE_GOURAUD
out vec3 V_D0, V_S0, V_D1, V_S1; /* front side, back side (-N) */
#else
flat out vec3 f_I0, f_I1;         /* front side, back side (-N) */
#endif

void main() {
  gl_Position = view_projection * vec4(a_position, 1.0);
  V_POSITION = a_position;
#if SHADING == SHADE_PHONG
  f_normal = a_normal;
#if SURFACE_DETAIL
  f_uv = a_uv;
#endif
#elif SHADING == SHADE_GOURAUD
  vec3 V = view_vector(a_position);
  LightSum front = illuminate(a_position, a_normal, V);
  V_D0 = front.D;
  V_S0 = u_Os * front.S;
  V_D1 = vec3(0.0);
  V_S1 = vec3(0.0);
  if (u_two_sided) {
    LightSum back = illuminate(a_position, -a_normal, V);
    V_D1 = back.D;
    V_S1 = u_Os * back.S;
  }
#else
  vec3 V = view_vector(a_centroid);
  f_I0 = surface_colour(illuminate(a_centroid, a_normal, V));
  f_I1 = u_two_sided ? surface_colour(illuminate(a_centroid, -a_normal, V)) : vec3(0.0);
#endif
}
