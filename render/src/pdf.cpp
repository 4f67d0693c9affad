// The vector scene as PDF through cairo (see render/pdf.h).
#include "render/pdf.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <stdexcept>

#include "base/atomic_file.h"
#include "marker.h"
#include "render/text.h"

namespace render {

namespace {

// The creation date every document carries (a fixed one: the same scene gives the same bytes).
constexpr const char* kCreateDate = "2000-01-01T00:00:00Z";

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("PDF: ") + what + ": " + cairo_status_to_string(status));
  }
}

// The cairo font face of a font file, one per path for the process. cairo keeps font faces (and
// the FreeType faces under them) in caches beyond any one document, so a face is never freed
// while cairo may still use it: it lives as long as the process. FreeType's library is not
// thread-safe for opening faces, hence the lock.
cairo_font_face_t* font_face(const std::string& path) {
  static std::mutex lock;
  static FT_Library library = nullptr;
  static std::map<std::string, cairo_font_face_t*> faces;
  const std::lock_guard<std::mutex> guard(lock);
  const auto found = faces.find(path);
  if (found != faces.end()) return found->second;
  if (!library && FT_Init_FreeType(&library) != 0) {
    library = nullptr;
    throw std::runtime_error("PDF: FreeType did not start");
  }
  FT_Face face = nullptr;
  if (FT_New_Face(library, path.c_str(), 0, &face) != 0) {
    throw std::runtime_error(path + ": FreeType cannot read this font");
  }
  cairo_font_face_t* cairo = cairo_ft_font_face_create_for_ft_face(face, 0);
  const cairo_status_t status = cairo_font_face_status(cairo);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_font_face_destroy(cairo);
    FT_Done_Face(face);
    throw std::runtime_error(path +
                             ": cairo cannot use this font: " + cairo_status_to_string(status));
  }
  faces.emplace(path, cairo);
  return cairo;
}

void set_color(cairo_t* cr, const Color& c) {
  // The colour the PNG and the SVG show: the display value rounded to 8 bits.
  cairo_set_source_rgb(cr, to_byte(c[0]) / 255.0, to_byte(c[1]) / 255.0, to_byte(c[2]) / 255.0);
}

void path_of(cairo_t* cr, const std::vector<double>& xy, bool close) {
  for (size_t i = 0; i + 1 < xy.size(); i += 2) {
    if (i == 0) {
      cairo_move_to(cr, xy[0], xy[1]);
    } else {
      cairo_line_to(cr, xy[i], xy[i + 1]);
    }
  }
  if (close) cairo_close_path(cr);
}

// `image` drawn into the box (x, y, w, h), scaled uniformly to fit and centred (SVG's
// preserveAspectRatio="xMidYMid meet").
void draw_image(cairo_t* cr, const Image& image, double x, double y, double w, double h) {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height);
  check(cairo_surface_status(surface), "an image");
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int row = 0; row < image.height; ++row) {
    auto* out = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(row) * stride);
    for (int col = 0; col < image.width; ++col) {
      const uint8_t* p = image.pixel(col, row);
      const uint32_t a = p[3];
      auto pre = [a](uint32_t v) { return (v * a + 127) / 255; };  // cairo's premultiplied alpha
      out[col] = (a << 24) | (pre(p[0]) << 16) | (pre(p[1]) << 8) | pre(p[2]);
    }
  }
  cairo_surface_mark_dirty(surface);
  const double scale = std::min(w / image.width, h / image.height);
  cairo_save(cr);
  cairo_translate(cr, x + (w - image.width * scale) / 2.0, y + (h - image.height * scale) / 2.0);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, surface, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr),
                           scale == 1.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(surface);
}

void draw_scene(cairo_t* cr, const VectorScene& scene, cairo_font_face_t* font) {
  set_color(cr, scene.background);
  cairo_rectangle(cr, 0, 0, scene.width, scene.height);
  cairo_fill(cr);
  cairo_set_font_face(cr, font);
  for (const VectorItem& it : scene.items) {
    set_color(cr, it.color);
    switch (it.kind) {
      case VectorItem::Kind::line:
      case VectorItem::Kind::polyline:
        if (it.points.size() < 4) break;
        cairo_set_line_width(cr, it.stroke);
        cairo_set_line_cap(
            cr, it.kind == VectorItem::Kind::line ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        path_of(cr, it.points, false);
        cairo_stroke(cr);
        break;
      case VectorItem::Kind::rect:
        cairo_rectangle(cr, it.x, it.y, it.w, it.h);
        cairo_fill(cr);
        break;
      case VectorItem::Kind::marker:
        if (it.shape == MarkerShape::circle) {
          cairo_new_sub_path(cr);
          cairo_arc(cr, it.points[0], it.points[1], it.stroke, 0.0, 6.283185307179586);
        } else {
          path_of(cr, detail::marker_polygon(it.shape, it.points[0], it.points[1], it.stroke),
                  true);
        }
        cairo_fill(cr);
        break;
      case VectorItem::Kind::text: {
        if (it.text.empty()) break;
        cairo_set_font_size(cr, it.font_size);
        cairo_text_extents_t extents;
        cairo_text_extents(cr, it.text.c_str(), &extents);
        const double shift = it.align == TextAlign::left     ? 0.0
                             : it.align == TextAlign::center ? extents.x_advance / 2.0
                                                             : extents.x_advance;
        cairo_move_to(cr, it.x - shift, it.y);
        cairo_show_text(cr, it.text.c_str());
        cairo_new_path(cr);
        break;
      }
      case VectorItem::Kind::image:
        if (it.image && !it.image->empty()) draw_image(cr, *it.image, it.x, it.y, it.w, it.h);
        break;
    }
  }
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string to_pdf(const VectorScene& scene) {
  if (scene.width <= 0 || scene.height <= 0) {
    throw std::invalid_argument("PDF: the scene has no size (" + std::to_string(scene.width) +
                                " x " + std::to_string(scene.height) + ")");
  }
  const std::string font_path = scene.font.empty() ? default_font_path() : scene.font;
  check_font(font_path);
  cairo_font_face_t* font = font_face(font_path);
  std::string bytes;
  cairo_surface_t* surface =
      cairo_pdf_surface_create_for_stream(append, &bytes, scene.width, scene.height);
  check(cairo_surface_status(surface), "the document");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "rigmap");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, kCreateDate);
  cairo_t* cr = cairo_create(surface);
  draw_scene(cr, scene, font);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t finished = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, "drawing");
  check(finished, "writing");
  return bytes;
}

bool is_pdf_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".pdf";
}

void write_pdf(const VectorScene& scene, const std::string& path) {
  const std::string pdf = to_pdf(scene);
  rigmap::write_file_atomically(path, [&](std::ostream& f) { f << pdf; });
}

}  // namespace render
