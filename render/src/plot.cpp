// Line plots and bar charts on render::Image (see render/plot.h).
#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "render/svg.h"
#include "render/text.h"

namespace render {

namespace {

const Color kInk{0.1f, 0.1f, 0.1f};
const Color kGrid{0.88f, 0.88f, 0.88f};
const Color kAxis{0.35f, 0.35f, 0.35f};
const Color kWhite{1.0f, 1.0f, 1.0f};

}  // namespace

Color plot_color(int i) {
  static const Color palette[12] = {
      {0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f}, {0.84f, 0.15f, 0.16f},
      {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
      {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}, {0.00f, 0.00f, 0.00f}, {0.40f, 0.20f, 0.60f}};
  return palette[((i % 12) + 12) % 12];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double mag = std::pow(10.0, e);
  double m = 1.0;
  for (double c : {1.0, 2.0, 5.0, 10.0}) {
    m = c;
    if (c * mag >= raw) break;
  }
  const double step = m * mag;
  // Each tick as an integer count of m, scaled by 10^e with one correctly rounded operation, so
  // that 3 x 0.2 prints and compares as 0.6.
  auto value = [&](long long k) {
    const double units = static_cast<double>(k) * m;
    return e < 0 ? units / std::pow(10.0, -e) : units * mag;
  };
  std::vector<double> ticks;
  const long long first = static_cast<long long>(std::ceil(lo / step - 1e-9));
  for (long long k = first; value(k) <= hi + 1e-9 * step; ++k) ticks.push_back(value(k));
  return ticks;
}

std::string format_tick(double value, double step) {
  char s[32];
  if (value != 0.0 && (std::abs(value) < 1e-3 || std::abs(value) >= 1e6)) {
    std::snprintf(s, sizeof s, "%.0e", value);
    return s;
  }
  const int digits =
      step >= 1.0 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(s, sizeof s, "%.*f", digits, value);
  return s;
}

VectorScene line_plot_scene(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  const std::string font = font_or_default(o.font_path);
  const int fs = o.font_size;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
  auto usable = [&](double y) { return std::isfinite(y) && (!o.log_y || y > 0.0); };
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size() || (!s.spread.empty() && s.spread.size() != s.y.size()))
      throw std::invalid_argument("line_plot: series '" + s.name + "' has mismatched sizes");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.y[i]) || !std::isfinite(s.x[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      const double e = s.spread.empty() ? 0.0 : s.spread[i];
      const double lo = o.log_y ? s.y[i] : s.y[i] - e;
      ymin = std::min(ymin, lo);
      ymax = std::max(ymax, s.y[i] + e);
    }
  }
  if (!(xmin <= xmax)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (!o.log_y && o.y_from_zero && ymin > 0.0) ymin = 0.0;
  auto ty = [&](double y) { return o.log_y ? std::log10(y) : y; };
  double y0 = ty(ymin), y1 = ty(ymax);
  std::vector<double> yt;
  if (o.log_y) {
    y0 = std::floor(y0);
    y1 = std::ceil(y1);
    if (y1 == y0) y1 += 1;
    // Decades; with few of them, also the 2 and 5 multiples.
    for (double e = y0; e <= y1 + 1e-9; e += 1) {
      yt.push_back(e);
      if (y1 - y0 <= 2 && e + 1 <= y1 + 1e-9) {
        yt.push_back(e + std::log10(2.0));
        yt.push_back(e + std::log10(5.0));
      }
    }
  } else {
    yt = nice_ticks(ymin, ymax, 6);
    y0 = std::min(y0, yt.front());
    y1 = std::max(y1, yt.back());
  }
  const std::vector<double> xt = nice_ticks(xmin, xmax, 8);
  const double x0 = std::min(xmin, xt.front()), x1 = std::max(xmax, xt.back());

  // Layout: legend on the right, sized to the longest name.
  int legend_w = 0;
  for (const PlotSeries& s : series) legend_w = std::max(legend_w, text_width(s.name, fs, font));
  legend_w += 60;
  const int left = 90, top = 70, bottom = 70;
  const int right = legend_w + 30;
  VectorScene scene;
  scene.width = o.width;
  scene.height = o.height;
  scene.background = kWhite;
  scene.font = font;
  const int pw = o.width - left - right, ph = o.height - top - bottom;
  if (pw < 50 || ph < 50)
    throw std::invalid_argument("line_plot: the image is too small for the legend");
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0 == 0 ? 1 : x1 - x0) * pw; };
  auto py = [&](double y) { return top + ph - (ty(y) - y0) / (y1 - y0 == 0 ? 1 : y1 - y0) * ph; };
  auto pyt = [&](double t) { return top + ph - (t - y0) / (y1 - y0 == 0 ? 1 : y1 - y0) * ph; };

  // Grid and ticks.
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : yt) {
    const double y = pyt(t);
    scene.line(left, y, left + pw, y, kGrid, 1);
    const double v = o.log_y ? std::pow(10.0, t) : t;
    const std::string lab =
        o.log_y ? format_tick(v, std::pow(10.0, std::floor(t + 1e-9))) : format_tick(t, ystep);
    scene.text(left - 8, static_cast<int>(y) + fs / 3, lab, fs, kInk, TextAlign::right);
  }
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double t : xt) {
    const double x = px(t);
    scene.line(x, top, x, top + ph, kGrid, 1);
    scene.line(x, top + ph, x, top + ph + 5, kAxis, 1);
    scene.text(static_cast<int>(x), top + ph + 8 + fs, format_tick(t, xstep), fs, kInk,
               TextAlign::center);
  }
  scene.line(left, top, left, top + ph, kAxis, 2);
  scene.line(left, top + ph, left + pw, top + ph, kAxis, 2);
  scene.text(left + pw / 2, o.height - 18, o.x_label, fs, kInk, TextAlign::center);
  scene.text(left - 70, top - 14, o.y_label, fs, kInk, TextAlign::left);
  scene.text(o.width / 2, 32, o.title, fs + 6, kInk, TextAlign::center);

  // Series.
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    const Color c = plot_color(static_cast<int>(k));
    const auto shape = static_cast<MarkerShape>(static_cast<int>(k / 12 + k) % 4);
    // One polyline per run of usable points (a skipped point breaks the line).
    std::vector<double> run;
    auto flush = [&]() {
      if (run.size() >= 4) scene.polyline(run, c, 2);
      run.clear();
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.y[i])) {
        flush();
        continue;
      }
      const double cx = px(s.x[i]), cy = py(s.y[i]);
      run.push_back(cx);
      run.push_back(cy);
      if (!s.spread.empty() && s.spread[i] > 0.0) {
        const double lo =
            o.log_y ? std::max(s.y[i] - s.spread[i], std::pow(10.0, y0)) : s.y[i] - s.spread[i];
        scene.line(cx, py(lo), cx, py(s.y[i] + s.spread[i]), c, 1);
      }
    }
    flush();
    for (size_t i = 0; i < s.x.size(); ++i)
      if (usable(s.y[i])) scene.marker(px(s.x[i]), py(s.y[i]), shape, 4, c);
    // Legend entry.
    const int ly = top + 10 + static_cast<int>(k) * (fs + 8);
    const int lx = left + pw + 25;
    scene.line(lx, ly - fs / 3, lx + 30, ly - fs / 3, c, 2);
    scene.marker(lx + 15, ly - fs / 3, shape, 4, c);
    scene.text(lx + 40, ly, s.name, fs, kInk);
  }
  return scene;
}

