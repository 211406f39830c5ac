#include "gl_renderer.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "base/errors.h"
#include "base/timing.h"

namespace clshade::peer {

namespace {


GlRenderbuffer make_renderbuffer(GLenum format, int w, int h) {
  GLuint id = 0;
  glCreateRenderbuffers(1, &id);
  glNamedRenderbufferStorage(id, format, w, h);
  return GlRenderbuffer(id);
}

GlFramebuffer make_framebuffer(const std::vector<std::pair<GLenum, GLuint>>& colour_renderbuffers,
                               GLuint colour_texture, GLuint depth, const char* what,
                               GLenum depth_attachment = GL_DEPTH_ATTACHMENT) {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  GlFramebuffer fb(id);
  std::vector<GLenum> draw_buffers;
  if (colour_texture) {
    glNamedFramebufferTexture(id, GL_COLOR_ATTACHMENT0, colour_texture, 0);
    draw_buffers.push_back(GL_COLOR_ATTACHMENT0);
  }
  for (const auto& [attachment, rb] : colour_renderbuffers) {
    glNamedFramebufferRenderbuffer(id, attachment, GL_RENDERBUFFER, rb);
    draw_buffers.push_back(attachment);
  }
  glNamedFramebufferRenderbuffer(id, depth_attachment, GL_RENDERBUFFER, depth);
  glNamedFramebufferDrawBuffers(id, GLsizei(draw_buffers.size()), draw_buffers.data());
  glNamedFramebufferReadBuffer(id, GL_COLOR_ATTACHMENT0);
  const GLenum status = glCheckNamedFramebufferStatus(id, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError(fmt::format("the {} framebuffer is incomplete (0x{:04x})", what, unsigned(status)));
  return fb;
}

// The SPEC §2 mapping and encoding of one colour on the host, as the 8-bit
// clear value (the background is mapped like any pixel).
std::array<float, 4> mapped_background(const Scene& scene) {
  Image one(1, 1);
  for (int c = 0; c < 3; ++c) one.rgb[c] = float(scene.image.background[c]);
  const std::vector<uint8_t> b = encode_8bit(apply_mapping(one, scene.image.mapping), scene.image.encoding);
  return {b[0] / 255.0f, b[1] / 255.0f, b[2] / 255.0f, 1.0f};
}

void add_pass(std::vector<PassTime>* passes, const std::string& name, Clock::time_point& t) {
  if (!passes) return;
  glFinish();
  passes->push_back({name, ms_since(t)});
  t = Clock::now();
}

}  // namespace

GlRenderer::GlRenderer(const Scene& scene, const SceneGeometry& geometry, bool closed_volumes)
    : scene_(scene),
      gl_scene_(scene, geometry),
      width_(scene.image.width),
      height_(scene.image.height),
      scale_image_(scene.image.mapping == Mapping::ScaleImage) {
  GLint max_size = 0, max_viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
  const int limit = std::min({max_size, max_viewport[0], max_viewport[1]});
  if (width_ > limit || height_ > limit)
    throw RenderError(fmt::format("{}x{} exceeds this OpenGL's largest render target ({} pixels a side)", width_,
                                  height_, limit));
  for (int c = 0; c < 3; ++c) background_linear_[c] = float(scene.image.background[c]);
  background_ldr_ = mapped_background(scene);

  depth_ = make_renderbuffer(GL_DEPTH_COMPONENT32F, width_, height_);
  colour8_ = make_renderbuffer(GL_RGBA8, width_, height_);
  ldr_target_ = make_framebuffer({{GL_COLOR_ATTACHMENT0, colour8_.get()}}, 0, depth_.get(), "8-bit");
  GLuint vao = 0;
  glCreateVertexArrays(1, &vao);
  empty_vao_ = GlVertexArray(vao);

  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].shadows) shadowed_lights_.push_back(int(i));
  const bool shadowed = !shadowed_lights_.empty();
  layers_ = has_layers(scene);
  for (size_t o = 0; o < scene.objects.size(); ++o)  // a GL program would draw them as decals; not done here
    if (!scene.objects[o].details.empty())
      throw InputError(scene.path, "/objects/" + std::to_string(o) + "/details",
                       "the llvmpipe peer draws no detail polygons (SPEC §6)");
  if (layers_ && shadowed)
    throw InputError(scene.path, "", "the llvmpipe peer draws no shadows on transparent layers (SPEC §7, §8)");

