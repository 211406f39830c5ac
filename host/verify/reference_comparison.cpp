#include "verify/reference_comparison.h"

#include <algorithm>
#include <cmath>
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
  in.shadow = &reference.shadow;
  in.layers = &reference.layers;
  in.layer_key = &reference.layer_key;
  in.seam_u = &reference.seam_u;
  in.horizon = &reference.horizon;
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

ojson error_stats_json(const ErrorStats& s) {
  return {{"max_abs", s.max_abs}, {"rmse", s.rmse}, {"psnr", std::isfinite(s.psnr) ? ojson(s.psnr) : ojson(nullptr)},
          {"share_8bit_off", s.share_8bit_off}, {"count_8bit_off", s.count_8bit_off}, {"values", s.values}};
}

ErrorStats error_stats_from_json(const ojson& j) {
  ErrorStats s;
  s.max_abs = j.value("max_abs", 0.0);
  s.rmse = j.value("rmse", 0.0);
  s.psnr = j.contains("psnr") && j["psnr"].is_number() ? j["psnr"].get<double>() : HUGE_VAL;
  s.share_8bit_off = j.value("share_8bit_off", 0.0);
  s.count_8bit_off = j.value("count_8bit_off", size_t(0));
  s.values = j.value("values", size_t(0));
  return s;
}

}  // namespace clshade
