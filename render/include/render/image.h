#pragma once
// An 8-bit RGBA image in memory: what the renderer reads back, the compositor fills and the
// sinks write. Rows run top to bottom; pixels are display-referred (sRGB) values.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace render {

// A display colour, components in [0, 1] (sRGB, as they will appear in the image).
using Color = std::array<float, 3>;

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // height x width x 4 (RGBA), top row first

  Image() = default;
  // A width x height image filled with `fill` (alpha 255).
  Image(int width, int height, const Color& fill = {0.0f, 0.0f, 0.0f});

  bool empty() const { return width == 0 || height == 0; }
  uint8_t* pixel(int x, int y) {
    return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  const uint8_t* pixel(int x, int y) const {
    return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
  // Resizes (contents unspecified) without reallocating when the size is unchanged.
  void resize(int width, int height);
  void fill(const Color& color);
};

// Converts a [0, 1] component to a byte with rounding and clamping.
uint8_t to_byte(float v);

// Copies `src` into `dst` with its top-left corner at (x, y); parts outside `dst` are clipped.
void blit(const Image& src, Image& dst, int x, int y);

// Fills the rectangle [x, x + w) x [y, y + h) of `dst` (clipped).
void fill_rect(Image& dst, int x, int y, int w, int h, const Color& color);

}  // namespace render
