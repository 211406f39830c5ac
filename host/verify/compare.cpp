// `clshade check`: how far a backend's image is from the reference, over all
// pixels and over the smooth ones. Near a discontinuity (a silhouette, a flat
// polygon's border, a spot cone's rim, a depth-cue step, a shadow's edge, a
// transparent layer's edge, a screen-door pattern, a texture's atan2 seam,
// a detail polygon's edge) a
// sub-pixel shift of the edge changes a pixel completely, so those pixels are
// reported apart.
#include "verify/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "base/errors.h"

namespace clshade {

namespace {

// What a pixel shows, as far as discontinuities go: the object (or the
// background), the polygon where the object is flat shaded, the region bits,
// the shadow bits, the transparent layers.
struct PixelClass {
  int64_t object = -1;
  int64_t polygon = -1;
  uint32_t region = 0;
  uint64_t shadow = 0;
  uint32_t layers = 0, layer_key = 0;
  bool horizon = false;  // an area-filtered footprint reaches the horizon
  float seam_u = std::numeric_limits<float>::quiet_NaN();  // raw atan2 u, NaN where none
  int32_t detail = -1;   // the detail polygon shown (SPEC §6), -1 where none
  bool operator!=(const PixelClass& o) const {
    return object != o.object || polygon != o.polygon || region != o.region || shadow != o.shadow ||
           layers != o.layers || layer_key != o.layer_key || horizon != o.horizon || detail != o.detail ||
           std::abs(seam_u - o.seam_u) > 0.5f;  // across the atan2 seam (false where either is NaN)
  }
};

PixelClass classify(const DiscontinuityInputs& in, size_t p) {
  PixelClass c;
  const int32_t t = (*in.triangle)[p];
  if (t >= 0) {
    c.object = in.triangle_object[size_t(t)];
    if (in.object_flat[size_t(c.object)]) c.polygon = in.triangle_polygon[size_t(t)];
  }
  if (in.region) c.region = (*in.region)[p];
  if (in.shadow && !in.shadow->empty()) c.shadow = (*in.shadow)[p];
  if (in.layers && !in.layers->empty()) c.layers = (*in.layers)[p];
  if (in.layer_key && !in.layer_key->empty()) c.layer_key = (*in.layer_key)[p];
  if (in.seam_u && !in.seam_u->empty()) c.seam_u = (*in.seam_u)[p];
  if (in.horizon && !in.horizon->empty()) c.horizon = (*in.horizon)[p] != 0;
  if (in.detail && !in.detail->empty()) c.detail = (*in.detail)[p];
  return c;
}

// Accumulates one ErrorStats.
struct Accumulator {
  size_t values = 0, off = 0;
  double max_abs = 0, sum_sq = 0;

  void add(float test, float ref, uint8_t test8, uint8_t ref8) {
    const double diff = std::abs(double(test) - double(ref));
    ++values;
    max_abs = std::max(max_abs, diff);
    sum_sq += diff * diff;
    if (std::abs(int(test8) - int(ref8)) > 1) ++off;
  }

  ErrorStats stats() const {
    ErrorStats s;
    s.values = values;
    if (values == 0) {
      s.psnr = std::numeric_limits<double>::infinity();
      return s;
    }
    const double mse = sum_sq / double(values);
    s.max_abs = max_abs;
    s.rmse = std::sqrt(mse);
    // Peak 1: the mapped values are in [0, 1].
    s.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
    s.count_8bit_off = off;
    s.share_8bit_off = double(off) / double(values);
    return s;
  }
};

// Vertex neighbourhoods of the mesh (compressed rows): the vertices that
// share a triangle with each vertex, sorted.
struct VertexNeighbours {
  std::vector<uint32_t> first, list;

