// `rigmap diff` through the executable: exit codes, the report folder, JUnit, blessing, tracks,
// videos, a job's check, and report.html opened in headless Chromium.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "cli_test_util.h"
#include "render/image.h"
#include "render/image_io.h"

namespace fs = std::filesystem;
using cli_test::rigmap;
using cli_test::shell;
using cli_test::slurp;
using nlohmann::json;

namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

render::Image picture(int w, int h, int seed) {
  render::Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<uint8_t>((x * 255) / (w - 1));
      p[1] = static_cast<uint8_t>((y * 255) / (h - 1));
      p[2] = static_cast<uint8_t>((x + y + 3 * seed) % 256);
    }
  }
  return im;
}

std::string frame_name(int i) {
  char b[32];
  std::snprintf(b, sizeof b, "frame_%05d.png", i);
  return b;
}

// `count` frames; frame `changed[k]` gets a red square of side `sides[k]`.
void write_frames(const fs::path& dir, int n, const std::vector<int>& changed = {},
                  const std::vector<int>& sides = {}, int w = 64, int h = 48) {
  fs::create_directories(dir);
  for (int i = 0; i < n; ++i) {
    render::Image im = picture(w, h, i);
    for (size_t k = 0; k < changed.size(); ++k) {
      if (changed[k] == i) render::fill_rect(im, 8, 8, sides[k], sides[k], {1.0f, 0.0f, 0.0f});
    }
    render::write_image(im, (dir / frame_name(i)).string());
  }
}

}  // namespace

class DiffCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "diff" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string p(const std::string& rel) const { return (dir_ / rel).string(); }
  fs::path dir_;
};

TEST_F(DiffCommand, IdenticalFramesPass) {
  write_frames(dir_ / "e", 5);
  write_frames(dir_ / "a", 5);
  const auto r = rigmap("diff " + p("e") + " " + p("a") + " -o " + p("report"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("pass: 5 frames, 5 compared (5 passed"), std::string::npos) << r.output;
  const json j = json::parse(slurp(dir_ / "report" / "report.json"));
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_EQ(j["failedItems"].size(), 0u);
  EXPECT_EQ(j["passedItems"].size(), 5u);
  EXPECT_FALSE(fs::exists(dir_ / "report" / "failing.mp4"));
}

TEST_F(DiffCommand, AChangedFrameIsExit4WithTheReportAndJunit) {
  write_frames(dir_ / "e", 6);
  write_frames(dir_ / "a", 6, {2, 4}, {3, 6});
  const auto r =
      rigmap("diff " + p("e") + " " + p("a") + " -o " + p("report") + " --junit " + p("junit.xml"));
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("frame 4: fail"), std::string::npos) << r.output;
  const json j = json::parse(slurp(dir_ / "report" / "report.json"));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["worst_frame"], 4) << "the larger square is the worse frame";
  EXPECT_EQ(j["failedItems"], json({"frame_00002.png", "frame_00004.png"}));
  const json& f4 = j["frames"][4];
  EXPECT_EQ(f4["fail_pixels"], 36);
  EXPECT_EQ(f4["max_pixel"], json({8, 8}));
  EXPECT_LT(f4["ssim"].get<double>(), 1.0);
  for (const char* d : {"expected", "actual", "diff", "heat"}) {
    EXPECT_TRUE(fs::exists(dir_ / "report" / d / "frame_00004.png")) << d;
  }
  EXPECT_TRUE(fs::exists(dir_ / "report" / "failing.mp4"));
  const auto probe = shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width -of csv=p=0 " +
      p("report/failing.mp4"));
  EXPECT_NE(probe.output.find("192,2"), std::string::npos)
      << "3 panels of 64, 2 failing frames: " << probe.output;
  const std::string x = slurp(dir_ / "junit.xml");
  EXPECT_NE(x.find("tests=\"6\" failures=\"2\""), std::string::npos) << x;
  EXPECT_EQ(count(x, "<testcase "), 6u);
  EXPECT_EQ(count(x, "<failure "), 2u);
  EXPECT_NE(x.find("name=\"frame 00004\""), std::string::npos) << x;
  EXPECT_NE(x.find("36 pixels"), std::string::npos) << "the figures are in the failure: " << x;
}

