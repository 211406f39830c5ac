// The host reference backend (SPEC §1–§3). Two passes over the triangles, in
// order:
//   raster — every triangle is scan-converted (scanline.cpp) into a depth
//            buffer and a triangle-id buffer: the nearest dist wins, strictly,
//            so on an exact tie the lower triangle index (lower object, then
//            lower face) keeps the pixel (SPEC §1).
//   shadows — only with a light that has shadows (SPEC §7): every triangle is
//            scanned again and, for each pixel it won, S_L of each shadowed
//            light is decided at the visible point (the chapter's scan-line
//            shadows, or the exact ray test above 100 000 casting triangles)
//            into ReferenceFrame::shadow;
//   shade  — every triangle is scanned again and each pixel it won is shaded
//            once, with that fragment's weights: flat, Gouraud or Phong
//            (SPEC §3), each shadowed light's terms times the pixel's S_L,
//            then depth cued (SPEC §2).
// With transparent materials (SPEC §8) raster keeps only opaque surfaces
// (screen-door ones where their Bayer threshold lets them draw), and a
// fourth pass, layers, gathers every fragment of the interpolated and
// filtered triangles in front of each pixel's opaque surface, sorts them by
// (depth, triangle), keeps the nearest max_layers, shades each with its own
// model, S_L and depth cue, and composites them from the back over the
// opaque colour (layer_lists.h, compositing.h). A scene without transparent
// materials never enters it.
// Scanning twice costs less than keeping every fragment's weights and keeps
// each pass simple. Everything is double precision and single-threaded: this
// is the yardstick, not the fast path.
#include "reference/renderer.h"

#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>

#include "scene/camera.h"
#include "reference/compositing.h"
#include "reference/details.h"
#include "reference/illumination.h"
#include "reference/layer_lists.h"
#include "reference/scanline.h"
#include "reference/screen_door.h"
#include "reference/scanline_shadows.h"
#include "reference/shadow_rays.h"
#include "reference/surface_detail.h"
#include "base/timing.h"

namespace clshade {

namespace {


// SPEC §1 facing, decided in world space from the winding as seen from the
// eye: front when the triangle's normal cross(P1 − P0, P2 − P0) points toward
// the eye (toward the observer at infinity, ortho_view, when orthographic).
bool front_facing(const CameraMatrices& m, const glm::dvec3 P[3]) {
  const glm::dvec3 n = glm::cross(P[1] - P[0], P[2] - P[0]);
  const glm::dvec3 toward_eye = m.orthographic ? m.ortho_view : m.eye - P[0];
  return glm::dot(n, toward_eye) > 0;
}

// The per-triangle facts both passes need.
struct TriangleSetup {
  glm::dvec4 clip[3];
  bool drawn = false;   // not culled
  bool layer = false;   // its material makes layers (SPEC §8): never in raster's opaque visibility
  double side = 1;      // −1: a back face drawn two-sided, lit with negated normals
};

std::vector<TriangleSetup> setup_triangles(const Scene& scene, const SceneGeometry& g,
                                           const CameraMatrices& m) {
  std::vector<TriangleSetup> setups(g.triangles.size());
  for (size_t t = 0; t < g.triangles.size(); ++t) {
    const DrawTriangle& tri = g.triangles[t];
    glm::dvec3 P[3];
    for (int k = 0; k < 3; ++k) {
      P[k] = g.vertices[tri.v[k]].position;
      setups[t].clip[k] = m.view_projection * glm::dvec4(P[k], 1.0);
    }
    const bool front = front_facing(m, P);
    const Object& object = scene.objects[tri.object];
    setups[t].drawn = front || object.cull == Cull::None;
    setups[t].layer = makes_layers(scene.materials[size_t(object.material)]);
    setups[t].side = front ? 1.0 : -1.0;
  }
  return setups;
}

// ------------------------------------------------------------------ shading --

// One evaluation of the lighting: the colour and the region bits of the point
// where the equation was evaluated (reference/renderer.h).
struct Shaded {
  glm::dvec3 I{0};
  uint32_t region = 0;
  int32_t detail = -1;  // the detail polygon shown (SPEC §6: index into the object's details), or -1
};


// The visible point of a fragment: the triangle's vertices at the
// perspective-correct weights (Phong's P, and where S_L is decided).
glm::dvec3 visible_point(const SceneGeometry& g, const DrawTriangle& tri, const ref::Fragment& f) {
  glm::dvec3 P(0);
  for (int k = 0; k < 3; ++k) P += f.perspective_weights[k] * g.vertices[tri.v[k]].position;
  return P;
}

// The scene lights with "shadows", in scene order: bit k of a pixel's shadow
// word belongs to scene light shadowed_lights()[k].
std::vector<size_t> shadowed_lights(const Scene& scene) {
  std::vector<size_t> out;
  for (size_t k = 0; k < scene.lights.size(); ++k)
    if (scene.lights[k].shadows) out.push_back(k);
  return out;
}

// Each pixel: the surface point (position, normal, view), then the material
// inputs at that point, then the shading model (Filament's material_inputs
// split), so that per-point material values slot in before lighting.
//
// Shadowed lights (SPEC §3, §7): Phong leaves the lights in shadow at the
// pixel out of its sum; Gouraud keeps each shadowed light's D and Sp per
// vertex apart from the sum of the others, and flat each one's colour per
// polygon, and adds those the pixel's S_L lets through. Without shadowed
// lights every sum is the one it was before shadows existed.
class Shader {
 public:
  // detail: textures, bump maps and solid textures (SPEC §5, §6); null
  // when no material has them.
  Shader(const Scene& scene, const SceneGeometry& g, const CameraMatrices& m, const ref::SurfaceDetail* detail)
      : scene_(scene), g_(g), m_(m), detail_(detail), shadowed_(shadowed_lights(scene)), flat_(2 * g.polygons.size()),
        vertex_(2 * g.vertices.size()) {
    if (!shadowed_.empty()) {
      unshadowed_.assign(scene.lights.size(), true);
      for (size_t k : shadowed_) unshadowed_[k] = false;
    }
  }

