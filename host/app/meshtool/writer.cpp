#include "app/meshtool/writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <fmt/format.h>

#include "base/errors.h"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the binary PLY writer stores host bytes as binary_little_endian"
#endif

namespace clshade {
namespace {

namespace fs = std::filesystem;

// A file written through a temporary beside it and renamed into place by
// commit(); destroyed uncommitted, it leaves nothing behind. Output is
// buffered in memory and flushed in blocks.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path)
      : path_(path),
        tmp_(fs::path(path).parent_path() /
             ("." + fs::path(path).filename().string() + ".tmp-" + std::to_string(getpid()))) {
    file_ = std::fopen(tmp_.c_str(), "wb");
    if (!file_) fail("cannot create");
  }
  ~AtomicFile() {
    if (file_) std::fclose(file_);
    if (!committed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  fmt::memory_buffer& buffer() { return buf_; }
  void maybe_flush() {
    if (buf_.size() >= kBlock) flush();
  }
  void commit() {
    flush();
    const int rc = std::fclose(file_);
    file_ = nullptr;
    if (rc != 0) fail("cannot write");
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) throw RenderError(fmt::format("cannot write {}: {}", path_, ec.message()));
    committed_ = true;
  }

 private:
  static constexpr size_t kBlock = size_t(1) << 20;
  void flush() {
    if (buf_.size() && std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size()) fail("cannot write");
    buf_.clear();
  }
  [[noreturn]] void fail(const char* what) {
    throw RenderError(fmt::format("{} {}: {}", what, path_, std::strerror(errno)));
  }

  std::string path_;
  fs::path tmp_;
  std::FILE* file_ = nullptr;
  fmt::memory_buffer buf_;
  bool committed_ = false;
};

template <class T>
void put_binary(fmt::memory_buffer& b, T value) {
  const char* p = reinterpret_cast<const char*>(&value);
  b.append(p, p + sizeof value);
}

// Through volatile: GCC 12.2 at -O2 can vectorise (double)(float)x of
// neighbouring values into a plain copy, which would call every double a
// float and round it in the file.
bool is_float_exact(double x) {
  volatile float f = float(x);
  return double(f) == x;
}

bool all_positions_float_exact(const ColouredMesh& m) {
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::dvec3 p = m.position(v);
    if (!(is_float_exact(p.x) && is_float_exact(p.y) && is_float_exact(p.z))) return false;
  }
  return true;
}

size_t largest_face(const ColouredMesh& m) {
  std::vector<uint32_t> corners;
  size_t largest = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    m.face(f, corners);
    largest = std::max(largest, corners.size());
  }
  return largest;
}

void write_ply(AtomicFile& out, const ColouredMesh& m, bool binary) {
  const bool as_float = all_positions_float_exact(m);
  const bool small_faces = largest_face(m) <= 255;
  fmt::memory_buffer& b = out.buffer();
  fmt::format_to(fmt::appender(b),
                 "ply\nformat {} 1.0\ncomment clshade mesh: per-vertex colours (illumination equation, SPEC 2)\n"
                 "element vertex {}\n",
                 binary ? "binary_little_endian" : "ascii", m.vertex_count());
  for (const char* axis : {"x", "y", "z"})
    fmt::format_to(fmt::appender(b), "property {} {}\n", as_float ? "float" : "double", axis);
  fmt::format_to(fmt::appender(b),
                 "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\n"
                 "property list {} int vertex_indices\nend_header\n",
                 m.face_count(), small_faces ? "uchar" : "int");
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::dvec3 p = m.position(v);
    const uint8_t* c = m.colour(v);
    if (!binary) {
      fmt::format_to(fmt::appender(b), "{} {} {} {} {} {}\n", p.x, p.y, p.z, c[0], c[1], c[2]);
    } else {
      for (int k = 0; k < 3; ++k) as_float ? put_binary(b, float(p[k])) : put_binary(b, p[k]);
      b.append(c, c + 3);
    }
    out.maybe_flush();
  }
  std::vector<uint32_t> corners;
  for (size_t f = 0; f < m.face_count(); ++f) {
    m.face(f, corners);
    if (!binary) {
      fmt::format_to(fmt::appender(b), "{}", corners.size());
      for (uint32_t i : corners) fmt::format_to(fmt::appender(b), " {}", i);
      b.push_back('\n');
    } else {
      small_faces ? put_binary(b, uint8_t(corners.size())) : put_binary(b, int32_t(corners.size()));
      for (uint32_t i : corners) put_binary(b, int32_t(i));
    }
    out.maybe_flush();
  }
}