  // The frame's programs: 8-bit output, or linear + the scale_image passes;
  // with shadows, linear passes per light + the mapping pass.
  if (!shadowed)  // a transparent frame is linear until map_encode
    for (const Draw& d : gl_scene_.draws())
      program_for(variant_of(scene, scene.objects[d.object], !scale_image_ && !layers_, d.detail.texture_axes,
                             d.detail.bump_axis));
  if (layers_) {
    peel_ = std::make_unique<PeelTargets>(width_, height_);
    layer_composite_ = build_program(layer_composite_program(scene, false), "layer_composite.frag");
    layer_final_ = build_program(layer_composite_program(scene, true), "layer_composite.frag (final)");
    glGenQueries(1, &peel_query_);
  }
  if (scale_image_ || shadowed || layers_) {
    make_linear_target();
    image_max_ = build_program(image_max_program(scene), "image_max.comp");
    map_encode_ = build_program(map_encode_program(scene), "map_encode.frag");
    GLuint id = 0;
    glCreateBuffers(1, &id);
    peak_ = GlBuffer(id);
    glNamedBufferStorage(id, sizeof(uint32_t), nullptr, GL_DYNAMIC_STORAGE_BIT);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, id);
    const uint32_t zero = 0;  // without scale_image the mapping ignores it
    glClearNamedBufferData(id, GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  }
  if (shadowed) {
    for (const Draw& d : gl_scene_.draws()) {
      SurfaceVariant v = variant_of(scene, scene.objects[d.object], false, d.detail.texture_axes, d.detail.bump_axis);
      v.pass = LightPass::Unshadowed;
      program_for(v);
      v.pass = LightPass::OneLight;
      for (int l : shadowed_lights_) {
        v.light = l;
        program_for(v);
      }
    }
    casters_ = std::make_unique<ShadowCasters>(scene, geometry, closed_volumes);
    volumes_.resize(shadowed_lights_.size());
    volume_buffers_.resize(shadowed_lights_.size());
    volume_program_ = build_program(shadow_volume_program(scene), "shadow_volume.vert");
    if (casters_->any_geometry_stage())
      volume_program_geom_ = build_program(shadow_volume_program(scene, true), "shadow_volume.geom");
    volume_light_ = glGetUniformLocation(volume_program_.get(), "u_light");
    volume_directional_ = glGetUniformLocation(volume_program_.get(), "u_directional");
    volume_reach_ = glGetUniformLocation(volume_program_.get(), "u_reach");
    std::vector<glm::vec4> twice;  // static: (p, 1) then (p, 0), extruded by the vertex shader
    for (float w : {1.0f, 0.0f})
      for (const glm::vec3& p : casters_->positions()) twice.emplace_back(p, w);
    GLuint id = 0;
    glCreateBuffers(1, &id);
    volume_vertices_ = GlBuffer(id);
    glNamedBufferStorage(id, GLsizeiptr(std::max<size_t>(twice.size(), 1) * sizeof(glm::vec4)), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    if (!twice.empty()) glNamedBufferSubData(id, 0, GLsizeiptr(twice.size() * sizeof(glm::vec4)), twice.data());
    depth_stencil_ = make_renderbuffer(GL_DEPTH32F_STENCIL8, width_, height_);
    shadow_target_ = make_framebuffer({}, linear_.get(), depth_stencil_.get(), "shadow", GL_DEPTH_STENCIL_ATTACHMENT);
  }

  glViewport(0, 0, width_, height_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);  // SPEC §1: nearer wins; an exact tie keeps the earlier (lower) object and face
  glFrontFace(GL_CW);    // clip y is negated (gl_scene.cpp)
  glCullFace(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  check_gl("setting up the render targets and programs");
}

GlRenderer::~GlRenderer() {
  if (peel_query_) glDeleteQueries(1, &peel_query_);
}

GlRenderer::Program GlRenderer::make_program(const std::vector<StageSource>& stages, const std::string& what) {
  Program p{build_program(stages, what), 0, 0, 0, 0, 0, 0, 0, 0};
  const GLuint id = p.program.get();
  p.Od = glGetUniformLocation(id, "u_Od");
  p.Os = glGetUniformLocation(id, "u_Os");
  p.ka = glGetUniformLocation(id, "u_ka");
  p.kd = glGetUniformLocation(id, "u_kd");
  p.ks = glGetUniformLocation(id, "u_ks");
  p.n = glGetUniformLocation(id, "u_n");
  p.two_sided = glGetUniformLocation(id, "u_two_sided");
  p.first_triangle = glGetUniformLocation(id, "u_first_triangle");
  return p;
}

GlRenderer::Program& GlRenderer::program_for(const SurfaceVariant& v) {
  auto it = programs_.find(v);
  if (it != programs_.end()) return it->second;
  const char* shading[] = {"flat", "gouraud", "phong"};
  const char* specular[] = {"no specular", "phong specular", "blinn specular"};
  const std::string pass = v.pass == LightPass::All          ? ""
                           : v.pass == LightPass::Unshadowed ? ", unshadowed lights"
                                                             : fmt::format(", light {} alone", v.light);
  const std::string what = fmt::format("surface program ({}, {}{}, {}{})", shading[int(v.shading)],
                                       specular[int(v.specular)], v.screen ? ", screen interpolation" : "",
                                       v.ldr ? "8-bit" : "linear", pass);
  return programs_.emplace(v, make_program(peer::surface_program(scene_, v), what)).first->second;
}

void GlRenderer::make_linear_target() {
  if (linear_target_.get()) return;
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  linear_ = GlTexture(id);
  glTextureStorage2D(id, 1, GL_RGBA32F, width_, height_);
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // one level: complete without mipmaps
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  linear_target_ = make_framebuffer({}, id, depth_.get(), "linear");
}

// The uniforms and texture units of shaders/surface_detail.glsl for one draw.
void GlRenderer::bind_detail(GLuint program, const DrawDetail& d) {
  auto at = [&](const char* name) { return glGetUniformLocation(program, name); };
  glUniformMatrix4fv(at("u_world_to_object"), 1, GL_FALSE, d.world_to_object.data());
  glUniformMatrix3fv(at("u_normal_to_object"), 1, GL_FALSE, d.normal_to_object.data());
  glUniformMatrix3fv(at("u_normal_to_world"), 1, GL_FALSE, d.normal_to_world.data());
  glUniform3fv(at("u_box_lo"), 1, d.box_lo.data());
  glUniform3fv(at("u_box_hi"), 1, d.box_hi.data());
  GLuint unit = 0;
  auto bind = [&](const DetailTexture& t) {
    glBindTextureUnit(unit, t.texture);
    glBindSampler(unit, t.sampler);
    glUniform1i(at(t.uniform.c_str()), GLint(unit));
    glUniform4fv(at((t.uniform + "_xf").c_str()), 1, t.xf.data());
    ++unit;
  };
  for (const DetailTexture& t : d.textures) bind(t);
  if (d.bump) {
    bind(d.bump_map);
    glUniform2fv(at("u_bump_size"), 1, d.bump_size.data());
    glUniform1f(at("u_bump_scale"), d.bump_scale);
  }
  if (d.solid) {
    glUniform3fv(at("u_solid_c0"), 1, d.solid_c0.data());
    glUniform3fv(at("u_solid_c1"), 1, d.solid_c1.data());
    glUniform1f(at("u_solid_f"), d.solid_f);
    glUniform1f(at("u_solid_a"), d.solid_a);
  }
}

void GlRenderer::draw_surfaces(bool ldr, Program* only, LightPass pass, int light, DrawFilter filter,
                               bool first_peel) {
  for (const Draw& d : gl_scene_.draws()) {
    if ((filter == DrawFilter::Opaque && d.transparency == 2) || (filter == DrawFilter::Layers && d.transparency != 2))
      continue;
    SurfaceVariant v = variant_of(scene_, scene_.objects[d.object], ldr, d.detail.texture_axes, d.detail.bump_axis);
    v.pass = pass;
    v.light = light;
    Program& p = only ? *only : program_for(v);
    glUseProgram(p.program.get());
    glUniform3fv(p.Od, 1, d.Od.data());
    glUniform3fv(p.Os, 1, d.Os.data());
    glUniform1f(p.ka, d.ka);
    glUniform1f(p.kd, d.kd);
    glUniform1f(p.ks, d.ks);
    glUniform1f(p.n, d.n);
    glUniform1i(p.two_sided, d.cull ? 0 : 1);
    glUniform1i(p.first_triangle, GLint(d.first_triangle));
    if (!v.detail.empty()) bind_detail(p.program.get(), d.detail);
    if (v.transparency != 0 && !only) {
      const GLuint id = p.program.get();
      glUniform1f(glGetUniformLocation(id, "u_kt"), d.kt);
      if (v.transparency == 2) {
        glUniform3fv(glGetUniformLocation(id, "u_Ot"), 1, d.Ot.data());
        glUniform1i(glGetUniformLocation(id, "u_filtered"), d.filtered ? 1 : 0);
        glUniform1i(glGetUniformLocation(id, "u_first_peel"), first_peel ? 1 : 0);
      }
    }
    gl_scene_.draw(d);
  }
}

void GlRenderer::read_rgba8(GLuint framebuffer, std::vector<uint8_t>& rgba) {
  rgba.resize(size_t(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
}

void GlRenderer::base_pass() {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_target_.get());
  glClearColor(background_linear_[0], background_linear_[1], background_linear_[2], 1.0f);
  glClearStencil(0);
  glStencilMask(0xff);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  draw_surfaces(false, nullptr, LightPass::Unshadowed);
}

// Shadowed light k's volume on the CPU (shadow_volumes.h), then its index
// list uploaded: the part of the frame timed as shadow_volumes_ms.
void GlRenderer::build_volume(size_t k) {
  const auto t0 = Clock::now();
  ShadowVolume& vol = volumes_[k];
  casters_->build(scene_.lights[size_t(shadowed_lights_[k])], vol);
  VolumeBuffer& vb = volume_buffers_[k];
  if (vol.indices.size() > vb.capacity) {  // grows, then is reused frame to frame
    vb.capacity = std::max<size_t>(vol.indices.size() + vol.indices.size() / 4, 3);
    GLuint id = 0;
    glCreateBuffers(1, &id);
    vb.indices = GlBuffer(id);
    glNamedBufferStorage(id, GLsizeiptr(vb.capacity * sizeof(uint32_t)), nullptr, GL_DYNAMIC_STORAGE_BIT);
    GLuint vao = 0;
    glCreateVertexArrays(1, &vao);
    vb.vao = GlVertexArray(vao);
    glVertexArrayVertexBuffer(vao, 0, volume_vertices_.get(), 0, sizeof(glm::vec4));
    glEnableVertexArrayAttrib(vao, 0);
    glVertexArrayAttribFormat(vao, 0, 4, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao, 0, 0);
    glVertexArrayElementBuffer(vao, id);
  }
  if (!vol.indices.empty())
    glNamedBufferSubData(vb.indices.get(), 0, GLsizeiptr(vol.indices.size() * sizeof(uint32_t)), vol.indices.data());
  last_volume_ms_ += ms_since(t0);
}

void GlRenderer::stencil_pass(size_t k) {
  const ShadowVolume& vol = volumes_[k];
  const VolumeBuffer& vb = volume_buffers_[k];
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_target_.get());
  if (k > 0) glClear(GL_STENCIL_BUFFER_BIT);  // the base pass cleared it for the first light
  if (!vb.vao.get()) return;                  // nothing casts: the light is everywhere unblocked
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, 0, 0xff);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_CLAMP);  // the far plane at infinity: vertices at w = 0 land on depth 1, unclipped
  const Light& light = scene_.lights[size_t(shadowed_lights_[k])];
  const bool directional = light.type == LightType::Directional;
  const glm::vec3 at(directional ? glm::normalize(light.direction) : light.position);
  glUseProgram(volume_program_.get());
  glUniform3fv(volume_light_, 1, &at.x);
  glUniform1i(volume_directional_, directional ? 1 : 0);
  glUniform1f(volume_reach_, casters_->orthographic_reach(light));
  glBindVertexArray(vb.vao.get());
  // z-fail: faces behind the visible point (depth test fails), +1 back-facing,
  // -1 front-facing. z-pass ("shadow_method": "zpass", the chapter's; wrong
  // where the eye is inside a volume): faces in front, +1 front-facing, -1
  // back-facing. Flipped caps keep their own winding, the opposite of their
  // orientation, so their signs are swapped.
  const bool zpass = scene_.lights[size_t(shadowed_lights_[k])].shadow_method == ShadowMethod::ZPass;
  auto count = [zpass](bool swapped) {
    GLenum front = zpass ? GL_INCR_WRAP : GL_DECR_WRAP, back = zpass ? GL_DECR_WRAP : GL_INCR_WRAP;
    if (swapped) std::swap(front, back);
    glStencilOpSeparate(GL_FRONT, GL_KEEP, zpass ? GL_KEEP : front, zpass ? front : GL_KEEP);
    glStencilOpSeparate(GL_BACK, GL_KEEP, zpass ? GL_KEEP : back, zpass ? back : GL_KEEP);
  };
  auto draw = [](size_t first, size_t count) {
    if (count)
      glDrawElements(GL_TRIANGLES, GLsizei(count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(first * sizeof(uint32_t)));
  };
  const size_t facing = 3 * (vol.facing_caps - vol.facing_caps_geom),
               flipped = 3 * (vol.flipped_caps - vol.flipped_caps_geom), facing_geom = 3 * vol.facing_caps_geom,
               flipped_geom = 3 * vol.flipped_caps_geom, caps = facing + flipped + facing_geom + flipped_geom;
  // Near caps, each batch twice. Seen from the light's side (oriented
  // front-facing), a cap tied in depth with the visible point is its own
  // triangle: it counts as crossed in z-fail, not in z-pass (depth test
  // "less"). Seen from the other side, the eye sees the point's unlit side
  // and SPEC §7 discounts the point's own volume too: "less or equal" counts
  // the tie the other way. Flipped caps are drawn in their own winding, so
  // their oriented front is GL's back.
  auto near_caps = [&](size_t first, size_t n, bool flipped) {
    if (!n) return;
    count(flipped);
    glEnable(GL_CULL_FACE);
    glCullFace(flipped ? GL_FRONT : GL_BACK);
    draw(first, n);
    glCullFace(flipped ? GL_BACK : GL_FRONT);
    glDepthFunc(GL_LEQUAL);
    draw(first, n);
    glDepthFunc(GL_LESS);
    glCullFace(GL_BACK);
    glDisable(GL_CULL_FACE);
  };
  near_caps(0, facing, false);
  near_caps(facing, flipped, true);
  if (facing_geom + flipped_geom) {
    glUseProgram(volume_program_geom_.get());
    near_caps(facing + flipped, facing_geom, false);
    near_caps(facing + flipped + facing_geom, flipped_geom, true);
    glUseProgram(volume_program_.get());
  }
  count(false);
  draw(caps, 3 * vol.sides_and_far_caps);
  glDisable(GL_DEPTH_CLAMP);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glDisable(GL_STENCIL_TEST);
}

// Light k added where its count is 0, on the visible surfaces only.
void GlRenderer::light_pass(size_t k) {
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  glDepthFunc(GL_EQUAL);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE);
  draw_surfaces(false, nullptr, LightPass::OneLight, shadowed_lights_[k]);
  glDisable(GL_BLEND);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_STENCIL_TEST);
}

