#include "geometry/off_reader.h"

#include <algorithm>
#include <fmt/format.h>
#include "base/errors.h"
#include "base/text_lines.h"
#include "geometry/prescan.h"

namespace clshade {
namespace {

struct OffHeader {
  bool uv = false, colour = false, normals = false;
  long vertices = 0, faces = 0;
  size_t first_data_line = 0;  // index into the lines
};

bool is_colorspec(size_t numbers) { return numbers == 1 || numbers == 3 || numbers == 4; }

std::string line_place(const char* what, size_t index, const TextLine& line) {
  return fmt::format("{} {}, line {}", what, index, line.number);
}

// "[ST][C][N]OFF", in this order.
bool parse_keyword(std::string_view word, OffHeader& h) {
  if (word.substr(0, 2) == "ST") h.uv = true, word.remove_prefix(2);
  if (word.substr(0, 1) == "C") h.colour = true, word.remove_prefix(1);
  if (word.substr(0, 1) == "N") h.normals = true, word.remove_prefix(1);
  return word == "OFF";
}

OffHeader read_header(const std::string& path, const std::vector<TextLine>& lines) {
  if (lines.empty()) throw InputError(path, "header", "the file is empty");
  OffHeader h;
  const TextLine& first = lines[0];
  if (!parse_keyword(first.tokens[0], h))
    throw InputError(path, fmt::format("header, line {}", first.number),
                     fmt::format("expected OFF, STOFF, COFF, NOFF or a combination, found {} "
                                 "(4OFF, nOFF and binary OFF are not supported)",
                                 quoted(first.tokens[0])));
  // The counts follow on the same line or on the next.
  size_t at = 0;
  std::vector<std::string_view> counts(first.tokens.begin() + 1, first.tokens.end());
  if (counts.empty()) {
    if (lines.size() < 2) throw InputError(path, "header", "the file ends before the vertex and face counts");
    at = 1;
    counts = lines[1].tokens;
  }
  const std::string place = fmt::format("header, line {}", lines[at].number);
  if (counts.size() < 2 || counts.size() > 3)
    throw InputError(path, place, "expected the counts \"vertices faces [edges]\"");
  long edges = 0;
  if (!parse_long(counts[0], h.vertices) || !parse_long(counts[1], h.faces) ||
      (counts.size() == 3 && !parse_long(counts[2], edges)) || h.vertices < 0 || h.faces < 0 || edges < 0)
    throw InputError(path, place, "the counts must be non-negative integers");
  h.first_data_line = at + 1;
  return h;
}

double number(const std::string& path, const std::string& place, std::string_view token, bool finite) {
  double v = 0;
  if (!parse_double(token, v)) throw InputError(path, place, fmt::format("{} is not a number", quoted(token)));
  if (finite && !std::isfinite(v))
    throw InputError(path, place, fmt::format("{} is not a finite number", quoted(token)));
  return v;
}

void read_vertex(const std::string& path, const OffHeader& h, size_t k, const TextLine& line,
                 MeshImporter& importer) {
  const std::string place = line_place("vertex", k, line);
  const size_t needed = 3 + (h.normals ? 3 : 0) + (h.uv ? 2 : 0);
  const size_t n = line.tokens.size();
  // A colour is Geomview's colorspec: an index, RGB or RGBA (1, 3 or 4 numbers).
  const size_t colour = n - std::min(n, needed);
  if (n < needed || (!h.colour && n > needed) || (h.colour && !is_colorspec(colour)))
    throw InputError(path, place, fmt::format("expected {} numbers{}, found {}", needed,
                                              h.colour ? " and a colour of 1, 3 or 4 numbers" : "", n));
  auto num = [&](size_t i, bool finite) { return number(path, place, line.tokens[i], finite); };
  for (size_t i = 0; i < n; ++i) num(i, false);  // every token must be a number
  const auto v = importer.add_vertex(OpenMesh::Vec3d(num(0, true), num(1, true), num(2, true)));
  if (h.normals) importer.set_normal(v, OpenMesh::Vec3d(num(3, true), num(4, true), num(5, true)));
  if (h.uv) importer.set_texcoord(v, OpenMesh::Vec2f(float(num(n - 2, true)), float(num(n - 1, true))));
}

void read_face(const std::string& path, const OffHeader& h, size_t k, const TextLine& line,
               MeshImporter& importer) {
  const std::string place = line_place("face", k, line);
  long count = 0;
  if (!parse_long(line.tokens[0], count) || count < 1)
    throw InputError(path, place, fmt::format("the vertex count {} is not a positive integer",
                                              quoted(line.tokens[0])));
  if (size_t(count) > kMaxFaceCorners)
    throw InputError(path, place, fmt::format("a face of {} vertices; at most {} are allowed", count,
                                              kMaxFaceCorners));
  if (line.tokens.size() < size_t(count) + 1)
    throw InputError(path, place, fmt::format("expected {} vertex indices, found {}", count,
                                              line.tokens.size() - 1));
  // After the indices, an optional face colour: 0, 1, 3 or 4 numbers.
  const size_t colour = line.tokens.size() - 1 - size_t(count);
  if (colour != 0 && !is_colorspec(colour))
    throw InputError(path, place, fmt::format("{} values after the {} vertex indices: a face colour is 1, 3 or 4 "
                                              "numbers",
                                              colour, count));
  MeshImporter::VHandles corners;
  for (long i = 1; i <= count; ++i) {
    long index = 0;
    if (!parse_long(line.tokens[i], index))
      throw InputError(path, place, fmt::format("vertex index {} is not an integer", quoted(line.tokens[i])));
    if (index < 0 || index >= h.vertices)
      throw InputError(path, place, fmt::format("vertex index {} is out of range (the file has {} vertices)",
                                                index, h.vertices));
    corners.emplace_back(int(index));
  }
  for (size_t i = size_t(count) + 1; i < line.tokens.size(); ++i)  // a face colour
    number(path, place, line.tokens[i], false);
  importer.add_face(corners);
}

}  // namespace

OffContents read_off(const std::string& path, const std::string& text, MeshImporter& importer) {
  const std::vector<TextLine> lines = split_lines(text);
  const OffHeader h = read_header(path, lines);
  const size_t data = lines.size() - h.first_data_line;
  const size_t last_line = lines.empty() ? 1 : lines.back().number;
  if (data < size_t(h.vertices))
    throw InputError(path, fmt::format("line {}", last_line),
                     fmt::format("the file ends after {} of the header's {} vertices", data, h.vertices));
  if (data < size_t(h.vertices + h.faces))
    throw InputError(path, fmt::format("line {}", last_line),
                     fmt::format("the file ends after {} of the header's {} faces", data - h.vertices, h.faces));
  if (data > size_t(h.vertices + h.faces)) {
    const TextLine& extra = lines[h.first_data_line + h.vertices + h.faces];
    throw InputError(path, fmt::format("line {}", extra.number),
                     fmt::format("more data than the header's {} vertices and {} faces", h.vertices, h.faces));
  }
  importer.reserve(unsigned(h.vertices), unsigned(3 * h.faces), unsigned(h.faces));
  for (long k = 0; k < h.vertices; ++k) read_vertex(path, h, k, lines[h.first_data_line + k], importer);
  for (long k = 0; k < h.faces; ++k)
    read_face(path, h, k, lines[h.first_data_line + h.vertices + k], importer);
  return {size_t(h.vertices), size_t(h.faces), h.normals, h.uv};
}

}  // namespace clshade
