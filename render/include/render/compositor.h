#pragma once
// Lays out one review frame: a grid of equally sized panels, each with a caption (the source,
// the method names), a header with the frame number and timecode, and an optional strip that
// plots chosen parameter curves over the whole clip with a cursor at the current frame.
//
// What stays the same for a clip (background, captions, the plotted curves) is drawn once into
// a template; compose() copies it, places the panels, the frame label and the cursor.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "render/image.h"

namespace render {

// Curves to plot: K named curves of N values each (one per clip frame, in clip order).
struct CurveSet {
  std::vector<std::string> names;          // K
  std::vector<std::vector<float>> values;  // K x N
  // Where the mapping guesses: one flag per clip frame (N, or empty); the strip shades those
  // spans. The strip is drawn when there are curves, shading or marks.
  std::vector<uint8_t> shaded;
  // Clip frames (indices into the N) that were posed (labelled): a tick each along the bottom.
  std::vector<size_t> marks;
};

struct CompositorOptions {
  int panel_width = 512;
  int panel_height = 512;
  int columns = 0;                    // panels per row; 0 = all in one row
  std::vector<std::string> captions;  // one per panel (the panel count)
  // Per panel (or empty: none): on a frame where the mapping guesses (FrameLabel::guessing) the
  // panel gets an orange outline and an "extrapolating" tag.
  std::vector<uint8_t> guess_marked;
  std::string title;  // optional, right of the frame label
  std::string font;   // empty = default_font_path()
  int font_size = 16;
  int strip_height = 110;  // height of the curve strip when curves are given
  Color background{0.07f, 0.07f, 0.08f};
  Color text_color{0.92f, 0.92f, 0.92f};
};

// What the header says about a frame.
struct FrameLabel {
  int64_t frame = 0;     // the real frame number (source numbering)
  double seconds = 0.0;  // time of the frame, for the timecode
  double fps = 30.0;
  bool guessing = false;  // the mapping extrapolates here (extrapolation flag over 1)
};

// Burn-ins, as review clips carry them: a line of text in each chosen corner of the frame over a
// semi-transparent backing. A corner's text names fields as {name}: {frame} and {timecode} are
// the frame's, the rest come from `fields` (a job gives shot, version, date, methods, rigmap).
struct Burnins {
  std::string top_left, top_right, bottom_left, bottom_right;
  std::map<std::string, std::string> fields;
  int font_size = 0;     // 0: from the frame's height (height / 36, 10 to 28 px)
  float opacity = 0.6f;  // of the backing
  Color backing{0.0f, 0.0f, 0.0f};
  Color text{1.0f, 1.0f, 1.0f};
  std::string font;  // empty = default_font_path()
  bool empty() const {
    return top_left.empty() && top_right.empty() && bottom_left.empty() && bottom_right.empty();
  }
};

// `text` with every {name} replaced by fields[name]; a name not in `fields` is appended to
// `unknown` (when given) and left as written. "{{" is a literal brace.
std::string expand_fields(const std::string& text, const std::map<std::string, std::string>& fields,
                          std::vector<std::string>* unknown = nullptr);
// Draws the burn-ins on `frame` (the corners' text expanded with the frame's number and
// timecode, each shortened to half the frame's width).
void draw_burnins(Image& frame, const Burnins& burnins, const FrameLabel& label);
// Blends `color` over [x, x + w) x [y, y + h) of `dst` (clipped) at `opacity` (0..1), in integer
// arithmetic (the same pixels everywhere).
void blend_rect(Image& dst, int x, int y, int w, int h, const Color& color, float opacity);

// A slate: the card before a review clip's first frame that names what it shows, a title and
// one "name: value" line per field, centred, sized to the frame (on a small frame, the fields
// that fit, in order).
struct SlateOptions {
  std::string title = "rigmap review";
  std::vector<std::pair<std::string, std::string>> fields;  // in order; empty values skipped
  std::string font;                                         // empty = default_font_path()
  Color background{0.07f, 0.07f, 0.08f};
  Color text{0.92f, 0.92f, 0.92f};
  Color label{0.60f, 0.62f, 0.66f};  // the field names
};
// Throws std::invalid_argument for a size under 16 x 16, std::runtime_error for a missing font.
Image make_slate(int width, int height, const SlateOptions& options);

class Compositor {
 public:
  // Throws std::invalid_argument for no panels or a bad size, std::runtime_error for a missing
  // font. `curves` (optional) are copied.
  explicit Compositor(const CompositorOptions& options, const CurveSet* curves = nullptr);

  int width() const { return width_; }    // even
  int height() const { return height_; }  // even

  // Composes a frame into `out` (resized to width() x height()). `panels` holds one image per
  // caption, in order; a panel of another size is scaled to fit, keeping its aspect. A null
  // panel is left blank. `curve_index` is the cursor's position along the curves (-1: none).
  void compose(const std::vector<const Image*>& panels, const FrameLabel& label, int curve_index,
               Image& out) const;

  // Top-left corner of panel i in the composed frame.
  int panel_x(int i) const;
  int panel_y(int i) const;

 private:
  CompositorOptions options_;
  CurveSet curves_;
  std::string font_;
  int columns_ = 1, rows_ = 1, header_ = 0, caption_ = 0, margin_ = 0;
  int strip_x_ = 0, strip_y_ = 0, strip_w_ = 0, strip_h_ = 0;
  int width_ = 0, height_ = 0;
  Image template_;
  mutable Image scratch_;  // a fitted panel
};

// Scales `src` to fit inside a w x h image (aspect kept, centred, the rest `background`).
void fit_image(const Image& src, int w, int h, const Color& background, Image& out);

}  // namespace render
