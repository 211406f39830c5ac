#include "gl_program.h"

#include <fmt/format.h>

#include "base/errors.h"

namespace clshade::peer {

void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void delete_program(GLuint id) { glDeleteProgram(id); }
void delete_sampler(GLuint id) { glDeleteSamplers(1, &id); }

namespace {

const char* stage_name(GLenum stage) {
  switch (stage) {
    case GL_VERTEX_SHADER: return "vertex";
    case GL_GEOMETRY_SHADER: return "geometry";
    case GL_FRAGMENT_SHADER: return "fragment";
    case GL_COMPUTE_SHADER: return "compute";
    default: return "shader";
  }
}


std::string legend(const StageSource& s) {
  std::string out;
  for (size_t i = 0; i < s.names.size(); ++i) out += fmt::format("{}{} = {}", i ? ", " : "", i, s.names[i]);
  return out;
}

}  // namespace

GlProgram build_program(const std::vector<StageSource>& stages, const std::string& what) {
  GlProgram program(glCreateProgram());
  std::vector<GLuint> shaders;
  auto cleanup = [&] {
    for (GLuint s : shaders) glDeleteShader(s);
  };
  for (const StageSource& s : stages) {
    const GLuint shader = glCreateShader(s.stage);
    shaders.push_back(shader);
    std::vector<const char*> text;
    for (const auto& p : s.pieces) text.push_back(p.c_str());
    glShaderSource(shader, GLsizei(text.size()), text.data(), nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      GLint length = 0;
      glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
      std::string log(size_t(std::max(length, 1)), '\0');
      glGetShaderInfoLog(shader, length, nullptr, log.data());
      cleanup();
      throw RenderError(fmt::format("{}: the {} shader does not compile (sources: {}):\n{}", what,
                                    stage_name(s.stage), legend(s), log.c_str()));
    }
    glAttachShader(program.get(), shader);
  }
  glLinkProgram(program.get());
  cleanup();  // flagged for deletion; they go with the program
  GLint ok = 0;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetProgramiv(program.get(), GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program.get(), length, nullptr, log.data());
    throw RenderError(fmt::format("{}: the program does not link:\n{}", what, log.c_str()));
  }
  return program;
}

void check_gl(const std::string& what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw RenderError(fmt::format("OpenGL error 0x{:04x} while {}", unsigned(e), what));
}

}  // namespace clshade::peer
