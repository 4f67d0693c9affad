// `rigmap compare` and `rigmap sheet` through the executable: the frames they write, their sizes,
// what each panel shows, the sources a comparison takes, and the frames a sheet picks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_golden_util.h"
#include "cli_test_util.h"
#include "render/clip.h"
#include "render/colormap.h"
#include "render/compositor.h"
#include "render/contact_sheet.h"
#include "render/image_io.h"
#include "sequence/channel_names.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;

const std::string kRig = std::string(RIGMAP_TEST_DATA) + "/rig/objset";  // parameters up, wide

class CompareSheet : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::path(RIGMAP_TEST_OUTPUT) / "compare_sheet" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name())
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Two 10-frame tracks of the OBJ rig that pose it differently at every frame.
    write_track(
        "rising.csv", [](int i) { return i / 9.0; }, [](int) { return 0.0; });
    write_track(
        "wide.csv", [](int) { return 0.0; }, [](int i) { return 1.0 - i / 9.0; });
  }
  template <typename Up, typename Wide>
  void write_track(const std::string& name, Up up, Wide wide) {
    std::ofstream out(dir_ + "/" + name);
    out << "frame,up,wide\n";
    for (int i = 0; i < 10; ++i) out << i << "," << up(i) << "," << wide(i) << "\n";
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

// Panel `i` of a composed frame, cut out as its own image.
render::Image panel_of(const render::Image& frame, const render::Compositor& layout, int i,
                       int width, int height) {
  render::Image panel(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const uint8_t* from = frame.pixel(layout.panel_x(i) + x, layout.panel_y(i) + y);
      std::copy(from, from + 4, panel.pixel(x, y));
    }
  }
  return panel;
}

// The frame numbers of the PNGs in `dir`, sorted.
std::vector<int> frame_files(const std::string& dir) {
  std::vector<int> frames;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && entry.path().extension() == ".png") {
      frames.push_back(std::stoi(name.substr(6, 5)));
    }
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

