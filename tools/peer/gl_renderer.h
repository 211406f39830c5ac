// The peer's frames. A frame is what an application pays per frame once its
// static geometry is uploaded and its programs built: the uniform blocks,
// clear, one draw per object, for scale_image the image maximum (a compute
// shader) and the mapping pass, glReadPixels of the final RGBA8 image into
// host memory, glFinish. No other synchronisation, unless per-pass times are
// asked for (a separate diagnostics frame with glFinish after each pass).
//
// With shadowed lights (SPEC §7) a frame is multi-pass, as GL programs draw
// stencil shadow volumes: a first pass of the ambient term and the unshadowed
// lights (which also lays down the depth), then per shadowed light its volume
// built on the CPU (shadow_volumes.h) and counted into the stencil, z-fail
// (Carmack's reverse) with near and far caps, depth clamp standing in for an
// infinite far plane, then that light added where its count is 0 (additive
// blending, depth test GL_EQUAL). The passes sum in a linear RGBA32F target;
// a full-screen pass maps and encodes it.
#pragma once
#include <memory>
#include <cstdint>
#include <map>
#include <vector>

#include <glm/glm.hpp>

#include "backend/frame.h"
#include "geometry/scene_geometry.h"
#include "gl_program.h"
#include "gl_scene.h"
#include "gl_transparency.h"
#include "image/image.h"
#include "scene/scene.h"
#include "base/timing.h"
#include "shader_source.h"
#include "shadow_volumes.h"

namespace clshade::peer {

class GlRenderer {
 public:
  // Set-up: uploads, the frame's programs, render targets. Throws RenderError.
  // closed_volumes: ShadowCasters' closed form for closed meshes.
  GlRenderer(const Scene& scene, const SceneGeometry& geometry, bool closed_volumes = false);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // One frame; rgba gets W·H·4 bytes, row 0 the top row. With `passes`, a
  // diagnostics frame: glFinish after each pass, whose times are appended.
  void frame(std::vector<uint8_t>& rgba, std::vector<PassTime>* passes = nullptr);

  // Untimed: the linear, unmapped image (RGBA32F target), for the error.
  Image linear_frame();

  // Untimed: per pixel the visible global triangle (-1: background) and the
  // visible point in world space (--reference: the discontinuity data).
  void visibility(std::vector<int32_t>& triangle, std::vector<glm::vec3>& position);

  // The lights with shadows, in scene order, and what the frames cost them.
  const std::vector<int>& shadowed_lights() const { return shadowed_lights_; }
  // CPU time building and uploading every shadowed light's volume in the last frame.
  double last_volume_ms() const { return last_volume_ms_; }
  // Transparent scenes: the depth-peeling passes of the last frame.
  int last_peels() const { return last_peels_; }
  const ShadowCasters* casters() const { return casters_.get(); }
  const std::vector<ShadowVolume>& volumes() const { return volumes_; }
  // Untimed: the stencil count of shadowed light k (an index into
  // shadowed_lights()) per pixel, row 0 the top row; 0 = lit.
  std::vector<uint8_t> stencil_counts(size_t k);
  // Untimed: the fragments light k's volume rasterizes (its fill, depth test off).
  uint64_t volume_fragments(size_t k);

 private:
  struct Program {
    GlProgram program;
    GLint Od, Os, ka, kd, ks, n, two_sided, first_triangle;
  };
  Program& program_for(const SurfaceVariant& v);  // built on first use
  Program make_program(const std::vector<StageSource>& stages, const std::string& what);
  // Which draws a pass issues: all, the opaque ones (screen door included), or the layer-making ones.
  enum class DrawFilter { All, Opaque, Layers };
  void draw_surfaces(bool ldr, Program* only = nullptr, LightPass pass = LightPass::All, int light = -1,
                     DrawFilter filter = DrawFilter::All, bool first_peel = false);
  // The transparent frame (gl_transparency.h) into linear_target_.
  void transparent_linear(std::vector<PassTime>* passes, Clock::time_point& t);
  static void bind_detail(GLuint program, const DrawDetail& d);
  // The shadowed frame's passes into shadow_target_ (the linear image).
  void base_pass();
  void build_volume(size_t k);  // CPU: shadow_volumes.h, then the upload
  void stencil_pass(size_t k);
  void light_pass(size_t k);
  void shadowed_linear(std::vector<PassTime>* passes, Clock::time_point& t);
  void map_encode_pass(std::vector<PassTime>* passes, Clock::time_point& t);
  void make_linear_target();
  void read_rgba8(GLuint framebuffer, std::vector<uint8_t>& rgba);

  const Scene& scene_;
  GlScene gl_scene_;
  int width_, height_;
  bool scale_image_;
  std::array<float, 4> background_linear_{}, background_ldr_{};
  std::map<SurfaceVariant, Program> programs_;
  GlProgram image_max_, map_encode_;
  GlRenderbuffer depth_, colour8_;
  GlTexture linear_;
  GlFramebuffer ldr_target_, linear_target_;
  GlBuffer peak_;
  GlVertexArray empty_vao_;  // the full-screen pass has no vertex data; core GL still wants a VAO

  // Scenes with layer-making materials only (SPEC §8): depth peeling.
  bool layers_ = false;
  std::unique_ptr<PeelTargets> peel_;
  GlProgram layer_composite_, layer_final_;
  GLuint peel_query_ = 0;
  int last_peels_ = 0;  // peels the last frame drew (the last one may have found nothing)

  // Shadowed lights only.
  std::vector<int> shadowed_lights_;
  std::unique_ptr<ShadowCasters> casters_;
  std::vector<ShadowVolume> volumes_;  // one per shadowed light, storage kept frame to frame
  GlRenderbuffer depth_stencil_;
  GlFramebuffer shadow_target_;        // linear_ + depth_stencil_
  GlProgram volume_program_;
  GlProgram volume_program_geom_;      // near caps of Gouraud "screen" objects (w = 1 only: no uniforms needed)
  GLint volume_light_ = -1, volume_directional_ = -1, volume_reach_ = -1;
  GlBuffer volume_vertices_;           // static: the welded casting vertices, w = 1 then w = 0
  struct VolumeBuffer {
    GlBuffer indices;                  // per frame: ShadowVolume::indices
    GlVertexArray vao;
    size_t capacity = 0;               // indices the buffer holds
  };
  std::vector<VolumeBuffer> volume_buffers_;  // one per shadowed light: no light's upload waits for another's draw
  double last_volume_ms_ = 0;
};

}  // namespace clshade::peer
