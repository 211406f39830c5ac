#include "opencl/device_records.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <glm/gtc/matrix_access.hpp>

#include <fmt/format.h>

#include "scene/camera.h"
#include "base/errors.h"
#include "opencl/specialisation.h"

namespace clshade::cl_runtime {

cls_float4 f4(const glm::dvec3& v, double w) {
  return cls_float4{float(v.x), float(v.y), float(v.z), float(w)};
}
cls_float4 f4(const glm::dvec4& v) { return cls_float4{float(v.x), float(v.y), float(v.z), float(v.w)}; }

// x − float(x), rounded to float. The float goes through a volatile: GCC 12's
// SLP vectoriser at -O3 folded the pairwise double → float → double round
// trip of x, y to x itself, and so their errors to 0.
static float rounding_error(double x) {
  volatile float hi = float(x);
  return float(x - double(hi));
}

cls_float4 f4_error(const glm::dvec4& v) {
  return cls_float4{rounding_error(v.x), rounding_error(v.y), rounding_error(v.z), rounding_error(v.w)};
}

void set_exact(cls_float4& hi, cls_float4& lo, const glm::dvec3& v) {
  hi = f4(v);
  lo = f4_error(glm::dvec4(v, 0.0));
}

ClsLight make_light(const Light& l, unsigned flags) {
  ClsLight c{};
  c.position = f4(l.position);
  c.direction = f4(glm::normalize(l.direction));
  c.intensity = f4(l.intensity);
  c.attenuation = f4(l.attenuation);
  c.flap_lo = cls_float4{-FLT_MAX, -FLT_MAX, -FLT_MAX, 0};
  c.flap_hi = cls_float4{FLT_MAX, FLT_MAX, FLT_MAX, 0};
  float* lo = &c.flap_lo.x;
  float* hi = &c.flap_hi.x;
  for (int a = 0; a < 3; ++a)
    if (l.flaps.has[a]) {
      lo[a] = float(l.flaps.lo[a]);
      hi[a] = float(l.flaps.hi[a]);
    }
  c.exponent = float(l.type == LightType::Spot ? l.exponent : 0.0);
  c.cos_cutoff = l.cutoff ? float(std::cos(glm::radians(*l.cutoff))) : -2.0f;
  c.kind = l.type == LightType::Point ? CLS_LIGHT_POINT
           : l.type == LightType::Directional ? CLS_LIGHT_DIRECTIONAL
                                              : CLS_LIGHT_SPOT;
  c.flags = flags;
  return c;
}

ClsLight make_light(const Light& l) { return make_light(l, light_flags(l)); }

ClsMaterial make_material(const Material& m) {
  ClsMaterial c{};
  c.Od = f4(m.Od);
  c.Os = f4(m.Os);
  c.ka = float(m.ka);
  c.kd = float(m.kd);
  c.ks = float(m.ks);
  c.n = float(m.n);
  c.specular = m.specular == SpecularModel::Blinn ? CLS_SPEC_BLINN : CLS_SPEC_PHONG;
  return c;
}

ClsObject make_object(const Object& o) {
  ClsObject c{};
  c.material = uint32_t(o.material);
  c.shading = o.shading == Shading::Flat ? CLS_SHADE_FLAT
              : o.shading == Shading::Gouraud ? CLS_SHADE_GOURAUD
                                              : CLS_SHADE_PHONG;
  c.flags = (o.cull == Cull::None ? CLS_OBJ_TWO_SIDED : 0u) |
            (o.interpolation == Interpolation::Screen ? CLS_OBJ_SCREEN_INTERP : 0u);
  return c;
}

ClsFrame make_frame(const Scene& scene, int tile) {
  const int W = scene.image.width, H = scene.image.height;
  const CameraMatrices cm = camera_matrices(scene.camera, W, H);
  ClsFrame f{};
  const glm::dmat4& vp = cm.view_projection;
  f.vp_row0 = f4(glm::row(vp, 0));
  f.vp_row1 = f4(glm::row(vp, 1));
  f.vp_row2 = f4(glm::row(vp, 2));
  f.vp_row3 = f4(glm::row(vp, 3));
  f.eye = f4(scene.camera.eye);
  f.forward = f4(glm::normalize(scene.camera.target - scene.camera.eye));
  f.ortho_view = f4(cm.ortho_view);
  auto unproject = [&](glm::dvec2 ndc, double z) {
    glm::dvec4 p = cm.inverse_view_projection * glm::dvec4(ndc, z, 1.0);
    return glm::dvec3(p) / p.w;
  };
  const glm::dvec2 n00 = pixel_ndc(0, 0, W, H), n10 = pixel_ndc(1, 0, W, H), n01 = pixel_ndc(0, 1, W, H);
  if (cm.orthographic) {
    const glm::dvec3 o00 = unproject(n00, -1), o10 = unproject(n10, -1), o01 = unproject(n01, -1);
    set_exact(f.ray_origin, f.ray_origin_lo, o00);
    set_exact(f.ray_dir, f.ray_dir_lo, glm::normalize(scene.camera.target - scene.camera.eye));
    set_exact(f.ray_dx, f.ray_dx_lo, o10 - o00);
    set_exact(f.ray_dy, f.ray_dy_lo, o01 - o00);
  } else {
    // Points on the far plane are affine in NDC; scaled by 1/far to stay near unit length.
    const double s = 1.0 / scene.camera.far;
    const glm::dvec3 e = scene.camera.eye;
    const glm::dvec3 d00 = (unproject(n00, 1) - e) * s, d10 = (unproject(n10, 1) - e) * s,
                     d01 = (unproject(n01, 1) - e) * s;
    set_exact(f.ray_origin, f.ray_origin_lo, e);
    set_exact(f.ray_dir, f.ray_dir_lo, d00);
    set_exact(f.ray_dx, f.ray_dx_lo, d10 - d00);
    set_exact(f.ray_dy, f.ray_dy_lo, d01 - d00);
  }
  f.ambient = f4(scene.ambient);
  f.background = f4(scene.image.background);
  if (scene.depth_cue) {
    const DepthCue& dc = *scene.depth_cue;
    f.cue = cls_float4{float(dc.front), float(dc.back), float(dc.s_front), float(dc.s_back)};
    f.cue_color = f4(dc.color);
  } else {
    f.cue = cls_float4{FLT_MAX, FLT_MAX, 1, 1};  // s = 1 everywhere (generic kernels)
  }
  f.guard = cls_float4{float(1.0 + 2.0 * CLS_GUARD_PIXELS / W), float(1.0 + 2.0 * CLS_GUARD_PIXELS / H), 0, 0};
  f.width = W;
  f.height = H;
  f.num_lights = uint32_t(scene.lights.size());
  f.output_scale = 1.0f;
  f.tiles_x = (W + tile - 1) / tile;
  f.tiles_y = (H + tile - 1) / tile;
  return f;
}

void check_float_range(const Scene& scene, const SceneGeometry& g) {
  const std::string file = scene.path.empty() ? "<scene>" : scene.path;
  auto check = [&](const glm::dvec3& v, const std::string& place, const char* what) {
    const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (m > kFloatCoordinateLimit)
      throw InputError(file, place,
                       fmt::format("{} ({:.3g}) is beyond ±{:.0e}: the single-precision kernels cannot square it "
                                   "(scale the scene down, or render with --backend host)",
                                   what, m, kFloatCoordinateLimit));
  };
  check(scene.camera.eye, "/camera/eye", "the eye's coordinate");
  check(scene.camera.target, "/camera/target", "the target's coordinate");
  check(glm::dvec3(scene.camera.far), "/camera/far", "the far distance");
  for (size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type != LightType::Directional)
      check(scene.lights[i].position, fmt::format("/lights/{}/position", i), "the light's coordinate");
  for (size_t o = 0; o < g.objects.size(); ++o) {
    const ObjectRange& r = g.objects[o];
    for (uint32_t k = 0; k < r.vertex_count; ++k)
      check(g.vertices[r.first_vertex + k].position, fmt::format("/objects/{}", o),
            "a vertex coordinate after the transform");
  }
}

}  // namespace clshade::cl_runtime
