// PLY: the header parsed by us, then every element's data walked once, in
// ASCII or binary, checked and handed to the importer (geometry/ply_reader.h).
#include "geometry/ply_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <fmt/format.h>
#include "base/errors.h"
#include "base/text_lines.h"

namespace clshade {
namespace {

struct PlyType {
  int size;
  bool is_float;
  bool is_signed;
};

const PlyType* ply_type(std::string_view name) {
  static const std::map<std::string_view, PlyType> types = {
      {"char", {1, false, true}},   {"int8", {1, false, true}},     {"uchar", {1, false, false}},
      {"uint8", {1, false, false}}, {"short", {2, false, true}},    {"int16", {2, false, true}},
      {"ushort", {2, false, false}}, {"uint16", {2, false, false}}, {"int", {4, false, true}},
      {"int32", {4, false, true}},  {"uint", {4, false, false}},    {"uint32", {4, false, false}},
      {"float", {4, true, true}},   {"float32", {4, true, true}},   {"double", {8, true, true}},
      {"float64", {8, true, true}}};
  const auto it = types.find(name);
  return it == types.end() ? nullptr : &it->second;
}

struct PlyProperty {
  std::string name;
  PlyType type{};
  bool list = false;
  PlyType count_type{};
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t body = 0;  // byte offset of the data
};

class HeaderParser {
 public:
  HeaderParser(const std::string& path, const std::string& b) : path_(path), b_(b) {}

  PlyHeader parse() {
    if (next_line() != "ply") fail("the file does not start with 'ply'");
    bool format_seen = false;
    for (;;) {
      if (pos_ >= b_.size()) throw InputError(path_, "header", "the header has no end_header line");
      const std::string line = next_line();
      const std::vector<TextLine> t = split_lines(line, '\0');
      if (t.empty()) continue;
      const auto& w = t[0].tokens;
      if (w[0] == "end_header") break;
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        if (format_seen) fail("a second format line");
        format(w), format_seen = true;
      }
      else if (w[0] == "element") element(w);
      else if (w[0] == "property") property(w);
      else fail(fmt::format("unknown header line {}", quoted(w[0])));
    }
    if (!format_seen) fail("no format line");
    h_.body = pos_;
    return h_;
  }

