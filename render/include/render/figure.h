#pragma once
// Figures for papers: a grid of tiles (rows: chosen frames; columns: the clip's panels, say the
// source, the truth and each method) with a caption over each column and beside each row, on a
// white ground, as an image (PNG), as SVG (the tiles embedded as PNG data URIs, every caption
// a <text>) and as PDF. clip_figure takes the tiles from the one clip renderer (render/clip.h).

#include <string>
#include <vector>

#include "render/clip.h"
#include "render/image.h"
#include "render/svg.h"

namespace render {

struct FigureGrid {
  std::vector<std::string> column_captions;  // C
  std::vector<std::string> row_captions;     // R
  std::vector<Image> tiles;                  // R x C, row by row; an empty image: a blank cell
};

struct FigureOptions {
  std::string title;  // optional, above the grid
  std::string font;   // empty = default_font_path()
  int font_size = 14;
  int gap = 6;  // between cells, and the outer margin
  Color background{1.0f, 1.0f, 1.0f};
  Color text{0.1f, 0.1f, 0.1f};
};

// Where everything goes: every cell is tile_width x tile_height (the first non-empty tile's
// size; others are fitted), cell (r, c) at (x(c), y(r)).
struct FigureLayout {
  int width = 0, height = 0;
  int tile_width = 0, tile_height = 0;
  int left = 0, top = 0, gap = 0;
  int x(int column) const { return left + column * (tile_width + gap); }
  int y(int row) const { return top + row * (tile_height + gap); }
};

// Throws std::invalid_argument when the tiles are not rows x columns, or all are empty.
FigureLayout figure_layout(const FigureGrid& grid, const FigureOptions& options);
// The figure as a vector scene; its images point into grid.tiles (keep the grid alive).
VectorScene figure_scene(const FigureGrid& grid, const FigureOptions& options);
// Writes the figure as PNG (`png`, "" = none), SVG (`svg`, "" = none) and PDF (`pdf`, "" =
// none; render/pdf.h: captions as text, tiles embedded losslessly).
void write_figure(const FigureGrid& grid, const FigureOptions& options, const std::string& png,
                  const std::string& svg, const std::string& pdf = "");

// The grid of `clip` at timeline rows `rows` (a row each, captioned "frame N"), one column per
// panel that shows something (ClipRenderer::panel_shows), captioned as the panel is. Renders each
// row through the clip (its last frame is then the last row's).
FigureGrid clip_figure(ClipRenderer& clip, const std::vector<int>& rows);

}  // namespace render
