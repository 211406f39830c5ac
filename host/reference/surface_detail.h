// Textures, bump maps and solid textures at the reference's visible points
// (SPEC §5, §6): what a material's per-point values are at one fragment.
//
// Built once per render from the scene, its geometry (SceneGeometry::images
// and material_images, ObjectRange::box_lo/box_hi) and the camera: each
// texture's pyramid and area table once per image, each object's inverse
// transform, each bump-mapped triangle's Pu and Pv once (on first use).
// Per fragment, for each texture: the coordinates at the visible point (uv
// perspective-correct, or affine for "screen" objects unless the triangle
// was clipped by the near plane; the computed mappings from the object-space
// point p = inverse(M)·P), their exact derivatives (texture_lod.h), the
// filter, and the target it supplies. The solid texture's Od comes from p.
// A material without any of these never reaches this code.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <vector>
#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "geometry/uv_mapping.h"
#include "reference/bump.h"
#include "reference/illumination.h"
#include "reference/mip_pyramid.h"
#include "reference/scanline.h"
#include "reference/texture_sampler.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace clshade::ref {

// Material needs per-point values: textures, a bump map or a solid texture.
bool has_surface_detail(const Material& m);
// Some object's material has them.
bool has_surface_detail(const Scene& scene);

// The coordinates of one texture at a fragment and their pixel derivatives
// (after scale_uv and offset). `infinite`: λ = +∞ (the plane edge-on, or the
// cylinder's or sphere's axis).
struct PixelCoordinates {
  glm::dvec2 uv{0}, duv_dx{0}, duv_dy{0};
  bool infinite = false;
};

class SurfaceDetail {
 public:
  // Throws RenderError when a textured material's images are missing from
  // the geometry (SceneGeometry::material_images not filled).
  SurfaceDetail(const Scene& scene, const SceneGeometry& g, const CameraMatrices& m);

  // The material inputs at the fragment: the material's constants, then
  // each texture's target (Od, Os: RGB; kd, ks: the first channel) and the
  // solid texture's Od.
  void apply(uint32_t triangle, const Fragment& f, MaterialInputs& inputs) const;
  // Od at the fragment (Gouraud and flat: Od(pixel) ⊙ D + Sp).
  glm::dvec3 od_at(uint32_t triangle, const Fragment& f) const;
  // kt at the fragment: the kt texture's first channel clamped to [0, 1], else the material's kt.
  double kt_at(uint32_t triangle, const Fragment& f) const;
  // Phong's bumped world-space unit normal (before a back face's negation),
  // or empty when the material has no bump map.
  std::optional<glm::dvec3> bumped_normal(uint32_t triangle, const Fragment& f) const;

  // For the discontinuity mask: the raw atan2 u (before scale_uv and offset,
  // in [0, 1]) of the first cylindrical or spherical mapping the fragment's
  // material uses, NaN where none; and whether an area-filtered footprint
  // reached the horizon there.
  double seam_u(uint32_t triangle, const Fragment& f) const;
  bool footprint_at_horizon(uint32_t triangle, const Fragment& f) const;

  // One texture's coordinates at the fragment (tests use it for the LOD).
  PixelCoordinates coordinates(const TextureCoordinates& c, uint32_t triangle, const Fragment& f) const;

 private:
  struct ObjectFrame {
    glm::dmat4 inverse{1};
    glm::dmat3 inverse3{1};       // inverse(M)'s upper 3×3: world vectors → object space
    glm::dmat3 normal_to_world{1};  // transpose(inverse3): object normals → world (SPEC §4)
    glm::dmat3 normal_to_object{1};  // transpose(M's 3×3): world normals → object directions
    clshade::MappingBox box;
  };
  struct TextureSlot {
    const Texture* texture = nullptr;
    std::shared_ptr<const MipPyramid> pyramid;
    std::shared_ptr<const AreaFilter> area;  // area filter only
  };
  struct MaterialDetail {
    std::vector<TextureSlot> textures;
    std::shared_ptr<const MipLevel> bump;  // the height map's level 0 (first channel used)
  };

  glm::dvec3 sample(const TextureSlot& slot, uint32_t triangle, const Fragment& f) const;
  std::optional<glm::dvec3> area_sample(const TextureSlot& slot, uint32_t triangle, const Fragment& f) const;
  const TriangleTangents& tangents(uint32_t triangle) const;
  const MaterialDetail& detail_of(uint32_t triangle) const;
  bool screen_weights(const TextureCoordinates& c, uint32_t triangle, const Fragment& f) const;
  std::array<glm::dvec3, 3> world_vertices(uint32_t triangle) const;
  glm::dvec3 object_point(uint32_t triangle, const Fragment& f) const;

  const Scene& scene_;
  const SceneGeometry& g_;
  const CameraMatrices& m_;
  std::vector<ObjectFrame> objects_;
  std::vector<MaterialDetail> materials_;
  mutable std::vector<std::optional<TriangleTangents>> tangents_;
};

}  // namespace clshade::ref
