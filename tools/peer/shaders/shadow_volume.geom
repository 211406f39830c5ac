/* The near caps of Gouraud "screen" objects pass through a geometry stage,
 * as their surfaces do (surface.geom), so that llvmpipe's geometry-stage
 * path gives them the very same depth. */
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

void main() {
  for (int k = 0; k < 3; ++k) {
    gl_Position = gl_in[k].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