  // shadow: the pixel's bits (ReferenceFrame::shadow), 0 without shadowed lights.
  // t: the global index of tri.
  Shaded shade(uint32_t t, const DrawTriangle& tri, const TriangleSetup& setup, const ref::Fragment& f,
               uint64_t shadow) {
    const Object& object = scene_.objects[tri.object];
    // A detail polygon shown here (SPEC §6) shades with its material, at the
    // base's points and with the base's texture coordinates.
    const int shown = detail_shown(tri, f);
    const int material_index = shown < 0 ? object.material : object.details[size_t(shown)].material;
    const Material& material = scene_.materials[size_t(material_index)];
    const ref::SurfaceDetail* detail = detail_ && ref::has_surface_detail(material) ? detail_ : nullptr;
    const int override = shown < 0 ? -1 : material_index;
    Shaded out;
    switch (object.shading) {
      case Shading::Flat: out = flat(t, tri, setup.side, material, f, shadow, detail, shown, override); break;
      case Shading::Gouraud:
        out = gouraud(t, tri, setup.side, material, object, f, shadow, detail, shown, override);
        break;
      case Shading::Phong: out = phong(t, tri, setup.side, material, f, shadow, detail, override); break;
    }
    out.detail = shown;
    return out;
  }

 private:
  static size_t side_index(size_t k, double side) { return 2 * k + (side < 0 ? 1 : 0); }

  // Detail polygons (SPEC §6): the detail showing where the pixel's ray
  // meets the triangle's face (reference/details.h), or -1; the shading
  // models then use its material, at the same points as the base's.
  int detail_shown(const DrawTriangle& tri, const ref::Fragment& f) const {
    if (g_.polygon_detail_face.empty() || g_.polygon_detail_face[tri.polygon] < 0) return -1;
    return ref::detail_at(g_, tri.polygon, visible_point(g_, tri, f));
  }
  // The cached terms of polygon or vertex slot k (side_index) lit with the
  // base's material (detail -1) or with a detail's.
  template <class T>
  static std::optional<T>& cached(std::vector<std::optional<T>>& base,
                                  std::unordered_map<uint64_t, std::optional<T>>& details, size_t k, int detail) {
    return detail < 0 ? base[k] : details[(uint64_t(k) << 32) | uint32_t(detail)];
  }
  static bool in_shadow(uint64_t shadow, size_t k) { return (shadow >> k) & 1u; }

