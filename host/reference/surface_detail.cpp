#include "reference/surface_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "base/errors.h"
#include "geometry/uv_mapping.h"
#include "reference/solid_noise.h"
#include "reference/texture_lod.h"

namespace clshade::ref {
namespace {

bool wraps_around(UvMapping m) { return m == UvMapping::Cylindrical || m == UvMapping::Spherical; }

MipLevel level_of(const TextureImage& image) {
  MipLevel l;
  l.width = image.width;
  l.height = image.height;
  l.texels.assign(image.texels.begin(), image.texels.end());
  return l;
}

}  // namespace

bool has_surface_detail(const Material& m) { return !m.textures.empty() || m.bump || m.solid; }

bool has_surface_detail(const Scene& scene) {
  for (const Object& o : scene.objects)
    if (has_surface_detail(scene.materials[size_t(o.material)])) return true;
  return false;
}

SurfaceDetail::SurfaceDetail(const Scene& scene, const SceneGeometry& g, const CameraMatrices& m)
    : scene_(scene), g_(g), m_(m), tangents_(g.triangles.size()) {
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    ObjectFrame f;
    const glm::dmat4 M = scene.objects[o].transform.matrix();
    f.inverse = glm::inverse(M);
    f.inverse3 = glm::dmat3(f.inverse);
    f.normal_to_world = glm::transpose(f.inverse3);
    f.normal_to_object = glm::transpose(glm::dmat3(M));
    if (o < g.objects.size()) f.box = MappingBox{g.objects[o].box_lo, g.objects[o].box_hi};
    objects_.push_back(f);
  }
  // One pyramid (and area table) per image, shared by every texture naming it.
  std::map<int, std::shared_ptr<const MipPyramid>> pyramids;
  std::map<int, std::shared_ptr<const AreaFilter>> areas;
  auto image = [&](int index, const std::string& what) -> const TextureImage& {
    if (index < 0 || size_t(index) >= g.images.size() || !g.images[size_t(index)])
      throw RenderError("the reference has no image for " + what + " (SceneGeometry::images not filled)");
    return *g.images[size_t(index)];
  };
  for (size_t k = 0; k < scene.materials.size(); ++k) {
    const Material& mat = scene.materials[k];
    MaterialDetail d;
    if (!has_surface_detail(mat) || (mat.textures.empty() && !mat.bump)) {
      materials_.push_back(std::move(d));
      continue;
    }
    if (k >= g.material_images.size() || g.material_images[k].textures.size() != mat.textures.size())
      throw RenderError("the reference has no texture images for material '" + mat.name +
                        "' (SceneGeometry::material_images not filled)");
    const MaterialImages& mi = g.material_images[k];
    for (size_t t = 0; t < mat.textures.size(); ++t) {
      TextureSlot slot;
      slot.texture = &mat.textures[t];
      const int index = mi.textures[t];
      auto& pyramid = pyramids[index];
      if (!pyramid) pyramid = std::make_shared<MipPyramid>(build_mip_pyramid(level_of(image(index, mat.textures[t].file))));
      slot.pyramid = pyramid;
      if (slot.texture->filter == TextureFilter::Area) {
        auto& area = areas[index];
        if (!area) area = std::make_shared<AreaFilter>(pyramid->base());
        slot.area = area;
      }
      d.textures.push_back(std::move(slot));
    }
    if (mat.bump) d.bump = std::make_shared<MipLevel>(level_of(image(mi.bump, mat.bump->file)));
    materials_.push_back(std::move(d));
  }
}

const SurfaceDetail::MaterialDetail& SurfaceDetail::detail_of(uint32_t triangle) const {
  return materials_[size_t(scene_.objects[g_.triangles[triangle].object].material)];
}

std::array<glm::dvec3, 3> SurfaceDetail::world_vertices(uint32_t triangle) const {
  const DrawTriangle& t = g_.triangles[triangle];
  return {g_.vertices[t.v[0]].position, g_.vertices[t.v[1]].position, g_.vertices[t.v[2]].position};
}

glm::dvec3 SurfaceDetail::object_point(uint32_t triangle, const Fragment& f) const {
  const std::array<glm::dvec3, 3> P = world_vertices(triangle);
  const glm::dvec3 X = f.perspective_weights[0] * P[0] + f.perspective_weights[1] * P[1] + f.perspective_weights[2] * P[2];
  return glm::dvec3(objects_[g_.triangles[triangle].object].inverse * glm::dvec4(X, 1));
}

