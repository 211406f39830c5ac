#include "gl_scene.h"

#include <cfloat>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "scene/camera.h"

namespace clshade::peer {

namespace {

std::array<float, 4> f4(const glm::dvec3& v, double w = 0) { return {float(v.x), float(v.y), float(v.z), float(w)}; }
std::array<float, 3> f3(const glm::dvec3& v) { return {float(v.x), float(v.y), float(v.z)}; }

// The kernels' light record (host/opencl/device_records.cpp make_light).
LightStd140 light_block(const Light& l) {
  LightStd140 b{};
  b.position = f4(l.position);
  b.direction = f4(glm::normalize(l.direction));
  b.intensity = f4(l.intensity);
  b.attenuation = f4(l.attenuation);
  b.flap_lo = {-FLT_MAX, -FLT_MAX, -FLT_MAX, 0};
  b.flap_hi = {FLT_MAX, FLT_MAX, FLT_MAX, 0};
  for (int a = 0; a < 3; ++a)
    if (l.flaps.has[a]) {
      b.flap_lo[a] = float(l.flaps.lo[a]);
      b.flap_hi[a] = float(l.flaps.hi[a]);
    }
  const int kind = l.type == LightType::Point ? 0 : l.type == LightType::Directional ? 1 : 2;
  int flags = 0;
  if (l.type != LightType::Directional && l.attenuates()) flags |= 1;
  if (l.type == LightType::Spot && l.cutoff) flags |= 2;
  if (l.type == LightType::Spot && l.flaps.any()) flags |= 4;
  if (l.shadows) flags |= 8;  // LF_SHADOWED: the first pass's run-time loop skips it
  b.params = {float(l.type == LightType::Spot ? l.exponent : 0.0),
              l.cutoff ? float(std::cos(glm::radians(*l.cutoff))) : -2.0f, float(kind), float(flags)};
  return b;
}

FrameStd140 frame_block(const Scene& scene) {
  const CameraMatrices cm = camera_matrices(scene.camera, scene.image.width, scene.image.height);
  // GL's window origin is the bottom-left; negating clip y puts image row 0
  // (SPEC §1: the top row) first in memory, so glReadPixels returns the image
  // in file order. Pixel centres stay those of SPEC §1. The flip mirrors the
  // winding on screen: front faces are then clockwise (glFrontFace(GL_CW)).
  const glm::dmat4 flip = glm::scale(glm::dmat4(1.0), glm::dvec3(1, -1, 1));
  const glm::mat4 vp(flip * cm.view_projection);
  FrameStd140 f{};
  std::copy(glm::value_ptr(vp), glm::value_ptr(vp) + 16, f.view_projection.begin());
  f.eye = f4(scene.camera.eye);
  f.forward = f4(glm::normalize(scene.camera.target - scene.camera.eye));
  f.ortho_view = f4(cm.ortho_view);
  f.ambient = f4(scene.ambient);
  if (scene.depth_cue) {
    const DepthCue& dc = *scene.depth_cue;
    f.cue = {float(dc.front), float(dc.back), float(dc.s_front), float(dc.s_back)};
    f.cue_color = f4(dc.color);
  } else {
    f.cue = {FLT_MAX, FLT_MAX, 1, 1};
  }
  return f;
}

template <class T>
GlBuffer make_buffer(const std::vector<T>& data) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  GlBuffer b(id);
  // Never empty: a zero-sized store is an error, and an unused binding is harmless.
  const size_t bytes = std::max<size_t>(data.size() * sizeof(T), 16);
  glNamedBufferStorage(id, GLsizeiptr(bytes), nullptr, GL_DYNAMIC_STORAGE_BIT);
  if (!data.empty()) glNamedBufferSubData(id, 0, GLsizeiptr(data.size() * sizeof(T)), data.data());
  return b;
}

GlVertexArray make_vertex_array(GLuint vertices, GLsizei stride, int attributes, GLuint indices) {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  GlVertexArray vao(id);
  glVertexArrayVertexBuffer(id, 0, vertices, 0, stride);
  for (int a = 0; a < attributes; ++a) {
    glEnableVertexArrayAttrib(id, GLuint(a));
    glVertexArrayAttribFormat(id, GLuint(a), 3, GL_FLOAT, GL_FALSE, GLuint(12 * a));
    glVertexArrayAttribBinding(id, GLuint(a), 0);
  }
  if (indices) glVertexArrayElementBuffer(id, indices);
  return vao;
}

}  // namespace

