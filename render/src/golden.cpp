#include "render/golden.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "render/image_diff.h"
#include "render/image_io.h"

namespace render {

namespace fs = std::filesystem;

bool golden_update_requested() {
  const char* v = std::getenv("RIGMAP_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

namespace {

void write_golden(const Image& actual, const std::string& png, const std::string& meta,
                  const GoldenOptions& options) {
  fs::create_directories(fs::path(png).parent_path());
  ImageWriteOptions w;
  w.png_compression = 9;
  write_image(actual, png, w);
  nlohmann::json j;
  j["renderer"] = options.renderer;
  j["width"] = actual.width;
  j["height"] = actual.height;
  j["made_by"] = options.made_by;
  rigmap::write_file_atomically(meta, [&](std::ostream& f) { f << j.dump(2) << "\n"; });
}

}  // namespace

GoldenResult check_golden(const Image& actual, const std::string& name,
                          const GoldenOptions& options) {
  GoldenResult result;
  const std::string png = (fs::path(options.golden_dir) / (name + ".png")).string();
  const std::string meta = (fs::path(options.golden_dir) / (name + ".json")).string();
  if (!fs::exists(png)) {
    if (options.update) {
      write_golden(actual, png, meta, options);
      result.passed = result.updated = true;
      result.message = "created golden " + png;
    } else {
      result.message = "missing golden " + png + " (run with RIGMAP_UPDATE_GOLDEN=1 to create it)";
    }
    return result;
  }
  std::string recorded;
  if (std::ifstream f(meta); f) {
    try {
      recorded = nlohmann::json::parse(f).value("renderer", "");
    } catch (const std::exception&) {
      recorded.clear();
    }
  }
  const Image expected = read_image(png);
  result.exact_tier = !recorded.empty() && recorded == options.renderer;
  std::ostringstream msg;
  msg << name << ": ";
  bool passed = false;
  if (expected.width != actual.width || expected.height != actual.height) {
    msg << "size " << actual.width << "x" << actual.height << " differs from the golden's "
        << expected.width << "x" << expected.height;
    result.max_error = 1.0;
    result.fail_share = 1.0;
  } else {
    // One comparison for the project: idiff's, as `rigmap diff` makes it (render/image_diff.h).
    DiffThresholds t;
    t.fail = t.warn = result.exact_tier ? 0.0 : options.fail_threshold;
    t.fail_percent = result.exact_tier ? 0.0 : options.fail_percent;
    const ImageDiffStats cmp = compare_images(expected, actual, t);
    result.max_error = cmp.max_error;
    result.max_x = cmp.max_x;
    result.max_y = cmp.max_y;
    result.fail_share = cmp.fail_share;
    passed = cmp.verdict != Verdict::fail;
    msg << (result.exact_tier
                ? "exact tier (renderer '" + recorded + "')"
                : "loose tier (golden from '" + recorded + "', this is '" + options.renderer + "')")
        << ", max error " << result.max_error << " at (" << result.max_x << ", " << result.max_y
        << "), " << result.fail_share * 100.0 << "% of pixels over " << t.fail;
  }
  result.passed = passed;
  if (!passed) {
    fs::create_directories(options.output_dir);
    const std::string base = (fs::path(options.output_dir) / name).string();
    write_image(actual, base + ".actual.png");
    write_image(expected, base + ".expected.png");
    if (expected.width == actual.width && expected.height == actual.height) {
      const Image diff = abs_diff_image(actual, expected, 16);
      write_image(diff, base + ".diff.png");
    }
    msg << "; wrote " << base << ".{actual,expected,diff}.png";
    if (options.update) {
      write_golden(actual, png, meta, options);
      result.updated = true;
      result.passed = true;
      msg << "; golden updated";
    }
  }
  result.message = msg.str();
  return result;
}

}  // namespace render
