/* Shadow volumes into the stencil (tools/peer/shadow_volumes.h). The static
 * vertex buffer holds every welded casting vertex twice: (p, 1) as it is, and
 * (p, 0), extruded here away from the light — to the point at infinity
 * (p - light, 0) or (direction, 0), drawn with depth clamp; an orthographic
 * camera cannot project those, so there a finite point u_reach beyond p.
 * A vertex with w = 1 is transformed by the very expression surface.vert
 * uses, so a near cap's depth equals its surface's. */
layout(location = 0) in vec4 a_position;

uniform vec3 u_light;       /* point and spot: the position; directional: the unit direction it travels */
uniform bool u_directional;
uniform float u_reach;      /* orthographic only */

invariant gl_Position;

void main() {
  if (a_position.w != 0.0) {
    gl_Position = view_projection * vec4(a_position.xyz, 1.0);
    return;
  }
  vec3 away = u_directional ? u_light : a_position.xyz - u_light;
#if ORTHOGRAPHIC
  float len = length(away);
  gl_Position = view_projection * vec4(len > 0.0 ? a_position.xyz + away * (u_reach / len) : a_position.xyz, 1.0);
#else
  gl_Position = view_projection * vec4(away, 0.0);
#endif
}
