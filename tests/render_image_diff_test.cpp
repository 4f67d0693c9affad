// Image comparison: idiff's figures and verdicts (checked against the idiff binary on the same
// files), SSIM against FFmpeg's ssim filter, sizes, unreadable files, clips of frames, blessing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_util.h"
#include "render/clip_diff.h"
#include "render/image_diff.h"
#include "render/image_io.h"
#include "rig/error.h"

namespace fs = std::filesystem;
using render::Image;
using render::Verdict;

namespace {

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "render" / "image_diff" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A smooth picture with some texture (so SSIM windows see variance).
Image picture(int w, int h, int seed = 0) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<uint8_t>((x * 255) / std::max(1, w - 1));
      p[1] = static_cast<uint8_t>((y * 255) / std::max(1, h - 1));
      p[2] = static_cast<uint8_t>(((x / 4 + y / 4 + seed) % 2) * 120 + 60);
    }
  }
  return im;
}

using Shell = cli_test::RunResult;
using cli_test::shell;

bool have(const std::string& tool) { return shell("command -v " + tool).status == 0; }

double field(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos) return NAN;
  return std::stod(text.substr(at + key.size()));
}

}  // namespace

TEST(ImageDiff, IdenticalImagesPass) {
  const Image a = picture(64, 48);
  const render::ImageDiffStats s = render::compare_images(a, a, {});
  EXPECT_EQ(s.verdict, Verdict::pass);
  EXPECT_EQ(s.mean_error, 0.0);
  EXPECT_EQ(s.rms_error, 0.0);
  EXPECT_EQ(s.max_error, 0.0);
  EXPECT_EQ(s.fail_pixels, 0);
  EXPECT_TRUE(std::isinf(s.psnr));
  EXPECT_DOUBLE_EQ(s.ssim, 1.0);
  EXPECT_TRUE(s.reason.empty());
}

// The same one-pixel changes judged by rigmap and by idiff (OpenImageIO's tool) under the same
// thresholds: the same verdict and the same figures.
TEST(ImageDiff, OnePixelChangeIsJudgedAsIdiffJudgesIt) {
  if (!have("idiff")) {
    GTEST_SKIP() << "idiff is not installed (Debian openimageio-tools; `make deps` installs it)";
  }
  const fs::path dir = out_dir("idiff");
  const Image a = picture(64, 64);
  render::write_image(a, (dir / "a.png").string());
  struct Case {
    int delta;  // added to the red channel of pixel (10, 20), in 8-bit levels
    render::DiffThresholds t;
    const char* args;
  };
  auto th = [](double fail, double failpercent, double hardfail, int allow, double warn,
               double warnpercent) {
    render::DiffThresholds t;
    t.fail = fail;
    t.fail_percent = failpercent;
    t.hard_fail = hardfail;
    t.allow_failures = allow;
    t.warn = warn;
    t.warn_percent = warnpercent;
    return t;
  };
  const double inf = INFINITY;
  const Case cases[] = {
      {1, th(1e-6, 0, inf, 0, 1e-6, 0), ""},
      {5, th(0.05, 0, inf, 0, 1e-6, 0), "-fail 0.05"},
      {20, th(0.05, 0, inf, 0, 1e-6, 0), "-fail 0.05"},
      {20, th(0.01, 0.1, inf, 0, 1e-6, 0), "-fail 0.01 -failpercent 0.1"},
      {20, th(0.01, 0.01, inf, 0, 1e-6, 0), "-fail 0.01 -failpercent 0.01"},
      {20, th(0.01, 1, 0.05, 0, 1e-6, 0), "-fail 0.01 -failpercent 1 -hardfail 0.05"},
      {20, th(0.01, 1, 0.1, 0, 1e-6, 0), "-fail 0.01 -failpercent 1 -hardfail 0.1"},
      {20, th(0.01, 0, inf, 1, 1e-6, 0), "-fail 0.01 -allowfailures 1"},
      {5, th(0.1, 0, inf, 0, 0.001, 0), "-fail 0.1 -warn 0.001"},
      {20, th(0.01, 0.1, inf, 0, 0.01, 0.1),
       "-fail 0.01 -failpercent 0.1 -warn 0.01 -warnpercent 0.1"},
  };
  int seen[3] = {0, 0, 0};
  for (const Case& c : cases) {
    Image b = a;
    b.pixel(10, 20)[0] = static_cast<uint8_t>(b.pixel(10, 20)[0] + c.delta);
    const std::string bp = (dir / ("b" + std::to_string(c.delta) + ".png")).string();
    render::write_image(b, bp);
    const render::ImageDiffStats s = render::compare_images(a, b, c.t);
    const Shell r =
        shell("idiff -v " + std::string(c.args) + " " + (dir / "a.png").string() + " " + bp);
    ASSERT_GE(r.status, 0) << r.output;
    ASSERT_LE(r.status, 2) << "idiff: " << r.output;
    EXPECT_EQ(static_cast<int>(s.verdict), r.status)
        << "delta " << c.delta << " with '" << c.args << "': rigmap says "
        << render::verdict_name(s.verdict) << " (" << s.reason << "), idiff:\n"
        << r.output;
    ++seen[r.status];
    EXPECT_NEAR(s.mean_error, field(r.output, "Mean error = "), 1e-6) << r.output;
    EXPECT_NEAR(s.rms_error, field(r.output, "RMS error = "), 1e-6) << r.output;
    EXPECT_NEAR(s.max_error, field(r.output, "Max error  = "), 1e-6) << r.output;
    EXPECT_NE(
        r.output.find("@ (" + std::to_string(s.max_x) + ", " + std::to_string(s.max_y) + ", R)"),
        std::string::npos)
        << r.output;
    EXPECT_EQ(s.max_x, 10);
    EXPECT_EQ(s.max_y, 20);
  }
  EXPECT_GT(seen[0], 0) << "some case passes";
  EXPECT_GT(seen[1], 0) << "some case warns";
  EXPECT_GT(seen[2], 0) << "some case fails";
}

