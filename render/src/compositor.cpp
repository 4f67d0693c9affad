#include "render/compositor.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/error.h"
#include "line_raster.h"
#include "render/text.h"
#include "render/timeline.h"

namespace render {

namespace {

// Curve colours (display sRGB), distinct on a dark background.
const Color kPalette[] = {{0.98f, 0.62f, 0.20f}, {0.35f, 0.75f, 0.98f}, {0.55f, 0.90f, 0.45f},
                          {0.95f, 0.45f, 0.70f}, {0.85f, 0.85f, 0.40f}, {0.70f, 0.55f, 0.98f}};

int even_up(int v) { return v + (v & 1); }

const Color kGuessColor{1.0f, 0.55f, 0.10f};  // the mark of frames where the mapping guesses

// A 1-pixel line from (x0, y0) to (x1, y1), clipped (line_raster.h, in float).
void draw_line(Image& image, float x0, float y0, float x1, float y1, const Color& color) {
  const uint8_t rgb[3] = {to_byte(color[0]), to_byte(color[1]), to_byte(color[2])};
  detail::step_line(x0, y0, x1, y1, detail::hairline_pen(image, rgb));
}

}  // namespace

void fit_image(const Image& src, int w, int h, const Color& background, Image& out) {
  out.resize(w, h);
  out.fill(background);
  if (src.empty()) return;
  if (src.width == w && src.height == h) {
    out.pixels = src.pixels;
    return;
  }
  const double scale =
      std::min(static_cast<double>(w) / src.width, static_cast<double>(h) / src.height);
  const int fw = std::max(1, static_cast<int>(std::lround(src.width * scale)));
  const int fh = std::max(1, static_cast<int>(std::lround(src.height * scale)));
  OIIO::ImageSpec in_spec(src.width, src.height, 4, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf in(in_spec, const_cast<uint8_t*>(src.pixels.data()));
  Image fitted(fw, fh);
  OIIO::ImageSpec out_spec(fw, fh, 4, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf dst(out_spec, fitted.pixels.data());
  if (!OIIO::ImageBufAlgo::resize(dst, in, "triangle", 0.0f, {}, 1)) {
    throw std::runtime_error("fit_image: resize failed: " + dst.geterror());
  }
  blit(fitted, out, (w - fw) / 2, (h - fh) / 2);
}

Compositor::Compositor(const CompositorOptions& options, const CurveSet* curves)
    : options_(options) {
  const int n = static_cast<int>(options.captions.size());
  if (n < 1) throw rigmap::InputError("", "panels", "none given, expected at least one panel");
  if (options.panel_width < 2 || options.panel_height < 2) {
    throw rigmap::InputError("", "panel size",
                             std::to_string(options.panel_width) + "x" +
                                 std::to_string(options.panel_height) + ", expected at least 2x2");
  }
  if (curves) {
    if (curves->names.size() != curves->values.size()) {
      throw std::invalid_argument("Compositor: curve names and values differ in count");
    }
    curves_ = *curves;
  }
  font_ = font_or_default(options.font);
  check_font(font_);
  const int fs = options.font_size;
  margin_ = std::max(4, fs / 2);
  header_ = fs + 2 * margin_;
  caption_ = fs + margin_;
  columns_ = options.columns > 0 ? std::min(options.columns, n) : n;
  rows_ = (n + columns_ - 1) / columns_;
  const int grid_w = margin_ + columns_ * (options.panel_width + margin_);
  const int grid_h = rows_ * (caption_ + options.panel_height + margin_);
  const bool strip =
      (!curves_.names.empty() || !curves_.shaded.empty() || !curves_.marks.empty()) &&
      options.strip_height > 0;
  width_ = even_up(grid_w);
  strip_x_ = margin_;
  strip_y_ = header_ + grid_h;
  strip_w_ = width_ - 2 * margin_;
  strip_h_ = strip ? options.strip_height : 0;
  height_ = even_up(header_ + grid_h + (strip ? strip_h_ + margin_ : 0));

  template_ = Image(width_, height_, options.background);
  for (int i = 0; i < n; ++i) {
    // Shortened to the panel's width so that it never runs into the next panel.
    draw_text(template_, panel_x(i), panel_y(i) - margin_ / 2 - 2,
              fit_text(options.captions[i], options.panel_width, fs, font_), fs, options.text_color,
              font_);
  }
  if (strip) {
    // The strip: a slightly lighter box, value range from the data (at least [0, 1]), curves.
    const Color box{options.background[0] + 0.05f, options.background[1] + 0.05f,
                    options.background[2] + 0.05f};
    fill_rect(template_, strip_x_, strip_y_, strip_w_, strip_h_, box);
    float lo = 0.0f, hi = 1.0f;
    size_t frames = curves_.shaded.size();
    for (const auto& c : curves_.values) {
      frames = std::max(frames, c.size());
      for (float v : c) {
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    }
    const float pad = 4.0f;
    auto to_x = [&](size_t i) {
      return strip_x_ + pad +
             (frames > 1 ? static_cast<float>(i) / (frames - 1) : 0.0f) * (strip_w_ - 2 * pad);
    };
    auto to_y = [&](float v) {
      return strip_y_ + pad + (hi - v) / (hi - lo) * (strip_h_ - 2 * pad);
    };
    // Guessing spans shaded (each frame's slot, half a step either side), posed frames ticked.
    const float step = frames > 1 ? (strip_w_ - 2 * pad) / (frames - 1) : 0.0f;
    const Color shade{box[0] + 0.16f, box[1] + 0.07f, box[2]};
    for (size_t i = 0; i < curves_.shaded.size(); ++i) {
      if (!curves_.shaded[i]) continue;
      const int x0 = static_cast<int>(std::floor(to_x(i) - step / 2));
      const int x1 = static_cast<int>(std::ceil(to_x(i) + step / 2));
      fill_rect(template_, std::max(x0, strip_x_), strip_y_,
                std::min(x1, strip_x_ + strip_w_) - std::max(x0, strip_x_) + 1, strip_h_, shade);
    }
    for (size_t i : curves_.marks) {
      if (i >= std::max<size_t>(frames, 1)) continue;
      fill_rect(template_, static_cast<int>(std::lround(to_x(i))) - 1, strip_y_ + strip_h_ - 8, 3,
                8, options.text_color);
    }
    const Color axis{0.35f, 0.35f, 0.38f};
    draw_line(template_, strip_x_ + pad, to_y(0.0f), strip_x_ + strip_w_ - pad, to_y(0.0f), axis);
    int legend_x = strip_x_ + margin_;
    const int legend_end = strip_x_ + strip_w_ - margin_;
    for (size_t k = 0; k < curves_.values.size(); ++k) {
      const Color& color = kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
      const auto& c = curves_.values[k];
      for (size_t i = 1; i < c.size(); ++i) {
        if (!std::isfinite(c[i - 1]) || !std::isfinite(c[i])) continue;
        draw_line(template_, to_x(i - 1), to_y(c[i - 1]), to_x(i), to_y(c[i]), color);
      }
      // The legend stops at the strip's right edge (the last name that reaches it shortened).
      const std::string name =
          legend_x < legend_end ? fit_text(curves_.names[k], legend_end - legend_x, fs - 2, font_)
                                : "";
      draw_text(template_, legend_x, strip_y_ + fs, name, fs - 2, color, font_);
      legend_x += text_width(name, fs - 2, font_) + 2 * margin_;
    }
    // What the shading and the ticks mean, right-aligned under the curves' names.
    std::string key;
    if (!curves_.shaded.empty()) key = "shaded: extrapolating";
    if (!curves_.marks.empty()) key += std::string(key.empty() ? "" : ", ") + "ticks: posed";
    draw_text(template_, legend_end, strip_y_ + 2 * fs,
              fit_text(key, strip_w_ - 2 * margin_, fs - 4, font_), fs - 4, options.text_color,
              font_, TextAlign::right);
  }
}

int Compositor::panel_x(int i) const {
  return margin_ + (i % columns_) * (options_.panel_width + margin_);
}

int Compositor::panel_y(int i) const {
  return header_ + (i / columns_) * (caption_ + options_.panel_height + margin_) + caption_;
}

void Compositor::compose(const std::vector<const Image*>& panels, const FrameLabel& label,
                         int curve_index, Image& out) const {
  if (panels.size() != options_.captions.size()) {
    throw std::invalid_argument("Compositor: " + std::to_string(panels.size()) + " panels for " +
                                std::to_string(options_.captions.size()) + " captions");
  }
  out.resize(width_, height_);
  out.pixels = template_.pixels;
  for (size_t i = 0; i < panels.size(); ++i) {
    const Image* p = panels[i];
    if (!p || p->empty()) continue;
    const int x = panel_x(static_cast<int>(i)), y = panel_y(static_cast<int>(i));
    if (p->width == options_.panel_width && p->height == options_.panel_height) {
      blit(*p, out, x, y);
    } else {
      fit_image(*p, options_.panel_width, options_.panel_height, options_.background, scratch_);
      blit(scratch_, out, x, y);
    }
  }
  const int fs = options_.font_size;
  if (label.guessing) {
    // Guessed panels: an orange outline just inside the panel and a tag in its corner.
    const int pw = options_.panel_width, ph = options_.panel_height, t = std::max(2, pw / 64);
    for (size_t i = 0; i < options_.guess_marked.size() && i < panels.size(); ++i) {
      if (!options_.guess_marked[i]) continue;
      const int x = panel_x(static_cast<int>(i)), y = panel_y(static_cast<int>(i));
      fill_rect(out, x, y, pw, t, kGuessColor);
      fill_rect(out, x, y + ph - t, pw, t, kGuessColor);
      fill_rect(out, x, y, t, ph, kGuessColor);
      fill_rect(out, x + pw - t, y, t, ph, kGuessColor);
      const int tag = std::max(8, fs - 4);
      draw_text(out, x + 2 * t + 1, y + 2 * t + tag,
                fit_text("extrapolating", pw - 4 * t - 2, tag, font_), tag, kGuessColor, font_);
    }
  }
  const std::string text =
      "frame " + std::to_string(label.frame) + "   " + format_timecode(label.seconds, label.fps);
  draw_text(out, margin_, margin_ + fs, text, fs, options_.text_color, font_);
  if (!options_.title.empty()) {
    // The title takes what the frame label leaves of the header.
    const int room = width_ - 2 * margin_ - text_width(text, fs, font_) - 2 * margin_;
    draw_text(out, width_ - margin_, margin_ + fs,
              room > 0 ? fit_text(options_.title, room, fs, font_) : "", fs, options_.text_color,
              font_, TextAlign::right);
  }
  if (strip_h_ > 0 && curve_index >= 0) {
    size_t frames = curves_.shaded.size();
    for (const auto& c : curves_.values) frames = std::max(frames, c.size());
    const float pad = 4.0f;
    const float x =
        strip_x_ + pad +
        (frames > 1 ? static_cast<float>(std::min<size_t>(curve_index, frames - 1)) / (frames - 1)
                    : 0.0f) *
            (strip_w_ - 2 * pad);
    draw_line(out, x, static_cast<float>(strip_y_), x, static_cast<float>(strip_y_ + strip_h_ - 1),
              {1.0f, 1.0f, 1.0f});
  }
}

// ---- burn-ins and slate ----

std::string expand_fields(const std::string& text, const std::map<std::string, std::string>& fields,
                          std::vector<std::string>* unknown) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "{{") == 0) {
      out += '{';
      ++i;
      continue;
    }
    const size_t close = text[i] == '{' ? text.find('}', i) : std::string::npos;
    if (close == std::string::npos) {
      out += text[i];
      continue;
    }
    const std::string name = text.substr(i + 1, close - i - 1);
    const auto it = fields.find(name);
    if (it != fields.end()) {
      out += it->second;
    } else {
      if (unknown) unknown->push_back(name);
      out += text.substr(i, close - i + 1);
    }
    i = close;
  }
  return out;
}

