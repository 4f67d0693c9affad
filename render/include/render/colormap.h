#pragma once
// The colour map of the error views: a perceptually uniform map from dark purple through blue,
// teal and green to yellow (viridis' route), defined in Oklab (Björn Ottosson, 2020): lightness
// rises linearly from 0.27 to 0.93, the hue turns from 300° to 105° and the chroma grows from 0.09
// to 0.17 (as t^3, which keeps the teal in the sRGB gamut); the curve is then re-parameterised
// by its Oklab arc length, so equal steps of the value are equal steps of perceived colour
// difference. Computed once from that definition into a 256-entry table.

#include <string>

#include "render/image.h"

namespace render {

// The colour of `t` in [0, 1] (clamped; NaN is 0), display sRGB.
Color error_color(double t);

// Oklab (L, a, b) of a display sRGB colour (the inverse of what the map is built with; for tests
// and for checking colours).
std::array<double, 3> srgb_to_oklab(const Color& srgb);

// A legend for error_color over [0, max_value]: a horizontal bar (x, y, width x height), ticks
// at 0, half and max_value below it, labelled "0", the half and "<max> <unit>" in `font_size`
// px text of `text_color` (font: the default when empty). Clipped to the image.
void draw_error_legend(Image& image, int x, int y, int width, int height, double max_value,
                       const std::string& unit, int font_size, const Color& text_color,
                       const std::string& font = "");

// A "nice" upper end for a scale holding `value`: the smallest of 1, 2, 2.5, 5 x 10^k that is
// >= value, within 0.01% (1 for value <= 0 or not finite).
double nice_scale(double value);

}  // namespace render
