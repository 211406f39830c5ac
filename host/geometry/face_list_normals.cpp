#include "geometry/face_list_normals.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include "base/parallel_for.h"
#include "geometry/polygon.h"

namespace clshade {
namespace {

// The corners of face f, from its first (the order OpenMesh's fh_range gives
// and Newell's sum follows).
void face_ring(const FaceList& m, uint32_t f, std::vector<glm::dvec3>& ring) {
  ring.clear();
  for (uint32_t i = m.face_start[f]; i < m.face_start[f + 1]; ++i) ring.push_back(m.position(m.corners[i]));
}

// Position of vertex v among face f's corners (v is on f exactly once).
uint32_t corner_of(const FaceList& m, uint32_t f, uint32_t v) {
  uint32_t i = m.face_start[f];
  while (m.corners[i] != v) ++i;
  return i;
}

// The corners before and after corner i of face f.
void neighbours(const FaceList& m, uint32_t f, uint32_t i, uint32_t& prev, uint32_t& next) {
  const uint32_t b = m.face_start[f], e = m.face_start[f + 1];
  prev = m.corners[i == b ? e - 1 : i - 1];
  next = m.corners[i + 1 == e ? b : i + 1];
}

// geometry/normals.cpp's interior_angle: the corner at v between the edges
// to prev and next, in (π, 2π) at a reflex corner of a face with normal n.
double interior_angle(const glm::dvec3& prev, const glm::dvec3& v, const glm::dvec3& next, const glm::dvec3& n) {
  const glm::dvec3 a = prev - v, b = next - v;
  const glm::dvec3 c = glm::cross(b, a);
  const double angle = std::atan2(glm::length(c), glm::dot(a, b));
  return glm::dot(c, n) < 0 ? 2 * M_PI - angle : angle;
}

// One vertex's fan test (is_manifold): `link` holds (prev, next) per face.
bool one_fan(std::vector<std::pair<uint32_t, uint32_t>>& link) {
  const size_t k = link.size();
  std::sort(link.begin(), link.end());  // by prev: each edge prev → v once
  for (size_t i = 1; i < k; ++i)
    if (link[i].first == link[i - 1].first) return false;
  const auto by_prev = [&](uint32_t p) -> long {
    const auto it = std::lower_bound(link.begin(), link.end(), std::make_pair(p, 0u));
    return it != link.end() && it->first == p ? long(it - link.begin()) : -1;
  };
  // Each edge v → next once, too.
  std::vector<uint32_t> nexts(k);
  for (size_t i = 0; i < k; ++i) nexts[i] = link[i].second;
  std::sort(nexts.begin(), nexts.end());
  if (std::adjacent_find(nexts.begin(), nexts.end()) != nexts.end()) return false;
  // Walk the fan from its open end (a face whose next edge has no face
  // after it), or anywhere on a closed one; one fan visits every face.
  long start = 0;
  for (size_t i = 0; i < k; ++i)
    if (!std::binary_search(nexts.begin(), nexts.end(), link[i].first)) start = long(i);  // nothing before it
  size_t seen = 1;
  for (long i = by_prev(link[size_t(start)].second); i >= 0 && i != start && seen <= k; i = by_prev(link[size_t(i)].second))
    ++seen;
  return seen == k;
}

}  // namespace

VertexFaces vertex_faces(const FaceList& m) {
  VertexFaces out;
  out.start.assign(m.vertex_count() + 1, 0);
  for (uint32_t v : m.corners) ++out.start[v + 1];
  for (size_t v = 0; v < m.vertex_count(); ++v) out.start[v + 1] += out.start[v];
  out.faces.resize(m.corners.size());
  std::vector<uint32_t> fill(out.start.begin(), out.start.end() - 1);
  for (uint32_t f = 0; f < m.face_count(); ++f)
    for (uint32_t i = m.face_start[f]; i < m.face_start[f + 1]; ++i) out.faces[fill[m.corners[i]]++] = f;
  return out;
}

bool is_manifold(const FaceList& m, const VertexFaces& around) {
  std::atomic<bool> ok{true};
  parallel_for(m.vertex_count(), [&](size_t v) {
    if (!ok.load(std::memory_order_relaxed)) return;
    thread_local std::vector<std::pair<uint32_t, uint32_t>> link;
    link.clear();
    for (uint32_t j = around.start[v]; j < around.start[v + 1]; ++j) {
      const uint32_t f = around.faces[j];
      uint32_t prev, next;
      neighbours(m, f, corner_of(m, f, uint32_t(v)), prev, next);
      link.emplace_back(prev, next);
    }
    if (!link.empty() && !one_fan(link)) ok.store(false, std::memory_order_relaxed);
  });
  return ok;
}

// Faces in order, each adding its term to the sums of its corners' vertices:
// every sum gets its terms in increasing face order. Thread t of n owns the
// vertices [t·V/n, (t+1)·V/n) and adds only to those (faces with corners in
// two ranges are computed by both), so the sums are the same on any number
// of threads, and the faces are read in order rather than gathered around
// each vertex.
std::optional<FaceListNormals> smooth_face_list_normals(const FaceList& m, NormalWeighting weighting) {
  FaceListNormals out;
  out.zero_area.assign(m.face_count(), 0);
  out.normals.assign(m.vertex_count(), glm::dvec3(0.0));
  std::vector<char> lit(m.vertex_count(), 0);  // on a face of non-zero area
  const size_t threads = m.vertex_count() < kParallelMinimum ? 1 : host_threads();
  const size_t block = (m.vertex_count() + threads - 1) / threads;
  const auto owned_range = [&](size_t t) {
    const uint32_t lo = uint32_t(std::min(m.vertex_count(), t * block));
    const uint32_t hi = uint32_t(std::min(m.vertex_count(), (t + 1) * block));
    std::vector<glm::dvec3> ring;
    for (uint32_t f = 0; f < m.face_count(); ++f) {
      const uint32_t b = m.face_start[f], e = m.face_start[f + 1];
      bool mine = false;
      for (uint32_t i = b; i < e && !mine; ++i) mine = m.corners[i] >= lo && m.corners[i] < hi;
      if (!mine) continue;
      face_ring(m, f, ring);
      const glm::dvec3 n = newell_vector(ring);
      const bool zero = is_zero_area(ring, n);
      if (m.corners[b] >= lo && m.corners[b] < hi) out.zero_area[f] = zero;  // one writer per face
      if (zero) continue;
      const glm::dvec3 unit = n * (1.0 / glm::length(n));
      const double area = glm::length(n) / 2;
      for (uint32_t i = b; i < e; ++i) {
        const uint32_t v = m.corners[i];
        if (v < lo || v >= hi) continue;
        double w = 1.0;
        if (weighting == NormalWeighting::Area) {
          w = area;
        } else if (weighting == NormalWeighting::Angle) {
          const uint32_t k = i - b, count = e - b;
          w = interior_angle(ring[(k + count - 1) % count], ring[k], ring[(k + 1) % count], unit);
        }
        out.normals[v] += w * unit;
        lit[v] = 1;
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(owned_range, t);
  owned_range(0);
  for (std::thread& th : pool) th.join();
  std::atomic<bool> zero_sum{false};
  parallel_for(m.vertex_count(), [&](size_t v) {
    if (!lit[v]) return;
    const glm::dvec3 n = normalised_or(out.normals[v], glm::dvec3(0.0));
    if (n == glm::dvec3(0.0)) zero_sum.store(true, std::memory_order_relaxed);
    out.normals[v] = n;
  });
  if (zero_sum) return std::nullopt;
  for (char l : lit) out.unlit_vertices += !l;
  return out;
}

}  // namespace clshade