void write_off(AtomicFile& out, const ColouredMesh& m) {
  fmt::memory_buffer& b = out.buffer();
  fmt::format_to(fmt::appender(b), "COFF\n{} {} 0\n", m.vertex_count(), m.face_count());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::dvec3 p = m.position(v);
    const uint8_t* c = m.colour(v);
    fmt::format_to(fmt::appender(b), "{} {} {} {} {} {} 255\n", p.x, p.y, p.z, c[0], c[1], c[2]);
    out.maybe_flush();
  }
  std::vector<uint32_t> corners;
  for (size_t f = 0; f < m.face_count(); ++f) {
    m.face(f, corners);
    fmt::format_to(fmt::appender(b), "{}", corners.size());
    for (uint32_t i : corners) fmt::format_to(fmt::appender(b), " {}", i);
    b.push_back('\n');
    out.maybe_flush();
  }
}

// byte/255 rounded up at the 4th decimal: v·255 ∈ [byte, byte + 0.026).
// (Exact multiples of 0.0001 — 0, 0.2, 0.4, 0.6, 0.8, 1 — read back as
// doubles and floats at or just above the byte.)
double obj_channel(uint8_t byte) { return std::ceil(byte * (1e4 / 255.0) - 1e-9) / 1e4; }

void write_obj(AtomicFile& out, const ColouredMesh& m) {
  fmt::memory_buffer& b = out.buffer();
  fmt::format_to(fmt::appender(b), "# clshade mesh: per-vertex colours as v x y z r g b\n# {} vertices, {} faces\n",
                 m.vertex_count(), m.face_count());
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const glm::dvec3 p = m.position(v);
    const uint8_t* c = m.colour(v);
    fmt::format_to(fmt::appender(b), "v {} {} {} {:.4f} {:.4f} {:.4f}\n", p.x, p.y, p.z, obj_channel(c[0]),
                   obj_channel(c[1]), obj_channel(c[2]));
    out.maybe_flush();
  }
  std::vector<uint32_t> corners;
  for (size_t f = 0; f < m.face_count(); ++f) {
    m.face(f, corners);
    b.push_back('f');
    for (uint32_t i : corners) fmt::format_to(fmt::appender(b), " {}", uint64_t(i) + 1);
    b.push_back('\n');
    out.maybe_flush();
  }
}

}  // namespace

MeshFormat mesh_output_format(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".obj") return MeshFormat::Obj;
  throw InputError(path, "", fmt::format("unknown output mesh format '{}' (expected .ply, .off or .obj)",
                                         ext.empty() ? std::string("no extension") : ext));
}

const char* mesh_format_name(MeshFormat f, bool binary) {
  switch (f) {
    case MeshFormat::Ply: return binary ? "binary PLY" : "ASCII PLY";
    case MeshFormat::Off: return "COFF";
    default: return "OBJ";
  }
}

void write_coloured_mesh(const std::string& path, const ColouredMesh& mesh, bool binary) {
  const MeshFormat format = mesh_output_format(path);
  AtomicFile out(path);
  switch (format) {
    case MeshFormat::Ply: write_ply(out, mesh, binary); break;
    case MeshFormat::Off: write_off(out, mesh); break;
    case MeshFormat::Obj: write_obj(out, mesh); break;
  }
  out.commit();
}

}  // namespace clshade
