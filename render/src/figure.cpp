// Paper figures: a grid of frames x panels with captions (see render/figure.h).
#include "render/figure.h"

#include <algorithm>
#include <stdexcept>

#include "render/image_io.h"
#include "render/pdf.h"
#include "render/text.h"

namespace render {

namespace {

std::string font_of(const FigureOptions& options) {
  return options.font.empty() ? default_font_path() : options.font;
}

}  // namespace

FigureLayout figure_layout(const FigureGrid& grid, const FigureOptions& options) {
  const size_t rows = grid.row_captions.size(), columns = grid.column_captions.size();
  if (rows == 0 || columns == 0 || grid.tiles.size() != rows * columns) {
    throw std::invalid_argument("figure: " + std::to_string(grid.tiles.size()) + " tiles for " +
                                std::to_string(rows) + " rows x " + std::to_string(columns) +
                                " columns");
  }
  const auto first = std::find_if(grid.tiles.begin(), grid.tiles.end(),
                                  [](const Image& tile) { return !tile.empty(); });
  if (first == grid.tiles.end()) throw std::invalid_argument("figure: every tile is empty");
  const std::string font = font_of(options);
  check_font(font);
  const int fs = options.font_size;
  FigureLayout layout;
  layout.gap = options.gap;
  layout.tile_width = first->width;
  layout.tile_height = first->height;
  int row_caption = 0;
  for (const std::string& caption : grid.row_captions) {
    row_caption = std::max(row_caption, text_width(caption, fs, font));
  }
  layout.left = options.gap + (row_caption > 0 ? row_caption + options.gap : 0);
  layout.top = options.gap + (options.title.empty() ? 0 : fs * 2) + fs + fs / 2;
  layout.width = layout.x(static_cast<int>(columns));
  layout.height = layout.y(static_cast<int>(rows));
  return layout;
}

VectorScene figure_scene(const FigureGrid& grid, const FigureOptions& options) {
  const FigureLayout layout = figure_layout(grid, options);
  const std::string font = font_of(options);
  const int fs = options.font_size;
  VectorScene scene;
  scene.width = layout.width;
  scene.height = layout.height;
  scene.background = options.background;
  scene.font = font;
  if (!options.title.empty()) {
    scene.text(layout.width / 2.0, options.gap + fs * 1.3,
               fit_text(options.title, layout.width - 2 * options.gap, fs + 2, font), fs + 2,
               options.text, TextAlign::center);
  }
  const int columns = static_cast<int>(grid.column_captions.size());
  for (int c = 0; c < columns; ++c) {
    scene.text(layout.x(c) + layout.tile_width / 2.0, layout.top - fs / 2.0,
               fit_text(grid.column_captions[static_cast<size_t>(c)], layout.tile_width, fs, font),
               fs, options.text, TextAlign::center);
  }
  for (size_t r = 0; r < grid.row_captions.size(); ++r) {
    const int y = layout.y(static_cast<int>(r));
    scene.text(layout.left - options.gap, y + layout.tile_height / 2.0 + fs / 3.0,
               grid.row_captions[r], fs, options.text, TextAlign::right);
    for (int c = 0; c < columns; ++c) {
      const Image& tile = grid.tiles[r * static_cast<size_t>(columns) + static_cast<size_t>(c)];
      if (!tile.empty()) {
        scene.image(layout.x(c), y, layout.tile_width, layout.tile_height, tile);
      }
    }
  }
  return scene;
}

void write_figure(const FigureGrid& grid, const FigureOptions& options, const std::string& png,
                  const std::string& svg, const std::string& pdf) {
  const VectorScene scene = figure_scene(grid, options);
  if (!png.empty()) write_image(rasterize(scene, 1), png);
  if (!svg.empty()) write_svg(scene, svg);
  if (!pdf.empty()) write_pdf(scene, pdf);
}

FigureGrid clip_figure(ClipRenderer& clip, const std::vector<int>& rows) {
  FigureGrid grid;
  std::vector<size_t> shown;
  for (size_t i = 0; i < clip.panel_count(); ++i) {
    if (!clip.panel_shows(i)) continue;
    shown.push_back(i);
    grid.column_captions.push_back(clip.panel_caption(i));
  }
  for (size_t k = 0; k < rows.size(); ++k) {
    clip.render_frame(rows[k], static_cast<int>(k));
    grid.row_captions.push_back(
        "frame " + std::to_string(clip.timeline().frames.at(static_cast<size_t>(rows[k]))));
    for (size_t i : shown) grid.tiles.push_back(clip.panel_image(i));
  }
  return grid;
}

}  // namespace render
