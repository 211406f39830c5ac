// The transparent layers along each pixel's ray (SPEC §8): every fragment of
// a layer-making triangle in front of the pixel's nearest opaque surface,
// kept per pixel in compressed rows (count, prefix sum, fill: exact, no pool
// to overflow), sorted by (depth, triangle) — SPEC §1's tie order, since a
// lower global triangle is a lower object, then a lower face — and cut to
// the nearest `max_layers`, the rest counted.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace clshade::ref {

class LayerLists {
 public:
  struct Entry {
    double depth;
    uint32_t triangle;
  };

  explicit LayerLists(size_t pixels) : first_(pixels + 1, 0), kept_(pixels, 0) {}

  // First scan: one call per fragment; then allocate(); second scan: add()
  // with the same fragments; then finish().
  void count(size_t p) { ++first_[p + 1]; }
  void allocate();
  void add(size_t p, double depth, uint32_t triangle) { entries_[fill_[p]++] = {depth, triangle}; }
  void finish(int max_layers);

  size_t kept(size_t p) const { return kept_[p]; }
  // The pixel's kept layers, nearest first; kept layer k has the slot
  // slot(p, k) among all kept layers (for what callers keep per layer: at
  // most max_layers per pixel, whatever the depth complexity).
  const Entry* layers(size_t p) const { return entries_.data() + first_[p]; }
  size_t slot(size_t p, size_t k) const { return kept_first_[p] + k; }
  size_t slots() const { return kept_first_.back(); }
  // The slot of triangle t among pixel p's kept layers, or -1 (a triangle
  // covers a pixel centre at most once).
  std::ptrdiff_t find(size_t p, uint32_t triangle) const;

  size_t fragments() const { return entries_.size(); }  // every fragment in front of the opaque surface
  size_t overflow_pixels() const { return overflow_pixels_; }
  size_t overflow_fragments() const { return overflow_fragments_; }

 private:
  std::vector<size_t> first_;     // compressed rows: pixel p's entries are [first_[p], first_[p + 1])
  std::vector<size_t> fill_;      // during the second scan
  std::vector<uint8_t> kept_;     // ≤ 64
  std::vector<size_t> kept_first_;  // compressed rows of the kept layers' slots
  std::vector<Entry> entries_;
  size_t overflow_pixels_ = 0, overflow_fragments_ = 0;
};

}  // namespace clshade::ref
