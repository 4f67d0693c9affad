// The video reader on frames of awkward widths: every decoded pixel, the last columns and rows
// included, is the one encoded (grey frames, lossless), and no size writes outside the image.
#include <gtest/gtest.h>

#include <cstdlib>
#include <ostream>
#include <string>

#include "render/frame_sink.h"
#include "render_test_util.h"
#include "test_names.h"
#include "video_test_util.h"

namespace {

struct Size {
  int width, height;
};

std::string size_name(const Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}
void PrintTo(const Size& s, std::ostream* out) { *out << size_name(s); }

// Reads every frame of `path` and checks it against grey frame 0, 1, ... of width x height.
void expect_grey_frames(const std::string& path, const Size& size, int frames) {
  render::VideoReader reader(path);
  EXPECT_EQ(reader.width(), size.width);
  EXPECT_EQ(reader.height(), size.height);
  int decoded = 0;
  render::Image image;
  while (reader.read(image)) {
    ASSERT_EQ(image.width, size.width);
    ASSERT_EQ(image.height, size.height);
    ASSERT_EQ(image.pixels.size(), static_cast<size_t>(size.width) * size.height * 4);
    EXPECT_EQ(video_test::grey_mismatch(image, 0, 0, size.width, size.height, decoded, 3), "")
        << path;
    ++decoded;
  }
  EXPECT_EQ(decoded, frames);
  // Into a fresh image each time, as a caller that keeps none does.
  render::Image fresh;
  ASSERT_TRUE(reader.read_frame(frames - 1, fresh));
  EXPECT_EQ(video_test::grey_mismatch(fresh, 0, 0, size.width, size.height, frames - 1, 3), "");
}

class VideoReaderWidths : public ::testing::TestWithParam<Size> {};

// Through rigmap's own encoder (yuv420p, even sizes). Widths that are not a multiple of 16
// pixels made swscale write past the end of each row (360, 362, 366: the heap corrupted after
// the last row) or leave the last columns unconverted (100, 18).
TEST_P(VideoReaderWidths, DecodesEveryPixelOfRigmapsOwnVideo) {
  const Size size = GetParam();
  const std::string path =
      render_test::output_dir("video_reader") + "/rigmap_" + size_name(size) + ".mp4";
  video_test::write_grey_video(path, size.width, size.height, 3);
  expect_grey_frames(path, size, 3);
}

INSTANTIATE_TEST_SUITE_P(Sizes, VideoReaderWidths,
                         ::testing::Values(Size{360, 240}, Size{362, 36}, Size{366, 20},
                                           Size{100, 48}, Size{18, 6}, Size{2, 2}, Size{4, 4},
                                           Size{6, 2}, Size{64, 64}, Size{1282, 4}),
                         test_names::by<Size>(size_name));

class VideoReaderOddSizes : public ::testing::TestWithParam<Size> {};

// Odd sizes (width 1 among them) that another tool wrote: yuv444p H.264 from the ffmpeg command.
TEST_P(VideoReaderOddSizes, DecodesEveryPixelOfAnFfmpegVideo) {
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffmpeg";
  const Size size = GetParam();
  const std::string path =
      render_test::output_dir("video_reader") + "/ffmpeg_" + size_name(size) + ".mp4";
  ASSERT_TRUE(video_test::ffmpeg_grey_video(path, size.width, size.height, 3)) << path;
  expect_grey_frames(path, size, 3);
}

INSTANTIATE_TEST_SUITE_P(Sizes, VideoReaderOddSizes,
                         ::testing::Values(Size{1, 30}, Size{3, 5}, Size{101, 17}, Size{361, 9},
                                           Size{1, 1}),
                         test_names::by<Size>(size_name));

}  // namespace
