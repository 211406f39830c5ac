// --reference FILE: the reference image read from a float file (e.g.
// `clshade render --backend host -o ref.exr`) instead of rendered. A file has
// no triangle ids, so the discontinuity data that `clshade check` takes from
// the reference renderer (host/reference/renderer.h) is rebuilt
// from the peer's own visibility pass: the visible triangle per pixel, and
// the region bits (spot cone and flaps, depth-cue step) at the point where
// the equation is evaluated there, exactly as the reference defines them.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene_geometry.h"
#include "reference/renderer.h"
#include "scene/scene.h"

namespace clshade::peer {

// Throws InputError when the file cannot be read or its size is not the scene's.
Image read_reference_image(const std::string& path, const Scene& scene);

ReferenceFrame reference_from_image(Image image, const Scene& scene, const SceneGeometry& geometry,
                                    std::vector<int32_t> triangle, const std::vector<glm::vec3>& position);

}  // namespace clshade::peer
