#pragma once
// Colour maps and their legend.
//
// error_color, the colour map of the error views: a perceptually uniform map from dark purple
// through blue, teal and green to yellow (viridis' route), defined in Oklab (Björn Ottosson, 2020):
// lightness rises linearly from 0.27 to 0.93, the hue turns from 300° to 105° and the chroma grows
// from 0.09 to 0.17 (as t^3, which keeps the teal in the sRGB gamut); the curve is then
// re-parameterised by its Oklab arc length, so equal steps of the value are equal steps of
// perceived colour difference. Computed once from that definition into a 256-entry table.
//
// heat_color, the diff report's heat maps (render/image_diff.h): black through purple and orange
// to pale yellow ("inferno"-like), linear between six control points. It stays a map of its own:
// drawn with error_color instead, every pixel of a heat map and of its scale would change, and
// "no error" would no longer be black (error_color(0) is a dark purple).

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "render/image.h"

namespace render {

// The colour of `t` in [0, 1] (clamped; NaN is 0), display sRGB.
Color error_color(double t);

// Oklab (L, a, b) of a display sRGB colour (the inverse of what the map is built with; for tests
// and for checking colours).
std::array<double, 3> srgb_to_oklab(const Color& srgb);

// The heat map's colour of `t` in [0, 1] (clamped), 8-bit display sRGB.
std::array<uint8_t, 3> heat_color(double t);

// How a legend's ticks and labels look.
struct LegendStyle {
  int font_size = 12;
  Color text{0.0f, 0.0f, 0.0f};  // ticks and labels
  std::string font;              // empty = default_font_path()
  int tick = 3;                  // tick length in px; a label's baseline is font_size below it
  // Leave out the middle label where it would crowd the end labels (closer than a font size).
  bool drop_crowded_middle = true;
};

// The one legend of a colour map: a horizontal bar (x, y, width x height) whose column i has
// color_of(i / (width - 1)), ticks below it at 0, the half and the end, and labels[k] under tick
// k (left-aligned, centred, right-aligned). Clipped to the image.
void draw_legend(Image& image, int x, int y, int width, int height,
                 const std::function<Color(double)>& color_of,
                 const std::array<std::string, 3>& labels, const LegendStyle& style);

// The legend of error_color over [0, max_value] (draw_legend; nothing for a bar under 2 x 1):
// labelled "0", the half and "<max> <unit>" in `font_size` px text of `text_color` (font: the
// default when empty), the middle label left out where crowded.
void draw_error_legend(Image& image, int x, int y, int width, int height, double max_value,
                       const std::string& unit, int font_size, const Color& text_color,
                       const std::string& font = "");

// A "nice" upper end for a scale holding `value`: the smallest of 1, 2, 2.5, 5 x 10^k that is
// >= value, within 0.01% (1 for value <= 0 or not finite).
double nice_scale(double value);

}  // namespace render
