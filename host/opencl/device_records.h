// Scene → the device records of kernels/clshade_types.h (float, 16-byte
// aligned). The one place where host data becomes kernel data.
#pragma once
#include <glm/glm.hpp>

#include "kernels/clshade_types.h"
#include "geometry/scene_geometry.h"
#include "scene/scene.h"

namespace clshade::cl_runtime {

cls_float4 f4(const glm::dvec3& v, double w = 0);
cls_float4 f4(const glm::dvec4& v);
// What rounding to float drops, in float: v − f4(v), component by component.
cls_float4 f4_error(const glm::dvec4& v);
// hi = v in float; lo = what that dropped (v − hi, in float): hi + lo holds v to ~2^-48
// (ClsFrame's *_lo, for the solid textures' exact ray).
void set_exact(cls_float4& hi, cls_float4& lo, const glm::dvec3& v);
// flags: CLS_LF_* (Features::uses.light_flags, with the geometry's culling).
ClsLight make_light(const Light& l, unsigned flags);
ClsLight make_light(const Light& l);  // with light_flags(l)
ClsMaterial make_material(const Material& m);
ClsObject make_object(const Object& o);
// The kernels compute in float, whose squares overflow beyond ~1.8e19:
// world coordinates (vertices, eye, target, lights) and the far distance
// must stay within ±1e18. Throws InputError naming the place otherwise
// (the double-precision host backend has no such limit).
constexpr double kFloatCoordinateLimit = 1e18;
void check_float_range(const Scene& scene, const SceneGeometry& geometry);

// Camera, pixel rays, ambient, depth cue, background and guard band.
ClsFrame make_frame(const Scene& scene, int tile);

}  // namespace clshade::cl_runtime
