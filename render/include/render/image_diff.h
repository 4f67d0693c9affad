#pragma once
// Comparing two images the way OpenImageIO's `idiff` does, plus SSIM, and the pictures that show
// a difference: |a - b| x scale and a heat map with its colour scale.
//
// Errors are per channel, in [0, 1] (8-bit values / 255). The channels compared are R, G, B, and
// A when either image has a pixel that is not opaque (idiff compares the channels the files
// have; rigmap writes opaque frames as RGB). The figures are ImageBufAlgo::compare's, the
// function idiff calls (mean and RMS over pixels and channels, PSNR = 20 log10(1 / RMS), the
// max error and the first pixel that has it, the counts of pixels over -fail and -warn), computed
// in one integer pass over the 8-bit values (tests check them against idiff's output). The verdict
// is idiff's (OpenImageIO 2.4, Debian 12):
//   nfail = pixels with some channel error > fail, nwarn = pixels with some channel error > warn;
//   nfail <= allow_failures                            -> pass (idiff looks no further);
//   nfail > fail_percent % of the pixels, or max error > hard_fail -> fail;
//   nwarn > warn_percent % of the pixels, or max error > hard_warn -> warn;
//   otherwise pass.
// So with the default allow_failures = 0 a frame with no pixel over `fail` passes even when
// pixels are over `warn`: a warning means "some pixels fail, but fewer than fail_percent".

#include <cstdint>
#include <limits>
#include <string>

#include "render/image.h"

namespace render {

// idiff's thresholds, with idiff's defaults (-fail 1e-6 -warn 1e-6: any difference fails).
struct DiffThresholds {
  double fail = 1e-6;         // -fail: per-channel error a pixel may have before it fails
  double fail_percent = 0.0;  // -failpercent: share of pixels (percent) allowed to fail
  double hard_fail = std::numeric_limits<double>::infinity();  // -hardfail: no pixel above
  int allow_failures = 0;     // -allowfailures: this many failing pixels always pass
  double warn = 1e-6;         // -warn
  double warn_percent = 0.0;  // -warnpercent
  double hard_warn = std::numeric_limits<double>::infinity();  // -hardwarn
};

enum class Verdict { pass = 0, warn = 1, fail = 2 };
const char* verdict_name(Verdict v);  // "pass", "warn", "fail"

struct ImageDiffStats {
  int width = 0, height = 0;   // of the expected image
  int channels = 3;            // channels compared (3, or 4 with alpha)
  bool size_mismatch = false;  // the images differ in size: a failed frame, no figures
  double mean_error = 0.0;     // mean absolute error over pixels and channels
  double rms_error = 0.0;      // root mean square error
  double psnr = std::numeric_limits<double>::infinity();  // 20 log10(1 / rms); inf when equal
  double max_error = 0.0;                                 // largest channel error
  int max_x = 0, max_y = 0;                               // its pixel (the first in scan order)
  int max_channel = 0;                                    // and channel (0 R, 1 G, 2 B, 3 A)
  int64_t fail_pixels = 0;                                // pixels over thresholds.fail
  int64_t warn_pixels = 0;                                // pixels over thresholds.warn
  double fail_share = 0.0;                                // fail_pixels / pixels, in [0, 1]
  double ssim = 1.0;                                      // see ssim()
  Verdict verdict = Verdict::pass;
  std::string reason;  // why it is not a pass ("" for a pass)
};

// Compares `actual` with `expected`. Images of different sizes give size_mismatch, verdict fail
// and the reason; nothing throws for a difference. Single-threaded (callers run frames in
// parallel); the result does not depend on the machine.
ImageDiffStats compare_images(const Image& expected, const Image& actual,
                              const DiffThresholds& thresholds);

// idiff's decision from the counts of a comparison (see the top of this file), with the reason.
Verdict decide_verdict(const ImageDiffStats& stats, const DiffThresholds& thresholds,
                       std::string* reason = nullptr);

// Mean structural similarity of the R, G and B channels (the mean of the three), each over 8 x 8
// windows placed every 4 pixels with uniform weights, C1 = (0.01 x 255)^2, C2 = (0.03 x 255)^2:
// the windows of FFmpeg's and x264's SSIM. 1 for equal images; images under 8 pixels a side
// compare as 1 when equal, else 0. Same-size images only.
double ssim(const Image& a, const Image& b);

// |a - b| x scale per channel (alpha 255): idiff's `-abs -scale`. Same-size images only.
Image abs_diff_image(const Image& a, const Image& b, double scale);

// The largest channel error of each pixel mapped through a perceptual colour map (black-purple-
// orange-yellow, "inferno"-like) from 0 to `max_value` (larger errors saturate). Same-size only.
Image heat_map_image(const Image& a, const Image& b, double max_value);

// A horizontal colour bar for heat_map_image(max_value) with ticks and labels (0 .. max_value,
// in 8-bit steps and as a fraction), width x height pixels. Throws when the font is missing.
Image heat_scale_image(double max_value, int width, int height);

}  // namespace render
