// The peer's frames. A frame is what an application pays per frame once its
// static geometry is uploaded and its programs built: the uniform blocks,
// clear, one draw per object, for scale_image the image maximum (a compute
// shader) and the mapping pass, glReadPixels of the final RGBA8 image into
// host memory, glFinish. No other synchronisation, unless per-pass times are
// asked for (a separate diagnostics frame with glFinish after each pass).
#pragma once
#include <cstdint>
#include <map>
#include <vector>

#include <glm/glm.hpp>

#include "backend/frame.h"
#include "geometry/scene_geometry.h"
#include "gl_program.h"
#include "gl_scene.h"
#include "image/image.h"
#include "scene/scene.h"
#include "shader_source.h"

namespace clshade::peer {

class GlRenderer {
 public:
  // Set-up: uploads, the frame's programs, render targets. Throws RenderError.
  GlRenderer(const Scene& scene, const SceneGeometry& geometry);

  // One frame; rgba gets W·H·4 bytes, row 0 the top row. With `passes`, a
  // diagnostics frame: glFinish after each pass, whose times are appended.
  void frame(std::vector<uint8_t>& rgba, std::vector<PassTime>* passes = nullptr);

  // Untimed: the linear, unmapped image (RGBA32F target), for the error.
  Image linear_frame();

  // Untimed: per pixel the visible global triangle (-1: background) and the
  // visible point in world space (--reference: the discontinuity data).
  void visibility(std::vector<int32_t>& triangle, std::vector<glm::vec3>& position);

 private:
  struct Program {
    GlProgram program;
    GLint Od, Os, ka, kd, ks, n, two_sided, first_triangle;
  };
  Program& program_for(const SurfaceVariant& v);  // built on first use
  Program make_program(const std::vector<StageSource>& stages, const std::string& what);
  void draw_surfaces(bool ldr, Program* only = nullptr);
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
};

}  // namespace clshade::peer
