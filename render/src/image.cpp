#include "render/image.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace render {

uint8_t to_byte(float v) {
  if (!(v > 0.0f)) return 0;  // also maps NaN to 0
  if (v >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(v * 255.0f));
}

Image::Image(int w, int h, const Color& color) {
  resize(w, h);
  fill(color);
}

void Image::resize(int w, int h) {
  width = w;
  height = h;
  pixels.resize(static_cast<size_t>(w) * h * 4);
}

void Image::fill(const Color& color) { fill_rect(*this, 0, 0, width, height, color); }

void blit(const Image& src, Image& dst, int x, int y) {
  const int x0 = std::max(0, x), x1 = std::min(dst.width, x + src.width);
  const int y0 = std::max(0, y), y1 = std::min(dst.height, y + src.height);
  if (x0 >= x1 || y0 >= y1) return;
  for (int row = y0; row < y1; ++row) {
    std::memcpy(dst.pixel(x0, row), src.pixel(x0 - x, row - y), static_cast<size_t>(x1 - x0) * 4);
  }
}

void fill_rect(Image& dst, int x, int y, int w, int h, const Color& color) {
  const int x0 = std::max(0, x), x1 = std::min(dst.width, x + w);
  const int y0 = std::max(0, y), y1 = std::min(dst.height, y + h);
  if (x0 >= x1 || y0 >= y1) return;
  const uint8_t rgba[4] = {to_byte(color[0]), to_byte(color[1]), to_byte(color[2]), 255};
  for (int row = y0; row < y1; ++row) {
    uint8_t* p = dst.pixel(x0, row);
    for (int col = x0; col < x1; ++col, p += 4) std::memcpy(p, rgba, 4);
  }
}

}  // namespace render