void GlRenderer::shadowed_linear(std::vector<PassTime>* passes, Clock::time_point& t) {
  last_volume_ms_ = 0;
  base_pass();
  add_pass(passes, "base", t);
  for (size_t k = 0; k < shadowed_lights_.size(); ++k) {
    const int l = shadowed_lights_[k];
    build_volume(k);
    add_pass(passes, fmt::format("shadow_volumes_light{}", l), t);
    stencil_pass(k);
    add_pass(passes, fmt::format("stencil_light{}", l), t);
    light_pass(k);
    add_pass(passes, fmt::format("lit_light{}", l), t);
  }
}

std::vector<uint8_t> GlRenderer::stencil_counts(size_t k) {
  gl_scene_.upload_uniforms();
  base_pass();
  build_volume(k);
  stencil_pass(k);
  std::vector<uint8_t> counts(size_t(width_) * height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, shadow_target_.get());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, counts.data());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  check_gl("reading the stencil counts");
  return counts;
}

uint64_t GlRenderer::volume_fragments(size_t k) {
  gl_scene_.upload_uniforms();
  build_volume(k);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, shadow_target_.get());
  GLuint q = 0;
  glGenQueries(1, &q);
  glDisable(GL_DEPTH_TEST);  // every fragment the volume rasterizes, whatever the depth
  glStencilMask(0);
  glBeginQuery(GL_SAMPLES_PASSED, q);
  stencil_pass(k);
  glEndQuery(GL_SAMPLES_PASSED);
  GLuint64 n = 0;
  glGetQueryObjectui64v(q, GL_QUERY_RESULT, &n);
  glDeleteQueries(1, &q);
  glStencilMask(0xff);
  glEnable(GL_DEPTH_TEST);
  check_gl("counting the volume's fragments");
  return n;
}

