#pragma once
// Golden-image comparison, in the manner of OpenImageIO's testsuite and Blender's render tests.
//
// golden/NAME.png is an 8-bit reference; golden/NAME.json records the renderer string
// (GL_RENDERER | GL_VERSION) that made it, its size and what made it. Two tiers:
//   the same renderer string  -> exact: any differing pixel fails;
//   another renderer          -> loose (Blender's): fail when more than `fail_percent` % of the
//                                pixels differ by more than `fail_threshold` in some channel.
// With update on (RIGMAP_UPDATE_GOLDEN=1), only failing or missing goldens are rewritten; a
// missing golden fails otherwise. On failure, NAME.actual.png, NAME.expected.png and
// NAME.diff.png (|a - b| x 16) are written to `output_dir`.

#include <string>

#include "render/image.h"

namespace render {

struct GoldenOptions {
  std::string golden_dir;         // where NAME.png / NAME.json live
  std::string output_dir;         // where failures write actual / expected / diff
  std::string renderer;           // the renderer string of `actual`
  std::string made_by;            // recorded on update: the test and inputs that made it
  bool update = false;            // rewrite failing or missing goldens
  float fail_threshold = 0.016f;  // loose tier, per channel, in [0, 1]
  double fail_percent = 1.0;      // loose tier, share of pixels in percent
};

// update defaults to whether RIGMAP_UPDATE_GOLDEN is set to a value other than 0.
bool golden_update_requested();

struct GoldenResult {
  bool passed = false;
  bool updated = false;      // the golden was (re)written
  bool exact_tier = false;   // compared with the exact tier
  double max_error = 0.0;    // largest channel difference, in [0, 1]
  int max_x = 0, max_y = 0;  // where it is
  double fail_share = 0.0;   // share of pixels over the threshold, in [0, 1]
  std::string message;       // what happened, for the test log
};

GoldenResult check_golden(const Image& actual, const std::string& name,
                          const GoldenOptions& options);

}  // namespace render
