// The sound of a clip in the library (render/audio.h): an MP4 written with an AAC track and a
// start timecode reads back through FFmpeg (its tmcd track's timecode, its audio stream), and
// the alignment rule places audio by offset, by timecode or from the take's start.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "audio_test_util.h"
#include "base/error.h"
#include "render/audio.h"
#include "render/frame_sink.h"

namespace fs = std::filesystem;

namespace {

// 30 frames (1 s) of a 32x32 grey card into `path` at 30 fps, with `audio` and `timecode` when set.
void write_clip(const fs::path& path, const std::string& audio, const std::string& timecode) {
  render::VideoOptions options;
  options.path = path.string();
  options.fps = {30, 1};
  options.preset = "ultrafast";
  options.audio = audio;
  options.timecode = timecode;
  auto sink = render::make_video_sink(32, 32, options);
  render::Image image(32, 32);
  for (int i = 0; i < 30; ++i) {
    for (size_t p = 0; p < image.pixels.size(); ++p)
      image.pixels[p] = static_cast<uint8_t>((p % 4 == 3) ? 255 : 8 * i);
    sink->write(image, i);
  }
  sink->finish();
}

// A take of 40 frames at 30 fps from 10:00:00 (seconds since midnight), or without timecodes.
render::ClipTimeline take(bool timecodes) {
  render::ClipTimeline timeline;
  timeline.fps = 30.0;
  for (int k = 0; k < 40; ++k) {
    timeline.frames.push_back(k);
    if (timecodes) timeline.timecodes.push_back(36000.0 + k / 30.0);
  }
  return timeline;
}

class ClipAudio : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "clip_audio" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

}  // namespace

TEST_F(ClipAudio, AnMp4KeepsItsTimecodeAndSoundAndIsPlacedByThem) {
  audio_test::write_click_wav(dir_ / "click.wav", 1.0, 0.2);
  const fs::path with_sound = dir_ / "take.mp4", silent = dir_ / "silent.mp4";
  write_clip(with_sound, (dir_ / "click.wav").string(), "10:00:00:15");
  write_clip(silent, "", "");

  double seconds = 0;
  ASSERT_TRUE(render::media_start_timecode(with_sound.string(), 30.0, seconds));
  EXPECT_NEAR(seconds, 36000.5, 1e-9);
  EXPECT_FALSE(render::media_start_timecode(silent.string(), 30.0, seconds));
  EXPECT_FALSE(render::media_start_timecode((dir_ / "click.wav").string(), 30.0, seconds));
  EXPECT_EQ(render::audio_problem(with_sound.string()), "");
  EXPECT_NE(render::audio_problem(silent.string()).find("no audio stream"), std::string::npos);
  EXPECT_NE(render::audio_problem((dir_ / "none.wav").string()).find("does not exist"),
            std::string::npos);

  render::AudioPlacement placement;
  placement.path = with_sound.string();
  // By timecode: the file starts at take frame 15, so frame 20 plays its time 5 / 30 s.
  EXPECT_NEAR(render::align_audio(placement, take(true), 20, 0.5), 5 / 30.0, 1e-9);
  // A take without timecodes: the file starts with the take.
  EXPECT_NEAR(render::align_audio(placement, take(false), 20, 0.5), 20 / 30.0, 1e-9);
  // An offset wins over the timecode: the file starts 0.2 s after the take's first frame.
  placement.has_offset = true;
  placement.offset = 0.2;
  EXPECT_NEAR(render::align_audio(placement, take(true), 20, 0.5), 20 / 30.0 - 0.2, 1e-9);
  // Starting 2 s after the take, the sound comes after a clip of frames 0-11 (0.4 s).
  placement.offset = 2.0;
  EXPECT_THROW(render::align_audio(placement, take(true), 0, 0.4), rigmap::InputError);
  // Starting 10 s before, it ends before the first frame.
  placement.offset = -10.0;
  EXPECT_THROW(render::align_audio(placement, take(true), 0, 0.4), rigmap::InputError);

  EXPECT_EQ(render::row_timecode(take(true), 20, 30.0), "10:00:00:20");
  EXPECT_EQ(render::row_timecode(take(false), 20, 30.0), "00:00:00:20");
  EXPECT_EQ(render::row_timecode(take(false), 20, 15.0), "00:00:00:10");
}

TEST(Timecode, CountsWholeFramesAndWrapsAtMidnight) {
  long long frames = 0;
  ASSERT_TRUE(render::parse_timecode("10:00:00:08", 30.0, frames));
  EXPECT_EQ(frames, 36000LL * 30 + 8);
  ASSERT_TRUE(render::parse_timecode("01:00:00;02", 29.97, frames));  // drop-frame separator
  EXPECT_EQ(frames, 3600LL * 30 + 2);
  EXPECT_FALSE(render::parse_timecode("10:00:00", 30.0, frames));
  EXPECT_FALSE(render::parse_timecode("10:00:00:08x", 30.0, frames));
  EXPECT_EQ(render::timecode_frames_before("10:00:00:08", 1, 30.0), "10:00:00:07");
  EXPECT_EQ(render::timecode_frames_before("10:00:01:00", 1, 30.0), "10:00:00:29");
  EXPECT_EQ(render::timecode_frames_before("00:00:00:00", 1, 24.0), "23:59:59:23");
  EXPECT_EQ(render::timecode_frames_before("10:00:00:08", 0, 30.0), "10:00:00:08");
  EXPECT_EQ(render::timecode_frames_before("", 1, 30.0), "");
  EXPECT_EQ(render::timecode_frames_before("not a timecode", 1, 30.0), "not a timecode");
}
