#include "app/batch/contact_sheet.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "image/image_io.h"

namespace clshade {
namespace {

int line_height(int font_size) { return int(std::ceil(1.3 * font_size)); }

int count_lines(const std::string& s) { return s.empty() ? 0 : 1 + int(std::count(s.begin(), s.end(), '\n')); }

OIIO::ImageBuf read_rgb(const std::string& path) {
  OIIO::ImageBuf in(path);
  if (!in.read(0, 0, true, OIIO::TypeDesc::FLOAT))
    throw RenderError("contact sheet: cannot read " + path + ": " + in.geterror());
  if (in.nchannels() == 3) return in;
  const int n = in.nchannels();
  const int order[3] = {0, n >= 3 ? 1 : 0, n >= 3 ? 2 : 0};  // grey is replicated, alpha dropped
  return OIIO::ImageBufAlgo::channels(in, 3, order);
}

int text_width(const std::string& text, int size, const std::string& font) {
  const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, size, font);
  if (!r.defined()) throw RenderError("contact sheet: cannot draw text with the font " + font + ": " + OIIO::geterror());
  return r.width();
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

void draw_text(OIIO::ImageBuf& dst, int x, int y, const std::string& text, int size, const ContactSheetSpec& spec) {
  const float colour[3] = {float(spec.text_color.x), float(spec.text_color.y), float(spec.text_color.z)};
  if (!OIIO::ImageBufAlgo::render_text(dst, x, y, text, size, spec.font, colour, OIIO::ImageBufAlgo::TextAlignX::Center,
                                       OIIO::ImageBufAlgo::TextAlignY::Top))
    throw RenderError("contact sheet: cannot draw text with the font " + spec.font + ": " + dst.geterror());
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
  std::vector<OIIO::ImageBuf> tiles;
  int cell_w = 1, cell_h = 1, lines = 0;
  for (const auto& path : images) {
    tiles.push_back(read_rgb(path));
    cell_w = std::max(cell_w, tiles.back().spec().width);
    cell_h = std::max(cell_h, tiles.back().spec().height);
  }
  for (const auto& label : s.labels) lines = std::max(lines, count_lines(label));
  const bool text = lines > 0 || !s.spec.title.empty();
  const int font_size = s.spec.font_size ? s.spec.font_size : text ? auto_font_size(s, cell_w, cell_h) : 12;
  const SheetLayout l = sheet_layout(s.spec, int(tiles.size()), cell_w, cell_h, lines, font_size);

  OIIO::ImageBuf sheet(OIIO::ImageSpec(l.width, l.height, 3, OIIO::TypeDesc::FLOAT));
  const float bg[3] = {float(s.spec.background.x), float(s.spec.background.y), float(s.spec.background.z)};
  OIIO::ImageBufAlgo::fill(sheet, bg);
  const int p = s.spec.padding;
  if (!s.spec.title.empty()) draw_text(sheet, l.width / 2, p, s.spec.title, l.title_size, s.spec);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int row = int(i) / l.columns, col = int(i) % l.columns;
    const int x0 = p + col * (cell_w + p), y0 = l.title_h + p + row * (cell_h + l.label_h + p);
    const OIIO::ImageSpec& t = tiles[i].spec();
    if (!OIIO::ImageBufAlgo::paste(sheet, x0 + (cell_w - t.width) / 2, y0 + (cell_h - t.height) / 2, 0, 0, tiles[i]))
      throw RenderError("contact sheet: cannot place " + images[i] + ": " + sheet.geterror());
    if (!s.labels[i].empty()) draw_text(sheet, x0 + cell_w / 2, y0 + cell_h, s.labels[i], l.font_size, s.spec);
  }
  std::vector<uint8_t> rgb(std::size_t(l.width) * l.height * 3);
  if (!sheet.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, rgb.data()))
    throw RenderError("contact sheet: " + sheet.geterror());
  write_image_8bit(s.output, l.width, l.height, rgb);
}

}  // namespace clshade
