#include "app/batch/contact_sheet.h"

#include <OpenImageIO/oiioversion.h>

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "image/image_io.h"
#include "image/oiio.h"

namespace clshade {
namespace {

int line_height(int font_size) { return int(std::ceil(1.3 * font_size)); }

int count_lines(const std::string& s) { return s.empty() ? 0 : 1 + int(std::count(s.begin(), s.end(), '\n')); }

Image read_rgb(const std::string& path) {
  try {
    return read_image(path);  // grey is replicated, alpha dropped
  } catch (const InputError& e) {
    throw RenderError(std::string("contact sheet: ") + e.what());
  }
}

int text_width(const std::string& text, int size, const std::string& font) {
  std::string why;
  const int w = oiio().text_width(text, size, font, &why);
  if (w < 0) throw RenderError("contact sheet: cannot draw text with the font " + font + ": " + why);
  return w;
}

// Without a size in the spec: the largest size (at most a sixth of the tile
// height, at least 6 px) at which every label fits the cell's width.
int auto_font_size(const SheetJob& s, int cell_w, int cell_h) {
  int size = std::clamp(cell_h / 6, 8, 32);
  auto widest = [&](int sz) {
    int w = 0;
    for (const auto& l : s.labels)
      if (!l.empty()) w = std::max(w, text_width(l, sz, s.spec.font));
    return w;
  };
  while (size > 6 && widest(size) > cell_w - 2) --size;
  return size;
}

void draw_text(oiio_module::Canvas& dst, int x, int y, const std::string& text, int size,
               const ContactSheetSpec& spec) {
  const float colour[3] = {float(spec.text_color.x), float(spec.text_color.y), float(spec.text_color.z)};
  std::string why;
  if (!dst.draw_text(x, y, text, size, spec.font, colour, &why))
    throw RenderError("contact sheet: cannot draw text with the font " + spec.font + ": " + why);
}

}  // namespace

bool sheet_text_supports_unicode() { return OIIO_VERSION >= 20500; }

SheetLayout sheet_layout(const ContactSheetSpec& spec, int tiles, int cell_w, int cell_h, int label_lines,
                         int font_size) {
  SheetLayout l;
  l.columns = std::max(1, std::min(spec.columns, tiles));
  l.rows = (tiles + l.columns - 1) / l.columns;
  l.cell_w = cell_w;
  l.cell_h = cell_h;
  l.font_size = font_size;
  l.title_size = int(std::lround(1.25 * font_size));
  l.label_h = label_lines * line_height(font_size);
  l.title_h = spec.title.empty() ? 0 : line_height(l.title_size) + spec.padding;
  const int p = spec.padding;
  l.width = l.columns * cell_w + (l.columns + 1) * p;
  l.height = l.title_h + l.rows * (cell_h + l.label_h) + (l.rows + 1) * p;
  return l;
}

void write_contact_sheet(const SheetJob& s, const std::vector<std::string>& images) {
  std::vector<Image> tiles;
  int cell_w = 1, cell_h = 1, lines = 0;
  for (const auto& path : images) {
    tiles.push_back(read_rgb(path));
    cell_w = std::max(cell_w, tiles.back().width);
    cell_h = std::max(cell_h, tiles.back().height);
  }
  for (const auto& label : s.labels) lines = std::max(lines, count_lines(label));
  const bool text = lines > 0 || !s.spec.title.empty();
  const int font_size = s.spec.font_size ? s.spec.font_size : text ? auto_font_size(s, cell_w, cell_h) : 12;
  const SheetLayout l = sheet_layout(s.spec, int(tiles.size()), cell_w, cell_h, lines, font_size);

  const float bg[3] = {float(s.spec.background.x), float(s.spec.background.y), float(s.spec.background.z)};
  const std::unique_ptr<oiio_module::Canvas> sheet = oiio().canvas(l.width, l.height, bg);
  const int p = s.spec.padding;
  if (!s.spec.title.empty()) draw_text(*sheet, l.width / 2, p, s.spec.title, l.title_size, s.spec);
  std::string why;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int row = int(i) / l.columns, col = int(i) % l.columns;
    const int x0 = p + col * (cell_w + p), y0 = l.title_h + p + row * (cell_h + l.label_h + p);
    const Image& t = tiles[i];
    if (!sheet->paste(x0 + (cell_w - t.width) / 2, y0 + (cell_h - t.height) / 2, t.width, t.height, t.rgb.data(), &why))
      throw RenderError("contact sheet: cannot place " + images[i] + ": " + why);
    if (!s.labels[i].empty()) draw_text(*sheet, x0 + cell_w / 2, y0 + cell_h, s.labels[i], l.font_size, s.spec);
  }
  std::vector<uint8_t> rgb;
  if (!sheet->get_rgb8(&rgb, &why)) throw RenderError("contact sheet: " + why);
  write_image_8bit(s.output, l.width, l.height, rgb);
}

}  // namespace clshade
