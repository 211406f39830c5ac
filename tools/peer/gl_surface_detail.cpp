#include "gl_surface_detail.h"

#include <glm/gtc/type_ptr.hpp>

#include "geometry/uv_mapping.h"
#include "reference/mip_pyramid.h"

namespace clshade::peer {

namespace {

std::array<float, 4> xf_of(const TextureCoordinates& c) {
  return {float(c.scale_uv.x), float(c.scale_uv.y), float(c.offset.x), float(c.offset.y)};
}

std::array<float, 3> f3(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

MappingBox box_of(const ObjectRange& r) { return {r.box_lo, r.box_hi}; }

// The pyramid as GL levels: RGB32F, level by level.
GlTexture upload_pyramid(const TextureImage& image) {
  const ref::MipPyramid pyramid = ref::build_mip_pyramid(image);
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  GlTexture t(id);
  glTextureStorage2D(id, GLsizei(pyramid.levels.size()), GL_RGB32F, image.width, image.height);
  std::vector<float> rgb;
  for (size_t k = 0; k < pyramid.levels.size(); ++k) {
    const ref::MipLevel& level = pyramid.levels[k];
    rgb.clear();
    for (const glm::dvec3& texel : level.texels) rgb.insert(rgb.end(), {float(texel.x), float(texel.y), float(texel.z)});
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(id, GLint(k), 0, 0, level.width, level.height, GL_RGB, GL_FLOAT, rgb.data());
  }
  return t;
}

GlTexture upload_heights(const TextureImage& image) {
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  GlTexture t(id);
  glTextureStorage2D(id, 1, GL_R32F, image.width, image.height);
  std::vector<float> first;
  first.reserve(image.texels.size());
  for (const glm::vec3& texel : image.texels) first.push_back(texel.x);
  glTextureSubImage2D(id, 0, 0, 0, image.width, image.height, GL_RED, GL_FLOAT, first.data());
  return t;
}

// Pu, Pv of triangle (p0, p1, p2) with texture coordinates (t0, t1, t2): the
// solution of p1 − p0 = Pu·Δu1 + Pv·Δv1, p2 − p0 = Pu·Δu2 + Pv·Δv2.
bool solve_tangents(const glm::dvec3 p[3], const glm::dvec2 t[3], glm::dvec3& Pu, glm::dvec3& Pv) {
  const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  const glm::dvec2 d1 = t[1] - t[0], d2 = t[2] - t[0];
  const double det = d1.x * d2.y - d2.x * d1.y;
  if (!(det != 0) || !std::isfinite(det)) return false;
  Pu = (e1 * d2.y - e2 * d1.y) / det;
  Pv = (e2 * d1.x - e1 * d2.x) / det;
  return true;
}

}  // namespace

GlSurfaceDetail::GlSurfaceDetail(const Scene& scene, const SceneGeometry& g) : scene_(scene), geometry_(g) {
  std::vector<std::array<float, 4>> tangents(2 * g.triangles.size(), {0, 0, 0, 0});
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Material& m = scene.materials[scene.objects[o].material];
    const MaterialImages& images = g.material_images[scene.objects[o].material];
    for (size_t k = 0; k < m.textures.size(); ++k) {
      const int image = images.textures[k];
      if (!colour_.count(image)) colour_.emplace(image, upload_pyramid(*g.images[image]));
    }
    if (!m.bump) continue;
    any_bump_ = true;
    if (!height_.count(images.bump)) height_.emplace(images.bump, upload_heights(*g.images[images.bump]));
    // Pu, Pv per triangle in object space, at the bump map's final (u, v);
    // a triangle across the atan2 seam is unwrapped so that its three u lie
    // within ½ (in mapping units) of the first (SPEC §6).
    const ObjectRange& r = g.objects[o];
    const glm::dmat4 to_object = glm::inverse(scene.objects[o].transform.matrix());
    const TextureCoordinates& c = m.bump->coordinates;
    const MappingBox box = box_of(r);
    const PlanarAxis axis = resolve_planar_axis(c.axis, box);
    for (uint32_t k = 0; k < r.triangle_count; ++k) {
      const DrawTriangle& tri = g.triangles[r.first_triangle + k];
      glm::dvec3 p[3];
      glm::dvec2 t[3];
      for (int i = 0; i < 3; ++i) {
        const DrawVertex& v = g.vertices[tri.v[i]];
        p[i] = glm::dvec3(to_object * glm::dvec4(v.position, 1.0));
        t[i] = c.mapping == UvMapping::Uv ? v.uv : computed_uv(c.mapping, axis, box, p[i]);
      }
      if (c.mapping == UvMapping::Cylindrical || c.mapping == UvMapping::Spherical)
        for (int i = 1; i < 3; ++i) t[i].x += std::round(t[0].x - t[i].x);
      for (glm::dvec2& x : t) x = x * c.scale_uv + c.offset;
      glm::dvec3 Pu, Pv;
      if (!solve_tangents(p, t, Pu, Pv)) continue;
      const size_t at = 2 * (size_t(r.first_triangle) + k);
      tangents[at] = {float(Pu.x), float(Pu.y), float(Pu.z), 1};
      tangents[at + 1] = {float(Pv.x), float(Pv.y), float(Pv.z), 0};
    }
  }
  if (any_bump_) {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    tangents_ = GlBuffer(id);
    glNamedBufferStorage(id, GLsizeiptr(std::max<size_t>(tangents.size(), 1) * sizeof(tangents[0])),
                         tangents.empty() ? nullptr : tangents.data(), 0);
  }
  check_gl("uploading textures, height maps and tangents");
}

GLuint GlSurfaceDetail::sampler(Wrap wrap, TextureFilter filter) {
  auto& s = samplers_[{int(wrap), int(filter)}];
  if (s.get()) return s.get();
  GLuint id = 0;
  glCreateSamplers(1, &id);
  s = GlSampler(id);
  const GLint w = wrap == Wrap::Repeat ? GL_REPEAT : wrap == Wrap::Clamp ? GL_CLAMP_TO_EDGE : GL_MIRRORED_REPEAT;
  glSamplerParameteri(id, GL_TEXTURE_WRAP_S, w);
  glSamplerParameteri(id, GL_TEXTURE_WRAP_T, w);
  const GLint min = filter == TextureFilter::Nearest ? GL_NEAREST
                    : filter == TextureFilter::Bilinear ? GL_LINEAR
                                                        : GL_LINEAR_MIPMAP_LINEAR;
  glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, min);
  glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, filter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
  return id;
}

