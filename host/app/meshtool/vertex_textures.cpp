#include "app/meshtool/vertex_textures.h"

#include <fmt/format.h>

#include "base/errors.h"
#include "geometry/uv_mapping.h"
#include "image/texel_sampler.h"
#include "image/texture_image.h"
#include "reference/solid_noise.h"

namespace clshade {
namespace {

glm::dvec3 position(const LoadedMesh& mesh, const VertexLayout& layout, size_t v) {
  const PolyMesh::Point& p = mesh.mesh.point(OpenMesh::VertexHandle(int(layout.source(v))));
  return {p[0], p[1], p[2]};
}

// The vertices the tool lights (on a face of nonzero area: a nonzero normal).
MappingBox lit_box(const LoadedMesh& mesh, const VertexLayout& layout) {
  MappingBox box;
  bool first = true;
  for (size_t v = 0; v < layout.size(); ++v) {
    if (layout.normals[v] == glm::dvec3(0)) continue;
    const glm::dvec3 p = position(mesh, layout, v);
    box.lo = first ? p : glm::min(box.lo, p);
    box.hi = first ? p : glm::max(box.hi, p);
    first = false;
  }
  return box;
}

// Each output vertex's uv: that of its corner in the lowest-numbered face.
std::vector<glm::dvec2> vertex_uv(const LoadedMesh& mesh, const VertexLayout& layout, const std::string& scene_path,
                                  const std::string& place) {
  const std::string hint = " (\"mapping\": \"uv\", the default, needs them: give \"planar\", \"cylindrical\" or "
                           "\"spherical\", SPEC §5)";
  if (mesh.uv == AttributeSource::None)
    throw InputError(scene_path, place, fmt::format("the mesh {} has no texture coordinates{}", mesh.report.source, hint));
  std::vector<glm::dvec2> uv(layout.size());
  std::vector<char> set(layout.size(), 0);
  for (OpenMesh::FaceHandle f : mesh.mesh.faces()) {  // in face order: the first corner seen is the lowest face's
    if (mesh.uv == AttributeSource::PerCorner && !mesh.face_has_uv[size_t(f.idx())])
      throw InputError(scene_path, place,
                       fmt::format("face {} of the mesh {} has no texture coordinates{}", f.idx(), mesh.report.source,
                                   hint));
    for (OpenMesh::HalfedgeHandle h : mesh.mesh.fh_range(f)) {
      const uint32_t v = layout.corner_vertex[size_t(h.idx())];
      if (!set[v]) uv[v] = corner_uv(mesh, f, h), set[v] = 1;
    }
  }
  return uv;
}

}  // namespace

bool bakes_od(const Material& m) { return m.solid || m.texture_for(TextureTarget::Od); }

bool bakes_mesh_uv(const Material& m) {
  const Texture* t = m.texture_for(TextureTarget::Od);
  return t && t->coordinates.mapping == UvMapping::Uv;
}

std::vector<glm::dvec3> baked_od(const Material& m, const LoadedMesh& mesh, const VertexLayout& layout,
                                 const std::string& scene_path) {
  std::vector<glm::dvec3> od(layout.size());
  if (m.solid) {
    for (size_t v = 0; v < layout.size(); ++v) od[v] = ref::solid_color(*m.solid, position(mesh, layout, v));
    return od;
  }
  const Texture& t = *m.texture_for(TextureTarget::Od);
  const std::string place = "/materials/" + m.name + "/texture";
  const MappingBox box = lit_box(mesh, layout);
  if (t.coordinates.mapping != UvMapping::Uv) {
    const std::string problem = mapping_box_problem(t.coordinates, box);
    if (!problem.empty())
      throw InputError(scene_path, place, fmt::format("{} (the box of the mesh {})", problem, mesh.report.source));
  }
  const std::vector<glm::dvec2> corner = t.coordinates.mapping == UvMapping::Uv
                                             ? vertex_uv(mesh, layout, scene_path, place)
                                             : std::vector<glm::dvec2>(layout.size(), glm::dvec2(0));
  TextureImage image;
  try {
    image = read_texture_image(t.file, t.colorspace);
  } catch (const InputError& e) {
    throw InputError(e.file(), e.place(), fmt::format("{} (the texture {} in {})", e.problem(), place, scene_path));
  }
  const UvMapper mapper(t.coordinates, box);
  for (size_t v = 0; v < layout.size(); ++v)
    od[v] = sample_bilinear_uv(image, mapper.at(position(mesh, layout, v), corner[v]), t.wrap);
  return od;
}

std::vector<glm::vec3> combine_baked(const std::vector<glm::dvec3>& od, const std::vector<glm::vec3>& lit_white,
                                     const std::vector<glm::vec3>& lit_black) {
  std::vector<glm::vec3> out(od.size());
  for (size_t v = 0; v < od.size(); ++v) {
    const glm::dvec3 black(lit_black[v]);
    out[v] = glm::vec3(od[v] * (glm::dvec3(lit_white[v]) - black) + black);
  }
  return out;
}

}  // namespace clshade