  // A point's terms: the sum over every light without shadows (and the
  // ambient term), and each shadowed light's own share (empty without them).
  struct SplitTerms {
    ref::GouraudTerms others;
    std::vector<ref::GouraudTerms> shadowed;
  };
  SplitTerms split_terms(const ref::Surface& s) const {
    SplitTerms t;
    t.others = ref::gouraud_terms(scene_, s, unshadowed_);
    for (size_t k : shadowed_) t.shadowed.push_back(ref::light_terms(scene_.lights[k], s));
    return t;
  }

  // Constant shading: once per original polygon and side, at its centroid
  // with its Newell normal (SPEC §3); a shadowed light's colour is added
  // where the pixel's S_L is 1.
  // With an Od texture or a solid texture the polygon keeps D and Sp (`split`)
  // and the pixel is Od(pixel) ⊙ D + Sp (the team's decision, docs/decisions.md).
  struct FlatTerms {
    Shaded others;
    std::vector<glm::dvec3> shadowed;
    SplitTerms split;
  };
  Shaded flat(uint32_t t, const DrawTriangle& tri, double side, const Material& material, const ref::Fragment& f,
              uint64_t shadow, const ref::SurfaceDetail* detail, int shown, int override) {
    std::optional<FlatTerms>& cached = Shader::cached(flat_, detail_flat_, side_index(tri.polygon, side), shown);
    if (!cached) {
      const DrawPolygon& poly = g_.polygons[tri.polygon];
      ref::Surface s;
      s.P = poly.centroid;
      s.N = side * poly.normal;
      s.V = ref::view_vector(m_, s.P, s.N);
      s.material = ref::material_inputs(material);
      const SplitTerms split = split_terms(s);
      FlatTerms terms;
      terms.others = Shaded{s.material.Od * split.others.D + split.others.Sp, ref::spot_region(scene_, s.P)};
      for (const ref::GouraudTerms& l : split.shadowed) terms.shadowed.push_back(s.material.Od * l.D + l.Sp);
      terms.split = split;
      cached = std::move(terms);
    }
    if (detail) {
      const glm::dvec3 Od = detail->od_at(t, f, override);
      Shaded out{Od * cached->split.others.D + cached->split.others.Sp, cached->others.region};
      for (size_t k = 0; k < shadowed_.size(); ++k)
        if (!in_shadow(shadow, k)) out.I += Od * cached->split.shadowed[k].D + cached->split.shadowed[k].Sp;
      return out;
    }
    Shaded out = cached->others;
    for (size_t k = 0; k < shadowed_.size(); ++k)
      if (!in_shadow(shadow, k)) out.I += cached->shadowed[k];
    return out;
  }

  // Gouraud: D and Sp at each vertex (V from the vertex), interpolated; the
  // pixel is Od ⊙ D + Sp with the pixel's Od (SPEC §3). Its result is
  // continuous: region 0.
  Shaded gouraud(uint32_t triangle, const DrawTriangle& tri, double side, const Material& material,
                 const Object& object, const ref::Fragment& f, uint64_t shadow, const ref::SurfaceDetail* detail,
                 int shown, int override) {
    const bool screen = object.interpolation == Interpolation::Screen && !f.clipped;
    const glm::dvec3& w = screen ? f.screen_weights : f.perspective_weights;
    ref::GouraudTerms sum;
    const SplitTerms* t[3];
    for (int k = 0; k < 3; ++k) {
      t[k] = &vertex_terms(tri.v[k], side, material, shown);
      sum.D += w[k] * t[k]->others.D;
      sum.Sp += w[k] * t[k]->others.Sp;
    }
    for (size_t l = 0; l < shadowed_.size(); ++l) {
      if (in_shadow(shadow, l)) continue;
      ref::GouraudTerms light;
      for (int k = 0; k < 3; ++k) {
        light.D += w[k] * t[k]->shadowed[l].D;
        light.Sp += w[k] * t[k]->shadowed[l].Sp;
      }
      sum.D += light.D;
      sum.Sp += light.Sp;
    }
    const glm::dvec3 Od = detail ? detail->od_at(triangle, f, override) : ref::material_inputs(material).Od;
    return {Od * sum.D + sum.Sp, 0};
  }

  const SplitTerms& vertex_terms(uint32_t v, double side, const Material& material, int shown) {
    std::optional<SplitTerms>& cached = Shader::cached(vertex_, detail_vertex_, side_index(v, side), shown);
    if (!cached) {
      const DrawVertex& dv = g_.vertices[v];
      ref::Surface s;
      s.P = dv.position;
      s.N = side * dv.normal;
      s.V = ref::view_vector(m_, s.P, s.N);
      s.material = ref::material_inputs(material);
      cached = split_terms(s);
    }
    return *cached;
  }