GlScene::GlScene(const Scene& scene, const SceneGeometry& g) : frame_(frame_block(scene)) {
  for (const Light& l : scene.lights) lights_.push_back(light_block(l));
  if (lights_.empty()) lights_.push_back(LightStd140{});  // LIGHT_ARRAY_SIZE is at least 1

  std::vector<float> smooth;  // position, vertex normal, texture coordinates
  smooth.reserve(g.vertices.size() * 8);
  for (const DrawVertex& v : g.vertices)
    for (double x : {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z, v.uv.x, v.uv.y})
      smooth.push_back(float(x));
  detail_ = std::make_unique<GlSurfaceDetail>(scene, g);
  std::vector<uint32_t> indices;
  indices.reserve(g.triangles.size() * 3);
  std::vector<std::array<float, 4>> triangle_normals;
  triangle_normals.reserve(g.triangles.size());
  for (const DrawTriangle& t : g.triangles) {
    indices.insert(indices.end(), t.v.begin(), t.v.end());
    triangle_normals.push_back(f4(g.polygons[t.polygon].normal));
  }
  std::vector<float> flat;  // position, polygon normal, polygon centroid per corner
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    const ObjectRange& r = g.objects[o];
    const Material& m = scene.materials[object.material];
    Draw d;
    d.object = uint32_t(o);
    d.indexed = object.shading != Shading::Flat;
    d.cull = object.cull == Cull::Back;
    d.first_triangle = r.first_triangle;
    d.shading = object.shading;
    d.Od = f3(m.Od);
    d.Os = f3(m.Os);
    d.ka = float(m.ka);
    d.kd = float(m.kd);
    d.ks = float(m.ks);
    d.n = float(m.n);
    d.detail = detail_->for_object(uint32_t(o));
    d.transparency = !is_transparent(m) ? 0 : makes_layers(m) ? 2 : 1;
    d.kt = float(m.kt);
    d.Ot = f3(m.Ot);
    d.filtered = m.transparency == TransparencyMode::Filtered;
    d.count = GLsizei(3 * r.triangle_count);
    if (d.indexed) {
      d.first = GLint(3 * r.first_triangle);
    } else {
      d.first = GLint(flat.size() / 9);
      for (uint32_t k = 0; k < r.triangle_count; ++k) {
        const DrawTriangle& t = g.triangles[r.first_triangle + k];
        const DrawPolygon& p = g.polygons[t.polygon];
        for (uint32_t v : t.v)
          for (const glm::dvec3* x : {&g.vertices[v].position, &p.normal, &p.centroid})
            flat.insert(flat.end(), {float(x->x), float(x->y), float(x->z)});
      }
    }
    if (d.count > 0) draws_.push_back(d);
  }
  smooth_vertices_ = make_buffer(smooth);
  indices_ = make_buffer(indices);
  flat_vertices_ = make_buffer(flat);
  triangle_normals_ = make_buffer(triangle_normals);
  light_block_ = make_buffer(lights_);
  frame_block_ = make_buffer(std::vector<FrameStd140>{frame_});
  smooth_vao_ = make_vertex_array(smooth_vertices_.get(), 32, 2, indices_.get());
  glEnableVertexArrayAttrib(smooth_vao_.get(), 3);  // a_uv
  glVertexArrayAttribFormat(smooth_vao_.get(), 3, 2, GL_FLOAT, GL_FALSE, 24);
  glVertexArrayAttribBinding(smooth_vao_.get(), 3, 0);
  flat_vao_ = make_vertex_array(flat_vertices_.get(), 36, 3, 0);
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, light_block_.get());
  glBindBufferBase(GL_UNIFORM_BUFFER, 1, frame_block_.get());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, triangle_normals_.get());
  detail_->bind();
  check_gl("uploading the geometry");
}

void GlScene::upload_uniforms() const {
  glNamedBufferSubData(light_block_.get(), 0, GLsizeiptr(lights_.size() * sizeof(LightStd140)), lights_.data());
  glNamedBufferSubData(frame_block_.get(), 0, sizeof frame_, &frame_);
}

void GlScene::draw(const Draw& d) const {
  if (d.cull)
    glEnable(GL_CULL_FACE);
  else
    glDisable(GL_CULL_FACE);
  if (d.indexed) {
    glBindVertexArray(smooth_vao_.get());
    glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(uintptr_t(d.first) * sizeof(uint32_t)));
  } else {
    glBindVertexArray(flat_vao_.get());
    glDrawArrays(GL_TRIANGLES, d.first, d.count);
  }
}

}  // namespace clshade::peer
