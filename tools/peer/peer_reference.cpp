#include "peer_reference.h"

#include <fmt/format.h>

#include "scene/camera.h"
#include "base/errors.h"
#include "image/image_io.h"
#include "reference/illumination.h"

namespace clshade::peer {

Image read_reference_image(const std::string& path, const Scene& scene) {
  if (!is_float_format(path))
    throw InputError(path, "", "--reference needs a float image (.exr or .hdr) of the linear reference frame");
  Image image = read_image(path);
  if (image.width != scene.image.width || image.height != scene.image.height)
    throw InputError(path, "", fmt::format("the reference is {}x{}, the scene renders {}x{}", image.width,
                                           image.height, scene.image.width, scene.image.height));
  return image;
}

ReferenceFrame reference_from_image(Image image, const Scene& scene, const SceneGeometry& geometry,
                                    std::vector<int32_t> triangle, const std::vector<glm::vec3>& position) {
  ReferenceFrame r;
  r.frame.width = image.width;
  r.frame.height = image.height;
  r.frame.linear = std::move(image);
  r.triangle = std::move(triangle);
  r.region.assign(r.triangle.size(), 0);
  const glm::dvec3 eye = scene.camera.eye, forward = glm::normalize(scene.camera.target - scene.camera.eye);
  const auto& cue = scene.depth_cue;
  for (size_t p = 0; p < r.triangle.size(); ++p) {
    if (r.triangle[p] < 0) continue;
    const DrawTriangle& t = geometry.triangles[size_t(r.triangle[p])];
    const glm::dvec3 P(position[p]);
    switch (scene.objects[t.object].shading) {
      case Shading::Flat: r.region[p] = ref::spot_region(scene, geometry.polygons[t.polygon].centroid); break;
      case Shading::Gouraud: break;  // continuous: region 0
      case Shading::Phong: r.region[p] = ref::spot_region(scene, P); break;
    }
    if (cue && cue->front == cue->back && glm::dot(P - eye, forward) > cue->front) r.region[p] |= 1u << 31;
  }
  return r;
}

}  // namespace clshade::peer