  // Phong: position and normal interpolated perspective-correctly, the normal
  // renormalised (zero length → the polygon's normal, SPEC §4), the equation
  // evaluated at the pixel with the pixel's S_L.
  // Textures and solid textures supply the material inputs at the pixel; a
  // bump map replaces the interpolated normal with the chapter's N′.
  Shaded phong(uint32_t t, const DrawTriangle& tri, double side, const Material& material,
               const ref::Fragment& f, uint64_t shadow, const ref::SurfaceDetail* detail, int override) {
    ref::Surface s;
    glm::dvec3 N(0);
    for (int k = 0; k < 3; ++k) {
      const DrawVertex& dv = g_.vertices[tri.v[k]];
      s.P += f.perspective_weights[k] * dv.position;
      N += f.perspective_weights[k] * dv.normal;
    }
    const double length = glm::length(N);
    s.N = side * (length > 0 ? N / length : g_.polygons[tri.polygon].normal);
    s.material = ref::material_inputs(material);
    if (detail) {
      detail->apply(t, f, s.material, override);
      if (const std::optional<glm::dvec3> bumped = detail->bumped_normal(t, f, override)) s.N = side * *bumped;
    }
    s.V = ref::view_vector(m_, s.P, s.N);
    if (shadow != 0) {
      lit_.assign(scene_.lights.size(), true);
      for (size_t k = 0; k < shadowed_.size(); ++k)
        if (in_shadow(shadow, k)) lit_[shadowed_[k]] = false;
      return {ref::illuminate(scene_, s, lit_), ref::spot_region(scene_, s.P)};
    }
    return {ref::illuminate(scene_, s), ref::spot_region(scene_, s.P)};
  }

  const Scene& scene_;
  const SceneGeometry& g_;
  const CameraMatrices& m_;
  const ref::SurfaceDetail* detail_;
  const std::vector<size_t> shadowed_;             // scene indices of the shadowed lights
  std::vector<bool> unshadowed_;                   // per scene light: no shadows (empty: all)
  std::vector<bool> lit_;                          // scratch: S_L per scene light at a pixel
  std::vector<std::optional<FlatTerms>> flat_;     // per polygon and side
  std::vector<std::optional<SplitTerms>> vertex_;  // per vertex and side
  std::unordered_map<uint64_t, std::optional<FlatTerms>> detail_flat_;     // per (polygon and side, detail)
  std::unordered_map<uint64_t, std::optional<SplitTerms>> detail_vertex_;  // per (vertex and side, detail)
};

// S_L of every shadowed light at a point of a receiving triangle, as bits of
// a shadow word: the chapter's scan-line shadows (`scanline`, receivers
// built on first use and kept for every pass) or the exact ray test.
class ShadowTest {
 public:
  ShadowTest(const Scene& scene, const SceneGeometry& geometry, const ref::ShadowCasters& casters, bool scanline)
      : scene_(scene), casters_(casters), lights_(shadowed_lights(scene)), scanline_(scanline) {
    if (scanline)
      for (size_t k : lights_) methods_.push_back(std::make_unique<ref::ScanlineShadows>(casters, geometry, scene.lights[k]));
  }
  uint64_t bits(uint32_t triangle, const glm::dvec3& P) {
    uint64_t out = 0;
    for (size_t k = 0; k < lights_.size(); ++k) {
      const bool dark = scanline_ ? methods_[k]->shadowed(triangle, P) : casters_.blocked(scene_.lights[lights_[k]], P);
      if (dark) out |= uint64_t(1) << k;
    }
    return out;
  }

