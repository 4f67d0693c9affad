// Compositor: layout, captions, frame label, curve strip cursor; contact sheet; timecodes.
#include <gtest/gtest.h>

#include <cstring>

#include "base/error.h"
#include "render/compositor.h"
#include "render/text.h"

namespace {

render::Image solid(int w, int h, float r, float g, float b) {
  return render::Image(w, h, {r, g, b});
}

// Number of pixels in a rectangle that differ from `bg`.
int count_non(const render::Image& image, int x0, int y0, int w, int h, const uint8_t* bg) {
  int n = 0;
  for (int y = y0; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x) {
      const uint8_t* p = image.pixel(x, y);
      if (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]) ++n;
    }
  }
  return n;
}

TEST(RenderText, Timecode) {
  EXPECT_EQ(render::format_timecode(0.0, 30.0), "00:00:00:00");
  EXPECT_EQ(render::format_timecode(1.5, 30.0), "00:00:01:15");
  EXPECT_EQ(render::format_timecode(3661.0 + 29.0 / 30.0, 30.0), "01:01:01:29");
  EXPECT_EQ(render::format_timecode(12.0 / 29.97, 29.97), "00:00:00:12");
  EXPECT_THROW(render::check_font("/nonexistent/font.ttf"), std::runtime_error);
  EXPECT_GT(render::text_width("jawOpen", 16, render::default_font_path()), 20);
}

TEST(RenderCompositor, PlacesPanelsCaptionsLabelAndCursor) {
  render::CompositorOptions options;
  options.panel_width = 63;  // odd on purpose: the frame must still be even
  options.panel_height = 50;
  options.captions = {"source", "rls", "svr"};
  options.columns = 2;
  render::CurveSet curves;
  curves.names = {"jawOpen", "smile"};
  curves.values = {{0.0f, 0.5f, 1.0f, 0.5f, 0.0f}, {1.0f, 0.8f, 0.6f, 0.4f, 0.2f}};
  const render::Compositor compositor(options, &curves);
  EXPECT_EQ(compositor.width() % 2, 0);
  EXPECT_EQ(compositor.height() % 2, 0);
  EXPECT_GE(compositor.width(), 2 * 63);
  EXPECT_GE(compositor.height(), 2 * 50 + options.strip_height);

  const render::Image red = solid(63, 50, 1, 0, 0), green = solid(63, 50, 0, 1, 0);
  const render::Image big_blue = solid(126, 50, 0, 0, 1);  // fitted: letterboxed into 63x50
  render::Image frame;
  compositor.compose({&red, &green, &big_blue}, {12, 0.4, 30.0, false}, 2, frame);
  ASSERT_EQ(frame.width, compositor.width());
  // Each panel lands where panel_x / panel_y say, in grid order (2 columns).
  EXPECT_EQ(frame.pixel(compositor.panel_x(0) + 30, compositor.panel_y(0) + 25)[0], 255);
  EXPECT_EQ(frame.pixel(compositor.panel_x(1) + 30, compositor.panel_y(1) + 25)[1], 255);
  EXPECT_GT(compositor.panel_y(2), compositor.panel_y(0) + 50);
  EXPECT_EQ(frame.pixel(compositor.panel_x(2) + 30, compositor.panel_y(2) + 25)[2], 255);
  EXPECT_NE(frame.pixel(compositor.panel_x(2) + 30, compositor.panel_y(2) + 2)[2],
            255);  // letterbox
  // Captions: text pixels in the strip above each panel.
  const uint8_t* bg = frame.pixel(frame.width - 1, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(count_non(frame, compositor.panel_x(i), compositor.panel_y(i) - options.font_size, 40,
                        options.font_size - 2, bg),
              10)
        << "caption " << i;
  }
  // The label depends on the frame; the cursor on the curve index.
  render::Image other, moved;
  compositor.compose({&red, &green, &big_blue}, {13, 0.433, 30.0, false}, 2, other);
  compositor.compose({&red, &green, &big_blue}, {12, 0.4, 30.0, false}, 4, moved);
  EXPECT_NE(frame.pixels, other.pixels);
  EXPECT_NE(frame.pixels, moved.pixels);
  const int strip_top = compositor.panel_y(2) + 50 + 4;
  int diff_rows_above_strip = 0;
  for (int y = 0; y < strip_top; ++y) {
    if (std::memcmp(frame.pixel(0, y), moved.pixel(0, y), frame.width * 4) != 0)
      ++diff_rows_above_strip;
  }
  EXPECT_EQ(diff_rows_above_strip, 0) << "the cursor must move only inside the strip";
  EXPECT_THROW(compositor.compose({&red}, {0, 0, 30, false}, 0, frame), std::invalid_argument);
}

