#include "gl_transparency.h"

#include <fmt/format.h>
#include <vector>

#include "base/errors.h"

namespace clshade::peer {

namespace {

GlTexture texture(GLenum format, int w, int h) {
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  GlTexture t(id);
  glTextureStorage2D(id, 1, format, w, h);
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

GlFramebuffer framebuffer(const std::vector<GLuint>& colours, GLuint depth, const char* what) {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  GlFramebuffer fb(id);
  std::vector<GLenum> buffers;
  for (size_t k = 0; k < colours.size(); ++k) {
    glNamedFramebufferTexture(id, GLenum(GL_COLOR_ATTACHMENT0 + k), colours[k], 0);
    buffers.push_back(GLenum(GL_COLOR_ATTACHMENT0 + k));
  }
  if (depth) glNamedFramebufferTexture(id, GL_DEPTH_ATTACHMENT, depth, 0);
  glNamedFramebufferDrawBuffers(id, GLsizei(buffers.size()), buffers.data());
  const GLenum status = glCheckNamedFramebufferStatus(id, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(fmt::format("the {} framebuffer is incomplete (0x{:04x})", what, unsigned(status)));
  return fb;
}

}  // namespace

PeelTargets::PeelTargets(int w, int h)
    : opaque_colour(texture(GL_RGBA32F, w, h)),
      opaque_depth(texture(GL_DEPTH_COMPONENT32F, w, h)),
      layer(texture(GL_RGBA32F, w, h)),
      layer_transmittance(texture(GL_RGBA32F, w, h)),
      peel_depth{texture(GL_DEPTH_COMPONENT32F, w, h), texture(GL_DEPTH_COMPONENT32F, w, h)},
      C{texture(GL_RGBA32F, w, h), texture(GL_RGBA32F, w, h)},
      T{texture(GL_RGBA32F, w, h), texture(GL_RGBA32F, w, h)} {
  opaque = framebuffer({opaque_colour.get()}, opaque_depth.get(), "opaque");
  for (int k = 0; k < 2; ++k) {
    peel[k] = framebuffer({layer.get(), layer_transmittance.get()}, peel_depth[k].get(), "peel");
    accumulate[k] = framebuffer({C[k].get(), T[k].get()}, 0, "accumulation");
  }
  check_gl("making the depth-peeling targets");
}

}  // namespace clshade::peer
