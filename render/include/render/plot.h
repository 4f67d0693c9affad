#pragma once
// Simple plots drawn by rigmap itself on a render::Image (text through render/text.h), for
// `rigmap eval`'s report: a line plot of an error against the label count, one line per method
// with a legend, and a horizontal bar chart (cross-talk per method). Each is a vector scene
// (render/svg.h): write it as SVG (render::write_svg: vector, text as text) or as an anti-aliased
// image (line_plot / bar_chart, then render::write_image). Both share one look: white ground,
// the title on top, axis labels (with their units, as the caller names them), grid and ticks,
// the same palette, fonts and margins.

#include <string>
#include <vector>

#include "render/image.h"
#include "render/svg.h"

namespace render {

struct PlotSeries {
  std::string name;            // legend entry
  std::vector<double> x;       // increasing
  std::vector<double> y;       // same size as x; non-finite points are skipped
  std::vector<double> spread;  // empty, or same size: a vertical bar of +- spread at each point
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 1100;
  int height = 700;
  int font_size = 16;
  bool log_y = false;       // logarithmic y axis (values <= 0 are skipped)
  bool y_from_zero = true;  // linear axis: start at 0 unless a value is negative
  std::string font_path;    // empty = default_font_path()
  int supersample = 3;      // the raster's anti-aliasing: drawn this many times larger, averaged
};

// Distinct colours for series i (cycled after 12); the marker shape also cycles (circle, square,
// triangle, diamond) so that lines sharing a colour remain apart.
Color plot_color(int i);

// "Nice" tick positions covering [lo, hi]: multiples of 1, 2 or 5 x 10^k, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A tick label: as few digits as tell neighbouring ticks apart ("0.05", "20", "1e-04").
std::string format_tick(double value, double step);

// Lines with markers, axes with ticks and grid, axis labels, title and a legend on the right.
// Throws std::invalid_argument when a series' sizes disagree, std::runtime_error when the font
// cannot be used.
VectorScene line_plot_scene(const std::vector<PlotSeries>& series, const PlotOptions& options);
Image line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

struct PlotBar {
  std::string label;
  double value = 0.0;   // >= 0
  double spread = 0.0;  // +- whisker (0 = none)
};

// Horizontal bars, one row per entry in the given order, labels on the left, value axis below
// with ticks and the value printed at each bar's end. options.height is raised to fit the rows.
VectorScene bar_chart_scene(const std::vector<PlotBar>& bars, const PlotOptions& options);
Image bar_chart(const std::vector<PlotBar>& bars, const PlotOptions& options);

}  // namespace render