TEST(RenderText, FitTextShortensWithAnEllipsis) {
  const std::string font = render::default_font_path();
  EXPECT_EQ(render::fit_text("rls", 128, 16, font), "rls");
  const std::string long_text = "character: radial basis functions, smoothed, take 07";
  const std::string fitted = render::fit_text(long_text, 128, 16, font);
  EXPECT_LT(fitted.size(), long_text.size());
  EXPECT_LE(render::text_width(fitted, 16, font), 128);
  ASSERT_GE(fitted.size(), 3u);
  EXPECT_EQ(fitted.substr(fitted.size() - 3), "...");
  EXPECT_EQ(long_text.compare(0, fitted.size() - 3, fitted, 0, fitted.size() - 3), 0)
      << "a prefix of the text: " << fitted;
  // The longest prefix: one more character would not fit.
  const std::string longer = long_text.substr(0, fitted.size() - 2) + "...";
  EXPECT_GT(render::text_width(longer, 16, font), 128);
  // Multi-byte characters are never cut in half.
  const std::string accents = "\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9\xC3\xA9";
  const std::string cut = render::fit_text(accents, 40, 16, font);
  EXPECT_EQ((cut.size() - 3) % 2, 0u) << cut;
  EXPECT_EQ(render::fit_text(long_text, 2, 16, font), "");
}

TEST(RenderCompositor, CaptionsStayAboveTheirPanelAt128Pixels) {
  render::CompositorOptions options;
  options.panel_width = 128;
  options.panel_height = 128;
  // The second caption is empty: whatever shows above its panel ran in from the first.
  options.captions = {"source: builtin:actor driven by the Live Link Face take 07", "",
                      "character: radial basis functions with smoothing",
                      "character: support vector regression"};
  const render::Compositor compositor(options);
  render::Image frame;
  const render::Image panel = solid(128, 128, 0.3f, 0.3f, 0.3f);
  compositor.compose({&panel, &panel, &panel, &panel}, {0, 0.0, 30.0, false}, -1, frame);
  const uint8_t* bg = frame.pixel(frame.width - 1, frame.height - 1);
  const int fs = options.font_size;
  const int band_y = compositor.panel_y(0) - fs - 4, band_h = fs + 4;
  EXPECT_EQ(count_non(frame, compositor.panel_x(1), band_y, 128, band_h, bg), 0)
      << "caption 0 ran into panel 1";
  for (int i = 0; i < 4; ++i) {
    // Ink above its own panel only: the gap to the next panel (or the frame's edge) stays clear.
    const int end = compositor.panel_x(i) + 128;
    const int gap = (i + 1 < 4 ? compositor.panel_x(i + 1) : frame.width) - end;
    EXPECT_EQ(count_non(frame, end, band_y, gap, band_h, bg), 0) << "caption " << i;
    if (i != 1) {
      EXPECT_GT(count_non(frame, compositor.panel_x(i), band_y, 128, band_h, bg), 20)
          << "caption " << i << " is drawn";
    }
  }
}