TEST_F(DiffCommand, WarningsAndLooseThresholdsExitZero) {
  write_frames(dir_ / "e", 3);
  write_frames(dir_ / "a", 3, {1}, {2});
  // 4 failing pixels of 3072 (0.13%) are within -failpercent 1 but over -warnpercent 0: warn.
  auto r = rigmap("diff " + p("e") + " " + p("a") + " --fail 0.01 --failpercent 1");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("warn: 3 frames"), std::string::npos) << r.output;
  r = rigmap("diff " + p("e") + " " + p("a") + " --fail 0.01 --failpercent 0.1");
  EXPECT_EQ(r.status, 4) << r.output;
  r = rigmap("diff " + p("e") + " " + p("a") + " --fail 0.01 --failpercent 1 --hardfail 0.5");
  EXPECT_EQ(r.status, 4) << "the red square is more than 0.5 off: " << r.output;
}

TEST_F(DiffCommand, MissingFramesWarnUnlessFailMissing) {
  write_frames(dir_ / "e", 4);
  write_frames(dir_ / "a", 4);
  fs::remove(dir_ / "a" / "frame_00003.png");
  auto r = rigmap("diff " + p("e") + " " + p("a") + " --junit " + p("j.xml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 missing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame 3: warn: missing"), std::string::npos) << r.output;
  EXPECT_NE(slurp(dir_ / "j.xml").find("<skipped message=\"missing"), std::string::npos);
  r = rigmap("diff " + p("e") + " " + p("a") + " --fail-missing");
  EXPECT_EQ(r.status, 4) << r.output;
}

TEST_F(DiffCommand, DifferentSizesFailNamingTheSizes) {
  write_frames(dir_ / "e", 2);
  write_frames(dir_ / "a", 2, {}, {}, 48, 48);
  const auto r = rigmap("diff " + p("e") + " " + p("a") + " -o " + p("report"));
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("size 48x48 differs from the expected 64x48"), std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "report" / "report.html"));
}

TEST_F(DiffCommand, UnreadableImageIsExit2NamingTheFile) {
  write_frames(dir_ / "e", 3);
  write_frames(dir_ / "a", 3);
  const fs::path bad = dir_ / "a" / "frame_00001.png";
  fs::resize_file(bad, fs::file_size(bad) / 2);
  const auto r = rigmap("diff " + p("e") + " " + p("a"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string()), std::string::npos) << r.output;
  EXPECT_EQ(rigmap("diff " + p("nothing") + " " + p("a")).status, 2);
}

TEST_F(DiffCommand, UpdateBlessesActualThenItPasses) {
  write_frames(dir_ / "e", 4);
  write_frames(dir_ / "a", 3, {1}, {5});
  auto r = rigmap("diff " + p("e") + " " + p("a") + " --update");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("blessed"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "e" / "frame_00003.png")) << "the reference is ACTUAL's frames";
  EXPECT_EQ(slurp(dir_ / "e" / "frame_00001.png"), slurp(dir_ / "a" / "frame_00001.png"));
  r = rigmap("diff " + p("e") + " " + p("a") + " --fail-missing");
  EXPECT_EQ(r.status, 0) << r.output;
  // A first run makes the reference.
  r = rigmap("diff " + p("new_ref") + " " + p("a") + " --update");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(rigmap("diff " + p("new_ref") + " " + p("a") + " --fail-missing").status, 0);
}