  explicit VertexNeighbours(const std::vector<std::array<uint32_t, 3>>& triangles) {
    uint32_t n = 0;
    for (const auto& t : triangles)
      for (uint32_t v : t) n = std::max(n, v + 1);
    std::vector<std::vector<uint32_t>> adj(n);
    for (const auto& t : triangles)
      for (int k = 0; k < 3; ++k) {
        adj[t[k]].push_back(t[(k + 1) % 3]);
        adj[t[k]].push_back(t[(k + 2) % 3]);
      }
    first.assign(size_t(n) + 1, 0);
    for (uint32_t v = 0; v < n; ++v) {
      std::sort(adj[v].begin(), adj[v].end());
      adj[v].erase(std::unique(adj[v].begin(), adj[v].end()), adj[v].end());
      first[v + 1] = first[v] + uint32_t(adj[v].size());
      list.insert(list.end(), adj[v].begin(), adj[v].end());
    }
  }
  bool adjacent(uint32_t a, uint32_t b) const {
    return std::binary_search(list.begin() + first[a], list.begin() + first[a + 1], b);
  }
};

// Two visible triangles of one object belong to one continuous surface when
// they lie within two rings of each other in the mesh: a vertex of one is a
// vertex of the other or shares a triangle with one. The 3×3 neighbourhood
// spans at most 1.5 pixels, and a straight path that short crosses at most
// four edges of triangles half a pixel wide or more, which keeps it within
// two rings; triangles farther apart that meet on screen are one surface
// occluding another (an inner silhouette) or surfaces crossing. (A crease
// splits vertices, so its two sides are not one surface either: shading
// jumps there.)
bool one_surface(const DiscontinuityInputs& in, const VertexNeighbours* nb, int32_t a, int32_t b) {
  if (a == b || a < 0 || b < 0 || in.triangle_vertices.empty()) return true;
  const auto& va = in.triangle_vertices[size_t(a)];
  const auto& vb = in.triangle_vertices[size_t(b)];
  for (uint32_t x : va)
    for (uint32_t y : vb)
      if (x == y || nb->adjacent(x, y)) return true;
  return false;
}

}  // namespace

std::vector<uint8_t> discontinuity_mask(const DiscontinuityInputs& in) {
  const size_t pixels = size_t(in.width) * in.height;
  if (!in.triangle || in.triangle->size() != pixels || (in.region && in.region->size() != pixels) ||
      (in.shadow && !in.shadow->empty() && in.shadow->size() != pixels) ||
      (in.layers && !in.layers->empty() && in.layers->size() != pixels) ||
      (in.layer_key && !in.layer_key->empty() && in.layer_key->size() != pixels) ||
      (in.seam_u && !in.seam_u->empty() && in.seam_u->size() != pixels) ||
      (in.horizon && !in.horizon->empty() && in.horizon->size() != pixels) ||
      (in.detail && !in.detail->empty() && in.detail->size() != pixels))
    throw RenderError("discontinuity_mask: buffers do not match the image size");
  std::vector<PixelClass> classes(pixels);
  for (size_t p = 0; p < pixels; ++p) classes[p] = classify(in, p);
  const VertexNeighbours neighbours(in.triangle_vertices);

  std::vector<uint8_t> mask(pixels, 0);
  for (int j = 0; j < in.height; ++j)
    for (int i = 0; i < in.width; ++i) {
      const size_t p = size_t(j) * in.width + i;
      const PixelClass& here = classes[p];
      for (int dj = -1; dj <= 1 && !mask[p]; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || nj < 0 || ni >= in.width || nj >= in.height) continue;
          const size_t q = size_t(nj) * in.width + ni;
          if (classes[q] != here || !one_surface(in, &neighbours, (*in.triangle)[p], (*in.triangle)[q])) {
            mask[p] = 1;
            break;
          }
        }
    }
  return mask;
}

Comparison compare_images(const Image& test, const Image& reference, const ImageSettings& settings,
                          const std::vector<uint8_t>& discontinuity) {
  if (test.width != reference.width || test.height != reference.height)
    throw RenderError("cannot compare a " + std::to_string(test.width) + "x" + std::to_string(test.height) +
                      " image with a " + std::to_string(reference.width) + "x" +
                      std::to_string(reference.height) + " reference");
  const size_t pixels = size_t(test.width) * test.height;
  if (!discontinuity.empty() && discontinuity.size() != pixels)
    throw RenderError("compare_images: the discontinuity mask does not match the image size");

  // Both sides as they would be stored: mapped to [0, 1], then encoded.
  const Image a = apply_mapping(test, settings.mapping);
  const Image b = apply_mapping(reference, settings.mapping);
  const std::vector<uint8_t> a8 = encode_8bit(a, settings.encoding);
  const std::vector<uint8_t> b8 = encode_8bit(b, settings.encoding);

  Accumulator all, smooth;
  for (size_t p = 0; p < pixels; ++p) {
    const bool is_smooth = discontinuity.empty() || discontinuity[p] == 0;
    for (size_t k = 3 * p; k < 3 * p + 3; ++k) {
      all.add(a.rgb[k], b.rgb[k], a8[k], b8[k]);
      if (is_smooth) smooth.add(a.rgb[k], b.rgb[k], a8[k], b8[k]);
    }
  }
  return {all.stats(), smooth.stats()};
}

}  // namespace clshade
