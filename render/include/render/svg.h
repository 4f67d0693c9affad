#pragma once
// A small vector scene (lines, polylines, rectangles, markers, text, embedded images) that
// rigmap's plots and figures are drawn as, and its two outputs: an SVG document (vector, text as
// <text> elements, images as PNG data URIs) and an anti-aliased raster image (drawn at
// `supersample` times the size and averaged down, box filter, integer arithmetic: the same pixels
// on every machine and thread count). Text is laid out with render/text.h's metrics, so the SVG
// and the PNG place it alike.

#include <string>
#include <vector>

#include "render/image.h"
#include "render/text.h"

namespace render {

enum class MarkerShape { circle, square, triangle, diamond };

struct VectorItem {
  enum class Kind { line, polyline, rect, marker, text, image } kind = Kind::line;
  std::vector<double> points;         // line: x0 y0 x1 y1; polyline: x y pairs; marker: cx cy
  double x = 0, y = 0, w = 0, h = 0;  // rect, image; text: x, y (baseline)
  double stroke = 1.0;                // line and polyline width; marker radius
  Color color{0, 0, 0};
  MarkerShape shape = MarkerShape::circle;
  std::string text;  // text
  int font_size = 12;
  TextAlign align = TextAlign::left;
  const Image* image = nullptr;  // image: drawn at (x, y) scaled to w x h; must outlive the scene
};

struct VectorScene {
  int width = 0, height = 0;
  Color background{1, 1, 1};
  std::string font;  // a .ttf path (empty = default_font_path()); the SVG names its family
  std::vector<VectorItem> items;

  void line(double x0, double y0, double x1, double y1, const Color& color, double width = 1.0);
  void polyline(std::vector<double> xy, const Color& color, double width = 1.0);
  void rect(double x, double y, double w, double h, const Color& color);
  void marker(double cx, double cy, MarkerShape shape, double radius, const Color& color);
  void text(double x, double y, std::string text, int font_size, const Color& color,
            TextAlign align = TextAlign::left);
  void image(double x, double y, double w, double h, const Image& image);
};

// The scene as an SVG 1.1 document (UTF-8; text escaped for XML).
std::string to_svg(const VectorScene& scene);
// The scene as pixels, width x height, anti-aliased by `supersample` (1: aliased, as drawn).
// Throws std::runtime_error when the font cannot be used.
Image rasterize(const VectorScene& scene, int supersample = 3);
// Writes the SVG of `scene` to `path` atomically.
void write_svg(const VectorScene& scene, const std::string& path);

// PNG bytes of `image` (for data URIs). Throws std::runtime_error when encoding fails.
std::string encode_png(const Image& image);
std::string base64(const std::string& bytes);
// `text` with &, <, >, " and ' escaped for XML and HTML (text and attributes); control
// characters other than tab and newline, which XML 1.0 does not allow, dropped.
std::string xml_escape(const std::string& text);

// `image` averaged down by `factor` in both directions (width and height divided, rounding down).
Image downsample(const Image& image, int factor);

}  // namespace render
