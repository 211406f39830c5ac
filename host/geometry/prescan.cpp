// OBJ and STL checks (PLY is read, checks and all, by geometry/ply_reader.cpp).
#include "geometry/prescan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <fmt/format.h>
#include "base/errors.h"
#include "base/text_lines.h"

namespace clshade {
namespace {

// ---- OBJ -------------------------------------------------------------------

// Statements of the OBJ specification that carry no polygon data: allowed and
// ignored (as OpenMesh does). Anything else is a typo or not an OBJ file.
bool ignored_obj_statement(std::string_view kw) {
  static const std::set<std::string_view> known = {
      "vp", "l", "p", "o", "g", "s", "mg", "usemtl", "mtllib", "cstype", "deg", "bmat", "step", "curv",
      "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "bevel", "c_interp",
      "d_interp", "lod", "maplib", "usemap", "shadow_obj", "trace_obj", "ctech", "stech"};
  return known.count(kw) > 0;
}

struct ObjCounts {
  long v = 0, vt = 0, vn = 0;
};

// "v x y z [w or colour]", "vt u [v [w]]", "vn x y z": every value a finite number.
void check_obj_numbers(const std::string& path, const TextLine& line, size_t min, size_t max) {
  const std::string place = fmt::format("line {}", line.number);
  const size_t n = line.tokens.size() - 1;
  if (n < min || n > max)
    throw InputError(path, place, fmt::format("'{}' needs {} to {} numbers, found {}", line.tokens[0],
                                              min, max, n));
  for (size_t i = 1; i <= n; ++i) {
    double x = 0;
    if (!parse_double(line.tokens[i], x))
      throw InputError(path, place, fmt::format("{} is not a number", quoted(line.tokens[i])));
    if (!std::isfinite(x))
      throw InputError(path, place, fmt::format("{} is not a finite number", quoted(line.tokens[i])));
    // OpenMesh 9.0 reads OBJ numbers as float and drops a vertex whose value
    // overflows, shifting every later index (found by fuzzing).
    if (std::fabs(x) > double(std::numeric_limits<float>::max()))
      throw InputError(path, place, fmt::format("{} is outside the single-precision range", quoted(line.tokens[i])));
  }
}

// One index of a face corner: 1..count, or -count..-1 counting back. Returns
// it 0-based.
long obj_index(const std::string& path, const std::string& place, std::string_view token, long count,
               const char* what) {
  long i = 0;
  if (!parse_long(token, i))
    throw InputError(path, place, fmt::format("{} index {} is not an integer", what, quoted(token)));
  const long resolved = i > 0 ? i - 1 : count + i;
  if (i == 0 || resolved < 0 || resolved >= count)
    throw InputError(path, place, fmt::format("{} index {} is out of range ({} defined so far)", what, i, count));
  return resolved;
}

// The form of a corner: which of v/vt/vn it gives.
const char* corner_form(size_t parts, bool has_vt) {
  if (parts == 1) return "v";
  if (parts == 2) return "v/vt";
  return has_vt ? "v/vt/vn" : "v//vn";
}

// "f v[/vt[/vn]] …" (also "v//vn"): 3 to kMaxFaceCorners corners, all of one
// form (the OBJ specification's grammar). Returns the number of distinct vertices.
size_t check_obj_face(const std::string& path, const TextLine& line, const ObjCounts& c) {
  const std::string place = fmt::format("line {}", line.number);
  const size_t corners = line.tokens.size() - 1;
  if (corners < 3)
    throw InputError(path, place,
                     fmt::format("a face needs at least 3 vertices, found {} (an OBJ 'f' lists 3 or more)", corners));
  if (corners > kMaxFaceCorners)
    throw InputError(path, place, fmt::format("a face of {} vertices; at most {} are allowed", corners,
                                              kMaxFaceCorners));
  const char* form = nullptr;
  std::set<long> distinct;
  for (size_t i = 1; i < line.tokens.size(); ++i) {
    std::string_view corner = line.tokens[i];
    std::array<std::string_view, 3> part{};
    size_t k = 0;
    while (true) {
      const size_t slash = corner.find('/');
      if (k == 3) throw InputError(path, place, fmt::format("bad face corner {}", quoted(line.tokens[i])));
      part[k++] = corner.substr(0, slash);
      if (slash == std::string_view::npos) break;
      corner.remove_prefix(slash + 1);
    }
    const char* this_form = corner_form(k, k > 1 && !part[1].empty());
    if (form && std::strcmp(form, this_form) != 0)
      throw InputError(path, place, fmt::format("corner {} is written {}, the face's first {}: all corners of a "
                                                "face must have the same form",
                                                quoted(line.tokens[i]), this_form, form));
    form = this_form;
    if (k == 2 && part[1].empty())
      throw InputError(path, place, fmt::format("bad face corner {} (texture coordinate index missing)",
                                                quoted(line.tokens[i])));
    distinct.insert(obj_index(path, place, part[0], c.v, "vertex"));
    if (k > 1 && !part[1].empty()) obj_index(path, place, part[1], c.vt, "texture coordinate");
    if (k > 2) obj_index(path, place, part[2], c.vn, "normal");
  }
  return distinct.size();
}

// ---- STL -------------------------------------------------------------------

using Position = std::array<float, 3>;

struct StlTally {
  FileInventory inv;
  std::set<Position> positions;  // value order: -0 and 0 are one position, as for OpenMesh
  void add(const std::array<Position, 3>& t) {
    ++inv.faces;
    inv.vertices += 3;
    for (const Position& p : t) positions.insert(p);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++inv.degenerate_faces;
  }
  FileInventory done() {
    inv.mesh_vertices = positions.size();
    return inv;
  }
};

uint32_t read_u32le(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | uint8_t(b[at + i]);
  return v;
}

float read_f32le(const std::string& b, size_t at) {
  const uint32_t bits = read_u32le(b, at);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

FileInventory scan_binary_stl(const std::string& path, const std::string& b, uint32_t count) {
  StlTally tally;
  for (uint32_t t = 0; t < count; ++t) {
    const size_t at = 84 + 50 * size_t(t) + 12;  // skip the facet normal
    std::array<Position, 3> tri;
    for (int c = 0; c < 9; ++c) {
      tri[c / 3][c % 3] = read_f32le(b, at + 4 * c);
      if (!std::isfinite(tri[c / 3][c % 3]))
        throw InputError(path, fmt::format("triangle {}", t), "a vertex coordinate is not finite");
    }
    tally.add(tri);
  }
  return tally.done();
}

// solid … { facet normal a b c / outer loop / vertex x y z ×3 / endloop /
// endfacet } endsolid, possibly several solids.
class AsciiStl {
 public:
  AsciiStl(const std::string& path, const std::string& text) : path_(path), lines_(split_lines(text, '\0')) {}

  FileInventory scan() {
    while (at_ < lines_.size()) {
      expect("solid", 0, 0, true);
      while (at_ < lines_.size() && lines_[at_].tokens[0] == "facet") facet();
      expect("endsolid", 0, 0, true);
    }
    return tally_.done();
  }

 private:
  void facet() {
    // facet normal a b c (the normal is not used, but must be three numbers)
    const TextLine& facet = expect("facet", 4, 4, false);
    expect_word(facet, 1, "normal");
    for (int c = 2; c < 5; ++c) coordinate(facet, facet.tokens[c]);
    expect_word(expect("outer", 1, 1, false), 1, "loop");
    std::array<Position, 3> tri;
    for (Position& p : tri) {
      const TextLine& line = expect("vertex", 3, 3, false);
      for (int c = 0; c < 3; ++c) p[c] = float(coordinate(line, line.tokens[c + 1]));
    }
    expect("endloop", 0, 0, false);
    expect("endfacet", 0, 0, false);
    tally_.add(tri);
  }

  void expect_word(const TextLine& line, size_t at, const char* word) {
    if (line.tokens[at] != word)
      throw InputError(path_, fmt::format("line {}", line.number),
                       fmt::format("expected '{} {}', found {}", line.tokens[0], word, quoted(line.tokens[at])));
  }

  double coordinate(const TextLine& line, std::string_view token) {
    double x = 0;
    const std::string place = fmt::format("line {}", line.number);
    if (!parse_double(token, x)) throw InputError(path_, place, fmt::format("{} is not a number", quoted(token)));
    if (!std::isfinite(x) || !std::isfinite(float(x)))
      throw InputError(path_, place, fmt::format("{} is not a finite number", quoted(token)));
    return x;
  }

  // The next line must start with `word` and have min..max more tokens
  // (any number when `rest_free`).
  const TextLine& expect(const char* word, size_t min, size_t max, bool rest_free) {
    if (at_ >= lines_.size()) {
      const size_t last = lines_.empty() ? 1 : lines_.back().number;
      throw InputError(path_, fmt::format("line {}", last), fmt::format("the file ends where '{}' was expected", word));
    }
    const TextLine& line = lines_[at_++];
    const size_t more = line.tokens.size() - 1;
    if (line.tokens[0] != word)
      throw InputError(path_, fmt::format("line {}", line.number),
                       fmt::format("expected '{}', found {}", word, quoted(line.tokens[0])));
    if (!rest_free && (more < min || more > max))
      throw InputError(path_, fmt::format("line {}", line.number),
                       fmt::format("'{}' needs {} more values, found {}", word, min, more));
    return line;
  }

  const std::string& path_;
  std::vector<TextLine> lines_;
  size_t at_ = 0;
  StlTally tally_;
};

bool starts_with_solid(const std::string& b) {
  size_t i = 0;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  return b.compare(i, 5, "solid") == 0;
}

}  // namespace

FileInventory scan_obj(const std::string& path, const std::string& text) {
  FileInventory inv;
  ObjCounts c;
  for (const TextLine& line : split_lines(text)) {
    const std::string_view kw = line.tokens[0];
    const std::string place = fmt::format("line {}", line.number);
    // The specification lets "\" at a line's end continue it; no exporter we
    // know writes it and OpenMesh does not read it, so it is refused by name.
    if (line.tokens.back() == "\\")
      throw InputError(path, place, "a line continued with '\\' is not supported (join the lines)");
    if (kw == "v") {
      // x y z, x y z w, or x y z r g b (the common colour extension).
      check_obj_numbers(path, line, 3, 6);
      if (line.tokens.size() == 6)
        throw InputError(path, place, "'v' needs 3, 4 (x y z w) or 6 (x y z r g b) numbers, found 5");
      ++c.v;
    } else if (kw == "vt") {
      check_obj_numbers(path, line, 1, 3);
      ++c.vt;
    } else if (kw == "vn") {
      check_obj_numbers(path, line, 3, 3);
      ++c.vn;
    } else if (kw == "f") {
      // OpenMesh 9.0 reads a comment after a face's corners as one more
      // corner and writes through an invalid vertex handle (found by fuzzing).
      const size_t end = size_t(line.tokens.back().data() + line.tokens.back().size() - text.data());
      const size_t eol = std::min(text.find('\n', end), text.size());
      if (text.find('#', end) < eol)
        throw InputError(path, fmt::format("line {}", line.number),
                         "a comment after a face's vertices is not supported (put it on its own line)");
      ++inv.faces;
      if (check_obj_face(path, line, c) < 3) ++inv.degenerate_faces;
    } else if ((kw == "usemtl" || kw == "mtllib") && line.tokens.size() < 2) {
      // Which materials exist does not matter (clshade takes materials from
      // the scene, never from .mtl files), but a statement without its name
      // is malformed.
      throw InputError(path, place, fmt::format("'{}' needs {}", kw, kw == "usemtl" ? "a material name" : "a material library's file name"));
    } else if (!ignored_obj_statement(kw)) {
      throw InputError(path, fmt::format("line {}", line.number),
                       fmt::format("unknown OBJ statement {}", quoted(kw)));
    }
  }
  inv.vertices = inv.mesh_vertices = size_t(c.v);
  return inv;
}

FileInventory scan_stl(const std::string& path, const std::string& b) {
  if (b.size() >= 84) {
    const uint32_t count = read_u32le(b, 80);
    if (b.size() == 84 + 50 * uint64_t(count)) return scan_binary_stl(path, b, count);
  }
  // Text without NUL bytes: a binary STL of the wrong size that happens to
  // begin with "solid" is reported as such below, not as bad ASCII.
  if (starts_with_solid(b) && b.find('\0') == std::string::npos) return AsciiStl(path, b).scan();
  if (b.size() < 84)
    throw InputError(path, "header", fmt::format("{} bytes: too short for a binary STL (84 at least) and "
                                                 "not an ASCII STL (no 'solid')", b.size()));
  const uint32_t count = read_u32le(b, 80);
  throw InputError(path, "header",
                   fmt::format("binary STL of {} triangles must be {} bytes, the file has {}", count,
                               84 + 50 * uint64_t(count), b.size()));
}

}  // namespace clshade
