#include "render/contact_sheet.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "base/error.h"
#include "render/compositor.h"
#include "render/image_io.h"
#include "render/text.h"

namespace render {

namespace {

int even_up(int v) { return v + (v & 1); }

}  // namespace

Image make_contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& captions,
                         const ContactSheetOptions& options) {
  if (tiles.empty())
    throw rigmap::InputError("", "contact sheet", "no frames, expected at least one");
  if (captions.size() != tiles.size()) {
    throw std::invalid_argument("contact sheet: " + std::to_string(captions.size()) +
                                " captions for " + std::to_string(tiles.size()) + " tiles");
  }
  const std::string font = options.font.empty() ? default_font_path() : options.font;
  check_font(font);
  const int n = static_cast<int>(tiles.size());
  const int cols = std::max(1, std::min(options.columns, n));
  const int rows = (n + cols - 1) / cols;
  const int tw = tiles[0].width, th = tiles[0].height;
  const int fs = options.font_size;
  const int m = std::max(4, fs / 2);
  const int caption = fs + m;
  const int title = options.title.empty() ? 0 : fs + 2 * m;
  Image sheet(even_up(m + cols * (tw + m)), even_up(title + m + rows * (th + caption + m)),
              options.background);
  if (!options.title.empty()) {
    draw_text(sheet, m, m + fs, fit_text(options.title, sheet.width - 2 * m, fs, font), fs,
              options.text_color, font);
  }
  Image fitted;
  for (int i = 0; i < n; ++i) {
    const int x = m + (i % cols) * (tw + m);
    const int y = title + m + (i / cols) * (th + caption + m);
    if (tiles[i].width == tw && tiles[i].height == th) {
      blit(tiles[i], sheet, x, y);
    } else {
      fit_image(tiles[i], tw, th, options.background, fitted);
      blit(fitted, sheet, x, y);
    }
    draw_text(sheet, x + tw / 2, y + th + fs, fit_text(captions[i], tw, fs, font), fs,
              options.text_color, font, TextAlign::center);
  }
  return sheet;
}

ContactSheetSink::ContactSheetSink(std::string path, std::vector<int64_t> frames,
                                   ContactSheetOptions options)
    : path_(std::move(path)), frames_(std::move(frames)), options_(std::move(options)) {}

bool ContactSheetSink::wants(int64_t frame) const {
  return frames_.empty() || std::count(frames_.begin(), frames_.end(), frame) > 0;
}

void ContactSheetSink::write(const Image& image, int64_t frame) {
  if (!wants(frame)) return;
  tiles_.push_back(image);
  captions_.push_back("frame " + std::to_string(frame));
}

void ContactSheetSink::finish() {
  if (!tiles_.empty()) write_image(make_contact_sheet(tiles_, captions_, options_), path_);
}

}  // namespace render