TEST_F(DiffCommand, TracksCompareWithATolerance) {
  std::ofstream(p("e.csv")) << "frame,jawOpen,smile\n0,0.1,0.2\n1,0.2,0.3\n2,0.3,0.4\n3,0.4,0.5\n";
  std::ofstream(p("a.csv"))
      << "frame,jawOpen,smile\n0,0.1,0.2\n1,0.2,0.3\n2,0.3,0.4005\n3,0.4,0.6\n";
  auto r = rigmap("diff " + p("e.csv") + " " + p("e.csv"));
  EXPECT_EQ(r.status, 0) << r.output;
  r = rigmap("diff " + p("e.csv") + " " + p("a.csv") + " --junit " + p("j.xml"));
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("first at frame 2 (smile)"), std::string::npos) << r.output;
  EXPECT_NE(slurp(dir_ / "j.xml").find("smile: max |diff| 0.1 at frame 3"), std::string::npos)
      << slurp(dir_ / "j.xml");
  r = rigmap("diff " + p("e.csv") + " " + p("a.csv") + " --tolerance 0.2");
  EXPECT_EQ(r.status, 0) << r.output;
  std::ofstream(p("b.csv")) << "frame,jawOpen\n0,0.1\n1,0.2\n2,0.3\n3,0.4\n";
  r = rigmap("diff " + p("e.csv") + " " + p("b.csv"));
  EXPECT_EQ(r.status, 4) << "a channel is missing: " << r.output;
}

TEST_F(DiffCommand, VideosCompareFrameByFrame) {
  if (shell("command -v ffmpeg").status != 0) GTEST_SKIP() << "ffmpeg is not installed";
  write_frames(dir_ / "e", 5);
  write_frames(dir_ / "a", 5, {3}, {12});
  for (const char* s : {"e", "a"}) {
    const auto r = shell("ffmpeg -nostdin -v error -framerate 10 -i " + p(s) +
                         "/frame_%05d.png -c:v libx264 -crf 0 -pix_fmt yuv444p " + p(s) + ".mp4");
    ASSERT_EQ(r.status, 0) << r.output;
  }
  auto r = rigmap("diff " + p("e.mp4") + " " + p("e.mp4"));
  EXPECT_EQ(r.status, 0) << r.output;
  // The video against its own PNG frames: close, not equal (YUV rounding).
  r = rigmap("diff " + p("e") + " " + p("e.mp4") + " --fail 0.05");
  EXPECT_EQ(r.status, 0) << r.output;
  r = rigmap("diff " + p("e.mp4") + " " + p("a.mp4") + " --fail 0.05 -o " + p("report"));
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_EQ(json::parse(slurp(dir_ / "report" / "report.json"))["worst_frame"], 3);
}

// The report in a real browser: Debian's chromium, headless, with no network. The page checks
// itself when its address ends in #selftest (its scripts ran, every image loaded, the first row
// is the worst frame, the toggle swaps actual and expected) and writes what it found into the
// DOM; the test reads the DOM and checks the first row against report.json on its own.
TEST_F(DiffCommand, ReportOpensInHeadlessChromium) {
  std::string chromium;
  for (const char* c : {"chromium", "chromium-browser"}) {
    if (shell(std::string("command -v ") + c).status == 0) chromium = c;
  }
  if (chromium.empty()) {
    GTEST_SKIP() << "chromium is not installed (Debian chromium; `make deps` installs it)";
  }
  write_frames(dir_ / "e", 8);
  write_frames(dir_ / "a", 8, {1, 5, 6}, {3, 10, 4});
  fs::remove(dir_ / "a" / "frame_00007.png");
  const auto r = rigmap("diff " + p("e") + " " + p("a") + " -o " + p("report"));
  ASSERT_EQ(r.status, 4) << r.output;
  const std::string flags =
      " --headless=new --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --user-data-dir=";
  const std::string url = "file://" + fs::absolute(dir_ / "report" / "report.html").string();
  const auto dom = shell("timeout 120 " + chromium + flags + p("profile-dom") + " --dump-dom '" +
                         url + "#selftest' 2>/dev/null");
  ASSERT_EQ(dom.status, 0) << dom.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      dom.output, m, std::regex("<pre id=\"selftest\" data-result=\"(\\w+)\">([^<]*)</pre>")))
      << "the page's script did not run: " << dom.output.substr(0, 2000);
  const json self = json::parse(m[2].str());
  EXPECT_EQ(m[1].str(), "ok") << self.dump();
  EXPECT_EQ(self["scripts"], true);
  EXPECT_EQ(self["broken"].size(), 0u) << self.dump();
  EXPECT_EQ(self["toggle"], "swaps") << self.dump();
  EXPECT_EQ(self["rows"], 8) << "7 compared frames and the missing one";
  const std::string html = slurp(dir_ / "report" / "report.html");
  EXPECT_EQ(self["images"].get<size_t>(), count(html, "<img ")) << "every image was counted";
  EXPECT_EQ(html.find("http"), std::string::npos) << "nothing from the network";
  // The worst frame by report.json's own figures: the failing frame with the largest RMS error.
  const json j = json::parse(slurp(dir_ / "report" / "report.json"));
  int64_t worst = -1;
  double worst_rms = -1;
  for (const json& f : j["frames"]) {
    if (f["verdict"] == "fail" && f["rms_error"].get<double>() > worst_rms) {
      worst_rms = f["rms_error"].get<double>();
      worst = f["frame"].get<int64_t>();
    }
  }
  EXPECT_EQ(worst, 5);
  EXPECT_EQ(self["first_frame"], worst);
  ASSERT_TRUE(std::regex_search(dom.output, m,
                                std::regex("<tbody>\\s*<tr class=\"\\w+\" data-frame=\"(\\d+)\"")))
      << "no rows in the DOM";
  EXPECT_EQ(std::stoll(m[1].str()), worst) << "the first row of the DOM";
  // A screenshot stays in the test output for people to look at.
  const std::string shot = p("report_screenshot.png");
  const auto s =
      shell("timeout 120 " + chromium + flags + p("profile-shot") + " --screenshot=" + shot +
            " --window-size=1300,1600 '" + url + "' 2>/dev/null");
  ASSERT_EQ(s.status, 0) << s.output;
  const render::Image png = render::read_image(shot);
  EXPECT_EQ(png.width, 1300);
  EXPECT_EQ(png.height, 1600);
}

