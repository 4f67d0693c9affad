#include "render/contact_sheet.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "base/error.h"
#include "render/compositor.h"
#include "render/image_io.h"
#include "render/pdf.h"
#include "render/text.h"

namespace render {

namespace {

int even_up(int v) { return v + (v & 1); }

}  // namespace

VectorScene contact_sheet_scene(const std::vector<Image>& tiles,
                                const std::vector<std::string>& captions,
                                const ContactSheetOptions& options) {
  if (tiles.empty())
    throw rigmap::InputError("", "contact sheet", "no frames, expected at least one");
  if (captions.size() != tiles.size()) {
    throw std::invalid_argument("contact sheet: " + std::to_string(captions.size()) +
                                " captions for " + std::to_string(tiles.size()) + " tiles");
  }
  const std::string font = font_or_default(options.font);
  check_font(font);
  const int n = static_cast<int>(tiles.size());
  const int cols = std::max(1, std::min(options.columns, n));
  const int rows = (n + cols - 1) / cols;
  const int tw = tiles[0].width, th = tiles[0].height;
  const int fs = options.font_size;
  const int m = std::max(4, fs / 2);
  const int caption = fs + m;
  const int title = options.title.empty() ? 0 : fs + 2 * m;
  VectorScene scene;
  scene.width = even_up(m + cols * (tw + m));
  scene.height = even_up(title + m + rows * (th + caption + m));
  scene.background = options.background;
  scene.font = font;
  if (!options.title.empty()) {
    scene.text(m, m + fs, fit_text(options.title, scene.width - 2 * m, fs, font), fs,
               options.text_color);
  }
  for (int i = 0; i < n; ++i) {
    const int x = m + (i % cols) * (tw + m);
    const int y = title + m + (i / cols) * (th + caption + m);
    scene.image(x, y, tw, th, tiles[static_cast<size_t>(i)]);
    scene.text(x + tw / 2, y + th + fs, fit_text(captions[static_cast<size_t>(i)], tw, fs, font),
               fs, options.text_color, TextAlign::center);
  }
  return scene;
}

Image make_contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& captions,
                         const ContactSheetOptions& options) {
  return rasterize(contact_sheet_scene(tiles, captions, options), 1);
}

void write_contact_sheet(const std::vector<Image>& tiles, const std::vector<std::string>& captions,
                         const ContactSheetOptions& options, const std::string& path) {
  if (is_pdf_path(path)) {
    write_pdf(contact_sheet_scene(tiles, captions, options), path);
  } else {
    write_image(make_contact_sheet(tiles, captions, options), path);
  }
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
  if (!tiles_.empty()) write_contact_sheet(tiles_, captions_, options_, path_);
}

}  // namespace render
