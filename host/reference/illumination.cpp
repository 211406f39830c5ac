// The chapter's illumination equation (SPEC §2), in double precision, one
// function per term:
//
//   I = Ia·ka·Od + Σ_lights spot·fatt·Ip ⊙ [kd·Od·(N·L) + ks·Os·(R·V)^n]
//
// The chapter builds it up term by term (ambient, Lambert's diffuse, fatt,
// coloured lights, Phong's specular, Warn's spot); the functions below follow
// the same order. Shadows (S_L, SPEC §7) are decided elsewhere
// (shadow_rays.h, scanline_shadows.h); here S_L arrives as `lit`.
#include "reference/illumination.h"

#include <cmath>
#include <limits>

namespace clshade::ref {

double power(double x, double n) {
  // SPEC §2: x^0 = 1, also for x = 0 (a specular exponent of 0 or a spot
  // exponent of 0 means "no falloff"). std::pow agrees, but say it outright.
  if (n == 0) return 1.0;
  return std::pow(x, n);
}

LightVector light_vector(const Light& light, const glm::dvec3& P) {
  LightVector lv;
  if (light.type == LightType::Directional) {
    // The light travels along `direction`; L points back toward it.
    lv.L = -glm::normalize(light.direction);
    lv.d = std::numeric_limits<double>::infinity();
    lv.valid = true;
    return lv;
  }
  const glm::dvec3 toward = light.position - P;
  lv.d = glm::length(toward);
  // SPEC §2: a point or spot light exactly at P has no direction; it
  // contributes nothing (valid stays false).
  if (lv.d == 0) return lv;
  lv.L = toward / lv.d;
  lv.valid = true;
  return lv;
}

double attenuation_factor(const Light& light, double d) {
  if (light.type == LightType::Directional) return 1.0;
  // The chapter's fatt = 1/dL² generalised: min(1, 1/(c1 + c2·d + c3·d²)).
  // The min keeps a near light from amplifying; a zero denominator (possible
  // only at d = 0 with c1 = 0) is defined as 1.
  const glm::dvec3& c = light.attenuation;
  const double denominator = c.x + c.y * d + c.z * d * d;
  if (denominator == 0) return 1.0;
  return std::min(1.0, 1.0 / denominator);
}

// −L·L′ = cos γ, the angle between the spot's axis L′ and the ray to P.
static double spot_cos_gamma(const Light& light, const glm::dvec3& L) {
  return -glm::dot(L, light.direction);
}

// Warn's flaps: P must lie inside every given world-space range (inclusive).
static bool inside_flaps(const Flaps& flaps, const glm::dvec3& P) {
  for (int axis = 0; axis < 3; ++axis) {
    if (!flaps.has[axis]) continue;
    if (P[axis] < flaps.lo[axis] || P[axis] > flaps.hi[axis]) return false;
  }
  return true;
}

bool spot_admits(const Light& light, const glm::dvec3& P, const glm::dvec3& L) {
  if (light.type != LightType::Spot) return true;
  // The cone: outside when the angle γ exceeds δ, i.e. cos γ < cos δ; a point
  // exactly at δ is inside.
  if (light.cutoff && spot_cos_gamma(light, L) < std::cos(glm::radians(*light.cutoff)))
    return false;
  return inside_flaps(light.flaps, P);
}

double spot_factor(const Light& light, const glm::dvec3& P, const glm::dvec3& L) {
  if (light.type != LightType::Spot) return 1.0;
  if (!spot_admits(light, P, L)) return 0.0;
  // Warn: I_L,γ = I_L·(cos γ)^p = I_L·(−L·L′)^p, no light behind the reflector.
  return power(std::max(spot_cos_gamma(light, L), 0.0), light.exponent);
}

// Lambert's cosine law: the diffuse term's N·L, no light from behind.
static double lambert(const glm::dvec3& N, const glm::dvec3& L) {
  return std::max(glm::dot(N, L), 0.0);
}

// The chapter's R = 2N(N·L) − L, L mirrored about N.
static glm::dvec3 reflection_vector(const glm::dvec3& N, const glm::dvec3& L) {
  return 2.0 * N * glm::dot(N, L) - L;
}

double specular_factor(SpecularModel model, const glm::dvec3& N, const glm::dvec3& L,
                       const glm::dvec3& V, double n) {
  // SPEC §2: no highlight from a light behind the surface.
  if (glm::dot(N, L) <= 0) return 0.0;
  if (model == SpecularModel::Phong)
    return power(std::max(glm::dot(reflection_vector(N, L), V), 0.0), n);
  // Blinn's halfway vector H = (L + V)/|L + V|; undefined (→ 0) when V = −L.
  const glm::dvec3 sum = L + V;
  const double length = glm::length(sum);
  if (length == 0) return 0.0;
  return power(std::max(glm::dot(N, sum / length), 0.0), n);
}

MaterialInputs material_inputs(const Material& m) {
  MaterialInputs in;
  in.Od = m.Od;
  in.Os = m.Os;
  in.ka = m.ka;
  in.kd = m.kd;
  in.ks = m.ks;
  in.n = m.n;
  in.specular = m.specular;
  return in;
}

// One light's share at the surface point, split the way Gouraud needs it
// (SPEC §3):
//   diffuse  = spot·fatt·Ip·kd·max(N·L, 0)        (to be multiplied by Od)
//   specular = spot·fatt·Ip ⊙ ks·Os·spec
struct LightShare {
  glm::dvec3 diffuse{0}, specular{0};
};

static LightShare light_share(const Light& light, const Surface& s) {
  LightShare share;
  const LightVector lv = light_vector(light, s.P);
  if (!lv.valid) return share;
  const double weight = spot_factor(light, s.P, lv.L) * attenuation_factor(light, lv.d);
  if (weight == 0) return share;
  const MaterialInputs& m = s.material;
  const glm::dvec3 Ip = weight * light.intensity;
  share.diffuse = Ip * (m.kd * lambert(s.N, lv.L));
  share.specular = Ip * m.Os * (m.ks * specular_factor(m.specular, s.N, lv.L, s.V, m.n));
  return share;
}

GouraudTerms gouraud_terms(const Scene& scene, const Surface& s, const std::vector<bool>& lit) {
  GouraudTerms t;
  t.D = scene.ambient * s.material.ka;  // Ia·ka: Od is applied by the caller
  for (size_t k = 0; k < scene.lights.size(); ++k) {
    if (!lit.empty() && !lit[k]) continue;  // S_L = 0 (§7)
    const LightShare share = light_share(scene.lights[k], s);
    t.D += share.diffuse;
    t.Sp += share.specular;
  }
  return t;
}

GouraudTerms gouraud_terms(const Scene& scene, const Surface& s) { return gouraud_terms(scene, s, {}); }

GouraudTerms light_terms(const Light& light, const Surface& s) {
  const LightShare share = light_share(light, s);
  return {share.diffuse, share.specular};
}

glm::dvec3 illuminate(const Scene& scene, const Surface& s, const std::vector<bool>& lit) {
  // Od·(Ia·ka + Σ diffuse) + Σ specular is the chapter's equation with Od
  // factored out of the ambient and diffuse terms.
  const GouraudTerms t = gouraud_terms(scene, s, lit);
  return s.material.Od * t.D + t.Sp;
}

glm::dvec3 illuminate(const Scene& scene, const Surface& s) { return illuminate(scene, s, {}); }

static Surface untextured(const Material& m, const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& V) {
  return Surface{P, N, V, material_inputs(m)};
}

GouraudTerms gouraud_terms(const Scene& scene, const Material& m, const glm::dvec3& P,
                           const glm::dvec3& N, const glm::dvec3& V) {
  return gouraud_terms(scene, untextured(m, P, N, V));
}

glm::dvec3 illuminate(const Scene& scene, const Material& m, const glm::dvec3& P,
                      const glm::dvec3& N, const glm::dvec3& V) {
  return illuminate(scene, untextured(m, P, N, V));
}

glm::dvec3 view_vector(const CameraMatrices& m, const glm::dvec3& P, const glm::dvec3& fallback) {
  if (m.orthographic) return m.ortho_view;
  const glm::dvec3 toward = m.eye - P;
  const double length = glm::length(toward);
  return length > 0 ? toward / length : fallback;
}

glm::dvec3 apply_depth_cue(const DepthCue& dc, const glm::dvec3& I, double dist) {
  // The chapter's atmospheric attenuation I′ = s·I + (1 − s)·Idc.
  const double s = depth_cue_factor(dc, dist);
  return s * I + (1.0 - s) * dc.color;
}

uint32_t spot_region(const Scene& scene, const glm::dvec3& P) {
  uint32_t bits = 0;
  for (size_t k = 0; k < scene.lights.size() && k < 31; ++k) {
    const Light& light = scene.lights[k];
    if (light.type != LightType::Spot) continue;
    const LightVector lv = light_vector(light, P);
    if (lv.valid && spot_admits(light, P, lv.L)) bits |= 1u << k;
  }
  return bits;
}

}  // namespace clshade::ref
