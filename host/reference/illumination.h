// The chapter's illumination equation (SPEC §2) in double precision, one
// function per term. This is the reference the kernels are checked against; it
// shares no code with them.
#pragma once
#include <cstdint>
#include <vector>
#include <glm/glm.hpp>
#include "scene/camera.h"
#include "scene/scene.h"

namespace clshade::ref {

// Unit vector L from P toward the light and the distance d (infinity for
// directional). valid is false for a point/spot light exactly at P (d = 0).
struct LightVector {
  glm::dvec3 L{0};
  double d = 0;
  bool valid = false;
};
LightVector light_vector(const Light& light, const glm::dvec3& P);

// fatt = min(1, 1/(c1 + c2 d + c3 d²)); 1 for directional or a zero denominator.
double attenuation_factor(const Light& light, double d);
// Warn's cone and flaps: false where the angle between -L and L' exceeds the
// cutoff δ (cos γ < cos δ; exactly δ is inside) or P lies outside a given flap
// range (bounds inclusive); true for non-spots. The steps of the spot factor.
bool spot_admits(const Light& light, const glm::dvec3& P, const glm::dvec3& L);

// Bit k (k < 31) set when spot light k's cone and flaps admit P: the steps in
// the lighting, which the discontinuity mask compares between neighbours.
uint32_t spot_region(const Scene& scene, const glm::dvec3& P);
// Warn: max(-L·L', 0)^p, 0 outside the cone or the flaps; 1 for non-spots.
double spot_factor(const Light& light, const glm::dvec3& P, const glm::dvec3& L);
// max(R·V, 0)^n (Phong) or max(N·H, 0)^n (Blinn), 0 where N·L ≤ 0 or |L+V| = 0.
double specular_factor(SpecularModel model, const glm::dvec3& N, const glm::dvec3& L,
                       const glm::dvec3& V, double n);
// x^n with x^0 = 1 (also for x = 0).
double power(double x, double n);

// The material's values at one surface point: what the equation reads. Filled
// before the shading model runs (material_inputs), so that a texture or a
// solid texture (SPEC §5, §6) can supply Od, Os, kd or ks at the point.
struct MaterialInputs {
  glm::dvec3 Od{1}, Os{1};
  double ka = 0, kd = 1, ks = 0, n = 1;
  SpecularModel specular = SpecularModel::Phong;
};
// The material's own constants (no textures).
MaterialInputs material_inputs(const Material& m);

// A point where the equation is evaluated (pbrt's SurfaceInteraction): world
// position, unit normal (negated for a back face drawn two-sided), unit view
// vector and the material there. Later features add their fields here
// (object-space point, uv and its derivatives, Pu and Pv, shadow counts).
struct Surface {
  glm::dvec3 P{0}, N{0}, V{0};
  MaterialInputs material;
};

// I = Ia·ka·Od + Σ spot·fatt·Ip ⊙ [kd·Od·max(N·L,0) + ks·Os·spec]  (no depth
// cue, every S_L = 1; the overloads below take S_L).
glm::dvec3 illuminate(const Scene& scene, const Surface& s);
// The same for a material without textures at P, N, V.
glm::dvec3 illuminate(const Scene& scene, const Material& m, const glm::dvec3& P,
                      const glm::dvec3& N, const glm::dvec3& V);

// Gouraud's two interpolated quantities (SPEC §3): I = Od ⊙ D + Sp.
struct GouraudTerms {
  glm::dvec3 D{0}, Sp{0};
};
GouraudTerms gouraud_terms(const Scene& scene, const Surface& s);
GouraudTerms gouraud_terms(const Scene& scene, const Material& m, const glm::dvec3& P,
                           const glm::dvec3& N, const glm::dvec3& V);

// Shadows (SPEC §7): `lit` holds S_L per scene light (false: S_L = 0, the
// light is left out of the sum); empty means every light is lit, the same sum
// as above bit for bit.
GouraudTerms gouraud_terms(const Scene& scene, const Surface& s, const std::vector<bool>& lit);
glm::dvec3 illuminate(const Scene& scene, const Surface& s, const std::vector<bool>& lit);
// One light's own share at s, with S_L = 1 and no ambient term: D = spot·fatt·
// Ip·kd·max(N·L, 0), Sp = spot·fatt·Ip ⊙ ks·Os·spec. What a shadowed light
// keeps apart under Gouraud and flat shading, to be multiplied by S_L (§3).
GouraudTerms light_terms(const Light& light, const Surface& s);

// V, the unit vector from P toward the observer (SPEC §2); constant under
// orthographic projection. `fallback` (usually N) guards a point at the eye.
glm::dvec3 view_vector(const CameraMatrices& m, const glm::dvec3& P, const glm::dvec3& fallback);

// I' = s·I + (1 - s)·Idc with s from depth_cue_factor (SPEC §2).
glm::dvec3 apply_depth_cue(const DepthCue& dc, const glm::dvec3& I, double dist);

}  // namespace clshade::ref