 private:
  const Scene& scene_;
  const ref::ShadowCasters& casters_;
  const std::vector<size_t> lights_;
  const bool scanline_;
  std::vector<std::unique_ptr<ref::ScanlineShadows>> methods_;
};

// The shadows pass: S_L of every shadowed light at each pixel's visible point.
void decide_shadows(const Scene& scene, const SceneGeometry& geometry, ShadowTest& test,
                    const std::vector<TriangleSetup>& setups, const ref::DepthConvention& depth,
                    ReferenceFrame& out) {
  const int W = scene.image.width, H = scene.image.height;
  for (size_t t = 0; t < setups.size(); ++t) {
    if (!setups[t].drawn || setups[t].layer) continue;  // a layer never wins raster
    const DrawTriangle& tri = geometry.triangles[t];
    ref::scan_triangle(setups[t].clip, W, H, [&](const ref::Fragment& f) {
      const size_t p = size_t(f.j) * W + f.i;
      if (out.triangle[p] != int32_t(t)) return;
      out.shadow[p] = test.bits(uint32_t(t), visible_point(geometry, tri, f));
    }, depth);
  }
}

// Bit 31: beyond a depth-cue step (df = db), where s jumps from sf to sb.
uint32_t depth_cue_region(const Scene& scene, double dist) {
  const auto& dc = scene.depth_cue;
  return dc && dc->front == dc->back && dist > dc->front ? 1u << 31 : 0u;
}


// FNV-1a over 32-bit words: ReferenceFrame::layer_key.
struct KeyHash {
  uint32_t h = 2166136261u;
  void add(uint32_t x) {
    for (int b = 0; b < 4; ++b) h = (h ^ ((x >> (8 * b)) & 0xffu)) * 16777619u;
  }
};

// What the discontinuity mask compares of one surface: its object, its
// polygon where the object is flat shaded, its shadow and region bits.
void add_surface(KeyHash& key, const Scene& scene, const SceneGeometry& g, int32_t triangle, uint64_t shadow,
                 uint32_t region) {
  if (triangle < 0) {
    key.add(0xffffffffu);
    return;
  }
  const DrawTriangle& tri = g.triangles[size_t(triangle)];
  key.add(tri.object);
  key.add(scene.objects[tri.object].shading == Shading::Flat ? tri.polygon : 0xffffffffu);
  key.add(uint32_t(shadow));
  if (shadow >> 32) key.add(uint32_t(shadow >> 32));  // lights 33-64 (the hash of 32 or fewer unchanged)
  key.add(region);
}

// The layers pass (SPEC §8): the fragments of the layer-making triangles in
// front of each pixel's opaque surface (a tie with it goes by triangle
// order, SPEC §1), sorted and cut to max_layers (LayerLists); each kept one
// shaded with its own model, S_L at its own point and depth cue at its own
// distance; composited from the back over `opaque`. Then each layered
// pixel's triangle, region and shadow become the nearest layer's, and
// layers, layer_key and frame.layers are filled.
void composite_layers(const Scene& scene, const SceneGeometry& g, const std::vector<TriangleSetup>& setups,
                      const ref::DepthConvention& depth, const std::vector<double>& nearest,
                      const std::vector<double>& hole, const std::vector<glm::dvec3>& opaque, Shader& shader,
                      ShadowTest* shadow_test, const ref::SurfaceDetail* detail, ReferenceFrame& out) {
  const int W = scene.image.width, H = scene.image.height;
  const size_t pixels = size_t(W) * H;
  const int max_layers = scene.image.max_layers;
  auto in_front = [&](const ref::Fragment& f, size_t p, size_t t) {
    if (f.depth < scene.camera.near || f.depth > scene.camera.far) return false;
    return f.depth < nearest[p] || (f.depth == nearest[p] && int32_t(t) < out.triangle[p]);
  };
  auto each_layer_fragment = [&](const auto& visit) {
    for (size_t t = 0; t < setups.size(); ++t) {
      if (!setups[t].drawn || !setups[t].layer) continue;
      ref::scan_triangle(setups[t].clip, W, H, [&](const ref::Fragment& f) {
        const size_t p = size_t(f.j) * W + f.i;
        if (in_front(f, p, t)) visit(t, p, f);
      }, depth);
    }
  };
  ref::LayerLists lists(pixels);
  each_layer_fragment([&](size_t, size_t p, const ref::Fragment&) { lists.count(p); });
  lists.allocate();
  each_layer_fragment([&](size_t t, size_t p, const ref::Fragment& f) { lists.add(p, f.depth, uint32_t(t)); });
  lists.finish(max_layers);

  // Shade each kept layer.
  std::vector<ref::Layer> layer(lists.slots());
  std::vector<uint64_t> layer_shadow(lists.slots(), 0);
  std::vector<uint32_t> layer_region(lists.slots(), 0);
  each_layer_fragment([&](size_t t, size_t p, const ref::Fragment& f) {
    const std::ptrdiff_t slot = lists.find(p, uint32_t(t));
    if (slot < 0) return;  // beyond max_layers
    const DrawTriangle& tri = g.triangles[t];
    const uint64_t shadow = shadow_test ? shadow_test->bits(uint32_t(t), visible_point(g, tri, f)) : 0u;
    Shaded s = shader.shade(uint32_t(t), tri, setups[t], f, shadow);
    if (scene.depth_cue) s.I = ref::apply_depth_cue(*scene.depth_cue, s.I, f.depth);
    const Material& material = scene.materials[size_t(scene.objects[tri.object].material)];
    const double kt = detail && ref::has_surface_detail(material) ? detail->kt_at(uint32_t(t), f) : material.kt;
    layer[size_t(slot)] = {s.I, kt, material.Ot, material.transparency};
    layer_shadow[size_t(slot)] = shadow;
    layer_region[size_t(slot)] = s.region | depth_cue_region(scene, f.depth);
  });

  // Composite, and describe each pixel for the discontinuity mask.
  LayerStats stats;
  stats.max_layers = max_layers;
  stats.histogram.assign(size_t(max_layers) + 1, 0);
  stats.overflow_pixels = lists.overflow_pixels();
  stats.overflow_fragments = lists.overflow_fragments();
  out.layers.assign(pixels, 0);
  out.layer_key.assign(pixels, 0);
  Image& image = out.frame.linear;
  for (size_t p = 0; p < pixels; ++p) {
    const size_t n = lists.kept(p);
    const uint64_t opaque_shadow = out.shadow.empty() ? 0u : out.shadow[p];
    KeyHash key;
    key.add(uint32_t(n));
    for (size_t k = 0; k < n; ++k) {
      const size_t slot = lists.slot(p, k);
      add_surface(key, scene, g, int32_t(lists.layers(p)[k].triangle), layer_shadow[slot], layer_region[slot]);
    }
    add_surface(key, scene, g, out.triangle[p], opaque_shadow, out.region[p]);
    key.add(hole[p] < nearest[p] ? 1u : 0u);
    out.layer_key[p] = key.h;
    out.layers[p] = uint8_t(n);
    ++stats.histogram[n];
    if (n == 0) continue;
    ++stats.layered_pixels;
    stats.layers += n;
    const size_t first = lists.slot(p, 0);
    const glm::dvec3 I = ref::composite(&layer[first], n, opaque[p]);
    float* rgb = image.rgb.data() + 3 * p;
    for (int c = 0; c < 3; ++c) rgb[c] = float(I[c]);
    out.triangle[p] = int32_t(lists.layers(p)[0].triangle);
    out.region[p] = layer_region[first];
    if (!out.shadow.empty()) out.shadow[p] = layer_shadow[first];
  }
  out.frame.layers = std::move(stats);
}

}  // namespace

ReferenceFrame render_reference(const Scene& scene, const SceneGeometry& geometry,
                                const ref::ShadowCasters* casters, bool force_ray_test) {
  const int W = scene.image.width, H = scene.image.height;
  const CameraMatrices m = camera_matrices(scene.camera, W, H);
  const ref::DepthConvention depth{m.orthographic, scene.camera.near, scene.camera.far};
  const size_t pixels = size_t(W) * H;

  ReferenceFrame out;
  out.triangle.assign(pixels, -1);
  out.region.assign(pixels, 0);
  if (!geometry.detail_faces.empty()) out.detail.assign(pixels, -1);

  // Textures, bump maps and solid textures: pyramids and object frames once.
  auto start = Clock::now();
  std::optional<ref::SurfaceDetail> detail;
  if (ref::has_surface_detail(scene)) {
    out.seam_u.assign(pixels, std::numeric_limits<float>::quiet_NaN());
    out.horizon.assign(pixels, 0);
    detail.emplace(scene, geometry, m);
    out.frame.passes.push_back({"texture_setup", ms_since(start)});
  }

  // Raster: visibility only (opaque surfaces: every one without transparent
  // materials, else also the screen-door ones where they draw).
  start = Clock::now();
  const std::vector<TriangleSetup> setups = setup_triangles(scene, geometry, m);
  std::vector<double> nearest(pixels, std::numeric_limits<double>::infinity());
  const bool transparency = has_transparency(scene);
  std::vector<double> hole;  // per pixel: the nearest screen-door fragment its pattern left out
  if (transparency) hole.assign(pixels, std::numeric_limits<double>::infinity());
  for (size_t t = 0; t < setups.size(); ++t) {
    if (!setups[t].drawn || setups[t].layer) continue;  // a layer never wins raster
    const Material& material = scene.materials[size_t(scene.objects[geometry.triangles[t].object].material)];
    const bool screen_door = is_transparent(material);  // the only transparent kind that is not a layer
    const bool kt_texture = screen_door && material.texture_for(TextureTarget::kt) != nullptr;
    ref::scan_triangle(setups[t].clip, W, H, [&](const ref::Fragment& f) {
      const size_t p = size_t(f.j) * W + f.i;
      // SPEC §1: depth test "less" among near ≤ dist ≤ far.
      if (f.depth < scene.camera.near || f.depth > scene.camera.far) return;
      const double kt = kt_texture ? detail->kt_at(uint32_t(t), f) : material.kt;
      if (screen_door && !ref::screen_door_covers(f.i, f.j, kt)) {
        hole[p] = std::min(hole[p], f.depth);
        return;
      }
      if (f.depth < nearest[p]) {
        nearest[p] = f.depth;
        out.triangle[p] = int32_t(t);
      }
    }, depth);
  }
  out.frame.passes.push_back({"raster", ms_since(start)});

  // Shadows: S_L per pixel and shadowed light.
  std::optional<ref::ShadowCasters> own;
  std::optional<ShadowTest> shadow_test;
  if (shadowed_light_count(scene) > 0) {
    if (!casters) {
      start = Clock::now();
      own.emplace(scene, geometry);
      casters = &*own;
      out.frame.passes.push_back({"shadow_bvh", ms_since(start)});
    }
    start = Clock::now();
    out.shadow.assign(pixels, 0);
    const bool scanline = !force_ray_test && ref::use_scanline_shadows(*casters);
    out.shadow_method = scanline ? "scanline" : "raycast";
    shadow_test.emplace(scene, geometry, *casters, scanline);
    decide_shadows(scene, geometry, *shadow_test, setups, depth, out);
    out.frame.passes.push_back({"shadows", ms_since(start)});
  }

  // Shade: each pixel once, by the triangle that won it.
  start = Clock::now();
  Image& image = out.frame.linear;
  image = Image(W, H);
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) image.rgb[3 * p + c] = float(scene.image.background[c]);
  Shader shader(scene, geometry, m, detail ? &*detail : nullptr);
  // With transparency, the opaque colour is also kept in double for the
  // composite (layer triangles never won raster, so they are skipped).
  std::vector<glm::dvec3> opaque;
  if (transparency) opaque.assign(pixels, scene.image.background);
  for (size_t t = 0; t < setups.size(); ++t) {
    if (!setups[t].drawn || setups[t].layer) continue;
    const DrawTriangle& tri = geometry.triangles[t];
    ref::scan_triangle(setups[t].clip, W, H, [&](const ref::Fragment& f) {
      const size_t p = size_t(f.j) * W + f.i;
      if (out.triangle[p] != int32_t(t)) return;
      Shaded s = shader.shade(uint32_t(t), tri, setups[t], f, out.shadow.empty() ? 0u : out.shadow[p]);
      if (scene.depth_cue) s.I = ref::apply_depth_cue(*scene.depth_cue, s.I, f.depth);
      float* rgb = image.at(f.i, f.j);
      for (int c = 0; c < 3; ++c) rgb[c] = float(s.I[c]);
      out.region[p] = s.region | depth_cue_region(scene, f.depth);
      if (!out.detail.empty()) out.detail[p] = s.detail;
      if (transparency) opaque[p] = s.I;
      if (detail) {
        out.seam_u[p] = float(detail->seam_u(uint32_t(t), f));
        out.horizon[p] = detail->footprint_at_horizon(uint32_t(t), f) ? 1 : 0;
      }
    }, depth);
  }
  out.frame.passes.push_back({"shade", ms_since(start)});

  if (transparency) {
    start = Clock::now();
    composite_layers(scene, geometry, setups, depth, nearest, hole, opaque, shader,
                     shadow_test ? &*shadow_test : nullptr, detail ? &*detail : nullptr, out);
    out.frame.passes.push_back({"layers", ms_since(start)});
  }
  return out;
}

}  // namespace clshade
