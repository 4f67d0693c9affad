// The vector scene, its SVG and its anti-aliased raster (see render/svg.h).
#include "render/svg.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "base/atomic_file.h"
#include "line_raster.h"
#include "marker.h"
#include "render/compositor.h"

namespace render {

namespace {

// "#rrggbb" of a display colour.
std::string hex(const Color& c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", to_byte(c[0]), to_byte(c[1]), to_byte(c[2]));
  return s;
}

// A coordinate with at most two decimals (trailing zeros dropped): compact and exact enough.
std::string num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f", std::abs(v) < 5e-3 ? 0.0 : v);
  std::string out = s;
  while (out.back() == '0') out.pop_back();
  if (out.back() == '.') out.pop_back();
  return out;
}

// Pixel centres inside a convex polygon (or a circle when `polygon` is empty).
void raster_marker(Image& im, MarkerShape shape, double cx, double cy, double r,
                   const uint8_t* rgb) {
  const std::vector<double> poly = detail::marker_polygon(shape, cx, cy, r);
  const int x0 = static_cast<int>(std::floor(cx - r)), x1 = static_cast<int>(std::ceil(cx + r));
  const int y0 = static_cast<int>(std::floor(cy - r)), y1 = static_cast<int>(std::ceil(cy + r));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      bool in = true;
      if (poly.empty()) {
        in = (px - cx) * (px - cx) + (py - cy) * (py - cy) <= r * r;
      } else {
        // Inside when on the same side of every edge (the corners run clockwise on screen).
        const size_t n = poly.size() / 2;
        for (size_t k = 0; k < n && in; ++k) {
          const double ax = poly[2 * k], ay = poly[2 * k + 1];
          const double bx = poly[2 * ((k + 1) % n)], by = poly[2 * ((k + 1) % n) + 1];
          in = (bx - ax) * (py - ay) - (by - ay) * (px - ax) >= 0.0;
        }
      }
      if (in) detail::put_pixel(im, x, y, rgb);
    }
}

}  // namespace

namespace {

// An item of `kind` in `color` at (x, y) with the size w x h.
VectorItem item_of(VectorItem::Kind kind, const Color& color, double x = 0, double y = 0,
                   double w = 0, double h = 0) {
  VectorItem item;
  item.kind = kind;
  item.color = color;
  item.x = x, item.y = y, item.w = w, item.h = h;
  return item;
}

}  // namespace

void VectorScene::line(double x0, double y0, double x1, double y1, const Color& color,
                       double width) {
  polyline({x0, y0, x1, y1}, color, width);
  items.back().kind = VectorItem::Kind::line;
}

void VectorScene::polyline(std::vector<double> xy, const Color& color, double width) {
  items.push_back(item_of(VectorItem::Kind::polyline, color));
  items.back().points = std::move(xy);
  items.back().stroke = width;
}

void VectorScene::rect(double x, double y, double w, double h, const Color& color) {
  items.push_back(item_of(VectorItem::Kind::rect, color, x, y, w, h));
}

void VectorScene::marker(double cx, double cy, MarkerShape shape, double radius,
                         const Color& color) {
  items.push_back(item_of(VectorItem::Kind::marker, color));
  items.back().points = {cx, cy};
  items.back().shape = shape;
  items.back().stroke = radius;
}

void VectorScene::text(double x, double y, std::string content, int font_size, const Color& color,
                       TextAlign align) {
  if (content.empty()) return;
  items.push_back(item_of(VectorItem::Kind::text, color, x, y));
  items.back().text = std::move(content);
  items.back().font_size = font_size;
  items.back().align = align;
}

void VectorScene::image(double x, double y, double w, double h, const Image& picture) {
  items.push_back(item_of(VectorItem::Kind::image, {0, 0, 0}, x, y, w, h));
  items.back().image = &picture;
}

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        // Control characters are not allowed in XML 1.0: dropped (tab and newline kept).
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* const table =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = static_cast<uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (n > 1) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (n > 2) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += n > 1 ? table[(v >> 6) & 63] : '=';
    out += n > 2 ? table[v & 63] : '=';
  }
  return out;
}

std::string encode_png(const Image& image) {
  std::vector<unsigned char> buffer;
  OIIO::Filesystem::IOVecOutput proxy(buffer);
  auto out = OIIO::ImageOutput::create("image.png", &proxy);
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  spec.attribute("png:compressionLevel", 6);
  if (!out || !out->open("image.png", spec) ||
      !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !out->close()) {
    throw std::runtime_error("could not encode a PNG in memory" +
                             (out ? ": " + out->geterror() : std::string()));
  }
  return std::string(buffer.begin(), buffer.end());
}

