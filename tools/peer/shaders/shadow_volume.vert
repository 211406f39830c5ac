/* Shadow volumes into the stencil (tools/peer/shadow_volumes.h): homogeneous
 * world positions, w = 0 for the extruded vertices at infinity. A vertex with
 * w = 1 is transformed by the very expression surface.vert uses, so a near
 * cap's depth equals its surface's and GL_EQUAL-like ties come out the same. */
layout(location = 0) in vec4 a_position;

invariant gl_Position;

void main() {
  if (a_position.w == 0.0)
    gl_Position = view_projection * vec4(a_position.xyz, 0.0);
  else
    gl_Position = view_projection * vec4(a_position.xyz, 1.0);
}
