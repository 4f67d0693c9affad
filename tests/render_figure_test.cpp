// Review and paper outputs: burn-ins (corner text over a semi-transparent backing, fields
// expanded per frame), the slate, and the paper figure's grid (its geometry, the PNG's pixels
// and the SVG's elements).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "render/compositor.h"
#include "render/figure.h"
#include "render/image_io.h"
#include "render/text.h"
#include "render_test_util.h"
#include "svg_test_util.h"

namespace {

const render::Color kGround{0.2f, 0.4f, 0.6f};

bool same(const uint8_t* p, const render::Color& c) {
  return p[0] == render::to_byte(c[0]) && p[1] == render::to_byte(c[1]) &&
         p[2] == render::to_byte(c[2]);
}

// Pixels in [x0, x1) x [y0, y1) that differ from the ground.
int changed(const render::Image& im, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += same(im.pixel(x, y), kGround) ? 0 : 1;
  return n;
}

TEST(RenderBurnins, FieldsExpandAndUnknownNamesAreReported) {
  std::vector<std::string> unknown;
  EXPECT_EQ(render::expand_fields("{shot} v{version} {{x} {nope}",
                                  {{"shot", "sh010"}, {"version", "3"}}, &unknown),
            "sh010 v3 {x} {nope}");
  EXPECT_EQ(unknown, std::vector<std::string>{"nope"});
}

TEST(RenderBurnins, CornersGetTextOnABlendedBacking) {
  render::Image frame(160, 120, kGround);
  render::Burnins b;
  b.top_left = "{shot}";
  b.bottom_right = "{frame} {timecode}";
  b.fields = {{"shot", "sh010"}};
  b.font_size = 10;
  render::FrameLabel label;
  label.frame = 42;
  label.seconds = 1.4;
  label.fps = 30;
  render::draw_burnins(frame, b, label);
  // Something drawn in the two corners named, nothing in the other two nor the middle.
  EXPECT_GT(changed(frame, 0, 0, 60, 18), 100);
  EXPECT_GT(changed(frame, 80, 102, 160, 120), 100);
  EXPECT_EQ(changed(frame, 100, 0, 160, 18), 0);
  EXPECT_EQ(changed(frame, 0, 102, 60, 120), 0);
  EXPECT_EQ(changed(frame, 20, 30, 140, 90), 0);
  // The backing is the ground darkened by 60 % (integer blend), the text white on it.
  const uint8_t* pad = frame.pixel(3, 3);
  const int g = render::to_byte(kGround[2]);
  EXPECT_EQ(pad[2], (g * (256 - 154) + 128) >> 8);
  int white = 0;
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 60; ++x) white += frame.pixel(x, y)[0] > 200 ? 1 : 0;
  EXPECT_GT(white, 10);
  // Deterministic, and the frame's number is what the corner says: another frame differs.
  render::Image again(160, 120, kGround);
  render::draw_burnins(again, b, label);
  EXPECT_EQ(again.pixels, frame.pixels);
  label.frame = 43;
  render::Image other(160, 120, kGround);
  render::draw_burnins(other, b, label);
  EXPECT_NE(other.pixels, frame.pixels);
  // The bottom-right box ends a padding from the right edge: its text reaches there.
  EXPECT_EQ(render::fit_text("42 00:00:01:12", 1000, 10, render::default_font_path()),
            "42 00:00:01:12");
}

TEST(RenderSlate, FieldsAreLaidOutCentredAndSkippedWhenEmpty) {
  render::SlateOptions o;
  o.fields = {{"shot", "sh010"}, {"version", "v002"}, {"date", ""}, {"methods", "a, b"}};
  const render::Image slate = render::make_slate(160, 120, o);
  render::write_image(slate, render_test::output_dir("figure") + "/slate.png");
  EXPECT_EQ(slate.width, 160);
  EXPECT_EQ(slate.height, 120);
  // Bands of rows that hold ink (title, rule, each field line); a filled field adds one.
  auto bands = [&](const render::Image& im) {
    int n = 0;
    bool in = false;
    for (int y = 0; y < im.height; ++y) {
      bool any = false;
      for (int x = 0; x < im.width && !any; ++x) any = !same(im.pixel(x, y), o.background);
      if (any && !in) ++n;
      in = any;
    }
    return n;
  };
  // The ink is centred: as much of it left of the middle as right, within a sixth.
  int left = 0, right = 0;
  for (int y = 0; y < slate.height; ++y)
    for (int x = 0; x < slate.width; ++x) {
      if (same(slate.pixel(x, y), o.background)) continue;
      (x < slate.width / 2 ? left : right) += 1;
    }
  EXPECT_GT(left + right, 200);
  EXPECT_NEAR(static_cast<double>(left) / (left + right), 0.5, 0.17);
  o.fields[2].second = "2026-12-15";
  const render::Image dated = render::make_slate(160, 120, o);
  EXPECT_EQ(bands(dated), bands(slate) + 1);
  EXPECT_EQ(render::make_slate(160, 120, o).pixels, dated.pixels);
  EXPECT_THROW(render::make_slate(8, 8, o), std::invalid_argument);
}