// Depth peeling (gl_transparency.h): the opaque pass, then one peel and one
// accumulation per layer until max_layers or a peel that draws nothing,
// then the opaque colour behind everything, into linear_target_.
void GlRenderer::transparent_linear(std::vector<PassTime>* passes, Clock::time_point& t) {
  PeelTargets& pt = *peel_;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, pt.opaque.get());
  glClearColor(background_linear_[0], background_linear_[1], background_linear_[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  draw_surfaces(false, nullptr, LightPass::All, -1, DrawFilter::Opaque);
  add_pass(passes, "opaque", t);
  const float zero[4] = {0, 0, 0, 0}, one[4] = {1, 1, 1, 1};
  glClearNamedFramebufferfv(pt.accumulate[0].get(), GL_COLOR, 0, zero);
  glClearNamedFramebufferfv(pt.accumulate[0].get(), GL_COLOR, 1, one);
  int current = 0;
  last_peels_ = 0;
  for (int k = 0; k < scene_.image.max_layers; ++k) {
    const int target = k % 2;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, pt.peel[target].get());
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, one);
    glClear(GL_DEPTH_BUFFER_BIT);
    glBindTextureUnit(6, pt.opaque_depth.get());
    glBindTextureUnit(7, pt.peel_depth[1 - target].get());
    glBeginQuery(GL_ANY_SAMPLES_PASSED, peel_query_);
    draw_surfaces(false, nullptr, LightPass::All, -1, DrawFilter::Layers, k == 0);
    glEndQuery(GL_ANY_SAMPLES_PASSED);
    ++last_peels_;
    GLuint any = 0;
    glGetQueryObjectuiv(peel_query_, GL_QUERY_RESULT, &any);  // waits for the peel: the price of stopping early
    add_pass(passes, fmt::format("peel{}", k), t);
    if (!any) break;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, pt.accumulate[1 - current].get());
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(layer_composite_.get());
    glBindTextureUnit(0, pt.C[current].get());
    glBindTextureUnit(1, pt.T[current].get());
    glBindTextureUnit(2, pt.layer.get());
    glBindTextureUnit(3, pt.layer_transmittance.get());
    glBindVertexArray(empty_vao_.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glEnable(GL_DEPTH_TEST);
    current = 1 - current;
    add_pass(passes, fmt::format("accumulate{}", k), t);
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, linear_target_.get());
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glUseProgram(layer_final_.get());
  glBindTextureUnit(0, pt.C[current].get());
  glBindTextureUnit(1, pt.T[current].get());
  glBindTextureUnit(2, pt.opaque_colour.get());
  glBindVertexArray(empty_vao_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  add_pass(passes, "composite", t);
}