// A job's "check": `rigmap run` renders, compares with the reference and exits with the diff's
// code.
TEST_F(DiffCommand, JobCheckComparesTheRunWithItsReference) {
  json job = {{"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
              {"character", "builtin:character"},
              {"examples", {{"suggest", 4}, {"artist", "builtin:artist"}}},
              {"methods", {"rls-none-linear"}},
              {"outputs", {{"video", ""}, {"sheet", ""}}},
              {"render", {{"size", {32, 32}}, {"frames", "0-5"}}}};
  std::ofstream(p("ref.json")) << job.dump(2);
  auto r = rigmap("run " + p("ref.json") + " -o " + p("ref") + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  job["check"] = {{"expected", "ref"}, {"fail", 0.01}, {"junit", "junit.xml"}};
  std::ofstream(p("job.json")) << job.dump(2);
  r = rigmap("run " + p("job.json") + " -o " + p("out"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("pass: 6 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 tracks, 0 failed"), std::string::npos)
      << "tracks compared: " << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "diff" / "report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "junit.xml"));
  // A reference made by --update from a run has the run's shape: frames, tracks, manifest.
  r = rigmap("diff " + p("blessed") + " " + p("out") + " --update");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "blessed" / "manifest.json"));
  EXPECT_TRUE(fs::exists(dir_ / "blessed" / "tracks" / "rls-none-linear.csv"));
  r = rigmap("diff " + p("blessed") + " " + p("out") + " --fail-missing");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("6 frames, 6 compared"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 tracks, 0 failed"), std::string::npos) << r.output;
  // The reference changes (as if the rig had): the run fails with exit 4.
  render::Image im = render::read_image(p("ref/frames/frame_00003.png"));
  render::fill_rect(im, 0, 0, 10, 10, {1.0f, 0.0f, 1.0f});
  render::write_image(im, p("ref/frames/frame_00003.png"));
  r = rigmap("run " + p("job.json") + " -o " + p("out2"));
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("frame 3: fail"), std::string::npos) << r.output;
  // A check naming a reference that does not exist is refused before any work.
  job["check"]["expected"] = "no-such-ref";
  std::ofstream(p("bad.json")) << job.dump(2);
  r = rigmap("run " + p("bad.json") + " -o " + p("out3"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("check.expected"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out3" / "frames"));
}
