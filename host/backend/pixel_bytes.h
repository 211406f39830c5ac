// The bytes of an 8-bit frame (RGBA8), read-only: either a vector the frame
// owns, or memory a backend lends — the OpenCL backend's mapped output
// buffer, which shade wrote and the image writer reads with no copy between
// (host/opencl/passes/readback.h). Copies share the bytes; the lender gets
// its memory back when the last copy goes.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace clshade {

class PixelBytes {
 public:
  PixelBytes() = default;
  explicit PixelBytes(std::vector<uint8_t> owned) {
    auto v = std::make_shared<const std::vector<uint8_t>>(std::move(owned));
    size_ = v->size();
    bytes_ = std::shared_ptr<const uint8_t>(v, v->data());
  }
  // `lent` points at `size` bytes; its deleter hands them back.
  PixelBytes(std::shared_ptr<const uint8_t> lent, size_t size) : bytes_(std::move(lent)), size_(size) {}

  const uint8_t* data() const { return bytes_.get(); }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  uint8_t operator[](size_t i) const { return bytes_.get()[i]; }
  const uint8_t* begin() const { return data(); }
  const uint8_t* end() const { return data() + size_; }
  bool operator==(const PixelBytes& o) const { return size_ == o.size_ && std::equal(begin(), end(), o.begin()); }
  bool operator!=(const PixelBytes& o) const { return !(*this == o); }

 private:
  std::shared_ptr<const uint8_t> bytes_;
  size_t size_ = 0;
};

}  // namespace clshade
