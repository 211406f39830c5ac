#include "reference/reference_comparison.h"

#include <algorithm>
#include <cstdlib>

namespace clshade {

ReferenceComparison compare_with_reference(const Scene& scene, const SceneGeometry& geometry,
                                           const ReferenceFrame& reference, const Image& linear) {
  ReferenceComparison r;
  DiscontinuityInputs in;
  in.width = scene.image.width;
  in.height = scene.image.height;
  in.triangle = &reference.triangle;
  in.region = &reference.region;
  for (const auto& t : geometry.triangles) {
    in.triangle_object.push_back(t.object);
    in.triangle_polygon.push_back(t.polygon);
    in.triangle_vertices.push_back(t.v);
  }
  for (const auto& obj : scene.objects) in.object_flat.push_back(obj.shading == Shading::Flat);
  r.mask = discontinuity_mask(in);
  r.comparison = compare_images(linear, reference.frame.linear, scene.image, r.mask);
  const auto k8 = encode_8bit(apply_mapping(linear, scene.image.mapping), scene.image.encoding);
  const auto r8 = encode_8bit(apply_mapping(reference.frame.linear, scene.image.mapping), scene.image.encoding);
  for (size_t i = 0; i < k8.size(); ++i)
    if (!r.mask[i / 3]) r.worst_smooth_8bit = std::max(r.worst_smooth_8bit, std::abs(int(k8[i]) - int(r8[i])));
  return r;
}

}  // namespace clshade
