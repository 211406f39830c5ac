/* --reference only (untimed): which triangle each pixel shows, and where on
 * it, so a reference image from a file can be compared away from
 * discontinuities (tools/peer/peer_reference.cpp). */
in vec3 f_position;
layout(location = 0) out uint o_triangle;
layout(location = 1) out vec4 o_position;

void main() {
  o_triangle = uint(u_first_triangle + gl_PrimitiveID);
  o_position = vec4(f_position, 1.0);
}