DrawDetail GlSurfaceDetail::for_object(uint32_t o) const {
  DrawDetail d;
  const Object& object = scene_.objects[o];
  const Material& m = scene_.materials[object.material];
  const MaterialImages& images = geometry_.material_images[object.material];
  const ObjectRange& r = geometry_.objects[o];
  const MappingBox box = box_of(r);
  auto& self = const_cast<GlSurfaceDetail&>(*this);  // samplers are made on first use
  const char* names[] = {"u_tex_Od", "u_tex_Os", "u_tex_kd", "u_tex_ks", "u_tex_kt"};
  for (size_t k = 0; k < m.textures.size(); ++k) {
    const Texture& t = m.textures[k];
    d.textures.push_back({names[int(t.target)], colour_.at(images.textures[k]).get(), self.sampler(t.wrap, t.filter),
                          xf_of(t.coordinates)});
    d.texture_axes.push_back(resolve_planar_axis(t.coordinates.axis, box));
  }
  if (m.bump) {
    d.bump = true;
    d.bump_map = {"u_bump", height_.at(images.bump).get(), self.sampler(m.bump->wrap, TextureFilter::Bilinear),
                  xf_of(m.bump->coordinates)};
    d.bump_axis = resolve_planar_axis(m.bump->coordinates.axis, box);
    const TextureImage& h = *geometry_.images[images.bump];
    d.bump_size = {float(h.width), float(h.height)};
    d.bump_scale = float(m.bump->scale);
  }
  if (m.solid) {
    d.solid = true;
    d.solid_c0 = f3(m.solid->colors[0]);
    d.solid_c1 = f3(m.solid->colors[1]);
    d.solid_f = float(m.solid->frequency);
    d.solid_a = float(m.solid->turbulence);
  }
  const glm::dmat4 M = object.transform.matrix();
  const glm::mat4 to_object(glm::inverse(M));
  std::copy(glm::value_ptr(to_object), glm::value_ptr(to_object) + 16, d.world_to_object.begin());
  const glm::mat3 n_obj(glm::transpose(glm::dmat3(M))), n_world(glm::transpose(glm::inverse(glm::dmat3(M))));
  std::copy(glm::value_ptr(n_obj), glm::value_ptr(n_obj) + 9, d.normal_to_object.begin());
  std::copy(glm::value_ptr(n_world), glm::value_ptr(n_world) + 9, d.normal_to_world.begin());
  d.box_lo = f3(r.box_lo);
  d.box_hi = f3(r.box_hi);
  return d;
}

void GlSurfaceDetail::bind() const {
  if (any_bump_) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, tangents_.get());
}

}  // namespace clshade::peer
