// PLY check: the header parsed by us, then every element's data walked, in
// ASCII or binary, so that a truncated or inconsistent file is named precisely
// instead of half-read by OpenMesh.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <fmt/format.h>
#include "base/errors.h"
#include "geometry/prescan.h"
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
      well_formed = parse_double(tokens_[token_++], out) &&
                    (type.is_float || (out == std::floor(out) && out >= lowest(type) && out <= highest(type)));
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
  double binary(const PlyType& type) const {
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

  const std::string& b_;
  PlyFormat format_;
  size_t pos_;
  std::vector<std::string_view> tokens_;
  size_t token_ = 0;
};

bool is_index_list(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

class BodyWalker {
 public:
  BodyWalker(const std::string& path, const std::string& b, const PlyHeader& h)
      : path_(path), h_(h), values_(b, h) {}

  FileInventory walk() {
    const PlyElement* vertex = find("vertex");
    if (!vertex) throw InputError(path_, "header", "no vertex element");
    for (const char* axis : {"x", "y", "z"}) {
      bool found = false;
      for (const PlyProperty& p : vertex->properties) found |= (p.name == axis && !p.list);
      if (!found) throw InputError(path_, "header", fmt::format("the vertex element has no property {}", axis));
    }
    vertices_ = vertex->count;
    for (const PlyElement& e : h_.elements)
      for (size_t i = 0; i < e.count; ++i) item(e, i);
    if (!values_.at_end()) throw InputError(path_, "", "data after the last element the header declares");
    inv_.vertices = inv_.mesh_vertices = vertices_;
    return inv_;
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

  void item(const PlyElement& e, size_t i) {
    const bool is_face = e.name == "face";
    if (is_face) ++inv_.faces;
    for (const PlyProperty& p : e.properties) {
      if (!p.list) {
        const double v = value(e, i, p.type);
        if (e.name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z") && !std::isfinite(v))
          throw InputError(path_, fmt::format("vertex {}", i), fmt::format("coordinate {} is not finite", p.name));
        continue;
      }
      const double n = value(e, i, p.count_type);
      if (n < 0) throw InputError(path_, fmt::format("{} {}", e.name, i), "a negative list length");
      if (is_index_list(e, p) && n > double(kMaxFaceCorners))
        throw InputError(path_, fmt::format("face {}", i),
                         fmt::format("a face of {} vertices; at most {} are allowed", n, kMaxFaceCorners));
      std::set<double> distinct;
      for (double k = 0; k < n; ++k) {
        const double v = value(e, i, p.type);
        if (!is_index_list(e, p)) continue;
        if (v < 0 || v >= double(vertices_))
          throw InputError(path_, fmt::format("face {}", i),
                           fmt::format("vertex index {} is out of range (the file has {} vertices)", v, vertices_));
        distinct.insert(v);
      }
      if (is_index_list(e, p) && distinct.size() < 3) ++inv_.degenerate_faces;
    }
  }

  const std::string& path_;
  const PlyHeader& h_;
  PlyValues values_;
  size_t vertices_ = 0;
  FileInventory inv_;
};

}  // namespace

FileInventory scan_ply(const std::string& path, const std::string& bytes) {
  const PlyHeader h = HeaderParser(path, bytes).parse();
  return BodyWalker(path, bytes, h).walk();
}

}  // namespace clshade