void blend_rect(Image& dst, int x, int y, int w, int h, const Color& color, float opacity) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(dst.width, x + w), y1 = std::min(dst.height, y + h);
  const int a = static_cast<int>(std::lround(std::clamp(opacity, 0.0f, 1.0f) * 256.0f));
  const int c[3] = {to_byte(color[0]), to_byte(color[1]), to_byte(color[2])};
  for (int yy = y0; yy < y1; ++yy) {
    uint8_t* p = dst.pixel(x0, yy);
    for (int xx = x0; xx < x1; ++xx, p += 4) {
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<uint8_t>((p[k] * (256 - a) + c[k] * a + 128) >> 8);
      p[3] = 255;
    }
  }
}

void draw_burnins(Image& frame, const Burnins& burnins, const FrameLabel& label) {
  if (burnins.empty() || frame.empty()) return;
  const std::string font = font_or_default(burnins.font);
  check_font(font);
  const int fs = burnins.font_size > 0 ? burnins.font_size : std::clamp(frame.height / 36, 10, 28);
  const int pad = std::max(2, fs / 4);
  std::map<std::string, std::string> fields = burnins.fields;
  fields["frame"] = std::to_string(label.frame);
  fields["timecode"] = format_timecode(label.seconds, label.fps);
  const std::string* corners[4] = {&burnins.top_left, &burnins.top_right, &burnins.bottom_left,
                                   &burnins.bottom_right};
  for (int k = 0; k < 4; ++k) {
    if (corners[k]->empty()) continue;
    const std::string text =
        fit_text(expand_fields(*corners[k], fields), frame.width / 2 - 4 * pad, fs, font);
    if (text.empty()) continue;
    const int w = text_width(text, fs, font) + 2 * pad;
    const int h = fs + 2 * pad;
    const bool right = k % 2 == 1, bottom = k >= 2;
    const int x = right ? frame.width - pad - w : pad;
    const int y = bottom ? frame.height - pad - h : pad;
    blend_rect(frame, x, y, w, h, burnins.backing, burnins.opacity);
    // The baseline a fifth of the size above the box's bottom padding (room for descenders).
    draw_text(frame, x + pad, y + pad + fs - fs / 5, text, fs, burnins.text, font);
  }
}

