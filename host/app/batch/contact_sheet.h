// Contact sheets: a batch's images in a labelled grid (e.g. the chapter's
// sphere figure with "n = 27  ks = 0.25" under each sphere), made with
// OpenImageIO and written atomically as an 8-bit image.
//
// Layout, in pixels (p = padding, tiles centred in cells as large as the
// largest image):
//   width  = columns·cell_w + (columns + 1)·p
//   height = title_h + rows·(cell_h + label_h) + (rows + 1)·p
//   label_h = lines·ceil(1.3·font_size) (0 without labels),
//   title_h = ceil(1.3·title_size) + p (0 without a title), title_size = round(1.25·font_size).
#pragma once
#include <string>
#include <vector>

#include "app/batch/plan.h"

namespace clshade {

struct SheetLayout {
  int columns = 1, rows = 1;
  int cell_w = 0, cell_h = 0, label_h = 0, title_h = 0;
  int font_size = 0, title_size = 0;
  int width = 0, height = 0;
};

// columns is clamped to the tile count; cell_w × cell_h is the largest image;
// label_lines: the most lines a label has (0: no labels).
SheetLayout sheet_layout(const ContactSheetSpec& spec, int tiles, int cell_w, int cell_h, int label_lines,
                         int font_size);

// Whether labels may hold characters beyond ASCII: OpenImageIO before 2.5
// decodes UTF-8 wrongly in render_text ("°" is drawn as "0"; OpenImageIO
// issue #3933, fixed in 2023), so there they are refused.
bool sheet_text_supports_unicode();

// Reads the images (in tile order) and writes the sheet. Throws RenderError
// when an image cannot be read or text cannot be drawn.
void write_contact_sheet(const SheetJob& sheet, const std::vector<std::string>& images);

}  // namespace clshade
