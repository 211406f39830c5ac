#include "shadow_volumes.h"

#include <unordered_map>

#include "geometry/float_weld.h"
#include "shadow_ray_test.h"

namespace clshade::peer {

ShadowCasters::ShadowCasters(const Scene& scene, const SceneGeometry& g, bool closed_form)
    : orthographic_(scene.camera.projection == Projection::Orthographic) {
  const Bounds box = drawn_bounds(g);
  box_centre_ = 0.5 * (box.lo + box.hi);
  box_diagonal_ = box.diagonal();
  FloatWelder weld(g);  // the float positions the GL draws
  std::unordered_map<uint64_t, uint32_t> edge_ids;
  std::vector<uint32_t> triangle_object;
  for (const DrawTriangle& t : g.triangles) {
    if (!scene.objects[t.object].casts_shadows) continue;
    Triangle tri;
    const Object& object = scene.objects[t.object];
    tri.geometry_stage = object.shading == Shading::Gouraud && object.interpolation == Interpolation::Screen;
    any_geometry_stage_ |= tri.geometry_stage;
    for (int k = 0; k < 3; ++k) tri.v[size_t(k)] = weld(t.v[size_t(k)]);
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri.v[size_t(k)], b = tri.v[size_t((k + 1) % 3)];
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      auto [it, added] = edge_ids.emplace((uint64_t(lo) << 32) | hi, uint32_t(edges_.size()));
      if (added) edges_.push_back({lo, hi});
      tri.edge[size_t(k)] = it->second;
      tri.sign[size_t(k)] = a < b ? 1 : -1;  // a == b (a collapsed edge) extrudes to nothing either way
    }
    tri.closed = false;
    triangles_.push_back(tri);
    triangle_object.push_back(t.object);
  }
  positions_ = weld.positions();
  if (!closed_form) return;
  // Closed objects: every edge used exactly twice, in opposite directions, by one object.
  std::vector<int> uses(edges_.size(), 0), direction(edges_.size(), 0);
  std::vector<uint32_t> owner(edges_.size(), UINT32_MAX);
  std::vector<uint8_t> open(scene.objects.size(), 0), casts(scene.objects.size(), 0);
  for (size_t i = 0; i < triangles_.size(); ++i) {
    casts[triangle_object[i]] = 1;
    for (int k = 0; k < 3; ++k) {
      const uint32_t e = triangles_[i].edge[size_t(k)];
      ++uses[e];
      direction[e] += triangles_[i].sign[size_t(k)];
      if (owner[e] != UINT32_MAX && owner[e] != triangle_object[i]) open[owner[e]] = open[triangle_object[i]] = 1;
      owner[e] = triangle_object[i];
    }
  }
  for (size_t e = 0; e < edges_.size(); ++e)
    if (uses[e] != 2 || direction[e] != 0 || edges_[e].lo == edges_[e].hi) open[owner[e]] = 1;
  for (size_t o = 0; o < scene.objects.size(); ++o) closed_objects_ += casts[o] && !open[o];
  for (size_t i = 0; i < triangles_.size(); ++i) triangles_[i].closed = !open[triangle_object[i]];
  for (size_t e = 0; e < edges_.size(); ++e) edges_[e].closed = !open[owner[e]];
}

float ShadowCasters::orthographic_reach(const Light& light) const {
  return light.type == LightType::Directional ? float(2 * box_diagonal_)
                                              : float(glm::length(light.position - box_centre_) + box_diagonal_);
}