Image make_slate(int width, int height, const SlateOptions& options) {
  if (width < 16 || height < 16) {
    throw std::invalid_argument("make_slate: " + std::to_string(width) + "x" +
                                std::to_string(height) + ", expected at least 16x16");
  }
  const std::string font = font_or_default(options.font);
  check_font(font);
  std::vector<std::pair<std::string, std::string>> fields;
  for (const auto& f : options.fields) {
    if (!f.second.empty()) fields.push_back(f);
  }
  // Sizes from the height, smaller when the lines would not fit: the title two lines' worth.
  // On a small frame, the fields that fit (in order).
  int fs = std::clamp(height / 22, 8, 32);
  auto lines = [&]() { return static_cast<int>(fields.size()) + 3; };
  while (fs > 6 && lines() * fs * 3 / 2 > height * 9 / 10) --fs;
  while (!fields.empty() && lines() * fs * 3 / 2 > height) fields.pop_back();
  const int title_fs = fs * 8 / 5, step = fs * 3 / 2;
  Image slate(width, height, options.background);
  int y = (height - (lines() * step)) / 2 + title_fs;
  draw_text(slate, width / 2, y, fit_text(options.title, width - 2 * fs, title_fs, font), title_fs,
            options.text, font, TextAlign::center);
  y += 2 * step;
  // A rule under the title, then the fields: names right-aligned left of the centre line, values
  // left-aligned right of it.
  fill_rect(slate, width / 8, y - step - fs / 4, width * 3 / 4, std::max(1, fs / 10),
            options.label);
  const int split = width * 2 / 5, gap = fs;
  for (const auto& f : fields) {
    draw_text(slate, split - gap / 2, y, fit_text(f.first, split - gap, fs, font), fs,
              options.label, font, TextAlign::right);
    draw_text(slate, split + gap / 2, y, fit_text(f.second, width - split - gap, fs, font), fs,
              options.text, font);
    y += step;
  }
  return slate;
}

}  // namespace render