// SPEC §5: "screen" objects interpolate the mesh's uv affinely in screen
// space, except on triangles the near plane clipped; the computed mappings
// are always taken at the visible point (the project's reading: "screen"
// is about interpolating the mesh's coordinates).
bool SurfaceDetail::screen_weights(const TextureCoordinates& c, uint32_t triangle, const Fragment& f) const {
  return c.mapping == UvMapping::Uv && !f.clipped &&
         scene_.objects[g_.triangles[triangle].object].interpolation == Interpolation::Screen;
}

PixelCoordinates SurfaceDetail::coordinates(const TextureCoordinates& c, uint32_t triangle, const Fragment& f) const {
  const DrawTriangle& t = g_.triangles[triangle];
  const ObjectFrame& of = objects_[t.object];
  const std::array<glm::dvec3, 3> P = world_vertices(triangle);
  const int W = scene_.image.width, H = scene_.image.height;
  const bool screen = screen_weights(c, triangle, f);
  WeightDerivatives d;
  glm::dvec3 w = f.perspective_weights;
  if (screen) {
    std::array<glm::dvec4, 3> clip;
    for (int k = 0; k < 3; ++k) clip[size_t(k)] = m_.view_projection * glm::dvec4(P[size_t(k)], 1);
    d = screen_weight_derivatives(clip, W, H);
    w = f.screen_weights;
  } else {
    d = plane_weight_derivatives(m_.view_projection, P, glm::dvec2(w[1], w[2]), W, H);
  }
  PixelCoordinates out;
  if (c.mapping == UvMapping::Uv) {
    const glm::dvec2 uv0 = g_.vertices[t.v[0]].uv, uv1 = g_.vertices[t.v[1]].uv, uv2 = g_.vertices[t.v[2]].uv;
    out.uv = w[0] * uv0 + w[1] * uv1 + w[2] * uv2;
    out.duv_dx = (uv1 - uv0) * d.d_dx.x + (uv2 - uv0) * d.d_dx.y;
    out.duv_dy = (uv1 - uv0) * d.d_dy.x + (uv2 - uv0) * d.d_dy.y;
    out.infinite = !d.finite;
  } else {
    const PlanarAxis axis = resolve_planar_axis(c.axis, of.box);
    const glm::dvec3 p = object_point(triangle, f);
    out.uv = computed_uv(c.mapping, axis, of.box, p);
    const glm::dvec3 e1 = of.inverse3 * (P[1] - P[0]), e2 = of.inverse3 * (P[2] - P[0]);
    const glm::dvec3 dp_dx = e1 * d.d_dx.x + e2 * d.d_dx.y, dp_dy = e1 * d.d_dy.x + e2 * d.d_dy.y;
    const MappingJacobian J = mapping_jacobian(c.mapping, axis, of.box, p);
    out.duv_dx = {glm::dot(J.du, dp_dx), glm::dot(J.dv, dp_dx)};
    out.duv_dy = {glm::dot(J.du, dp_dy), glm::dot(J.dv, dp_dy)};
    out.infinite = !d.finite || J.infinite;
  }
  out.uv = out.uv * c.scale_uv + c.offset;
  out.duv_dx *= c.scale_uv;
  out.duv_dy *= c.scale_uv;
  return out;
}

