#include "egl_context.h"

#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>

#include "base/errors.h"

namespace clshade::peer {

namespace {

[[noreturn]] void fail(const char* call) {
  throw RenderError(fmt::format("{} failed (EGL error 0x{:04x}); the peer needs Mesa's EGL with "
                                "EGL_MESA_platform_surfaceless and OpenGL 4.5 (libegl-mesa0, libgl1-mesa-dri)",
                                call, unsigned(eglGetError())));
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

EglContext::EglContext() {
  try {
    open();
  } catch (...) {
    close();  // what was opened before the failure
    throw;
  }
}

void EglContext::open() {
  setenv("LIBGL_ALWAYS_SOFTWARE", "1", /*overwrite=*/0);  // llvmpipe, even where a GPU driver exists
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
    throw RenderError("EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display_ == EGL_NO_DISPLAY) fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display_, &major, &minor)) fail("eglInitialize");
  const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context") || !has_extension(extensions, "EGL_KHR_no_config_context"))
    throw RenderError("EGL lacks EGL_KHR_surfaceless_context or EGL_KHR_no_config_context");
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext (OpenGL 4.5 core)");
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) fail("eglMakeCurrent");
}

EglContext::~EglContext() { close(); }

void EglContext::close() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  eglTerminate(display_);
  display_ = EGL_NO_DISPLAY;
  context_ = EGL_NO_CONTEXT;
}

std::string EglContext::renderer() const { return gl_string(GL_RENDERER); }
std::string EglContext::gl_version() const { return gl_string(GL_VERSION); }
std::string EglContext::glsl_version() const { return gl_string(GL_SHADING_LANGUAGE_VERSION); }

}  // namespace clshade::peer
