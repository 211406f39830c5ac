// The scene as the GPU holds it: geometry uploaded once (set-up), the
// per-frame uniform blocks packed std140 as tools/peer/shaders/frame.glsl
// declares them, and one draw per object with its material.
//
// Geometry: the draw geometry of host/geometry/scene_geometry.h, in float, exactly the
// triangles and normals the kernels and the reference draw. Smooth (Gouraud,
// Phong) objects are indexed draws of shared vertices (position, vertex
// normal); flat objects are non-indexed, each corner carrying its polygon's
// Newell normal and centroid. Triangles keep their order, so with the depth
// test "less" an exact tie goes to the lower object, then face (SPEC §1).
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "geometry/scene_geometry.h"
#include "gl_program.h"
#include "gl_surface_detail.h"
#include "scene/scene.h"
#include "shader_source.h"

namespace clshade::peer {

struct LightStd140 {
  std::array<float, 4> position, direction, intensity, attenuation, flap_lo, flap_hi, params;
};
struct FrameStd140 {
  std::array<float, 16> view_projection;  // column-major
  std::array<float, 4> eye, forward, ortho_view, ambient, cue, cue_color;
};
static_assert(sizeof(LightStd140) == 112 && sizeof(FrameStd140) == 160, "std140 layout of frame.glsl");

// One object's draw call and the uniforms it sets.
struct Draw {
  uint32_t object = 0;
  bool indexed = true;         // smooth objects; flat ones are non-indexed
  GLint first = 0;             // first index (indexed) or vertex (flat)
  GLsizei count = 0;           // indices or vertices
  bool cull = true;            // cull back faces (SPEC §1 "cull": "back")
  uint32_t first_triangle = 0;
  Shading shading = Shading::Phong;
  std::array<float, 3> Od{}, Os{};
  float ka = 0, kd = 0, ks = 0, n = 0;
  DrawDetail detail;           // textures, bump map, solid texture (Phong objects)
  int transparency = 0;        // SurfaceVariant::transparency: 0 opaque, 1 screen door, 2 makes layers
  float kt = 0;
  std::array<float, 3> Ot{};
  bool filtered = false;
};

class GlScene {
 public:
  GlScene(const Scene& scene, const SceneGeometry& geometry);  // uploads everything

  const std::vector<Draw>& draws() const { return draws_; }
  // Per frame: the uniform blocks (what an application that moves its
  // camera or lights would upload every frame).
  void upload_uniforms() const;
  // Binds the vertex array of a draw and issues it.
  void draw(const Draw& d) const;

 private:
  FrameStd140 frame_{};
  std::vector<LightStd140> lights_;
  std::vector<Draw> draws_;
  std::unique_ptr<GlSurfaceDetail> detail_;
  GlBuffer smooth_vertices_, indices_, flat_vertices_, triangle_normals_, light_block_, frame_block_;
  GlVertexArray smooth_vao_, flat_vao_;
};

}  // namespace clshade::peer