VectorScene bar_chart_scene(const std::vector<PlotBar>& bars, const PlotOptions& o) {
  const std::string font = font_or_default(o.font_path);
  const int fs = o.font_size;
  int label_w = 0;
  double vmax = 0.0;
  for (const PlotBar& b : bars) {
    label_w = std::max(label_w, text_width(b.label, fs, font));
    if (std::isfinite(b.value))
      vmax = std::max(vmax, b.value + (std::isfinite(b.spread) ? b.spread : 0.0));
  }
  const int row = fs + 12;
  const int left = label_w + 30, top = 70, bottom = 70, right = 110;
  const int height = std::max(o.height, top + bottom + row * static_cast<int>(bars.size()) + 10);
  VectorScene scene;
  scene.width = o.width;
  scene.height = height;
  scene.background = kWhite;
  scene.font = font;
  const int pw = o.width - left - right, ph = height - top - bottom;
  if (pw < 50) throw std::invalid_argument("bar_chart: the image is too narrow for the labels");
  const std::vector<double> xt = nice_ticks(0.0, vmax > 0.0 ? vmax : 1.0, 6);
  const double x1 = std::max(vmax, xt.back());
  auto px = [&](double v) { return left + v / (x1 > 0 ? x1 : 1.0) * pw; };
  const double step = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double t : xt) {
    const double x = px(t);
    scene.line(x, top, x, top + ph, kGrid, 1);
    scene.text(static_cast<int>(x), top + ph + 8 + fs, format_tick(t, step), fs, kInk,
               TextAlign::center);
  }
  scene.line(left, top, left, top + ph, kAxis, 2);
  scene.line(left, top + ph, left + pw, top + ph, kAxis, 2);
  scene.text(left + pw / 2, height - 18, o.x_label, fs, kInk, TextAlign::center);
  scene.text(o.width / 2, 32, o.title, fs + 6, kInk, TextAlign::center);
  for (size_t k = 0; k < bars.size(); ++k) {
    const PlotBar& b = bars[k];
    const int y = top + 5 + static_cast<int>(k) * row;
    scene.text(left - 8, y + row / 2 + fs / 3, b.label, fs, kInk, TextAlign::right);
    const double v = std::isfinite(b.value) ? std::max(0.0, b.value) : 0.0;
    const int w = static_cast<int>(std::lround(px(v) - left));
    scene.rect(left + 1, y + 3, w, row - 6, plot_color(0));
    if (b.spread > 0.0 && std::isfinite(b.spread)) {
      const double lo = px(std::max(0.0, v - b.spread)), hi = px(v + b.spread);
      scene.line(lo, y + row / 2, hi, y + row / 2, kInk, 1);
      scene.line(hi, y + 5, hi, y + row - 5, kInk, 1);
    }
    char s[32];
    std::snprintf(s, sizeof s, "%.3g", v);
    scene.text(static_cast<int>(px(v + std::max(0.0, b.spread))) + 6, y + row / 2 + fs / 3, s,
               fs - 2, kInk);
  }
  return scene;
}

Image line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  return rasterize(line_plot_scene(series, options), options.supersample);
}

Image bar_chart(const std::vector<PlotBar>& bars, const PlotOptions& options) {
  return rasterize(bar_chart_scene(bars, options), options.supersample);
}

}  // namespace render
