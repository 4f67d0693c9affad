// `rigmap compare --source VIDEO` with videos of awkward widths: the source panel of every frame
// shows the video's frame, pixel for pixel (grey frames encoded losslessly).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include "cli_test_util.h"
#include "render/compositor.h"
#include "render/image_io.h"
#include "test_names.h"
#include "video_test_util.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;

const std::string kRig = std::string(RIGMAP_TEST_DATA) + "/rig/objset";
constexpr int kFrames = 3;

struct Source {
  int width, height;
  bool ffmpeg;  // written by the ffmpeg command (any size), else by rigmap's encoder (even sizes)
};

std::string source_name(const Source& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + (s.ffmpeg ? "_ffmpeg" : "");
}
void PrintTo(const Source& s, std::ostream* out) { *out << source_name(s); }

class CompareVideoSource : public ::testing::TestWithParam<Source> {};

// Panels as large as the video show its frames as decoded; a narrower video (width 1) is
// centred in the panel at its own size.
TEST_P(CompareVideoSource, TheSourcePanelShowsEachFrameOfTheVideo) {
  const Source source = GetParam();
  if (source.ffmpeg && std::system("ffmpeg -version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no ffmpeg";
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "compare_video" / source_name(source);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string video = (dir / "source.mp4").string();
  if (source.ffmpeg) {
    ASSERT_TRUE(video_test::ffmpeg_grey_video(video, source.width, source.height, kFrames));
  } else {
    video_test::write_grey_video(video, source.width, source.height, kFrames);
  }
  {
    std::ofstream track(dir / "track.csv");
    track << "frame,up,wide\n";
    for (int i = 0; i < kFrames; ++i) track << i << "," << i / 2.0 << ",0\n";
  }
  const int panel_width = std::max(source.width, 8);
  const std::string size = std::to_string(panel_width) + "x" + std::to_string(source.height);
  const auto result = rigmap("compare --source '" + video + "' --panel 'a=" + kRig + ":" +
                             (dir / "track.csv").string() + "' --size " + size + " -q -o '" +
                             (dir / "clip").string() + "'");
  ASSERT_EQ(result.status, 0) << result.output;

  render::CompositorOptions options;
  options.panel_width = panel_width;
  options.panel_height = source.height;
  options.captions = {"source video", "a"};
  const render::Compositor layout(options);
  const int x0 = layout.panel_x(0) + (panel_width - source.width) / 2;
  for (int f = 0; f < kFrames; ++f) {
    const render::Image frame =
        render::read_image((dir / "clip" / ("frame_0000" + std::to_string(f) + ".png")).string());
    ASSERT_EQ(frame.width, layout.width());
    ASSERT_EQ(frame.height, layout.height());
    EXPECT_EQ(video_test::grey_mismatch(frame, x0, layout.panel_y(0), source.width, source.height,
                                        f, 3, false),
              "");
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, CompareVideoSource,
                         ::testing::Values(Source{360, 240, false}, Source{362, 36, false},
                                           Source{366, 20, false}, Source{100, 48, false},
                                           Source{1, 30, true}, Source{101, 17, true}),
                         test_names::by<Source>(source_name));

}  // namespace
