#include "render/golden.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/image_io.h"
#include "rigmap/atomic_file.h"

namespace render {

namespace fs = std::filesystem;

bool golden_update_requested() {
  const char* v = std::getenv("RIGMAP_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

namespace {

OIIO::ImageBuf wrap_rgb(const Image& image) {
  // View the RGB channels of an RGBA image (alpha is always opaque in renders).
  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf rgba(spec, const_cast<uint8_t*>(image.pixels.data()));
  OIIO::ImageBuf rgb;
  OIIO::ImageBufAlgo::channels(rgb, rgba, 3, {});
  return rgb;
}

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
    const OIIO::ImageBuf a = wrap_rgb(actual), b = wrap_rgb(expected);
    const float threshold = result.exact_tier ? 0.0f : options.fail_threshold;
    const auto cmp = OIIO::ImageBufAlgo::compare(a, b, threshold, threshold);
    result.max_error = cmp.maxerror;
    result.max_x = cmp.maxx;
    result.max_y = cmp.maxy;
    result.fail_share =
        static_cast<double>(cmp.nfail) / (static_cast<double>(actual.width) * actual.height);
    passed =
        (result.exact_tier ? cmp.nfail == 0 : result.fail_share * 100.0 <= options.fail_percent);
    msg << (result.exact_tier
                ? "exact tier (renderer '" + recorded + "')"
                : "loose tier (golden from '" + recorded + "', this is '" + options.renderer + "')")
        << ", max error " << result.max_error << " at (" << result.max_x << ", " << result.max_y
        << "), " << result.fail_share * 100.0 << "% of pixels over " << threshold;
  }
  result.passed = passed;
  if (!passed) {
    fs::create_directories(options.output_dir);
    const std::string base = (fs::path(options.output_dir) / name).string();
    write_image(actual, base + ".actual.png");
    write_image(expected, base + ".expected.png");
    if (expected.width == actual.width && expected.height == actual.height) {
      Image diff(actual.width, actual.height);
      for (size_t i = 0; i < diff.pixels.size(); ++i) {
        const int d = std::abs(int{actual.pixels[i]} - int{expected.pixels[i]}) * 16;
        diff.pixels[i] = (i % 4 == 3) ? 255 : static_cast<uint8_t>(std::min(d, 255));
      }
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
