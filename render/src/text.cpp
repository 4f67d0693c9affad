#include "render/text.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#ifndef RIGMAP_DEFAULT_FONT
#define RIGMAP_DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#endif

namespace render {

std::string default_font_path() {
  const char* env = std::getenv("RIGMAP_FONT");
  return env && *env ? std::string(env) : std::string(RIGMAP_DEFAULT_FONT);
}

std::string font_or_default(const std::string& font) {
  return font.empty() ? default_font_path() : font;
}

void check_font(const std::string& font_path) {
  if (!std::filesystem::is_regular_file(font_path)) {
    throw std::runtime_error("font '" + font_path +
                             "' not found (apt-get install fonts-dejavu-core, or set RIGMAP_FONT "
                             "to a .ttf file)");
  }
}

void draw_text(Image& image, int x, int y, const std::string& text, int font_size,
               const Color& color, const std::string& font_path, TextAlign align) {
  if (text.empty() || image.empty()) return;
  // Text wholly above or below the image draws nothing (OpenImageIO asserts on such boxes).
  if (y + font_size < 0 || y - font_size > image.height) return;
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf buf(spec, image.pixels.data());
  const float rgba[4] = {color[0], color[1], color[2], 1.0f};
  const auto align_x = align == TextAlign::left     ? OIIO::ImageBufAlgo::TextAlignX::Left
                       : align == TextAlign::center ? OIIO::ImageBufAlgo::TextAlignX::Center
                                                    : OIIO::ImageBufAlgo::TextAlignX::Right;
  if (!OIIO::ImageBufAlgo::render_text(buf, x, y, text, font_size, font_path, rgba, align_x,
                                       OIIO::ImageBufAlgo::TextAlignY::Baseline, 0, {}, 1)) {
    check_font(font_path);
    throw std::runtime_error("could not draw text with font '" + font_path +
                             "': " + buf.geterror());
  }
}

int text_width(const std::string& text, int font_size, const std::string& font_path) {
  if (text.empty()) return 0;
  const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(text, font_size, font_path);
  return roi.defined() ? roi.width() : 0;
}

std::string fit_text(const std::string& text, int max_width, int font_size,
                     const std::string& font_path) {
  if (text_width(text, font_size, font_path) <= max_width) return text;
  // Three full stops: OpenImageIO's render_text draws U+2026 as '&' (it keeps the low byte).
  const std::string ellipsis = "...";
  if (text_width(ellipsis, font_size, font_path) > max_width) return "";
  // Character boundaries (not UTF-8 continuation bytes); the widest prefix that fits, found by
  // bisection (the width grows with the prefix).
  std::vector<size_t> cuts;
  for (size_t i = 1; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) cuts.push_back(i);
  }
  const auto shortened = [&](size_t cut) {
    std::string prefix = text.substr(0, cut);
    while (!prefix.empty() && prefix.back() == ' ') prefix.pop_back();
    return prefix + ellipsis;
  };
  size_t lo = 0, hi = cuts.size();  // cuts[0, lo) fit; cuts[hi, end) do not
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (text_width(shortened(cuts[mid]), font_size, font_path) <= max_width) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo == 0 ? ellipsis : shortened(cuts[lo - 1]);
}

}  // namespace render
