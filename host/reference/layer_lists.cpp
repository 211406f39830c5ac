#include "reference/layer_lists.h"

#include <algorithm>

namespace clshade::ref {

void LayerLists::allocate() {
  for (size_t p = 1; p < first_.size(); ++p) first_[p] += first_[p - 1];
  fill_.assign(first_.begin(), first_.end() - 1);
  entries_.resize(first_.back());
}

void LayerLists::finish(int max_layers) {
  fill_.clear();
  fill_.shrink_to_fit();
  for (size_t p = 0; p + 1 < first_.size(); ++p) {
    Entry* b = entries_.data() + first_[p];
    Entry* e = entries_.data() + first_[p + 1];
    // (depth, triangle) is a total order: a triangle has one fragment per pixel.
    std::sort(b, e, [](const Entry& x, const Entry& y) {
      return x.depth < y.depth || (x.depth == y.depth && x.triangle < y.triangle);
    });
    const size_t n = size_t(e - b);
    kept_[p] = uint8_t(std::min(n, size_t(max_layers)));
    if (n > size_t(max_layers)) {
      ++overflow_pixels_;
      overflow_fragments_ += n - size_t(max_layers);
    }
  }
  kept_first_.assign(kept_.size() + 1, 0);
  for (size_t p = 0; p < kept_.size(); ++p) kept_first_[p + 1] = kept_first_[p] + kept_[p];
}

std::ptrdiff_t LayerLists::find(size_t p, uint32_t triangle) const {
  for (size_t k = 0; k < kept_[p]; ++k)
    if (entries_[first_[p] + k].triangle == triangle) return std::ptrdiff_t(kept_first_[p] + k);
  return -1;
}

}  // namespace clshade::ref
