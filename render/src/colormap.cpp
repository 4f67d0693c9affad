#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "render/text.h"

namespace render {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The map's definition in Oklab, for a curve parameter s in [0, 1] (before re-parameterising).
std::array<double, 3> definition(double s) {
  const double lightness = 0.27 + (0.93 - 0.27) * s;
  const double hue = (300.0 + (105.0 - 300.0) * s) * kPi / 180.0;
  const double chroma = 0.09 + (0.17 - 0.09) * s * s * s;
  return {lightness, chroma * std::cos(hue), chroma * std::sin(hue)};
}

// Oklab -> linear sRGB, Ottosson's published matrices.
std::array<double, 3> oklab_to_linear(const std::array<double, 3>& lab) {
  const double l = std::pow(lab[0] + 0.3963377774 * lab[1] + 0.2158037573 * lab[2], 3.0);
  const double m = std::pow(lab[0] - 0.1055613458 * lab[1] - 0.0638541728 * lab[2], 3.0);
  const double s = std::pow(lab[0] - 0.0894841775 * lab[1] - 1.2914855480 * lab[2], 3.0);
  return {4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
          -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
          -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}

double encode_srgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

double decode_srgb(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// 256 colours at equal steps of the curve's Oklab arc length.
std::array<Color, 256> build_table() {
  constexpr int kSamples = 4096;
  std::vector<double> length(kSamples + 1, 0.0);
  std::array<double, 3> previous = definition(0.0);
  for (int i = 1; i <= kSamples; ++i) {
    const std::array<double, 3> point = definition(static_cast<double>(i) / kSamples);
    length[i] = length[i - 1] + distance(previous, point);
    previous = point;
  }
  std::array<Color, 256> table;
  for (int k = 0; k < 256; ++k) {
    const double target = length.back() * k / 255.0;
    const auto it = std::lower_bound(length.begin(), length.end(), target);
    const int i = std::max(1, static_cast<int>(it - length.begin()));
    const double span = length[i] - length[i - 1];
    const double u = span > 0 ? (target - length[i - 1]) / span : 0.0;
    const double s = (i - 1 + std::clamp(u, 0.0, 1.0)) / kSamples;
    const std::array<double, 3> linear = oklab_to_linear(definition(s));
    for (int c = 0; c < 3; ++c) table[k][c] = static_cast<float>(encode_srgb(linear[c]));
  }
  return table;
}

}  // namespace

Color error_color(double t) {
  static const std::array<Color, 256> table = build_table();
  if (!(t > 0.0)) t = 0.0;
  return table[static_cast<size_t>(std::lround(std::min(t, 1.0) * 255.0))];
}

std::array<double, 3> srgb_to_oklab(const Color& srgb) {
  const double r = decode_srgb(srgb[0]), g = decode_srgb(srgb[1]), b = decode_srgb(srgb[2]);
  const double l = std::cbrt(0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b);
  const double m = std::cbrt(0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b);
  const double s = std::cbrt(0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b);
  return {0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s,
          1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s,
          0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s};
}

double nice_scale(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (double step : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    // Slack (0.01%) for values that are a nice number but for float rounding.
    if (step * decade >= value * (1.0 - 1e-4)) return step * decade;
  }
  return 10.0 * decade;
}

std::array<uint8_t, 3> heat_color(double t) {
  // Control points (t, r, g, b), dark to bright.
  static constexpr float kHeat[][4] = {{0.00f, 0, 0, 4},      {0.20f, 66, 10, 104},
                                       {0.40f, 147, 38, 103}, {0.60f, 221, 81, 58},
                                       {0.80f, 252, 165, 10}, {1.00f, 252, 255, 164}};
  t = std::clamp(t, 0.0, 1.0);
  size_t i = 0;
  while (i + 2 < std::size(kHeat) && t > kHeat[i + 1][0]) ++i;
  const float* p = kHeat[i];
  const float* q = kHeat[i + 1];
  const double u = (t - p[0]) / (q[0] - p[0]);
  std::array<uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<uint8_t>(std::lround(p[k + 1] + u * (q[k + 1] - p[k + 1])));
  return c;
}

void draw_legend(Image& image, int x, int y, int width, int height,
                 const std::function<Color(double)>& color_of,
                 const std::array<std::string, 3>& labels, const LegendStyle& style) {
  const std::string font = style.font.empty() ? default_font_path() : style.font;
  for (int i = 0; i < width; ++i) {
    fill_rect(image, x + i, y, 1, height,
              color_of(static_cast<double>(i) / std::max(1, width - 1)));
  }
  bool middle = true;
  if (style.drop_crowded_middle) {
    // The middle label only where it clears the ends (a gap of a font size each side).
    const int room = width / 2 - std::max(text_width(labels[0], style.font_size, font),
                                          text_width(labels[2], style.font_size, font));
    middle = text_width(labels[1], style.font_size, font) / 2 + style.font_size <= room;
  }
  for (int k = 0; k <= 2; ++k) {
    const int tick_x = x + (width - 1) * k / 2;
    fill_rect(image, tick_x, y + height, 1, style.tick, style.text);
    const std::string& label = k == 1 && !middle ? std::string() : labels[static_cast<size_t>(k)];
    const TextAlign align = k == 0   ? TextAlign::left
                            : k == 2 ? TextAlign::right
                                     : TextAlign::center;
    draw_text(image, tick_x, y + height + style.tick + style.font_size, label, style.font_size,
              style.text, font, align);
  }
}

void draw_error_legend(Image& image, int x, int y, int width, int height, double max_value,
                       const std::string& unit, int font_size, const Color& text_color,
                       const std::string& font) {
  if (width < 2 || height < 1) return;
  std::array<std::string, 3> labels;
  for (int k = 0; k <= 2; ++k) {
    char number[32];
    std::snprintf(number, sizeof number, "%.3g", max_value * k / 2.0);
    labels[static_cast<size_t>(k)] =
        k == 2 ? std::string(number) + " " + unit : std::string(number);
  }
  LegendStyle style;
  style.font_size = font_size;
  style.text = text_color;
  style.font = font;
  draw_legend(image, x, y, width, height, error_color, labels, style);
}

}  // namespace render