TEST(ImageDiff, SsimAgreesWithFfmpeg) {
  if (!have("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed (`make deps` installs it)";
  const fs::path dir = out_dir("ssim");
  const Image a = picture(96, 64, 0);
  Image b = picture(96, 64, 1);  // the checker pattern shifted
  for (int y = 0; y < 64; ++y) b.pixel(y, y)[1] = 0;
  render::write_image(a, (dir / "a.png").string());
  render::write_image(b, (dir / "b.png").string());
  const Shell r = shell("ffmpeg -nostdin -hide_banner -i " + (dir / "a.png").string() + " -i " +
                        (dir / "b.png").string() +
                        " -lavfi '[0]format=gbrp[x];[1]format=gbrp[y];[x][y]ssim' -f null -");
  const double theirs = field(r.output, "All:");
  ASSERT_TRUE(std::isfinite(theirs)) << r.output;
  const double ours = render::ssim(a, b);
  EXPECT_LT(ours, 0.99);
  EXPECT_NEAR(ours, theirs, 0.005) << r.output;
  EXPECT_DOUBLE_EQ(render::ssim(a, a), 1.0);
}

TEST(ImageDiff, DifferentSizesAreAFailedFrameWithTheReason) {
  const render::ImageDiffStats s = render::compare_images(picture(64, 48), picture(48, 64), {});
  EXPECT_TRUE(s.size_mismatch);
  EXPECT_EQ(s.verdict, Verdict::fail);
  EXPECT_NE(s.reason.find("48x64"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("64x48"), std::string::npos) << s.reason;
}

TEST(ImageDiff, TruncatedPngIsBadInputNamingTheFile) {
  const fs::path dir = out_dir("truncated");
  const std::string p = (dir / "frame_00001.png").string();
  render::write_image(picture(64, 64), p, {});
  fs::resize_file(p, fs::file_size(p) / 2);
  try {
    render::read_image(p);
    FAIL() << "a truncated PNG was read";
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(ImageDiff, DiffAndHeatImages) {
  Image a = picture(32, 32), b = a;
  b.pixel(3, 4)[2] = static_cast<uint8_t>(b.pixel(3, 4)[2] + 10);
  const Image d = render::abs_diff_image(a, b, 16);
  EXPECT_EQ(d.pixel(3, 4)[2], 160);
  EXPECT_EQ(d.pixel(3, 4)[0], 0);
  EXPECT_EQ(d.pixel(0, 0)[2], 0);
  const Image h = render::heat_map_image(a, b, 10 / 255.0);
  const uint8_t* hot = h.pixel(3, 4);
  const uint8_t* cold = h.pixel(0, 0);
  EXPECT_GT(hot[0] + hot[1] + hot[2], 600) << "the largest error is the brightest colour";
  EXPECT_LT(cold[0] + cold[1] + cold[2], 20) << "no error is black";
  const Image scale = render::heat_scale_image(10 / 255.0, 400, 48);
  EXPECT_EQ(scale.width, 400);
}

namespace {

void write_frames(const fs::path& dir, int count, int changed = -1) {
  fs::create_directories(dir);
  for (int i = 0; i < count; ++i) {
    Image im = picture(48, 32, i);
    if (i == changed) render::fill_rect(im, 5, 5, 4, 4, {1.0f, 0.0f, 0.0f});
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", i);
    render::write_image(im, (dir / name).string());
  }
}

}  // namespace

TEST(ClipDiff, PairsFramesByNumberAndListsMissingAndExtra) {
  const fs::path dir = out_dir("clip");
  write_frames(dir / "e", 6);
  write_frames(dir / "a", 6, 2);
  fs::remove(dir / "a" / "frame_00004.png");
  fs::copy_file(dir / "e" / "frame_00001.png", dir / "a" / "frame_00009.png");
  const render::FrameSet e = render::open_frame_set((dir / "e").string());
  const render::FrameSet a = render::open_frame_set((dir / "a" / "frame_%05d.png").string());
  EXPECT_EQ(a.kind, render::FrameSet::Kind::pattern);
  render::ClipDiffOptions o;
  o.threads = 1;
  const render::ClipDiff one = render::diff_clips(e, a, o);
  ASSERT_EQ(one.frames.size(), 7u);
  EXPECT_EQ(one.compared, 5);
  EXPECT_EQ(one.failed, 1);
  EXPECT_EQ(one.missing, 1);
  EXPECT_EQ(one.extra, 1);
  EXPECT_EQ(one.verdict, Verdict::fail);
  EXPECT_EQ(one.frames[2].verdict, Verdict::fail);
  EXPECT_EQ(one.frames[4].status, render::FrameStatus::missing);
  EXPECT_EQ(one.frames[4].verdict, Verdict::warn);
  EXPECT_EQ(one.frames[6].frame, 9);
  EXPECT_EQ(one.frames[6].status, render::FrameStatus::extra);
  // The same figures with any thread count.
  o.threads = 3;
  const render::ClipDiff three = render::diff_clips(e, a, o);
  for (size_t i = 0; i < one.frames.size(); ++i) {
    EXPECT_EQ(one.frames[i].stats.rms_error, three.frames[i].stats.rms_error);
    EXPECT_EQ(one.frames[i].stats.ssim, three.frames[i].stats.ssim);
    EXPECT_EQ(one.frames[i].verdict, three.frames[i].verdict);
  }
  o.fail_missing = true;
  EXPECT_EQ(render::diff_clips(e, e, o).verdict, Verdict::pass);
  const render::ClipDiff strict = render::diff_clips(e, a, o);
  EXPECT_EQ(strict.frames[4].verdict, Verdict::fail);
}

TEST(ClipDiff, AnUnreadableFrameIsBadInputNamingIt) {
  const fs::path dir = out_dir("unreadable");
  write_frames(dir / "e", 3);
  write_frames(dir / "a", 3);
  const fs::path bad = dir / "a" / "frame_00001.png";
  fs::resize_file(bad, 100);
  try {
    render::diff_clips(render::open_frame_set((dir / "e").string()),
                       render::open_frame_set((dir / "a").string()), {});
    FAIL() << "a truncated frame was compared";
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

TEST(ClipDiff, BlessReplacesTheReferenceFolderWhole) {
  const fs::path dir = out_dir("bless");
  write_frames(dir / "ref", 5);
  std::ofstream(dir / "ref" / "README.txt") << "kept\n";
  write_frames(dir / "new", 3, 1);
  render::bless_frames(render::open_frame_set((dir / "new").string()), (dir / "ref").string());
  const render::FrameSet ref = render::open_frame_set((dir / "ref").string());
  EXPECT_EQ(ref.numbers(), (std::vector<int64_t>{0, 1, 2}));
  EXPECT_TRUE(fs::exists(dir / "ref" / "README.txt")) << "other files of the folder are kept";
  EXPECT_EQ(render::diff_clips(ref, render::open_frame_set((dir / "new").string()), {}).verdict,
            Verdict::pass);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().filename().string()[0], '.') << "left behind: " << e.path();
  }
  // A reference that does not exist yet is created.
  render::bless_frames(render::open_frame_set((dir / "new").string()), (dir / "fresh").string());
  EXPECT_EQ(render::open_frame_set((dir / "fresh").string()).numbers().size(), 3u);
}
