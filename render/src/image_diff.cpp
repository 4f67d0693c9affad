#include "render/image_diff.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "render/colormap.h"
#include "render/text.h"

namespace render {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass:
      return "pass";
    case Verdict::warn:
      return "warn";
    case Verdict::fail:
      return "fail";
  }
  return "?";
}

namespace {

bool opaque(const Image& image) {
  for (size_t i = 3; i < image.pixels.size(); i += 4) {
    if (image.pixels[i] != 255) return false;
  }
  return true;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

void require_same_size(const Image& a, const Image& b, const char* what) {
  if (a.width != b.width || a.height != b.height) {
    throw std::invalid_argument(std::string(what) + ": images of different sizes");
  }
}

}  // namespace

Verdict decide_verdict(const ImageDiffStats& s, const DiffThresholds& t, std::string* reason) {
  const double pixels = std::max(1.0, static_cast<double>(s.width) * s.height);
  auto why = [&](const std::string& r) {
    if (reason) *reason = r;
  };
  why("");
  if (s.size_mismatch) return Verdict::fail;  // the caller's reason names the sizes
  const auto percent = [&](int64_t n) { return fmt(100.0 * static_cast<double>(n) / pixels); };
  // idiff: within -allowfailures it passes without looking at the warning thresholds.
  if (s.fail_pixels <= t.allow_failures) return Verdict::pass;
  if (static_cast<double>(s.fail_pixels) > t.fail_percent / 100.0 * pixels) {
    why(std::to_string(s.fail_pixels) + " pixels (" + percent(s.fail_pixels) + "%) over -fail " +
        fmt(t.fail) + " (allowed " + fmt(t.fail_percent) + "%)");
    return Verdict::fail;
  }
  if (s.max_error > t.hard_fail) {
    why("max error " + fmt(s.max_error) + " over -hardfail " + fmt(t.hard_fail));
    return Verdict::fail;
  }
  if (static_cast<double>(s.warn_pixels) > t.warn_percent / 100.0 * pixels) {
    why(std::to_string(s.warn_pixels) + " pixels (" + percent(s.warn_pixels) + "%) over -warn " +
        fmt(t.warn) + " (allowed " + fmt(t.warn_percent) + "%)");
    return Verdict::warn;
  }
  if (s.max_error > t.hard_warn) {
    why("max error " + fmt(s.max_error) + " over -hardwarn " + fmt(t.hard_warn));
    return Verdict::warn;
  }
  return Verdict::pass;
}

ImageDiffStats compare_images(const Image& expected, const Image& actual,
                              const DiffThresholds& thresholds) {
  ImageDiffStats s;
  s.width = expected.width;
  s.height = expected.height;
  if (expected.width != actual.width || expected.height != actual.height || expected.empty()) {
    s.size_mismatch = true;
    s.verdict = Verdict::fail;
    s.max_error = 1.0;
    s.fail_share = 1.0;
    s.ssim = 0.0;
    s.psnr = 0.0;
    s.reason = "size " + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
               " differs from the expected " + std::to_string(expected.width) + "x" +
               std::to_string(expected.height);
    return s;
  }
  s.channels = (opaque(expected) && opaque(actual)) ? 3 : 4;
  // One pass over the pixels in integers: channel differences d in 0..255 (error d / 255).
  // A pixel is over a threshold when its largest d / 255 is; the first pixel with the largest
  // error is kept, as ImageBufAlgo::compare keeps it.
  auto cutoff = [](double threshold) {  // the smallest d with d / 255 > threshold
    int d = 0;
    while (d < 256 && !(d / 255.0 > threshold)) ++d;
    return d;
  };
  const int fail_d = cutoff(thresholds.fail), warn_d = cutoff(thresholds.warn);
  const int nc = s.channels;
  uint64_t sum = 0, sum2 = 0;
  int64_t nfail = 0, nwarn = 0;
  int best = 0;
  for (int y = 0; y < expected.height; ++y) {
    const uint8_t* p = expected.pixel(0, y);
    const uint8_t* q = actual.pixel(0, y);
    uint32_t row_sum = 0, row_sum2 = 0;  // at most 16384 x 4 x 255^2 < 2^32
    for (int x = 0; x < expected.width; ++x, p += 4, q += 4) {
      int m = 0, mc = 0;
      for (int c = 0; c < nc; ++c) {
        const int d = std::abs(int{p[c]} - int{q[c]});
        row_sum += static_cast<uint32_t>(d);
        row_sum2 += static_cast<uint32_t>(d * d);
        if (d > m) {
          m = d;
          mc = c;
        }
      }
      nfail += m >= fail_d;
      nwarn += m >= warn_d;
      if (m > best) {
        best = m;
        s.max_x = x;
        s.max_y = y;
        s.max_channel = mc;
      }
    }
    sum += row_sum;
    sum2 += row_sum2;
  }
  const double values = static_cast<double>(expected.width) * expected.height * nc;
  s.mean_error = static_cast<double>(sum) / 255.0 / values;
  s.rms_error = std::sqrt(static_cast<double>(sum2) / values) / 255.0;
  s.psnr = s.rms_error > 0 ? 20.0 * std::log10(1.0 / s.rms_error)
                           : std::numeric_limits<double>::infinity();
  s.max_error = best / 255.0;
  s.fail_pixels = nfail;
  s.warn_pixels = nwarn;
  s.fail_share = static_cast<double>(nfail) / (static_cast<double>(s.width) * s.height);
  s.ssim = sum == 0 ? 1.0 : ssim(expected, actual);  // equal pixels: 1 without the windows
  s.verdict = decide_verdict(s, thresholds, &s.reason);
  return s;
}

double ssim(const Image& a, const Image& b) {
  require_same_size(a, b, "ssim");
  const int bw = a.width / 4, bh = a.height / 4;  // 4 x 4 blocks
  if (bw < 2 || bh < 2) return a.pixels == b.pixels ? 1.0 : 0.0;
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  // Per block and channel: sum a, sum b, sum a^2 + b^2, sum ab.
  struct Sums {
    int64_t a, b, ss, ab;
  };
  std::vector<Sums> blocks(static_cast<size_t>(bw) * bh * 3, Sums{0, 0, 0, 0});
  for (int y = 0; y < bh * 4; ++y) {
    const uint8_t* pa = a.pixel(0, y);
    const uint8_t* pb = b.pixel(0, y);
    Sums* row = blocks.data() + static_cast<size_t>(y / 4) * bw * 3;
    for (int bx = 0; bx < bw; ++bx) {
      int sa[3] = {0, 0, 0}, sb[3] = {0, 0, 0}, sss[3] = {0, 0, 0}, sab[3] = {0, 0, 0};
      for (int x = bx * 4; x < bx * 4 + 4; ++x) {
        for (int c = 0; c < 3; ++c) {
          const int va = pa[x * 4 + c], vb = pb[x * 4 + c];
          sa[c] += va;
          sb[c] += vb;
          sss[c] += va * va + vb * vb;
          sab[c] += va * vb;
        }
      }
      for (int c = 0; c < 3; ++c) {
        Sums& s = row[bx * 3 + c];
        s.a += sa[c];
        s.b += sb[c];
        s.ss += sss[c];
        s.ab += sab[c];
      }
    }
  }
  double total = 0.0;
  for (int by = 0; by + 1 < bh; ++by) {
    for (int bx = 0; bx + 1 < bw; ++bx) {
      for (int c = 0; c < 3; ++c) {
        Sums w{0, 0, 0, 0};
        for (int dy = 0; dy < 2; ++dy) {
          for (int dx = 0; dx < 2; ++dx) {
            const Sums& s = blocks[(static_cast<size_t>(by + dy) * bw + bx + dx) * 3 + c];
            w.a += s.a;
            w.b += s.b;
            w.ss += s.ss;
            w.ab += s.ab;
          }
        }
        const double ma = w.a / 64.0, mb = w.b / 64.0;
        const double vars = w.ss / 64.0 - ma * ma - mb * mb;
        const double cov = w.ab / 64.0 - ma * mb;
        total += (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (vars + c2));
      }
    }
  }
  return total / (3.0 * (bw - 1) * (bh - 1));
}

Image abs_diff_image(const Image& a, const Image& b, double scale) {
  require_same_size(a, b, "abs_diff_image");
  std::array<uint8_t, 256> lut;
  for (int d = 0; d < 256; ++d) {
    lut[d] = static_cast<uint8_t>(std::min(255.0, std::round(d * scale)));
  }
  Image out(a.width, a.height);
  for (size_t i = 0; i < out.pixels.size(); ++i) {
    out.pixels[i] = (i % 4 == 3)
                        ? 255
                        : lut[static_cast<size_t>(std::abs(int{a.pixels[i]} - int{b.pixels[i]}))];
  }
  return out;
}

Image heat_map_image(const Image& a, const Image& b, double max_value) {
  require_same_size(a, b, "heat_map_image");
  std::array<std::array<uint8_t, 3>, 256> lut;
  const double top = std::max(max_value, 1e-12);
  for (int d = 0; d < 256; ++d) lut[d] = heat_color(d / 255.0 / top);
  Image out(a.width, a.height);
  const size_t n = static_cast<size_t>(a.width) * a.height;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = a.pixels.data() + i * 4;
    const uint8_t* q = b.pixels.data() + i * 4;
    int d = 0;
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int{p[c]} - int{q[c]}));
    uint8_t* o = out.pixels.data() + i * 4;
    o[0] = lut[d][0];
    o[1] = lut[d][1];
    o[2] = lut[d][2];
    o[3] = 255;
  }
  return out;
}

Image heat_scale_image(double max_value, int width, int height) {
  const std::string font = default_font_path();
  check_font(font);
  Image out(width, height, {1.0f, 1.0f, 1.0f});
  const int margin = 16, bar_h = std::max(8, height / 3);
  std::array<std::string, 3> labels = {"0", "", ""};
  for (int k = 1; k <= 2; ++k) {
    const double v = max_value * k / 2.0;
    char label[64];
    std::snprintf(label, sizeof label, "%.3g (%.0f/255)", v, v * 255.0);
    labels[static_cast<size_t>(k)] = label;
  }
  LegendStyle style;
  style.font_size = std::max(10, height / 4);
  style.font = font;
  style.tick = 4;
  style.drop_crowded_middle = false;
  const auto color_of = [](double t) {
    const auto c = heat_color(t);
    return Color{c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
  };
  draw_legend(out, margin, 4, width - 2 * margin, bar_h, color_of, labels, style);
  return out;
}

}  // namespace render
