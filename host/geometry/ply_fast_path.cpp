// The plain binary PLY fast path: header matched against the one pattern
// geometry/ply_fast_path.h names, data read from a read-only mapping of the
// file (no copy of it in memory; its pages are dropped as they are passed).
#include "geometry/ply_fast_path.h"

#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <sstream>
#include <string_view>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace clshade {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the fast path reads little-endian data in place");

// The file, mapped read-only; empty when it cannot be (the strict path then
// says why).
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p = ::mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (p != MAP_FAILED) {
        data_ = static_cast<const char*>(p), size_ = size_t(st.st_size);
        ::madvise(p, size_, MADV_SEQUENTIAL);
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;

  const char* data() const { return data_; }
  size_t size() const { return size_; }
  // Pages wholly before `end` are not needed again: let them go, so that
  // they do not count in the process's memory beside the arrays read.
  void release_before(size_t end) const {
    const size_t page = size_t(::sysconf(_SC_PAGESIZE));
    const size_t upto = end / page * page;
    if (upto > released_) ::madvise(const_cast<char*>(data_) + released_, upto - released_, MADV_DONTNEED);
    released_ = std::max(released_, upto);
  }

 private:
  const char* data_ = nullptr;
  size_t size_ = 0;
  mutable size_t released_ = 0;
};

struct PlainHeader {
  size_t vertices = 0, faces = 0;
  int coordinate_size = 0;  // 4 (float) or 8 (double)
  size_t body = 0;
};

std::vector<std::string> words(std::string_view line) {
  std::istringstream in{std::string(line)};
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

bool parse_count(const std::string& s, size_t& out) {
  if (s.empty() || s.size() > 10 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoull(s);
  return true;
}

// The header when it is exactly the plain pattern, else nullopt.
std::optional<PlainHeader> plain_header(const MappedFile& file) {
  const std::string_view all(file.data(), std::min<size_t>(file.size(), 1 << 16));
  PlainHeader h;
  size_t pos = 0;
  int step = 0;  // how much of the pattern has been matched
  for (;;) {
    const size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) return std::nullopt;
    const std::vector<std::string> w = words(all.substr(pos, end - pos));
    if (all.substr(pos, end - pos).find('\r') != std::string_view::npos) return std::nullopt;
    pos = end + 1;
    if (!w.empty() && (w[0] == "comment" || w[0] == "obj_info") && step > 0) continue;
    const auto is = [&](std::initializer_list<const char*> expected) {  // "*": any word
      if (w.size() != expected.size()) return false;
      size_t i = 0;
      for (const char* e : expected) {
        if (std::strcmp(e, "*") != 0 && w[i] != e) return false;
        ++i;
      }
      return true;
    };
    const auto coordinate = [&](const char* axis) {
      if (!is({"property", "*", axis})) return false;
      const int size = w[1] == "float" || w[1] == "float32" ? 4 : w[1] == "double" || w[1] == "float64" ? 8 : 0;
      if (size == 0 || (h.coordinate_size != 0 && size != h.coordinate_size)) return false;
      h.coordinate_size = size;
      return true;
    };
    bool ok = false;
    switch (step) {
      case 0: ok = is({"ply"}); break;
      case 1: ok = is({"format", "binary_little_endian", "1.0"}); break;
      case 2: ok = is({"element", "vertex", "*"}) && parse_count(w[2], h.vertices); break;
      case 3: ok = coordinate("x"); break;
      case 4: ok = coordinate("y"); break;
      case 5: ok = coordinate("z"); break;
      case 6: ok = is({"element", "face", "*"}) && parse_count(w[2], h.faces); break;
      case 7:
        ok = w.size() == 5 && w[0] == "property" && w[1] == "list" && (w[2] == "uchar" || w[2] == "uint8") &&
             (w[3] == "int" || w[3] == "int32" || w[3] == "uint" || w[3] == "uint32") &&
             (w[4] == "vertex_indices" || w[4] == "vertex_index");
        break;
      case 8:
        if (!is({"end_header"})) return std::nullopt;
        h.body = pos;
        return h.vertices > 0 && h.vertices < UINT32_MAX && h.faces > 0 ? std::optional(h) : std::nullopt;
    }
    if (!ok) return std::nullopt;
    ++step;
  }
}

template <class Vec>
bool read_positions(const char* p, std::vector<Vec>& out) {
  for (Vec& q : out) {
    std::memcpy(&q, p, sizeof q);
    p += sizeof q;
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) return false;
  }
  return true;
}

// Every face: 3 or more corners, each index in range, no vertex twice.
bool read_faces(const MappedFile& file, size_t pos, size_t faces, uint32_t vertices, FaceList& out) {
  const char* data = file.data();
  const size_t size = file.size();
  if (pos > size || faces > (size - pos) / 13) return false;  // each face takes 13 bytes at least: no huge reserve
  out.face_start.reserve(faces + 1);
  out.corners.reserve(3 * faces);
  out.face_start.push_back(0);
  for (size_t f = 0; f < faces; ++f) {
    if (pos >= size) return false;
    const size_t k = uint8_t(data[pos++]);
    if (k < 3 || size - pos < 4 * k || out.corners.size() + k >= UINT32_MAX) return false;
    const size_t first = out.corners.size();
    for (size_t i = 0; i < k; ++i, pos += 4) {
      uint32_t v;
      std::memcpy(&v, data + pos, 4);
      if (v >= vertices) return false;  // also a negative int
      for (size_t j = first; j < out.corners.size(); ++j)
        if (out.corners[j] == v) return false;
      out.corners.push_back(v);
    }
    out.face_start.push_back(uint32_t(out.corners.size()));
    if ((f & 0xffff) == 0) file.release_before(pos);
  }
  return pos == size;
}

}  // namespace

std::optional<FaceList> read_plain_binary_ply(const std::string& path) {
  const MappedFile file(path);
  if (!file.data()) return std::nullopt;
  const std::optional<PlainHeader> h = plain_header(file);
  if (!h) return std::nullopt;
  const size_t vertex_bytes = h->vertices * 3 * size_t(h->coordinate_size);
  if (file.size() - h->body < vertex_bytes) return std::nullopt;
  FaceList out;
  const char* p = file.data() + h->body;
  static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::dvec3) == 24, "positions are read in place");
  if (h->coordinate_size == 4) out.float_positions.resize(h->vertices);
  else out.double_positions.resize(h->vertices);
  if (!(h->coordinate_size == 4 ? read_positions(p, out.float_positions) : read_positions(p, out.double_positions)))
    return std::nullopt;
  if (!read_faces(file, h->body + vertex_bytes, h->faces, uint32_t(h->vertices), out)) return std::nullopt;
  return out;
}

}  // namespace clshade
