// GL objects the peer owns (RAII), shader programs built from sources with
// their logs on failure, and GL error checks that name what was being done.
#pragma once
#include <GL/glcorearb.h>
#include <string>
#include <utility>
#include <vector>

namespace clshade::peer {

// A GL name with its deleter; movable, not copyable.
template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id) {}
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  ~GlName() { reset(); }
  GLuint get() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_texture(GLuint id);
void delete_renderbuffer(GLuint id);
void delete_framebuffer(GLuint id);
void delete_program(GLuint id);
void delete_sampler(GLuint id);
using GlBuffer = GlName<delete_buffer>;
using GlVertexArray = GlName<delete_vertex_array>;
using GlTexture = GlName<delete_texture>;
using GlRenderbuffer = GlName<delete_renderbuffer>;
using GlFramebuffer = GlName<delete_framebuffer>;
using GlProgram = GlName<delete_program>;
using GlSampler = GlName<delete_sampler>;

// One stage's source: the pieces in order (shader_source.h), and for error
// logs the name of each piece (GLSL's #line numbers pieces 0, 1, ...).
struct StageSource {
  GLenum stage;
  std::vector<std::string> pieces;
  std::vector<std::string> names;
};

// Compiles and links; throws RenderError with the compiler's log.
GlProgram build_program(const std::vector<StageSource>& stages, const std::string& what);

// Throws RenderError when glGetError reports something.
void check_gl(const std::string& what);

}  // namespace clshade::peer