 private:
  std::string next_line() {
    ++line_;
    size_t end = b_.find('\n', pos_);
    if (end == std::string::npos) end = b_.size();
    std::string line = b_.substr(pos_, end - pos_);
    pos_ = std::min(end + 1, b_.size());  // a last line without '\n' (found by fuzzing)
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  }
  [[noreturn]] void fail(const std::string& problem) {
    throw InputError(path_, fmt::format("header, line {}", line_), problem);
  }
  void format(const std::vector<std::string_view>& w) {
    if (w.size() != 3) fail("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    if (w[1] == "ascii") h_.format = PlyFormat::Ascii;
    else if (w[1] == "binary_little_endian") h_.format = PlyFormat::BinaryLittle;
    else if (w[1] == "binary_big_endian") h_.format = PlyFormat::BinaryBig;
    else fail(fmt::format("unknown format {}", quoted(w[1])));
    // PLY has one version. OpenMesh 9.0 reads it as a number and, when that
    // fails, loops forever looking for end_header (found by fuzzing).
    if (w[2] != "1.0") fail(fmt::format("unsupported PLY version {} (expected 1.0)", quoted(w[2])));
  }
  void element(const std::vector<std::string_view>& w) {
    long count = 0;
    if (w.size() != 3 || !parse_long(w[2], count) || count < 0) fail("expected 'element <name> <count>'");
    for (const PlyElement& e : h_.elements)
      if (e.name == w[1]) fail(fmt::format("a second element {}", quoted(w[1])));
    h_.elements.push_back({std::string(w[1]), size_t(count), {}});
  }
  const PlyType& type(std::string_view name) {
    const PlyType* t = ply_type(name);
    if (!t) fail(fmt::format("unknown property type {}", quoted(name)));
    return *t;
  }
  void property(const std::vector<std::string_view>& w) {
    if (h_.elements.empty()) fail("a property before any element");
    PlyProperty p;
    if (w.size() == 5 && w[1] == "list") {
      p.list = true;
      p.count_type = type(w[2]);
      if (p.count_type.is_float) fail("a list count must have an integer type");
      p.type = type(w[3]);
      p.name = w[4];
    } else if (w.size() == 3) {
      p.type = type(w[1]);
      p.name = w[2];
    } else {
      fail("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
    }
    for (const PlyProperty& q : h_.elements.back().properties)
      if (q.name == p.name)
        fail(fmt::format("a second property {} in element {}", quoted(p.name), quoted(h_.elements.back().name)));
    h_.elements.back().properties.push_back(p);
  }

  const std::string& path_;
  const std::string& b_;
  size_t pos_ = 0, line_ = 0;
  PlyHeader h_;
};

// The data's values one at a time, in ASCII or binary. `next` returns false
// at the end of the data.
class PlyValues {
 public:
  PlyValues(const std::string& b, const PlyHeader& h) : b_(b), format_(h.format), pos_(h.body) {
    if (format_ == PlyFormat::Ascii)
      for (const TextLine& line : split_lines(std::string_view(b).substr(h.body), '\0'))
        for (std::string_view t : line.tokens) tokens_.push_back(t);
  }

  // ok: a value was there; well_formed: it is a number fitting the type.
  bool next(const PlyType& type, double& out, bool& well_formed) {
    well_formed = true;
    if (format_ == PlyFormat::Ascii) {
      if (token_ >= tokens_.size()) return false;
      // An integer must fit its type ("uchar 300" is not a uchar).
      const std::string_view token = tokens_[token_++];
      well_formed = parse_double(token, out) &&
                    (type.is_float || (out == std::floor(out) && out >= lowest(type) && out <= highest(type)));
      // A float property is the float nearest the text, not the double
      // rounded again to float (which can differ in the last bit).
      if (well_formed && type.is_float && type.size == 4) out = parse_float(token);
      return true;
    }
    if (pos_ + type.size > b_.size()) return false;
    out = binary(type);
    pos_ += type.size;
    return true;
  }

  static double highest(const PlyType& t) { return std::ldexp(1.0, 8 * t.size - (t.is_signed ? 1 : 0)) - 1; }
  static double lowest(const PlyType& t) { return t.is_signed ? -std::ldexp(1.0, 8 * t.size - 1) : 0; }

  bool at_end() const {
    return format_ == PlyFormat::Ascii ? token_ == tokens_.size() : pos_ == b_.size();
  }

 private:
  static double parse_float(std::string_view token) {
    const std::string text(token);
    return double(std::strtof(text.c_str(), nullptr));
  }

  double binary(const PlyType& type) const {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (format_ == PlyFormat::BinaryLittle) return little_endian(type);
#endif
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, type.size);
    const bool little = format_ == PlyFormat::BinaryLittle;
    uint64_t u = 0;
    for (int i = 0; i < type.size; ++i) u |= uint64_t(raw[little ? i : type.size - 1 - i]) << (8 * i);
    if (type.is_float) {
      if (type.size == 4) {
        float f;
        const uint32_t u32 = uint32_t(u);
        std::memcpy(&f, &u32, 4);
        return f;
      }
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
    if (type.is_signed) {
      const int shift = 64 - 8 * type.size;
      return double(int64_t(u << shift) >> shift);  // sign-extend
    }
    return double(u);
  }

  // This machine's own byte order (x86, ARM): a plain load per value.
  double little_endian(const PlyType& type) const {
    const char* at = b_.data() + pos_;
    if (type.is_float) {
      if (type.size == 4) {
        float f;
        std::memcpy(&f, at, 4);
        return f;
      }
      double d;
      std::memcpy(&d, at, 8);
      return d;
    }
    switch (type.size * (type.is_signed ? -1 : 1)) {
      case 1: return double(uint8_t(*at));
      case -1: return double(int8_t(*at));
      case 2: { uint16_t u; std::memcpy(&u, at, 2); return double(u); }
      case -2: { int16_t u; std::memcpy(&u, at, 2); return double(u); }
      case 4: { uint32_t u; std::memcpy(&u, at, 4); return double(u); }
      default: { int32_t u; std::memcpy(&u, at, 4); return double(u); }
    }
  }

  const std::string& b_;
  PlyFormat format_;
  size_t pos_;
  std::vector<std::string_view> tokens_;
  size_t token_ = 0;
};

bool is_index_list(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

// What a vertex property means to the mesh.
enum class VertexRole { Other, X, Y, Z, NX, NY, NZ, U, V };

VertexRole vertex_role(const PlyProperty& p) {
  if (p.list) return VertexRole::Other;
  static const std::map<std::string, VertexRole> roles = {
      {"x", VertexRole::X},         {"y", VertexRole::Y},         {"z", VertexRole::Z},
      {"nx", VertexRole::NX},       {"ny", VertexRole::NY},       {"nz", VertexRole::NZ},
      {"u", VertexRole::U},         {"s", VertexRole::U},         {"texture_u", VertexRole::U},
      {"v", VertexRole::V},         {"t", VertexRole::V},         {"texture_v", VertexRole::V}};
  const auto it = roles.find(p.name);
  return it == roles.end() ? VertexRole::Other : it->second;
}

class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& b, const PlyHeader& h, MeshImporter& importer)
      : path_(path), h_(h), values_(b, h), importer_(importer) {}

  PlyContents read() {
    const PlyElement* vertex = find("vertex");
    if (!vertex) throw InputError(path_, "header", "no vertex element");
    for (const char* axis : {"x", "y", "z"}) {
      bool found = false;
      for (const PlyProperty& p : vertex->properties) found |= (p.name == axis && !p.list);
      if (!found) throw InputError(path_, "header", fmt::format("the vertex element has no property {}", axis));
    }
    vertices_ = vertex->count;
    for (const PlyProperty& p : vertex->properties) {
      const VertexRole r = vertex_role(p);
      roles_.push_back(r);
      out_.normals |= r == VertexRole::NX || r == VertexRole::NY || r == VertexRole::NZ;
      out_.uv |= r == VertexRole::U || r == VertexRole::V;
    }
    if (const PlyElement* face = find("face")) {
      bool indices = false;
      for (const PlyProperty& p : face->properties) indices |= is_index_list(*face, p);
      if (!indices) throw InputError(path_, "header", "the face element has no vertex_indices list");
    }
    bool vertices_read = false;
    for (const PlyElement& e : h_.elements) {
      if (e.name == "face" && !vertices_read)
        throw InputError(path_, "header", "the face element comes before the vertex element");
      if (&e == vertex) {
        vertices_read = true;
        const PlyElement* face = find("face");
        const size_t faces = face ? face->count : 0;
        // Edges of a closed triangle mesh: 3/2 per face (the vectors grow if more).
        importer_.reserve(unsigned(vertices_), unsigned(faces + faces / 2), unsigned(faces));
        for (size_t i = 0; i < e.count; ++i) vertex_item(e, i);
      } else if (e.name == "face") {
        for (size_t i = 0; i < e.count; ++i) face_item(e, i);
      } else {
        for (size_t i = 0; i < e.count; ++i) other_item(e, i);
      }
    }
    if (!values_.at_end()) throw InputError(path_, "", "data after the last element the header declares");
    out_.inventory.vertices = out_.inventory.mesh_vertices = vertices_;
    out_.inventory.degenerate_faces = importer_.faces_dropped;
    return out_;
  }

 private:
  const PlyElement* find(const char* name) const {
    for (const PlyElement& e : h_.elements)
      if (e.name == name) return &e;
    return nullptr;
  }

  double value(const PlyElement& e, size_t i, const PlyType& t) {
    double v = 0;
    bool ok = true;
    if (!values_.next(t, v, ok))
      throw InputError(path_, fmt::format("{} {}", e.name, i),
                       fmt::format("the file ends early (the header declares {} {} elements)", e.count, e.name));
    if (!ok) throw InputError(path_, fmt::format("{} {}", e.name, i), "a value is not a number of its type (or outside its range)");
    return v;
  }

  double list_length(const PlyElement& e, size_t i, const PlyProperty& p) {
    const double n = value(e, i, p.count_type);
    if (n < 0) throw InputError(path_, fmt::format("{} {}", e.name, i), "a negative list length");
    return n;
  }

  void skip_list(const PlyElement& e, size_t i, const PlyProperty& p) {
    const double n = list_length(e, i, p);
    for (double k = 0; k < n; ++k) value(e, i, p.type);
  }

  void vertex_item(const PlyElement& e, size_t i) {
    double x[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // indexed by VertexRole
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      if (p.list) {
        skip_list(e, i, p);
        continue;
      }
      const double v = value(e, i, p.type);
      const VertexRole r = roles_[k];
      if (r == VertexRole::Other) continue;
      if ((r == VertexRole::X || r == VertexRole::Y || r == VertexRole::Z) && !std::isfinite(v))
        throw InputError(path_, fmt::format("vertex {}", i), fmt::format("coordinate {} is not finite", p.name));
      x[int(r)] = v;
    }
    const auto vh = importer_.add_vertex(OpenMesh::Vec3d(x[1], x[2], x[3]));
    if (out_.normals) importer_.set_normal(vh, OpenMesh::Vec3d(x[4], x[5], x[6]));
    if (out_.uv) importer_.set_texcoord(vh, OpenMesh::Vec2f(float(x[7]), float(x[8])));
  }

  void face_item(const PlyElement& e, size_t i) {
    ++out_.inventory.faces;
    bool indices_seen = false;
    for (const PlyProperty& p : e.properties) {
      if (!p.list) {
        value(e, i, p.type);
        continue;
      }
      if (!is_index_list(e, p) || indices_seen) {
        skip_list(e, i, p);
        continue;
      }
      indices_seen = true;
      const double n = list_length(e, i, p);
      if (n > double(kMaxFaceCorners))
        throw InputError(path_, fmt::format("face {}", i),
                         fmt::format("a face of {} vertices; at most {} are allowed", n, kMaxFaceCorners));
      corners_.clear();
      for (double k = 0; k < n; ++k) {
        const double v = value(e, i, p.type);
        if (v < 0 || v >= double(vertices_))
          throw InputError(path_, fmt::format("face {}", i),
                           fmt::format("vertex index {} is out of range (the file has {} vertices)", v, vertices_));
        corners_.emplace_back(int(v));
      }
      importer_.add_face(corners_);
    }
  }

  void other_item(const PlyElement& e, size_t i) {
    for (const PlyProperty& p : e.properties) {
      if (p.list) skip_list(e, i, p);
      else value(e, i, p.type);
    }
  }

  const std::string& path_;
  const PlyHeader& h_;
  PlyValues values_;
  MeshImporter& importer_;
  std::vector<VertexRole> roles_;
  MeshImporter::VHandles corners_;
  size_t vertices_ = 0;
  PlyContents out_;
};

}  // namespace

PlyContents read_ply(const std::string& path, const std::string& bytes, MeshImporter& importer) {
  const PlyHeader h = HeaderParser(path, bytes).parse();
  return BodyReader(path, bytes, h, importer).read();
}

}  // namespace clshade