// SPEC §5's area filter: the pixel's four corners through the triangle's
// plane (or its screen weights) into (s, t) on level 0; the computed
// mappings map each corner's point, with u unwrapped to within ½ of the
// pixel centre's across the atan2 seam. Empty where a corner's ray misses
// the plane in front of the camera: the footprint reaches the horizon.
std::optional<glm::dvec3> SurfaceDetail::area_sample(const TextureSlot& slot, uint32_t triangle,
                                                     const Fragment& f) const {
  const TextureCoordinates& c = slot.texture->coordinates;
  const DrawTriangle& t = g_.triangles[triangle];
  const ObjectFrame& of = objects_[t.object];
  const std::array<glm::dvec3, 3> P = world_vertices(triangle);
  const int W = scene_.image.width, H = scene_.image.height;
  const bool screen = screen_weights(c, triangle, f);
  std::array<glm::dvec4, 3> clip;
  if (screen)
    for (int k = 0; k < 3; ++k) clip[size_t(k)] = m_.view_projection * glm::dvec4(P[size_t(k)], 1);
  const PlanarAxis axis = resolve_planar_axis(c.axis, of.box);
  const double centre_u = c.mapping == UvMapping::Uv ? 0 : computed_uv(c.mapping, axis, of.box, object_point(triangle, f)).x;
  const MipLevel& level = slot.pyramid->base();
  std::array<glm::dvec2, 4> quad;
  const glm::dvec2 corners[4] = {{f.i, f.j}, {f.i + 1, f.j}, {f.i + 1, f.j + 1}, {f.i, f.j + 1}};
  for (int k = 0; k < 4; ++k) {
    glm::dvec2 ab;
    if (screen) {
      ab = screen_weights_at(clip, corners[k], W, H);
    } else {
      const std::optional<glm::dvec2> hit = plane_weights_at(m_, P, corners[k], W, H);
      if (!hit) return std::nullopt;
      ab = *hit;
    }
    glm::dvec2 uv;
    if (c.mapping == UvMapping::Uv) {
      const glm::dvec2 uv0 = g_.vertices[t.v[0]].uv, uv1 = g_.vertices[t.v[1]].uv, uv2 = g_.vertices[t.v[2]].uv;
      uv = uv0 + ab.x * (uv1 - uv0) + ab.y * (uv2 - uv0);
    } else {
      const glm::dvec3 X = P[0] + ab.x * (P[1] - P[0]) + ab.y * (P[2] - P[0]);
      uv = computed_uv(c.mapping, axis, of.box, glm::dvec3(of.inverse * glm::dvec4(X, 1)));
      if (wraps_around(c.mapping)) uv.x += std::round(centre_u - uv.x);
    }
    uv = uv * c.scale_uv + c.offset;
    quad[size_t(k)] = {uv.x * level.width, uv.y * level.height};
  }
  return slot.area->mean(quad, slot.texture->wrap);
}

glm::dvec3 SurfaceDetail::sample(const TextureSlot& slot, uint32_t triangle, const Fragment& f) const {
  const Texture& tex = *slot.texture;
  const MipPyramid& pyr = *slot.pyramid;
  if (tex.filter == TextureFilter::Area) {
    const std::optional<glm::dvec3> v = area_sample(slot, triangle, f);
    return v ? *v : pyr.mean();
  }
  const PixelCoordinates pc = coordinates(tex.coordinates, triangle, f);
  const MipLevel& base = pyr.base();
  switch (tex.filter) {
    case TextureFilter::Nearest: return sample_nearest(base, pc.uv.x * base.width, pc.uv.y * base.height, tex.wrap);
    case TextureFilter::Bilinear: return sample_bilinear(base, pc.uv.x * base.width, pc.uv.y * base.height, tex.wrap);
    default: break;
  }
  const glm::dvec2 size(base.width, base.height);
  const double lambda =
      pc.infinite ? std::numeric_limits<double>::infinity() : lod_lambda(pc.duv_dx * size, pc.duv_dy * size);
  return sample_trilinear(pyr, pc.uv, lambda, tex.wrap);
}

void SurfaceDetail::apply(uint32_t triangle, const Fragment& f, MaterialInputs& in) const {
  const MaterialDetail& d = detail_of(triangle);
  for (const TextureSlot& slot : d.textures) {
    const TextureTarget target = slot.texture->target;
    if (target == TextureTarget::kt) continue;  // kt_at: the layer's transmission
    const glm::dvec3 v = sample(slot, triangle, f);
    switch (target) {
      case TextureTarget::Od: in.Od = v; break;
      case TextureTarget::Os: in.Os = v; break;
      case TextureTarget::kd: in.kd = v.x; break;
      case TextureTarget::ks: in.ks = v.x; break;
      case TextureTarget::kt: break;
    }
  }
  const Material& mat = scene_.materials[size_t(scene_.objects[g_.triangles[triangle].object].material)];
  if (mat.solid) in.Od = solid_color(*mat.solid, object_point(triangle, f));
}

glm::dvec3 SurfaceDetail::od_at(uint32_t triangle, const Fragment& f) const {
  const Material& mat = scene_.materials[size_t(scene_.objects[g_.triangles[triangle].object].material)];
  if (mat.solid) return solid_color(*mat.solid, object_point(triangle, f));
  for (const TextureSlot& slot : detail_of(triangle).textures)
    if (slot.texture->target == TextureTarget::Od) return sample(slot, triangle, f);
  return mat.Od;
}

