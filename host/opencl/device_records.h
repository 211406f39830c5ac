// Scene → the device records of kernels/clshade_types.h (float, 16-byte
// aligned). The one place where host data becomes kernel data.
#pragma once
#include <glm/glm.hpp>

#include "kernels/clshade_types.h"
#include "scene.h"

namespace clshade::cl_runtime {

cls_float4 f4(const glm::dvec3& v, double w = 0);
cls_float4 f4(const glm::dvec4& v);
ClsLight make_light(const Light& l);
ClsMaterial make_material(const Material& m);
ClsObject make_object(const Object& o);
// Camera, pixel rays, ambient, depth cue, background and guard band.
ClsFrame make_frame(const Scene& scene, int tile);

}  // namespace clshade::cl_runtime
