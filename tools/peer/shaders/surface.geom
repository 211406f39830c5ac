/* Gouraud with "interpolation": "screen" only (SPEC §3): passes each
 * triangle through and adds noperspective copies of D and Sp — the
 * chapter's scan-line interpolation in screen space — and whether the
 * triangle crosses the near or far plane, where the kernels and the
 * reference fall back to perspective-correct interpolation. Needs the whole
 * triangle, hence a geometry stage. */
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 g_position[];
in vec3 g_D0[];
in vec3 g_S0[];
in vec3 g_D1[];
in vec3 g_S1[];

out vec3 f_position;
out vec3 f_D0, f_S0, f_D1, f_S1;
noperspective out vec3 f_sD0, f_sS0, f_sD1, f_sS1;
flat out int f_crosses;

bool crosses_depth_range(vec4 c) { return c.z < -c.w || c.z > c.w; }

void main() {
  int crosses = 0;
  for (int k = 0; k < 3; ++k)
    if (crosses_depth_range(gl_in[k].gl_Position)) crosses = 1;
  for (int k = 0; k < 3; ++k) {
    gl_Position = gl_in[k].gl_Position;
    gl_PrimitiveID = gl_PrimitiveIDIn;
    f_position = g_position[k];
    f_D0 = g_D0[k];
    f_S0 = g_S0[k];
    f_D1 = g_D1[k];
    f_S1 = g_S1[k];
    f_sD0 = g_D0[k];
    f_sS0 = g_S0[k];
    f_sD1 = g_D1[k];
    f_sS1 = g_S1[k];
    f_crosses = crosses;
    EmitVertex();
  }
  EndPrimitive();
}