render::FigureGrid grid_of(int rows, int columns, int width = 40) {
  render::FigureGrid grid;
  for (int c = 0; c < columns; ++c) grid.column_captions.push_back("method " + std::to_string(c));
  for (int r = 0; r < rows; ++r) {
    grid.row_captions.push_back("frame " + std::to_string(10 * r));
    for (int c = 0; c < columns; ++c) {
      grid.tiles.emplace_back(width, 30, render::Color{0.1f * c, 0.5f, 0.2f * r});
    }
  }
  return grid;
}

TEST(RenderFigure, GridGeometryAndPixels) {
  const render::FigureGrid grid = grid_of(2, 3);
  render::FigureOptions o;
  o.font_size = 12;
  o.gap = 5;
  const render::FigureLayout l = render::figure_layout(grid, o);
  EXPECT_EQ(l.tile_width, 40);
  EXPECT_EQ(l.tile_height, 30);
  const int label = render::text_width("frame 10", 12, render::default_font_path());
  EXPECT_EQ(l.left, 5 + label + 5);
  EXPECT_EQ(l.width, l.left + 3 * 45);
  EXPECT_EQ(l.height, l.top + 2 * 35);
  const render::Image im = render::rasterize(render::figure_scene(grid, o), 1);
  ASSERT_EQ(im.width, l.width);
  ASSERT_EQ(im.height, l.height);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) {
      // Each tile lands whole at its cell: its corners and centre hold its colour.
      const render::Color want{0.1f * c, 0.5f, 0.2f * r};
      for (int dx : {0, 20, 39})
        for (int dy : {0, 15, 29})
          EXPECT_TRUE(same(im.pixel(l.x(c) + dx, l.y(r) + dy), want)) << r << "," << c;
      // The gap right of it is the ground.
      EXPECT_TRUE(same(im.pixel(l.x(c) + 42, l.y(r) + 15), o.background));
    }
  // A wrong tile count is refused.
  render::FigureGrid bad = grid;
  bad.tiles.pop_back();
  EXPECT_THROW(render::figure_layout(bad, o), std::invalid_argument);
}

TEST(RenderFigure, SvgEmbedsTheTilesAndCaptionsAsText) {
  if (svg_test::python().empty()) GTEST_SKIP() << "no python3 to parse the SVG with";
  render::FigureGrid grid = grid_of(2, 2, 150);
  grid.column_captions[1] = "svr & \"rbf\" <b>";
  render::FigureOptions o;
  o.title = "figure";
  const std::string dir = render_test::output_dir("figure");
  render::write_figure(grid, o, dir + "/figure.png", dir + "/figure.svg");
  std::string error;
  const nlohmann::json s = svg_test::summary(dir + "/figure.svg", error);
  ASSERT_TRUE(s.is_object()) << error;
  const render::FigureLayout l = render::figure_layout(grid, o);
  EXPECT_EQ(s["width"], static_cast<double>(l.width));
  ASSERT_EQ(s["images"].size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    const auto& image = s["images"][k];
    EXPECT_TRUE(image["png"].get<bool>());
    EXPECT_EQ(image["png_width"], 150);
    EXPECT_EQ(image["png_height"], 30);
    EXPECT_EQ(image["x"], static_cast<double>(l.x(static_cast<int>(k % 2))));
    EXPECT_EQ(image["y"], static_cast<double>(l.y(static_cast<int>(k / 2))));
  }
  std::set<std::string> texts;
  for (const auto& t : s["texts"]) texts.insert(t["text"].get<std::string>());
  EXPECT_EQ(texts, (std::set<std::string>{"figure", "method 0", "svr & \"rbf\" <b>", "frame 0",
                                          "frame 10"}));
}

}  // namespace