void ShadowCasters::build(const Light& light, ShadowVolume& out) const {
  const bool directional = light.type == LightType::Directional;
  const glm::vec3 Lp(light.position), d(glm::normalize(light.direction));
  const uint32_t N = uint32_t(positions_.size());  // vertex N + i: vertex i extruded

  facing_.resize(triangles_.size());
  multiplicity_.assign(edges_.size(), 0);
  for (size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    const glm::vec3 &a = positions_[t.v[0]], &b = positions_[t.v[1]], &c = positions_[t.v[2]];
    const glm::vec3 n = glm::cross(b - a, c - a);
    const glm::vec3 to_light = directional ? -d : Lp - a;
    // The one facing decision, used for the caps and for the edges alike.
    const int8_t f = glm::dot(n, to_light) > 0 ? 1 : -1;
    facing_[i] = f;
    for (int k = 0; k < 3; ++k) multiplicity_[t.edge[size_t(k)]] += f * t.sign[size_t(k)];
  }

  std::vector<uint32_t>& x = out.indices;
  x.clear();
  // Near caps: light-facing first, then flipped, each in its own vertex
  // order; those drawn through the geometry stage after the others.
  size_t batch[2][2] = {{0, 0}, {0, 0}};  // [geometry stage][flipped]
  for (int geom = 0; geom < 2; ++geom)
    for (int flipped = 0; flipped < 2; ++flipped)
      for (size_t i = 0; i < triangles_.size(); ++i)
        if ((facing_[i] < 0) == bool(flipped) && triangles_[i].geometry_stage == bool(geom) &&
            !(flipped && triangles_[i].closed)) {  // closed form: no near caps for back-facing triangles
          x.insert(x.end(), triangles_[i].v.begin(), triangles_[i].v.end());
          ++batch[geom][flipped];
        }
  out.facing_caps = batch[0][0] + batch[1][0];
  out.flipped_caps = batch[0][1] + batch[1][1];
  out.facing_caps_geom = batch[1][0];
  out.flipped_caps_geom = batch[1][1];
  const size_t sides_start = x.size();
  // Far caps: the oriented triangle seen from beyond, i.e. reversed (a, c, b)
  // for a light-facing one, (a, b, c) for a flipped one. A directional light
  // sends a whole cap to one point at infinity: nothing to draw.
  const bool finite = !directional || orthographic_;
  if (finite)
    for (size_t i = 0; i < triangles_.size(); ++i) {
      const Triangle& t = triangles_[i];
      if (t.closed && facing_[i] > 0) continue;  // closed form: far caps of back-facing triangles only
      x.push_back(N + t.v[0]);
      x.push_back(N + (facing_[i] > 0 ? t.v[2] : t.v[1]));
      x.push_back(N + (facing_[i] > 0 ? t.v[1] : t.v[2]));
    }
  // Silhouette quads: an oriented edge u → v (the volume on its left as seen
  // from the light) bounds the volume with the outward quad (v, u, u∞, v∞),
  // drawn |m| times.
  out.silhouette_edges = out.silhouette_quads = 0;
  for (size_t e = 0; e < edges_.size(); ++e) {
    const int m = edges_[e].closed ? multiplicity_[e] / 2 : multiplicity_[e];  // closed: 0 or ±2
    if (m == 0) continue;
    ++out.silhouette_edges;
    out.silhouette_quads += size_t(std::abs(m));
    const uint32_t u = m > 0 ? edges_[e].lo : edges_[e].hi, v = m > 0 ? edges_[e].hi : edges_[e].lo;
    for (int k = 0; k < std::abs(m); ++k) {
      x.insert(x.end(), {v, u, N + u});
      if (finite) x.insert(x.end(), {v, N + u, N + v});  // else u∞ = v∞
    }
  }
  out.sides_and_far_caps = (x.size() - sides_start) / 3;
}

bool ShadowCasters::is_closed(const Light& light, const ShadowVolume& vol) const {
  const uint32_t N = uint32_t(positions_.size());
  const bool apex = light.type == LightType::Directional && !orthographic_;
  auto id = [&](uint32_t i) { return apex && i >= N ? N : i; };
  std::unordered_map<uint64_t, int> balance;  // directed edge a → b: +1, b → a: -1, keyed by (min, max)
  auto add = [&](uint32_t a, uint32_t b) {
    a = id(a);
    b = id(b);
    if (a == b) return;
    balance[(uint64_t(std::min(a, b)) << 32) | std::max(a, b)] += a < b ? 1 : -1;
  };
  const size_t facing = vol.facing_caps - vol.facing_caps_geom, flipped = vol.flipped_caps - vol.flipped_caps_geom;
  // Batches in order: facing, flipped, facing (geometry stage), flipped (geometry stage), the rest.
  const size_t ends[5] = {facing, facing + flipped, facing + flipped + vol.facing_caps_geom,
                          vol.facing_caps + vol.flipped_caps, vol.indices.size() / 3};
  for (size_t t = 0, batch = 0; t < vol.indices.size() / 3; ++t) {
    while (t >= ends[batch]) ++batch;
    const uint32_t* v = &vol.indices[3 * t];
    const bool reverse = batch == 1 || batch == 3;  // flipped caps: drawn in their own winding
    if (reverse) {
      add(v[0], v[2]);
      add(v[2], v[1]);
      add(v[1], v[0]);
    } else {
      add(v[0], v[1]);
      add(v[1], v[2]);
      add(v[2], v[0]);
    }
  }
  for (const auto& [edge, b] : balance)
    if (b != 0) return false;
  return true;
}

}  // namespace clshade::peer
