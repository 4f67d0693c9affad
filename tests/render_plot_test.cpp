// render/plot.h: tick choice, tick labels, and that line plots and bar charts put their series'
// colours where the data says.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "render/plot.h"
#include "render/svg.h"
#include "render_test_util.h"
#include "svg_test_util.h"

namespace {

int count_color(const render::Image& im, const render::Color& c, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = im.pixel(x, y);
      if (p[0] == render::to_byte(c[0]) && p[1] == render::to_byte(c[1]) &&
          p[2] == render::to_byte(c[2]))
        ++n;
    }
  return n;
}

TEST(RenderPlot, NiceTicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(render::nice_ticks(0.0, 1.0, 5), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  const auto t = render::nice_ticks(4.0, 30.0, 8);
  ASSERT_GE(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 5.0);
  EXPECT_GE(t.front(), 4.0);
  EXPECT_LE(t.back(), 30.0);
  EXPECT_EQ(render::format_tick(0.05, 0.01), "0.05");
  EXPECT_EQ(render::format_tick(20.0, 5.0), "20");
  EXPECT_EQ(render::format_tick(1e-4, 1e-4), "1e-04");
}

TEST(RenderPlot, LinePlotDrawsEachSeriesInItsColour) {
  render::PlotSeries a{"falling", {4, 8, 16}, {1.0, 0.5, 0.25}, {}};
  render::PlotSeries b{"flat", {4, 8, 16}, {0.3, 0.3, 0.3}, {0.05, 0.05, 0.05}};
  render::PlotOptions o;
  o.title = "test";
  o.width = 800;
  o.height = 500;
  const render::Image im = render::line_plot({a, b}, o);
  EXPECT_EQ(im.width, 800);
  EXPECT_EQ(im.height, 500);
  // Both colours appear inside the plot area (left of the legend) and in the legend.
  EXPECT_GT(count_color(im, render::plot_color(0), 90, 500), 50);
  EXPECT_GT(count_color(im, render::plot_color(1), 90, 500), 50);
  EXPECT_GT(count_color(im, render::plot_color(0), 600, 800), 10);
  // A log axis skips values <= 0 instead of failing.
  o.log_y = true;
  a.y[1] = 0.0;
  EXPECT_NO_THROW(render::line_plot({a, b}, o));
  // ... and a log plot whose every value is 0 (a perfect method) is drawn, not an endless loop.
  const render::PlotSeries zero{"perfect", {4, 8, 16}, {0.0, 0.0, 0.0}, {}};
  EXPECT_EQ(render::line_plot({zero}, o).width, 800);
  a.y.pop_back();
  EXPECT_THROW(render::line_plot({a}, o), std::invalid_argument);
}

TEST(RenderPlot, BarLengthsFollowTheValues) {
  render::PlotOptions o;
  o.width = 700;
  o.height = 200;
  const render::Image im = render::bar_chart({{"big", 2.0, 0.0}, {"small", 0.5, 0.1}}, o);
  // The first bar is four times as long as the second: count its pixels on one row each.
  auto bar_len = [&](int row_y) {
    int n = 0;
    for (int x = 0; x < im.width; ++x) {
      const uint8_t* p = im.pixel(x, row_y);
      const auto c = render::plot_color(0);
      if (p[0] == render::to_byte(c[0]) && p[1] == render::to_byte(c[1]) &&
          p[2] == render::to_byte(c[2]))
        ++n;
    }
    return n;
  };
  const int row = o.font_size + 12;
  // One pixel row inside each bar, above the whisker.
  const int big = bar_len(70 + 5 + 4);
  const int small = bar_len(70 + 5 + row + 4);
  ASSERT_GT(small, 0);
  EXPECT_NEAR(static_cast<double>(big) / small, 4.0, 0.1);
}

// The SVG of a plot is well-formed XML holding what the raster shows as vector elements: a
// polyline per series, a marker per point, the title, axis labels, tick labels and legend as
// <text>; text is escaped.
TEST(RenderPlot, SvgIsWellFormedWithTextAsText) {
  if (svg_test::python().empty()) GTEST_SKIP() << "no python3 to parse the SVG with";
  render::PlotSeries a{"a <&> b", {4, 8, 16}, {1.0, 0.5, 0.25}, {0.1, 0.1, 0.1}};
  render::PlotSeries b{"flat", {4, 8, 16}, {0.3, 0.3, 0.3}, {}};
  render::PlotOptions o;
  o.title = "rmse vs labels";
  o.x_label = "labelled frames l";
  o.y_label = "rmse (rig units)";
  o.width = 640;
  o.height = 400;
  const render::VectorScene scene = render::line_plot_scene({a, b}, o);
  const std::string path = render_test::output_dir("plot_svg") + "/plot.svg";
  render::write_svg(scene, path);
  std::string error;
  const nlohmann::json s = svg_test::summary(path, error);
  ASSERT_TRUE(s.is_object()) << error;
  EXPECT_EQ(s["width"], 640.0);
  EXPECT_EQ(s["height"], 400.0);
  EXPECT_EQ(s["counts"]["polyline"], 2);  // one per series
  // 3 points per series plus one legend marker each: circles for a, squares (polygons) for b.
  EXPECT_EQ(s["counts"]["circle"], 4);
  EXPECT_EQ(s["counts"]["polygon"], 4);
  std::set<std::string> texts;
  for (const auto& t : s["texts"]) texts.insert(t["text"].get<std::string>());
  for (const char* expected :
       {"rmse vs labels", "labelled frames l", "rmse (rig units)", "a <&> b", "flat", "16"}) {
    EXPECT_TRUE(texts.count(expected)) << "no <text> " << expected;
  }
}

// The PNG is anti-aliased: a sloped line leaves pixels between its colour and the white ground,
// and the result is the same on every call.
TEST(RenderPlot, RasterIsAntiAliasedAndDeterministic) {
  render::PlotSeries a{"rising", {0, 10}, {0.0, 1.0}, {}};
  render::PlotOptions o;
  o.width = 400;
  o.height = 300;
  o.font_size = 12;
  const render::Image smooth = render::line_plot({a}, o);
  EXPECT_EQ(smooth.pixels, render::line_plot({a}, o).pixels);
  o.supersample = 1;
  const render::Image hard = render::line_plot({a}, o);
  // Blend shades of the series colour with white, inside the plot area (left of the legend).
  const render::Color c = render::plot_color(0);
  auto blends = [&](const render::Image& im) {
    int n = 0;
    for (int y = 80; y < 220; ++y)
      for (int x = 100; x < 250; ++x) {
        const uint8_t* p = im.pixel(x, y);
        const double t = (255.0 - p[2]) / (255.0 - render::to_byte(c[2]));
        const bool on_mix = t > 0.15 && t < 0.85 &&
                            std::abs(p[0] - (255.0 - t * (255.0 - render::to_byte(c[0])))) < 3;
        n += on_mix ? 1 : 0;
      }
    return n;
  };
  EXPECT_GT(blends(smooth), 100);
  EXPECT_GT(blends(smooth), 5 * blends(hard) + 10);
}

}  // namespace