void GlRenderer::map_encode_pass(std::vector<PassTime>* passes, Clock::time_point& t) {
  if (scale_image_) {
    const uint32_t zero = 0;
    glClearNamedBufferData(peak_.get(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
    glUseProgram(image_max_.get());
    glBindTextureUnit(0, linear_.get());
    glDispatchCompute(GLuint((width_ + 63) / 64), GLuint((height_ + 63) / 64), 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    add_pass(passes, "image_max", t);
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, ldr_target_.get());
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glUseProgram(map_encode_.get());
  glBindTextureUnit(0, linear_.get());
  glBindVertexArray(empty_vao_.get());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_DEPTH_TEST);
  add_pass(passes, "map_encode", t);
}

void GlRenderer::frame(std::vector<uint8_t>& rgba, std::vector<PassTime>* passes) {
  auto t = Clock::now();
  if (layers_) {
    gl_scene_.upload_uniforms();
    transparent_linear(passes, t);
    map_encode_pass(passes, t);
    read_rgba8(ldr_target_.get(), rgba);
    glFinish();
    add_pass(passes, "readback", t);
    check_gl("rendering a transparent frame");
    return;
  }
  if (!shadowed_lights_.empty()) {
    gl_scene_.upload_uniforms();
    shadowed_linear(passes, t);
    map_encode_pass(passes, t);
    read_rgba8(ldr_target_.get(), rgba);
    glFinish();
    add_pass(passes, "readback", t);
    check_gl("rendering a shadowed frame");
    return;
  }
  gl_scene_.upload_uniforms();
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, scale_image_ ? linear_target_.get() : ldr_target_.get());
  const std::array<float, 4>& bg = scale_image_ ? background_linear_ : background_ldr_;
  glClearColor(bg[0], bg[1], bg[2], bg[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  add_pass(passes, "clear", t);
  draw_surfaces(!scale_image_);
  add_pass(passes, "draw", t);
  if (scale_image_) map_encode_pass(passes, t);  // else the draw mapped and encoded itself
  read_rgba8(ldr_target_.get(), rgba);
  glFinish();
  add_pass(passes, "readback", t);
  check_gl("rendering a frame");
}

Image GlRenderer::linear_frame() {
  make_linear_target();
  gl_scene_.upload_uniforms();
  if (layers_) {
    auto t = Clock::now();
    transparent_linear(nullptr, t);
  } else if (!shadowed_lights_.empty()) {
    auto t = Clock::now();
    shadowed_linear(nullptr, t);
  } else {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, linear_target_.get());
    glClearColor(background_linear_[0], background_linear_[1], background_linear_[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    draw_surfaces(false);
  }
  std::vector<float> rgba(size_t(width_) * height_ * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, shadow_target_.get() ? shadow_target_.get() : linear_target_.get());
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, rgba.data());
  check_gl("rendering the linear frame");
  Image image(width_, height_);
  for (size_t p = 0; p < size_t(width_) * height_; ++p)
    for (int c = 0; c < 3; ++c) image.rgb[3 * p + c] = rgba[4 * p + c];
  return image;
}

void GlRenderer::visibility(std::vector<int32_t>& triangle, std::vector<glm::vec3>& position) {
  Program ids = make_program(surface_id_program(scene_), "surface_id.frag");
  GlRenderbuffer id_rb = make_renderbuffer(GL_R32UI, width_, height_);
  GlRenderbuffer position_rb = make_renderbuffer(GL_RGBA32F, width_, height_);
  GlFramebuffer fb = make_framebuffer(
      {{GL_COLOR_ATTACHMENT0, id_rb.get()}, {GL_COLOR_ATTACHMENT1, position_rb.get()}}, 0, depth_.get(), "visibility");
  gl_scene_.upload_uniforms();
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fb.get());
  const GLuint none[4] = {0xffffffffu, 0, 0, 0};
  const GLfloat zero[4] = {0, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, none);
  glClearBufferfv(GL_COLOR, 1, zero);
  glClear(GL_DEPTH_BUFFER_BIT);
  draw_surfaces(false, &ids);
  const size_t pixels = size_t(width_) * height_;
  std::vector<uint32_t> id(pixels);
  std::vector<float> xyzw(pixels * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fb.get());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_INT, id.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, xyzw.data());
  check_gl("rendering the visibility pass");
  triangle.resize(pixels);
  position.resize(pixels);
  for (size_t p = 0; p < pixels; ++p) {
    triangle[p] = id[p] == 0xffffffffu ? -1 : int32_t(id[p]);
    position[p] = glm::vec3(xyzw[4 * p], xyzw[4 * p + 1], xyzw[4 * p + 2]);
  }
}

}  // namespace clshade::peer
