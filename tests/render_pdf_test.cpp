// PDF figures (render/pdf.h): the bytes are the same every run, poppler's pdftotext finds the
// labels as text, and poppler's pdftoppm renders a page that matches the PNG of the same scene.
// poppler-utils comes with `make test`; without it these tests fail rather than skip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/contact_sheet.h"
#include "render/figure.h"
#include "render/image_io.h"
#include "render/pdf.h"
#include "render/plot.h"
#include "render_test_util.h"

namespace {

namespace fs = std::filesystem;

struct Shell {
  int status = -1;
  std::string out;
};

Shell run(const std::string& command) {
  Shell r;
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  r.status = pclose(p);
  return r;
}

void require_poppler() {
  ASSERT_EQ(run("pdftotext -v").status, 0)
      << "pdftotext is missing: apt-get install poppler-utils (make test installs it)";
  ASSERT_EQ(run("pdftoppm -v").status, 0)
      << "pdftoppm is missing: apt-get install poppler-utils (make test installs it)";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The text pdftotext reads from `pdf`.
std::string pdf_text(const std::string& pdf) {
  const Shell r = run("pdftotext -layout '" + pdf + "' -");
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

// The first page of `pdf` as pdftoppm renders it at 72 dpi (one scene pixel a pixel).
render::Image pdf_page(const std::string& pdf) {
  const std::string stem = fs::path(pdf).replace_extension("").string() + "-page";
  const Shell r = run("pdftoppm -r 72 -png -singlefile '" + pdf + "' '" + stem + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  return render::read_image(stem + ".png");
}

struct Difference {
  double mean = 0;       // mean absolute difference over pixels and RGB, in 0..255
  double far_share = 0;  // share of pixels with a channel off by more than 64
};

Difference difference(const render::Image& a, const render::Image& b) {
  Difference d;
  double sum = 0;
  long far = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const uint8_t* p = a.pixel(x, y);
      const uint8_t* q = b.pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 3; ++c) {
        const int e = std::abs(int(p[c]) - int(q[c]));
        sum += e;
        worst = std::max(worst, e);
      }
      far += worst > 64 ? 1 : 0;
    }
  const double n = double(a.width) * a.height;
  d.mean = sum / (3 * n);
  d.far_share = far / n;
  return d;
}

render::VectorScene a_plot() {
  std::vector<render::PlotSeries> series;
  series.push_back({"ridge", {6, 8, 12, 15}, {0.061, 0.054, 0.041, 0.033}, {}});
  series.push_back({"lasso", {6, 8, 12, 15}, {0.066, 0.052, 0.039, 0.030}, {}});
  render::PlotOptions options;
  options.title = "Held-out RMSE";
  options.x_label = "labelled frames";
  options.y_label = "RMSE";
  options.width = 640;
  options.height = 400;
  return render::line_plot_scene(series, options);
}

TEST(RenderPdf, SameBytesEveryRunAndAPdfHeader) {
  const render::VectorScene scene = a_plot();
  const std::string a = render::to_pdf(scene);
  EXPECT_EQ(a.rfind("%PDF-", 0), 0u);
  EXPECT_EQ(a, render::to_pdf(scene));
  EXPECT_NE(a.find("2000"), std::string::npos) << "the fixed creation date";
}

TEST(RenderPdf, LabelsAreTextAndCurvesAreVectors) {
  require_poppler();
  const std::string dir = render_test::output_dir("pdf");
  const std::string path = dir + "/plot.pdf";
  render::write_pdf(a_plot(), path);
  const std::string text = pdf_text(path);
  for (const char* label : {"Held-out RMSE", "labelled frames", "RMSE", "ridge", "lasso"}) {
    EXPECT_NE(text.find(label), std::string::npos) << label << " not found in:\n" << text;
  }
  // No raster stands in for the plot: a vector scene without images embeds none.
  const Shell images = run("pdfimages -list '" + path + "'");
  ASSERT_EQ(images.status, 0) << images.out;
  EXPECT_EQ(images.out.find("image"), images.out.rfind("image")) << images.out;  // header only
}

TEST(RenderPdf, PageMatchesThePng) {
  require_poppler();
  const std::string dir = render_test::output_dir("pdf");
  const render::VectorScene scene = a_plot();
  render::write_pdf(scene, dir + "/match.pdf");
  const render::Image page = pdf_page(dir + "/match.pdf");
  const render::Image png = render::rasterize(scene, 3);
  ASSERT_EQ(page.width, png.width);
  ASSERT_EQ(page.height, png.height);
  const Difference d = difference(page, png);
  // Both anti-alias, by different rules and glyph rasterizers: close, not equal.
  EXPECT_LT(d.mean, 4.0);
  EXPECT_LT(d.far_share, 0.02);
  // A scene that is not this one is far: the tolerance can fail.
  render::VectorScene other = scene;
  other.background = {0.0f, 0.0f, 0.0f};
  EXPECT_GT(difference(page, render::rasterize(other, 3)).mean, 100.0);
}

TEST(RenderPdf, FigureTilesAreEmbeddedLosslessly) {
  require_poppler();
  render::FigureGrid grid;
  grid.column_captions = {"source", "auto"};
  grid.row_captions = {"frame 12"};
  for (int k = 0; k < 2; ++k) {
    render::Image tile(64, 48, {0.1f, 0.2f + 0.5f * k, 0.3f});
    for (int y = 10; y < 30; ++y)
      for (int x = 5 + k * 20; x < 25 + k * 20; ++x) {
        uint8_t* p = tile.pixel(x, y);
        p[0] = 250;
        p[1] = static_cast<uint8_t>(x * 3);
        p[2] = static_cast<uint8_t>(y * 5);
      }
    grid.tiles.push_back(tile);
  }
  const std::string dir = render_test::output_dir("pdf");
  render::FigureOptions options;
  options.title = "Figure 3";
  render::write_figure(grid, options, dir + "/figure.png", "", dir + "/figure.pdf");
  const std::string text = pdf_text(dir + "/figure.pdf");
  for (const char* label : {"Figure 3", "source", "auto", "frame 12"}) {
    EXPECT_NE(text.find(label), std::string::npos) << label;
  }
  // Each tile is in the document as it is: pdfimages takes out the two images, pixel for pixel.
  const Shell extracted = run("pdfimages -png '" + dir + "/figure.pdf' '" + dir + "/figure-image'");
  ASSERT_EQ(extracted.status, 0) << extracted.out;
  for (int c = 0; c < 2; ++c) {
    const std::string name = dir + "/figure-image-00" + std::to_string(c) + ".png";
    const render::Image image = render::read_image(name);
    const render::Image& tile = grid.tiles[static_cast<size_t>(c)];
    ASSERT_EQ(image.width, tile.width) << name;
    ASSERT_EQ(image.height, tile.height) << name;
    int differ = 0;
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x)
        for (int k = 0; k < 3; ++k) differ += image.pixel(x, y)[k] != tile.pixel(x, y)[k];
    EXPECT_EQ(differ, 0) << name;
  }
  // The page as poppler draws it is the PNG within a tolerance: poppler stretches an image to
  // whole device pixels (a row and a column more here) and anti-aliases the text, which on a
  // figure this small is a large share of the pixels; a white page would be far off.
  const render::Image page = pdf_page(dir + "/figure.pdf");
  const render::Image png = render::read_image(dir + "/figure.png");
  ASSERT_EQ(page.width, png.width);
  ASSERT_EQ(page.height, png.height);
  const Difference d = difference(page, png);
  EXPECT_LT(d.mean, 8.0);
  EXPECT_LT(d.far_share, 0.1);
  const render::Image white(png.width, png.height, {1.0f, 1.0f, 1.0f});
  EXPECT_GT(difference(white, png).mean, 2 * d.mean);
}

TEST(RenderPdf, ContactSheetAsPdfByItsExtension) {
  require_poppler();
  std::vector<render::Image> tiles(3, render::Image(80, 60, {0.5f, 0.3f, 0.2f}));
  const std::vector<std::string> captions = {"frame 0", "frame 5", "frame 9"};
  render::ContactSheetOptions options;
  options.title = "sh010 v002";
  const std::string dir = render_test::output_dir("pdf");
  render::write_contact_sheet(tiles, captions, options, dir + "/sheet.PDF");
  EXPECT_TRUE(render::is_pdf_path(dir + "/sheet.PDF"));
  EXPECT_FALSE(render::is_pdf_path(dir + "/sheet.png"));
  EXPECT_EQ(slurp(dir + "/sheet.PDF").rfind("%PDF-", 0), 0u);
  const std::string text = pdf_text(dir + "/sheet.PDF");
  for (const std::string& label : {std::string("sh010 v002"), captions[0], captions[2]}) {
    EXPECT_NE(text.find(label), std::string::npos) << label;
  }
  const render::Image page = pdf_page(dir + "/sheet.PDF");
  const render::Image png = render::make_contact_sheet(tiles, captions, options);
  ASSERT_EQ(page.width, png.width);
  ASSERT_EQ(page.height, png.height);
  EXPECT_LT(difference(page, png).mean, 4.0);
}

TEST(RenderPdf, BadScenesAndFontsAreRefused) {
  render::VectorScene empty;
  EXPECT_THROW(render::to_pdf(empty), std::invalid_argument);
  render::VectorScene scene = a_plot();
  scene.font = "/nonexistent/font.ttf";
  EXPECT_THROW(render::to_pdf(scene), std::runtime_error);
}

}  // namespace