TEST(RenderCompositor, MarksWhereTheMappingGuesses) {
  render::CompositorOptions options;
  options.panel_width = 64;
  options.panel_height = 64;
  options.captions = {"source", "method"};
  options.guess_marked = {0, 1};  // the method guesses, the source does not
  render::CurveSet curves;
  curves.names = {"jaw"};
  curves.values = {std::vector<float>(11, 0.0f)};  // along the strip's bottom
  render::CurveSet marked = curves;
  marked.shaded = {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0};
  marked.marks = {8};
  const render::Compositor plain(options, &curves), guessing(options, &marked);
  const render::Image panel = solid(64, 64, 0.3f, 0.3f, 0.3f);
  render::Image calm, flagged, flagged_plain;
  guessing.compose({&panel, &panel}, {5, 0.2, 30.0, false}, 0, calm);
  guessing.compose({&panel, &panel}, {5, 0.2, 30.0, true}, 0, flagged);
  plain.compose({&panel, &panel}, {5, 0.2, 30.0, false}, 0, flagged_plain);
  // The guessing frame outlines the method's panel in orange, not the source's.
  const int mx = guessing.panel_x(1), my = guessing.panel_y(1) + 32;
  EXPECT_EQ(flagged.pixel(mx, my)[0], 255);
  EXPECT_LT(flagged.pixel(mx, my)[2], 60);
  EXPECT_EQ(calm.pixel(mx, my)[0], panel.pixel(0, 0)[0]);
  EXPECT_EQ(flagged.pixel(guessing.panel_x(0), my)[0], panel.pixel(0, 0)[0]);
  // The strip (from a margin under the panels): frames 3-5 shaded, frame 8 ticked.
  const int margin = 8, strip_y = guessing.panel_y(0) + 64 + margin;
  const int strip_w = guessing.width() - 2 * margin;
  const auto x_of = [&](int i) { return margin + 4 + i * (strip_w - 8) / 10; };
  const int mid = strip_y + options.strip_height / 2;
  EXPECT_NE(std::memcmp(calm.pixel(x_of(4), mid), flagged_plain.pixel(x_of(4), mid), 3), 0)
      << "frame 4 is shaded";
  EXPECT_EQ(std::memcmp(calm.pixel(x_of(1), mid), flagged_plain.pixel(x_of(1), mid), 3), 0)
      << "frame 1 is not";
  EXPECT_EQ(std::memcmp(calm.pixel(x_of(7), mid), flagged_plain.pixel(x_of(7), mid), 3), 0);
  const int tick_y = strip_y + options.strip_height - 3;
  EXPECT_GT(calm.pixel(x_of(8), tick_y)[1], 200) << "frame 8 was posed";
  EXPECT_EQ(std::memcmp(calm.pixel(x_of(6), tick_y), flagged_plain.pixel(x_of(6), tick_y), 3), 0);
}

TEST(RenderCompositor, RejectsBadOptions) {
  render::CompositorOptions options;
  EXPECT_THROW(render::Compositor{options}, rigmap::InputError);  // no captions
  options.captions = {"a"};
  options.panel_width = 1;  // a size given on the command line or in a job
  EXPECT_THROW(render::Compositor{options}, rigmap::InputError);
  options.panel_width = 64;
  options.font = "/nonexistent/font.ttf";
  EXPECT_THROW(render::Compositor{options}, std::runtime_error);
}

TEST(RenderContactSheet, TilesWithCaptions) {
  std::vector<render::Image> tiles;
  std::vector<std::string> captions;
  for (int i = 0; i < 5; ++i) {
    tiles.push_back(solid(40, 30, i / 4.0f, 0.5f, 1.0f - i / 4.0f));
    captions.push_back("frame " + std::to_string(i * 10));
  }
  render::ContactSheetOptions options;
  options.columns = 3;
  options.title = "take S07";
  const render::Image sheet = render::make_contact_sheet(tiles, captions, options);
  EXPECT_EQ(sheet.width % 2, 0);
  EXPECT_GE(sheet.width, 3 * 40);
  EXPECT_GE(sheet.height, 2 * 30 + 2 * options.font_size);
  // Tile colours appear in order: count pixels of each tile's exact colour.
  for (int i = 0; i < 5; ++i) {
    const uint8_t* want = tiles[i].pixel(0, 0);
    int n = 0;
    for (int y = 0; y < sheet.height; ++y) {
      for (int x = 0; x < sheet.width; ++x) {
        if (std::memcmp(sheet.pixel(x, y), want, 4) == 0) ++n;
      }
    }
    EXPECT_EQ(n, 40 * 30) << "tile " << i;
  }
  // A caption longer than its tile is shortened to the tile's width: the gaps between the
  // tiles in the caption row stay clear.
  captions[0] = "frame 0 of the take S07, the actor's neutral pose before the line";
  const render::Image shortened = render::make_contact_sheet(tiles, captions, options);
  const uint8_t* bg = shortened.pixel(0, shortened.height - 1);
  const int m = std::max(4, options.font_size / 2), title = options.font_size + 2 * m;
  EXPECT_EQ(count_non(shortened, m + 40, title + m + 30, m, options.font_size + m, bg), 0);
  EXPECT_THROW(render::make_contact_sheet(tiles, {"one"}, options), std::invalid_argument);
  EXPECT_THROW(render::make_contact_sheet({}, {}, options), rigmap::InputError);
}

}  // namespace
