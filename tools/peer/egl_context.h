// A headless OpenGL 4.5 core context on Mesa through EGL's surfaceless
// platform (EGL_MESA_platform_surfaceless): no window, no pbuffer, no X;
// everything is drawn into framebuffer objects. Software rendering (llvmpipe)
// is asked for with LIBGL_ALWAYS_SOFTWARE unless the caller set it.
#pragma once
#include <EGL/egl.h>
#include <string>

namespace clshade::peer {

class EglContext {
 public:
  EglContext();  // throws RenderError naming the EGL call and error code
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  std::string renderer() const;      // GL_RENDERER
  std::string gl_version() const;    // GL_VERSION
  std::string glsl_version() const;  // GL_SHADING_LANGUAGE_VERSION

 private:
  void open();
  void close();
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace clshade::peer