std::string to_svg(const VectorScene& scene) {
  const std::string font = font_or_default(scene.font);
  // The family of the font file (DejaVuSans.ttf -> DejaVu Sans), sans-serif as the fallback.
  std::string family = std::filesystem::path(font).stem().string();
  const size_t dash = family.find('-');
  if (dash != std::string::npos) family = family.substr(0, dash);
  if (family.rfind("DejaVu", 0) == 0 && family.size() > 6 && family[6] != ' ') {
    family.insert(6, " ");
  }
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
       "version=\"1.1\" width=\"" +
       std::to_string(scene.width) + "\" height=\"" + std::to_string(scene.height) +
       "\" viewBox=\"0 0 " + std::to_string(scene.width) + " " + std::to_string(scene.height) +
       "\" font-family=\"" + xml_escape(family) + ", sans-serif\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(scene.width) + "\" height=\"" +
       std::to_string(scene.height) + "\" fill=\"" + hex(scene.background) + "\"/>\n";
  for (const VectorItem& it : scene.items) {
    const std::string color = hex(it.color);
    switch (it.kind) {
      case VectorItem::Kind::line:
        s += "<line x1=\"" + num(it.points[0]) + "\" y1=\"" + num(it.points[1]) + "\" x2=\"" +
             num(it.points[2]) + "\" y2=\"" + num(it.points[3]) + "\" stroke=\"" + color +
             "\" stroke-width=\"" + num(it.stroke) + "\" stroke-linecap=\"round\"/>\n";
        break;
      case VectorItem::Kind::polyline: {
        std::string pts;
        for (size_t i = 0; i + 1 < it.points.size(); i += 2) {
          pts += (i ? " " : "") + num(it.points[i]) + "," + num(it.points[i + 1]);
        }
        s += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + color +
             "\" stroke-width=\"" + num(it.stroke) + "\" stroke-linejoin=\"round\"/>\n";
        break;
      }
      case VectorItem::Kind::rect:
        s += "<rect x=\"" + num(it.x) + "\" y=\"" + num(it.y) + "\" width=\"" + num(it.w) +
             "\" height=\"" + num(it.h) + "\" fill=\"" + color + "\"/>\n";
        break;
      case VectorItem::Kind::marker: {
        const double cx = it.points[0], cy = it.points[1], r = it.stroke;
        if (it.shape == MarkerShape::circle) {
          s += "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(r) +
               "\" fill=\"" + color + "\"/>\n";
        } else {
          const std::vector<double> poly = detail::marker_polygon(it.shape, cx, cy, r);
          std::string pts;
          for (size_t i = 0; i + 1 < poly.size(); i += 2) {
            pts += (i ? " " : "") + num(poly[i]) + "," + num(poly[i + 1]);
          }
          s += "<polygon points=\"" + pts + "\" fill=\"" + color + "\"/>\n";
        }
        break;
      }
      case VectorItem::Kind::text: {
        const char* anchor = it.align == TextAlign::left     ? "start"
                             : it.align == TextAlign::center ? "middle"
                                                             : "end";
        s += "<text x=\"" + num(it.x) + "\" y=\"" + num(it.y) + "\" font-size=\"" +
             std::to_string(it.font_size) + "\" fill=\"" + color + "\" text-anchor=\"" + anchor +
             "\">" + xml_escape(it.text) + "</text>\n";
        break;
      }
      case VectorItem::Kind::image:
        if (!it.image || it.image->empty()) break;
        s += "<image x=\"" + num(it.x) + "\" y=\"" + num(it.y) + "\" width=\"" + num(it.w) +
             "\" height=\"" + num(it.h) +
             "\" preserveAspectRatio=\"xMidYMid meet\" xlink:href=\"data:image/png;base64," +
             base64(encode_png(*it.image)) + "\"/>\n";
        break;
    }
  }
  s += "</svg>\n";
  return s;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  const int w = image.width / factor, h = image.height / factor;
  Image out(w, h);
  const int n = factor * factor;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sum[4] = {0, 0, 0, 0};
      for (int b = 0; b < factor; ++b) {
        const uint8_t* p = image.pixel(x * factor, y * factor + b);
        for (int a = 0; a < factor; ++a, p += 4)
          for (int c = 0; c < 4; ++c) sum[c] += p[c];
      }
      uint8_t* q = out.pixel(x, y);
      for (int c = 0; c < 4; ++c) q[c] = static_cast<uint8_t>((sum[c] + n / 2) / n);
    }
  return out;
}

Image rasterize(const VectorScene& scene, int supersample) {
  const int s = std::max(1, supersample);
  const std::string font = font_or_default(scene.font);
  check_font(font);
  Image im(scene.width * s, scene.height * s, scene.background);
  Image fitted;
  auto at = [s](double v) { return static_cast<int>(std::lround(v * s)); };
  for (const VectorItem& it : scene.items) {
    const uint8_t rgb[3] = {to_byte(it.color[0]), to_byte(it.color[1]), to_byte(it.color[2])};
    switch (it.kind) {
      case VectorItem::Kind::line:
      case VectorItem::Kind::polyline:
        for (size_t i = 0; i + 3 < it.points.size(); i += 2) {
          detail::step_line(it.points[i] * s, it.points[i + 1] * s, it.points[i + 2] * s,
                            it.points[i + 3] * s, detail::round_pen(im, rgb, it.stroke * s));
        }
        break;
      case VectorItem::Kind::rect: {
        const int x0 = at(it.x), y0 = at(it.y);
        fill_rect(im, x0, y0, at(it.x + it.w) - x0, at(it.y + it.h) - y0, it.color);
        break;
      }
      case VectorItem::Kind::marker:
        raster_marker(im, it.shape, it.points[0] * s, it.points[1] * s, it.stroke * s, rgb);
        break;
      case VectorItem::Kind::text:
        draw_text(im, at(it.x), at(it.y), it.text, it.font_size * s, it.color, font, it.align);
        break;
      case VectorItem::Kind::image: {
        if (!it.image || it.image->empty()) break;
        const int x0 = at(it.x), y0 = at(it.y);
        const int w = at(it.x + it.w) - x0, h = at(it.y + it.h) - y0;
        if (it.image->width == w && it.image->height == h) {
          blit(*it.image, im, x0, y0);
        } else {
          fit_image(*it.image, w, h, scene.background, fitted);
          blit(fitted, im, x0, y0);
        }
        break;
      }
    }
  }
  return downsample(im, s);
}

void write_svg(const VectorScene& scene, const std::string& path) {
  const std::string svg = to_svg(scene);
  rigmap::write_file_atomically(path, [&](std::ostream& f) { f << svg; });
}

}  // namespace render
