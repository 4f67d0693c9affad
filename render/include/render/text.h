#pragma once
// Text on images: FreeType through OpenImageIO (ImageBufAlgo::render_text) with a font named by
// path, so output does not depend on which fonts a machine happens to have.

#include <string>

#include "render/image.h"

namespace render {

// The font the project installs: RIGMAP_DEFAULT_FONT at build time (fonts-dejavu-core's
// DejaVuSans.ttf), or $RIGMAP_FONT when set.
std::string default_font_path();
// `font`, or default_font_path() when it is empty (what every font option means).
std::string font_or_default(const std::string& font);

// Throws std::runtime_error naming the font and the package to install when it is missing.
void check_font(const std::string& font_path);

enum class TextAlign { left, center, right };

// Draws `text` with its baseline at y, starting at / centred on / ending at x. Clipped to the
// image. Throws std::runtime_error when the font cannot be used.
void draw_text(Image& image, int x, int y, const std::string& text, int font_size,
               const Color& color, const std::string& font_path, TextAlign align = TextAlign::left);

// Width in pixels of `text` at `font_size`.
int text_width(const std::string& text, int font_size, const std::string& font_path);

// `text` shortened to at most `max_width` pixels at `font_size`: the whole text when it fits,
// else its longest prefix (cut between UTF-8 characters, trailing spaces dropped) followed by an
// ellipsis ("..."), or just the ellipsis, or "" when even that does not fit.
std::string fit_text(const std::string& text, int max_width, int font_size,
                     const std::string& font_path);

}  // namespace render
