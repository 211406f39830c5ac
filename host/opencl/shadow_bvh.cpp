#include "opencl/shadow_bvh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "base/timing.h"

namespace clshade::cl_runtime {

namespace {

struct Box {
  std::array<float, 3> lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::max()};
  std::array<float, 3> hi{-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          -std::numeric_limits<float>::max()};
  void grow(const Box& b) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], b.lo[a]), hi[a] = std::max(hi[a], b.hi[a]);
  }
  void grow(const std::array<float, 3>& p) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  bool empty() const { return lo[0] > hi[0]; }
  // Half the surface area (the SAH's ratios need no factor 2), in double.
  double area() const {
    if (empty()) return 0;
    const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
    return x * y + y * z + z * x;
  }
};

struct Prim {
  Box box;
  std::array<float, 3> centre;
};

class Builder {
 public:
  Builder(std::vector<Prim>& prims, std::vector<uint32_t>& order, const ShadowBvhOptions& o, ShadowBvh& out)
      : prims_(prims), order_(order), o_(o), out_(out) {}

  // Emits the subtree over order_[b, e) depth first; returns its bounds.
  Box build(uint32_t b, uint32_t e, int depth) {
    out_.depth = std::max(out_.depth, depth);
    const uint32_t self = uint32_t(out_.nodes.size());
    out_.nodes.push_back(ClsBvhNode{});
    Box bounds, centres;
    for (uint32_t i = b; i < e; ++i) bounds.grow(prims_[order_[i]].box), centres.grow(prims_[order_[i]].centre);
    const uint32_t n = e - b;
    uint32_t mid = b;
    if (n > uint32_t(o_.max_leaf) && depth < CLS_BVH_MAX_DEPTH) mid = split(b, e, bounds, centres);
    if (mid == b) {  // a leaf
      set(self, bounds, b, n);
      ++out_.leaves;
      return bounds;
    }
    build(b, mid, depth + 1);
    const uint32_t right = uint32_t(out_.nodes.size());
    build(mid, e, depth + 1);
    set(self, bounds, right, 0);
    return bounds;
  }

 private:
  void set(uint32_t node, const Box& box, uint32_t index, uint32_t count) {
    ClsBvhNode& n = out_.nodes[node];
    n.lo_x = box.lo[0], n.lo_y = box.lo[1], n.lo_z = box.lo[2];
    n.hi_x = box.hi[0], n.hi_y = box.hi[1], n.hi_z = box.hi[2];
    n.index = index;
    n.count = count;
  }

  // The binned SAH's best split of order_[b, e) (partitioned around it), or b
  // when a leaf costs less; the middle when every centre coincides.
  uint32_t split(uint32_t b, uint32_t e, const Box& bounds, const Box& centres) {
    const uint32_t n = e - b;
    const int bins = o_.bins;
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_bin = 0;
    std::vector<Box> bin_box(bins), right_box(bins);
    std::vector<uint32_t> bin_count(bins), right_count(bins);
    for (int a = 0; a < 3; ++a) {
      const double lo = centres.lo[a], extent = double(centres.hi[a]) - lo;
      if (!(extent > 0)) continue;
      std::fill(bin_box.begin(), bin_box.end(), Box{});
      std::fill(bin_count.begin(), bin_count.end(), 0u);
      const double scale = bins / extent;
      for (uint32_t i = b; i < e; ++i) {
        const Prim& p = prims_[order_[i]];
        const int k = std::min(bins - 1, int((p.centre[a] - lo) * scale));
        bin_box[k].grow(p.box);
        ++bin_count[k];
      }
      Box acc;
      uint32_t cnt = 0;
      for (int k = bins - 1; k > 0; --k) {
        acc.grow(bin_box[k]);
        cnt += bin_count[k];
        right_box[k] = acc;
        right_count[k] = cnt;
      }
      Box left;
      uint32_t left_count = 0;
      for (int k = 1; k < bins; ++k) {  // split before bin k
        left.grow(bin_box[k - 1]);
        left_count += bin_count[k - 1];
        if (left_count == 0 || right_count[k] == 0) continue;
        const double cost = left.area() * left_count + right_box[k].area() * right_count[k];
        if (cost < best_cost) best_cost = cost, best_axis = a, best_bin = k;
      }
    }
    const double area = bounds.area();
    if (best_axis < 0) {  // every centre the same point: halve by index
      return b + n / 2;
    }
    // SAH: traversal cost 1, intersection cost 1, relative to the parent's area.
    const double split_cost = 1.0 + (area > 0 ? best_cost / area : double(n));
    if (split_cost >= double(n) && n <= uint32_t(4 * o_.max_leaf)) return b;
    const double lo = centres.lo[best_axis], scale = bins / (double(centres.hi[best_axis]) - lo);
    auto it = std::partition(order_.begin() + b, order_.begin() + e, [&](uint32_t i) {
      return std::min(bins - 1, int((prims_[i].centre[best_axis] - lo) * scale)) < best_bin;
    });
    return uint32_t(it - order_.begin());
  }

  std::vector<Prim>& prims_;
  std::vector<uint32_t>& order_;
  const ShadowBvhOptions& o_;
  ShadowBvh& out_;
};

std::array<float, 3> to_float(const glm::dvec3& p) { return {float(p.x), float(p.y), float(p.z)}; }

}  // namespace

double shadow_epsilon(const SceneGeometry& g) {
  if (g.triangles.empty()) return 0;
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const DrawTriangle& t : g.triangles)
    for (uint32_t v : t.v) lo = glm::min(lo, g.vertices[v].position), hi = glm::max(hi, g.vertices[v].position);
  return 1e-6 * glm::length(hi - lo);
}

ShadowBvh build_shadow_bvh(const Scene& scene, const SceneGeometry& g, const ShadowBvhOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ShadowBvh out;
  std::vector<Prim> prims;
  std::vector<uint32_t> source;  // scene triangle of each prim
  for (uint32_t t = 0; t < g.triangles.size(); ++t) {
    const DrawTriangle& tri = g.triangles[t];
    if (!scene.objects[tri.object].casts_shadows) continue;
    Prim p;
    for (uint32_t v : tri.v) p.box.grow(to_float(g.vertices[v].position));
    for (int a = 0; a < 3; ++a) p.centre[a] = float(0.5 * (double(p.box.lo[a]) + p.box.hi[a]));
    prims.push_back(p);
    source.push_back(t);
  }
  std::vector<uint32_t> order(prims.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  if (!prims.empty()) {
    out.nodes.reserve(2 * prims.size() / size_t(std::max(1, options.max_leaf)) + 1);
    Builder(prims, order, options, out).build(0, uint32_t(prims.size()), 1);
  }
  out.triangles.reserve(order.size());
  for (uint32_t i : order) {
    const uint32_t t = source[i];
    ClsShadowTriangle c{};
    cls_float4* v[3] = {&c.v0, &c.v1, &c.v2};
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& p = g.vertices[g.triangles[t].v[k]].position;
      *v[k] = cls_float4{float(p.x), float(p.y), float(p.z), 0.0f};
    }
    c.triangle = t;
    out.triangles.push_back(c);
  }
  out.build_ms = ms_since(start);
  return out;
}

}  // namespace clshade::cl_runtime
