#include "opencl/shadow_geometry.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "base/errors.h"
#include "geometry/float_weld.h"

namespace clshade::cl_runtime {

namespace {

glm::dvec3 dvec(const cls_float4& v) { return {v.x, v.y, v.z}; }

// Möller–Trumbore: the parameter t of the line o + t·d on triangle abc, or NaN.
double line_triangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b,
                     const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  if (det == 0) return std::numeric_limits<double>::quiet_NaN();
  const glm::dvec3 tv = o - a;
  const double u = glm::dot(tv, pv) / det;
  const glm::dvec3 qv = glm::cross(tv, e1);
  const double v = glm::dot(d, qv) / det;
  if (u < 0 || v < 0 || u + v > 1) return std::numeric_limits<double>::quiet_NaN();
  return glm::dot(e2, qv) / det;
}

}  // namespace

ShadowTopology build_shadow_topology(const Scene& scene, const SceneGeometry& g) {
  ShadowTopology t;
  FloatWelder weld(g);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  std::unordered_map<uint64_t, uint32_t> edge_of;
  std::vector<uint32_t> edge_uses;
  for (size_t o = 0; o < g.objects.size(); ++o) {
    const ObjectRange& r = g.objects[o];
    for (uint32_t k = 0; k < r.triangle_count; ++k) {
      const uint32_t tri = r.first_triangle + k;
      const DrawTriangle& d = g.triangles[tri];
      for (uint32_t v : d.v) {
        lo = glm::min(lo, g.vertices[v].position);
        hi = glm::max(hi, g.vertices[v].position);
      }
      if (!scene.objects[o].casts_shadows) continue;
      const uint32_t w[3] = {weld(d.v[0]), weld(d.v[1]), weld(d.v[2])};
      if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;  // no area: never faces a light
      ClsCaster c{w[0], w[1], w[2], tri, {0, 0, 0}, 0};
      for (int e = 0; e < 3; ++e) {
        const uint32_t x = w[e], y = w[(e + 1) % 3], u = std::min(x, y), v = std::max(x, y);
        auto [it, fresh] = edge_of.emplace((uint64_t(u) << 32) | v, uint32_t(t.edges.size()));
        if (fresh) {
          t.edges.push_back(ClsShadowEdge{u, v, 0, 0});
          edge_uses.push_back(0);
        }
        ++t.edges[it->second].count;
        c.edge[e] = int32_t(it->second + 1) * (x == u ? 1 : -1);
      }
      if (t.casters.size() >= uint32_t(INT32_MAX)) throw RenderError("too many casting triangles for the shadow volumes");
      t.casters.push_back(c);
    }
  }
  for (const glm::vec3& p : weld.positions()) t.positions.push_back(cls_float4{p.x, p.y, p.z, 1.0f});
  uint32_t first = 0;
  for (ClsShadowEdge& e : t.edges) {
    e.first = first;
    first += e.count;
  }
  t.incidence.resize(first);
  for (size_t i = 0; i < t.casters.size(); ++i)
    for (int x : t.casters[i].edge) {
      const uint32_t e = uint32_t(std::abs(x) - 1);
      t.incidence[t.edges[e].first + edge_uses[e]++] = int32_t(i + 1) * (x > 0 ? 1 : -1);
    }
  t.epsilon = lo.x <= hi.x ? 1e-6 * glm::length(hi - lo) : 0.0;
  return t;
}

cls_float4 shadow_light_vector(const Light& l) {
  if (l.type == LightType::Directional)
    return cls_float4{float(l.direction.x), float(l.direction.y), float(l.direction.z), 0.0f};
  return cls_float4{float(l.position.x), float(l.position.y), float(l.position.z), 1.0f};
}

std::vector<int> caster_facing(const ShadowTopology& t, const Light& light) {
  const cls_float4 lv = shadow_light_vector(light);
  const glm::dvec3 L(lv.x, lv.y, lv.z);
  std::vector<int> facing(t.casters.size());
  for (size_t i = 0; i < t.casters.size(); ++i) {
    const ClsCaster& c = t.casters[i];
    const glm::dvec3 a = dvec(t.positions[c.a]), b = dvec(t.positions[c.b]), cc = dvec(t.positions[c.c]);
    const glm::dvec3 toward = lv.w != 0 ? L - a : -L;
    const double s = glm::dot(glm::cross(b - a, cc - a), toward);
    facing[i] = s > 0 ? 1 : (s < 0 ? -1 : 0);
  }
  return facing;
}

std::vector<int> edge_multiplicity(const ShadowTopology& t, const std::vector<int>& facing) {
  std::vector<int> m(t.edges.size(), 0);
  for (size_t e = 0; e < t.edges.size(); ++e)
    for (uint32_t k = 0; k < t.edges[e].count; ++k) {
      const int x = t.incidence[t.edges[e].first + k];
      m[e] += x > 0 ? facing[size_t(x - 1)] : -facing[size_t(-x - 1)];
    }
  return m;
}

int volumes_containing(const ShadowTopology& t, const Light& light, const glm::dvec3& point) {
  return count_volumes_at(t, light, point).volumes;
}

VolumeCount count_volumes_at(const ShadowTopology& t, const Light& light, const glm::dvec3& point) {
  const bool directional = light.type == LightType::Directional;
  const glm::dvec3 d = directional ? -light.direction : light.position - point;
  constexpr double kTie = 1e-6;  // far above double's rounding, far below anything a scene means
  VolumeCount r;
  for (const ClsCaster& c : t.casters) {
    const glm::dvec3 a = dvec(t.positions[c.a]), b = dvec(t.positions[c.b]), cc = dvec(t.positions[c.c]);
    const double s = line_triangle(point, d, a, b, cc);
    if (s > 0 && (directional || s < 1)) ++r.volumes;
    if (!r.clear) continue;
    // the same test with the triangle grown and shrunk by the margin: a
    // segment that meets one but not the other passes near its boundary
    const glm::dvec3 e1 = b - a, e2 = cc - a, pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    const double size = glm::length(e1) * glm::length(e2) * glm::length(d);
    if (std::abs(det) <= kTie * size) {  // the segment (nearly) in the caster's plane
      const glm::dvec3 n = glm::cross(e1, e2);
      const double nn = glm::length(n);
      const double far = directional ? 0 : std::abs(glm::dot(n, light.position - a));
      if (nn > 0 && std::abs(glm::dot(n, point - a)) <= kTie * nn * glm::length(d) && far <= kTie * nn * glm::length(d))
        r.clear = false;
      continue;
    }
    const glm::dvec3 tv = point - a, qv = glm::cross(tv, e1);
    const double u = glm::dot(tv, pv) / det, v = glm::dot(d, qv) / det, st = glm::dot(e2, qv) / det;
    const bool inside_grown = u >= -kTie && v >= -kTie && u + v <= 1 + kTie;
    const bool inside_shrunk = u > kTie && v > kTie && u + v < 1 - kTie;
    const bool on_segment_grown = st > -kTie && (directional || st < 1 + kTie);
    const bool on_segment_shrunk = st > kTie && (directional || st < 1 - kTie);
    if (inside_grown && on_segment_grown && !(inside_shrunk && on_segment_shrunk)) r.clear = false;
  }
  return r;
}

}  // namespace clshade::cl_runtime
