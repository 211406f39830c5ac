// Surface detail in the peer (SPEC §5, §6; shaders/surface_detail.glsl): the
// GL objects a textured, solid-textured or bump-mapped Phong object draws
// with, made once at set-up, and what one draw binds.
//
// - Textures: one GL texture per image a material samples, its MIP levels
//   the reference's pyramid (host/reference/mip_pyramid.h) converted to
//   float and uploaded level by level (RGB32F), so GL filters the same
//   texels the reference does; wrap and filter are sampler objects
//   (GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT — SPEC's mirror is GL's;
//   GL_NEAREST, GL_LINEAR on level 0, GL_LINEAR_MIPMAP_LINEAR).
// - Bump maps: the height image's first channel as R32F, level 0, GL_LINEAR
//   (SPEC §6: bilinear on level 0), and Pu, Pv per triangle in object space
//   computed on the host (as a GL program would precompute tangents): a
//   shader storage buffer, w = 0 where the uv map is singular.
// - Per draw: the object's inverse transform, its normal matrices and box,
//   each texture's scale_uv/offset, the solid texture's parameters.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "geometry/scene_geometry.h"
#include "gl_program.h"
#include "scene/scene.h"

namespace clshade::peer {

struct DetailTexture {
  std::string uniform;         // the sampler's uniform ("u_tex_Od", "u_bump")
  GLuint texture = 0, sampler = 0;
  std::array<float, 4> xf{};   // scale_uv, offset
};

struct DrawDetail {
  std::vector<DetailTexture> textures;  // the material's, in its order
  std::vector<PlanarAxis> texture_axes; // each texture's planar axis, resolved on the box
  bool bump = false;
  DetailTexture bump_map;
  PlanarAxis bump_axis = PlanarAxis::Z;
  std::array<float, 2> bump_size{};     // W, H of the height map
  float bump_scale = 1;
  bool solid = false;
  std::array<float, 3> solid_c0{}, solid_c1{};
  float solid_f = 1, solid_a = 0;
  std::array<float, 16> world_to_object{};
  std::array<float, 9> normal_to_object{}, normal_to_world{};
  std::array<float, 3> box_lo{}, box_hi{};
  bool any() const { return !textures.empty() || bump || solid; }
};

class GlSurfaceDetail {
 public:
  GlSurfaceDetail(const Scene& scene, const SceneGeometry& geometry);
  DrawDetail for_object(uint32_t object) const;
  // Binds the tangent buffer (binding 4) where some object has a bump map.
  void bind() const;

 private:
  GLuint sampler(Wrap wrap, TextureFilter filter);
  const Scene& scene_;
  const SceneGeometry& geometry_;
  std::map<int, GlTexture> colour_, height_;  // by SceneGeometry::images index
  std::map<std::pair<int, int>, GlSampler> samplers_;
  GlBuffer tangents_;
  bool any_bump_ = false;
};

}  // namespace clshade::peer