double SurfaceDetail::kt_at(uint32_t triangle, const Fragment& f) const {
  for (const TextureSlot& slot : detail_of(triangle).textures)
    if (slot.texture->target == TextureTarget::kt) return std::clamp(sample(slot, triangle, f).x, 0.0, 1.0);
  return scene_.materials[size_t(scene_.objects[g_.triangles[triangle].object].material)].kt;
}

const TriangleTangents& SurfaceDetail::tangents(uint32_t triangle) const {
  std::optional<TriangleTangents>& cached = tangents_[triangle];
  if (!cached) {
    const DrawTriangle& t = g_.triangles[triangle];
    const ObjectFrame& of = objects_[t.object];
    const TextureCoordinates& c = scene_.materials[size_t(scene_.objects[t.object].material)].bump->coordinates;
    const PlanarAxis axis = resolve_planar_axis(c.axis, of.box);
    std::array<glm::dvec3, 3> p;
    std::array<glm::dvec2, 3> uv;
    for (int k = 0; k < 3; ++k) {
      const DrawVertex& v = g_.vertices[t.v[size_t(k)]];
      p[size_t(k)] = glm::dvec3(of.inverse * glm::dvec4(v.position, 1));
      uv[size_t(k)] = c.mapping == UvMapping::Uv ? v.uv : computed_uv(c.mapping, axis, of.box, p[size_t(k)]);
    }
    if (wraps_around(c.mapping)) unwrap_seam(uv);
    for (glm::dvec2& x : uv) x = x * c.scale_uv + c.offset;
    cached = triangle_tangents(p, uv);
  }
  return *cached;
}

std::optional<glm::dvec3> SurfaceDetail::bumped_normal(uint32_t triangle, const Fragment& f) const {
  const MaterialDetail& d = detail_of(triangle);
  if (!d.bump) return std::nullopt;
  const DrawTriangle& t = g_.triangles[triangle];
  const ObjectFrame& of = objects_[t.object];
  const BumpMap& bump = *scene_.materials[size_t(scene_.objects[t.object].material)].bump;
  // n̂: the object-space vertex normals interpolated perspective-correctly.
  glm::dvec3 n(0);
  for (int k = 0; k < 3; ++k)
    n += f.perspective_weights[k] * glm::normalize(of.normal_to_object * g_.vertices[t.v[size_t(k)]].normal);
  if (!(glm::length(n) > 0)) n = of.normal_to_object * g_.polygons[t.polygon].normal;
  n = glm::normalize(n);
  const PixelCoordinates pc = coordinates(bump.coordinates, triangle, f);
  const glm::dvec2 gradient = bump_gradient(*d.bump, pc.uv, bump.scale, bump.wrap);
  const glm::dvec3 perturbed = perturbed_normal(n, tangents(triangle), gradient);
  return glm::normalize(of.normal_to_world * perturbed);
}

double SurfaceDetail::seam_u(uint32_t triangle, const Fragment& f) const {
  const Material& mat = scene_.materials[size_t(scene_.objects[g_.triangles[triangle].object].material)];
  const ObjectFrame& of = objects_[g_.triangles[triangle].object];
  auto raw_u = [&](const TextureCoordinates& c) {
    return computed_uv(c.mapping, PlanarAxis::Z, of.box, object_point(triangle, f)).x;
  };
  for (const Texture& t : mat.textures)
    if (wraps_around(t.coordinates.mapping)) return raw_u(t.coordinates);
  if (mat.bump && wraps_around(mat.bump->coordinates.mapping)) return raw_u(mat.bump->coordinates);
  return std::numeric_limits<double>::quiet_NaN();
}

bool SurfaceDetail::footprint_at_horizon(uint32_t triangle, const Fragment& f) const {
  for (const TextureSlot& slot : detail_of(triangle).textures)
    if (slot.texture->filter == TextureFilter::Area) {
      const TextureCoordinates& c = slot.texture->coordinates;
      if (screen_weights(c, triangle, f)) continue;
      const std::array<glm::dvec3, 3> P = world_vertices(triangle);
      const glm::dvec2 corners[4] = {{f.i, f.j}, {f.i + 1, f.j}, {f.i + 1, f.j + 1}, {f.i, f.j + 1}};
      for (const glm::dvec2& q : corners)
        if (!plane_weights_at(m_, P, q, scene_.image.width, scene_.image.height)) return true;
    }
  return false;
}

}  // namespace clshade::ref
