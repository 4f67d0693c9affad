#pragma once
// Private to the render library: the one line rasterizer of rigmap's images (the compositor's
// curve strip, the raster of a vector scene). A line from (x0, y0) to (x1, y1) is stepped along
// its longer axis, one step per pixel of its length (both ends included), and each step is
// stamped with a pen: the nearest pixel (hairline_pen, pixel centres at whole coordinates) or a
// round pen (round_pen, pixel centres at +0.5). Deterministic, no library needed.
//
// The arithmetic's precision is the caller's `Real`: the curve strip steps in float, a vector
// scene in double. Stepping both in double would move about one hairline in 700 by a pixel
// somewhere (a count over random strip-sized lines), and with it the goldens' curve strips, so
// each keeps its own.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/image.h"

namespace render::detail {

// Calls stamp(x, y) at every step of the line, x and y of type Real.
template <typename Real, typename Stamp>
void step_line(Real x0, Real y0, Real x1, Real y1, Stamp&& stamp) {
  const Real dx = x1 - x0, dy = y1 - y0;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(dx), std::abs(dy)))));
  for (int i = 0; i <= steps; ++i) {
    const Real t = static_cast<Real>(i) / static_cast<Real>(steps);
    stamp(x0 + t * dx, y0 + t * dy);
  }
}

// Sets a pixel to an opaque colour (clipped to the image).
inline void put_pixel(Image& image, int x, int y, const uint8_t* rgb) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  uint8_t* p = image.pixel(x, y);
  p[0] = rgb[0];
  p[1] = rgb[1];
  p[2] = rgb[2];
  p[3] = 255;
}

// A 1-pixel pen: the pixel nearest to the step.
inline auto hairline_pen(Image& image, const uint8_t* rgb) {
  return [&image, rgb](auto x, auto y) {
    put_pixel(image, static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), rgb);
  };
}

// A round pen of diameter `width` pixels (at least one pixel across): every pixel whose centre
// lies within it.
inline auto round_pen(Image& image, const uint8_t* rgb, double width) {
  const double r = std::max(0.5, width / 2.0);
  const int ri = static_cast<int>(std::ceil(r));
  return [&image, rgb, r, ri](double cx, double cy) {
    const int bx = static_cast<int>(std::floor(cx)), by = static_cast<int>(std::floor(cy));
    for (int y = by - ri; y <= by + ri + 1; ++y)
      for (int x = bx - ri; x <= bx + ri + 1; ++x) {
        const double ox = x + 0.5 - cx, oy = y + 0.5 - cy;
        if (ox * ox + oy * oy <= r * r) put_pixel(image, x, y, rgb);
      }
  };
}

}  // namespace render::detail