TEST_F(CompareSheet, CompareWritesOneFramePerSelectedFrameWithTheSourceBesideEachMethod) {
  const auto result =
      rigmap("compare --source " + path("rising.csv") + " --source-rig " + kRig +
             " --panel a=" + kRig + ":" + path("rising.csv") + " --panel b=" + kRig + ":" +
             path("wide.csv") + " --plot up --frames 2-7 --size 64x48 -q -o " + path("clip"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(frame_files(path("clip")), (std::vector<int>{2, 3, 4, 5, 6, 7}));

  render::CompositorOptions options;
  options.panel_width = 64;
  options.panel_height = 48;
  options.captions = {"source: objset", "a", "b"};
  render::CurveSet curves{{"up"}, {std::vector<float>(6, 0.0f)}, {}, {}};
  const render::Compositor layout(options, &curves);
  std::vector<render::Image> method_b;
  for (int frame : {2, 5, 7}) {
    const render::Image image =
        render::read_image(path("clip/frame_0000" + std::to_string(frame) + ".png"));
    ASSERT_EQ(image.width, layout.width());
    ASSERT_EQ(image.height, layout.height());
    const render::Image source = panel_of(image, layout, 0, 64, 48);
    const render::Image a = panel_of(image, layout, 1, 64, 48);
    const render::Image b = panel_of(image, layout, 2, 64, 48);
    // The source and method a show one track on one rig; method b poses it otherwise.
    EXPECT_EQ(source.pixels, a.pixels) << "frame " << frame;
    EXPECT_NE(a.pixels, b.pixels) << "frame " << frame;
    method_b.push_back(b);
  }
  EXPECT_NE(method_b[0].pixels, method_b[2].pixels);  // b moves over the clip
}

// A Live Link Face take (its 52 blendshape channels, tongueOut among them, and the head and eye
// rotations) as --source without --source-rig is shown on builtin:ict-actor, the compact ICT
// actor, which binds every channel it has a shape for and leaves tongueOut out.
TEST_F(CompareSheet, ASourceTakeIsShownOnTheIctActorByDefault) {
  const std::vector<std::string>& names = retarget::arkit_blendshape_names();
  {
    std::ofstream out(path("take.csv"));
    out << "Timecode,BlendShapeCount";
    for (const std::string& n : names) out << "," << n;
    out << ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,"
           "RightEyePitch,RightEyeRoll\n";
    for (int i = 0; i < 3; ++i) {
      out << "10:00:00:0" << i << ".000,61";
      for (const std::string& n : names)
        out << "," << (n == "JawOpen" ? 0.3 * i : n == "TongueOut" ? 1.0 : 0.0);
      out << ",0.1,0,0,0,0,0,0,0,0\n";
    }
  }
  const auto result = rigmap("compare --source " + path("take.csv") +
                             " --panel a=builtin:ict-actor:" + path("take.csv") +
                             " --size 64x64 -v -o " + path("clip"));
  ASSERT_EQ(result.status, 0) << result.output;
  // Both the source and panel a: every shape driven; -v names the columns the actor lacks.
  const std::string bound =
      "drives 51 of 51 parameters of builtin:ict-actor; channels that drive nothing: TongueOut";
  const size_t first = result.output.find(bound);
  ASSERT_NE(first, std::string::npos) << result.output;
  EXPECT_NE(result.output.find(bound, first + 1), std::string::npos) << result.output;

  render::CompositorOptions options;
  options.panel_width = options.panel_height = 64;
  options.captions = {"source: ict-actor", "a"};
  const render::Compositor layout(options, nullptr);
  std::vector<render::Image> shown;
  for (int frame : frame_files(path("clip"))) {
    const render::Image image =
        render::read_image(path("clip/frame_0000" + std::to_string(frame) + ".png"));
    ASSERT_EQ(image.width, layout.width());
    shown.push_back(panel_of(image, layout, 0, 64, 64));
    EXPECT_EQ(shown.back().pixels, panel_of(image, layout, 1, 64, 64).pixels) << "frame " << frame;
  }
  ASSERT_EQ(shown.size(), 3u);
  EXPECT_NE(shown.front().pixels, shown.back().pixels);  // the jaw opens
}

// The largest Oklab lightness inside the face (pixels whose 3x3 neighbourhood is off the error
// views' background) in the top `rows` rows of a panel (above an error view's legend).
double brightest(const render::Image& panel, int rows) {
  const render::Color bg = render::ClipOptions().error.background;
  const auto is_bg = [&](int x, int y) {
    const uint8_t* p = panel.pixel(x, y);
    int d = 0;
    for (int c = 0; c < 3; ++c) d += std::abs(p[c] - render::to_byte(bg[c]));
    return d < 6;
  };
  double lightness = 0.0;
  for (int y = 1; y < rows; ++y) {
    for (int x = 1; x + 1 < panel.width; ++x) {
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) interior = interior && !is_bg(x + dx, y + dy);
      if (!interior) continue;
      const uint8_t* p = panel.pixel(x, y);
      lightness = std::max(lightness,
                           render::srgb_to_oklab({p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f})[0]);
    }
  }
  return lightness;
}

TEST_F(CompareSheet, CompareWithATruthShowsItAndEachMethodsErrorView) {
  const std::string panels = " --panel a=" + kRig + ":" + path("rising.csv") +
                             " --panel b=" + kRig + ":" + path("wide.csv");
  const auto result =
      rigmap("compare --source " + path("rising.csv") + " --source-rig " + kRig + panels +
             " --truth " + path("rising.csv") + " --frames 2-3 --size 64x48 -q -o " + path("clip"));
  ASSERT_EQ(result.status, 0) << result.output;
  render::CompositorOptions options;
  options.panel_width = 64;
  options.panel_height = 48;
  options.captions = {"source: objset", "truth", "a", "b", "", "", "error: a", "error: b"};
  options.columns = 4;
  const render::Compositor layout(options);
  const render::Image image = render::read_image(path("clip/frame_00002.png"));
  ASSERT_EQ(image.width, layout.width());
  ASSERT_EQ(image.height, layout.height());
  EXPECT_EQ(panel_of(image, layout, 1, 64, 48).pixels, panel_of(image, layout, 2, 64, 48).pixels)
      << "a is the truth";
  EXPECT_TRUE(panel_of(image, layout, 4, 64, 48).pixels ==
              render::Image(64, 48, options.background).pixels)
      << "blank under the source";
  // Above the legend (from row 28 down at 64x48): a, equal to the truth, is the map's dark end
  // (lit at most to its colour); b is far off somewhere on its face.
  const double zero = render::srgb_to_oklab(render::error_color(0.0))[0];
  EXPECT_GT(brightest(panel_of(image, layout, 6, 64, 48), 27), 0.1) << "a face is there";
  EXPECT_LE(brightest(panel_of(image, layout, 6, 64, 48), 27), zero + 0.01);
  EXPECT_GT(brightest(panel_of(image, layout, 7, 64, 48), 27),
            render::srgb_to_oklab(render::error_color(0.3))[0]);
  // A truth on a rig with other vertices is bad input.
  EXPECT_EQ(rigmap("compare" + panels + " --truth " + path("rising.csv") +
                   " --truth-rig builtin:character --size 64x48 -q -o " + path("bad"))
                .status,
            2);
}

TEST_F(CompareSheet, CompareTakesAFrameFolderAsItsSourceAndWritesOnlyTheVideoWhenAsked) {
  ASSERT_EQ(rigmap("render --rig " + kRig + " --params " + path("wide.csv") +
                   " --size 32x32 -q -o " + path("shots"))
                .status,
            0);
  const auto result = rigmap("compare --source " + path("shots") + " --panel a=" + kRig + ":" +
                             path("rising.csv") + " --every 3 --size 64x48 -q --no-frames -o " +
                             path("clip") + " --video " + path("clip.mp4"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_FALSE(fs::exists(path("clip")) && !fs::is_empty(path("clip")));
  ASSERT_TRUE(fs::exists(path("clip.mp4")));
  EXPECT_GT(fs::file_size(path("clip.mp4")), 0u);

  ASSERT_EQ(rigmap("compare --source " + path("shots") + " --panel a=" + kRig + ":" +
                   path("rising.csv") + " --every 3 --size 64x48 -q -o " + path("frames"))
                .status,
            0);
  EXPECT_EQ(frame_files(path("frames")), (std::vector<int>{0, 3, 6, 9}));
  render::CompositorOptions options;
  options.panel_width = 64;
  options.panel_height = 48;
  options.captions = {"source", "a"};
  const render::Compositor layout(options);
  // Each 32 x 32 shot is fitted into the 64 x 48 source panel of its frame.
  std::vector<render::Image> sources;
  for (const std::string frame : {"00003", "00006"}) {
    const render::Image composed = render::read_image(path("frames/frame_" + frame + ".png"));
    render::Image fitted;
    render::fit_image(render::read_image(path("shots/frame_" + frame + ".png")), 64, 48,
                      options.background, fitted);
    sources.push_back(panel_of(composed, layout, 0, 64, 48));
    EXPECT_EQ(sources.back().pixels, fitted.pixels) << frame;
  }
  EXPECT_NE(sources[0].pixels, sources[1].pixels);
}

TEST_F(CompareSheet, ComparePanelsWithOtherFramesAreBadInput) {
  std::ofstream(path("short.csv")) << "frame,up,wide\n0,0,0\n1,0.5,0.5\n";
  const auto result =
      rigmap("compare --panel a=" + kRig + ":" + path("rising.csv") + " --panel b=" + kRig + ":" +
             path("short.csv") + " -q -o " + path("clip"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("short.csv has other frames"), std::string::npos) << result.output;
}

TEST_F(CompareSheet, SheetTilesTheSpreadFramesInRowsOfColumns) {
  ASSERT_EQ(rigmap("sheet --rig " + kRig + " --params " + path("rising.csv") +
                   " --count 3 --columns 2 --size 32x32 -q -o " + path("count.png"))
                .status,
            0);
  const render::Image sheet = render::read_image(path("count.png"));
  render::ContactSheetOptions options;
  options.columns = 2;
  const std::vector<render::Image> three(3, render::Image(32, 32));
  const render::Image expected =
      render::make_contact_sheet(three, {"frame 0", "frame 5", "frame 9"}, options);
  EXPECT_EQ(sheet.width, expected.width);
  EXPECT_EQ(sheet.height, expected.height);
  const std::vector<render::Image> two(2, render::Image(32, 32));
  EXPECT_GT(sheet.height, render::make_contact_sheet(two, {"a", "b"}, options).height);

  // Three frames spread over 0..9 are 0, 5 and 9: the same sheet as --at 0,5,9, not --at 0,4,9.
  ASSERT_EQ(rigmap("sheet --rig " + kRig + " --params " + path("rising.csv") +
                   " --at 0,5,9 --columns 2 --size 32x32 -q -o " + path("at.png"))
                .status,
            0);
  ASSERT_EQ(rigmap("sheet --rig " + kRig + " --params " + path("rising.csv") +
                   " --at 0,4,9 --columns 2 --size 32x32 -q -o " + path("other.png"))
                .status,
            0);
  EXPECT_EQ(render::read_image(path("at.png")).pixels, sheet.pixels);
  EXPECT_NE(render::read_image(path("other.png")).pixels, sheet.pixels);
}

TEST_F(CompareSheet, SheetAtAFrameTheTrackLacksIsBadInput) {
  const auto result = rigmap("sheet --rig " + kRig + " --params " + path("rising.csv") +
                             " --at 0,12 -q -o " + path("sheet.png"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("has no frame 12"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(path("sheet.png")));
}

}  // namespace

// render --burnins --slate: the corners carry a blended backing (the frame's pixels darkened
// there and only there), the video starts with the slate (one frame more than the frame files).
TEST_F(CompareSheet, RenderBurninsAndSlate) {
  const std::string common = "render --rig " + kRig + " --params " + path("wide.csv") +
                             " --frames 0-2 --size 64x48 -q -o ";
  ASSERT_EQ(rigmap(common + path("plain")).status, 0);
  const auto result = rigmap(common + path("review") + " --burnins --slate --shot sh010 --video " +
                             path("review.mp4"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(frame_files(path("review")), (std::vector<int>{0, 1, 2}));
  const render::Image plain = render::read_image(path("plain/frame_00000.png"));
  const render::Image burnt = render::read_image(path("review/frame_00000.png"));
  ASSERT_EQ(burnt.width, plain.width);
  // The bottom-right corner's padding: 60 % black over what was there.
  const uint8_t* before = plain.pixel(plain.width - 3, plain.height - 3);
  const uint8_t* after = burnt.pixel(burnt.width - 3, burnt.height - 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(after[c], (before[c] * (256 - 154) + 128) >> 8);
  // The middle of the frame is untouched.
  const int mid = (burnt.height / 2 * burnt.width + burnt.width / 2) * 4;
  EXPECT_EQ(std::vector<uint8_t>(burnt.pixels.begin() + mid, burnt.pixels.begin() + mid + 4),
            std::vector<uint8_t>(plain.pixels.begin() + mid, plain.pixels.begin() + mid + 4));
  render::VideoReader video(path("review.mp4"));
  render::Image image;
  int count = 0;
  while (video.read(image)) ++count;
  EXPECT_EQ(count, 4);
}

// compare --examples: frames farther from every labelled frame than the labels' spread get the
// methods' panels outlined in orange, as a job's render stage does; the source is not marked.
TEST_F(CompareSheet, CompareMarksTheFramesWhereTheMethodsExtrapolate) {
  // Labels at frames 0 and 2 of `rising` (up = frame / 9; the flag is over the source's values):
  // the spread is 2/9, so frames 5-9 are more than one spread from both, 3 is not.
  std::ofstream(path("examples.csv")) << "frame,up,wide\n0,0,0\n2,0.2,0\n";
  const auto result =
      rigmap("compare --source " + path("rising.csv") + " --source-rig " + kRig +
             " --panel a=" + kRig + ":" + path("rising.csv") + " --examples " +
             path("examples.csv") + " --frames 3-7 --size 64x48 -q -o " + path("clip"));
  ASSERT_EQ(result.status, 0) << result.output;
  render::CompositorOptions options;
  options.panel_width = 64;
  options.panel_height = 48;
  options.captions = {"source", "a"};
  const render::Compositor layout(options);
  auto orange = [&](const render::Image& image, int panel) {
    const uint8_t* p = image.pixel(layout.panel_x(panel), layout.panel_y(panel) + 24);
    return p[0] == 255 && p[1] == 140 && p[2] == 26;
  };
  for (int frame : {3, 5, 6, 7}) {  // frame 4 lies exactly one spread away: left out
    const render::Image image =
        render::read_image(path("clip/frame_0000" + std::to_string(frame) + ".png"));
    EXPECT_EQ(orange(image, 1), frame >= 5) << "frame " << frame;
    EXPECT_FALSE(orange(image, 0)) << "frame " << frame;
  }
  // A source that is not a track has no flag to measure.
  const auto bad = rigmap("compare --source " + path("clip") + " --panel a=" + kRig + ":" +
                          path("rising.csv") + " --examples " + path("examples.csv") +
                          " --frames 3-4 --size 64x48 -q -o " + path("bad"));
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--examples needs --source to be a track"), std::string::npos)
      << bad.output;
}

// One frame of a comparison with everything on (a source take on the ICT actor, two methods, a
// truth with the error views, the labelled frames' marks, a curve and the burn-ins) keeps its
// pixels: golden/compare_truth_review.png.
TEST_F(CompareSheet, CompareWithTruthExamplesAndBurninsKeepsItsFrame) {
  {
    std::ofstream truth(path("truth.csv")), a(path("a.csv")), b(path("b.csv"));
    truth << "frame,mouth_open,smile\n";
    a << "frame,mouth_open,smile\n";
    b << "frame,mouth_open,smile\n";
    for (int i = 0; i < 30; ++i) {
      truth << i << "," << i / 29.0 << "," << 1.0 - i / 29.0 << "\n";
      a << i << "," << 0.8 * i / 29.0 << "," << 1.0 - i / 29.0 << "\n";
      b << i << "," << i / 29.0 << "," << 0.5 << "\n";
    }
  }
  std::ofstream(path("examples.csv")) << "frame,mouth_open\n0,0\n4,0.1\n";
  const auto result = cli_test::shell(
      std::string("SOURCE_DATE_EPOCH=0 '") + RIGMAP_EXE +
      "' compare --source builtin:performance --panel a=builtin:character:" + path("a.csv") +
      " --panel b=builtin:character:" + path("b.csv") + " --truth " + path("truth.csv") +
      " --examples " + path("examples.csv") +
      " --plot mouth_open --frames 10-13 --size 64x64 --burnins --shot sh010 -q -o " +
      path("clip"));
  ASSERT_EQ(result.status, 0) << result.output;
  cli_test::expect_frame_golden(
      path("clip/frame_00012.png"), "compare_truth_review",
      "tests/cli_compare_sheet_test.cpp: rigmap compare, builtin:performance on builtin:ict-actor, "
      "two builtin:character panels, --truth, --examples 0,4, --plot mouth_open, --burnins "
      "--shot sh010 (SOURCE_DATE_EPOCH=0), 64x64, frame 12");
}
