// Media that review tools play: the MP4's web-review encoding (yuv420p, BT.709 tags, the index
// first, a one-second GOP), the QuickTime .mov (H.264 with PCM sound and a tmcd track) and ProRes
// 422 HQ, each read back with ffprobe, and the click of a test WAV found at its sample in the
// sound ffmpeg decodes from each container.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "audio_test_util.h"
#include "base/error.h"
#include "render/frame_sink.h"
#include "render_test_util.h"

namespace fs = std::filesystem;

namespace {

using render_test::card;

// A command's standard output, without its last line break.
std::string run(const std::string& cmd) { return render_test::command_output(cmd, true); }

bool have_ffmpeg() {
  static const bool found =
      !run("ffprobe -version 2>/dev/null").empty() && !run("ffmpeg -version 2>/dev/null").empty();
  return found;
}

// ffprobe's `entries` (e.g. "stream=pix_fmt") of the streams `select` picks (v:0, a:0, d:0).
std::string probe(const std::string& path, const std::string& select, const std::string& entries) {
  return run("ffprobe -v error -select_streams " + select + " -show_entries " + entries +
             " -of default=noprint_wrappers=1:nokey=1 '" + path + "' 2>/dev/null");
}

// The video stream's key frames, as display-order frame indices.
std::vector<int> key_frames(const std::string& path) {
  std::istringstream flags(
      run("ffprobe -v error -select_streams v:0 -show_entries packet=flags -of csv=p=0 '" + path +
          "' 2>/dev/null"));
  // Packets come in decode order; with B-frames that differs from display order, so count
  // them by pts instead.
  std::istringstream pts(
      run("ffprobe -v error -select_streams v:0 -show_entries packet=pts "
          "-of csv=p=0 '" +
          path + "' 2>/dev/null"));
  std::vector<std::string> f;
  std::vector<long> p;
  for (std::string line; std::getline(flags, line);) f.push_back(line);
  for (std::string line; std::getline(pts, line);) p.push_back(std::stol(line));
  std::vector<long> all = p;
  std::sort(all.begin(), all.end());
  std::vector<int> keys;
  for (size_t i = 0; i < f.size() && i < p.size(); ++i) {
    if (f[i].find('K') == std::string::npos) continue;
    keys.push_back(static_cast<int>(std::lower_bound(all.begin(), all.end(), p[i]) - all.begin()));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

// The top-level atoms of an MP4 / QuickTime file, in file order.
std::vector<std::string> top_level_atoms(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::string> atoms;
  size_t at = 0;
  while (at + 8 <= bytes.size()) {
    uint64_t size = 0;
    for (int i = 0; i < 4; ++i) size = (size << 8) | static_cast<uint8_t>(bytes[at + i]);
    const std::string type = bytes.substr(at + 4, 4);
    if (size == 1 && at + 16 <= bytes.size()) {
      size = 0;
      for (int i = 0; i < 8; ++i) size = (size << 8) | static_cast<uint8_t>(bytes[at + 8 + i]);
    }
    if (size < 8) break;
    atoms.push_back(type);
    at += size;
  }
  return atoms;
}

size_t index_of(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<size_t>(std::find(v.begin(), v.end(), s) - v.begin());
}

// The first sample (at 48 kHz, mono) of the sound ffmpeg decodes from `video` above half scale;
// -1 when none is.
long click_sample(const std::string& video) {
  const std::string cmd =
      "ffmpeg -v error -i '" + video + "' -map 0:a -f s16le -ac 1 -ar 48000 - 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return -1;
  std::vector<int16_t> samples;
  std::array<int16_t, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), sizeof(int16_t), buf.size(), f)) > 0)
    samples.insert(samples.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  pclose(f);
  for (size_t i = 0; i < samples.size(); ++i)
    if (std::abs(samples[i]) > 15000) return static_cast<long>(i);
  return -1;
}

void write_clip(render::VideoOptions options, int frames) {
  auto sink = render::make_video_sink(96, 64, options);
  for (int f = 0; f < frames; ++f) sink->write(card(96, 64, f), f);
  sink->finish();
}

constexpr long kClick = 12000;  // the test WAV's click: 0.25 s at 48 kHz

}  // namespace

TEST(RenderMedia, Mp4FollowsTheWebReviewConventions) {
  if (!have_ffmpeg()) GTEST_SKIP() << "needs ffmpeg and ffprobe (apt-get install ffmpeg)";
  const std::string dir = render_test::output_dir("media_mp4");
  audio_test::write_click_wav(dir + "/click.wav", 3.0, kClick / 48000.0);
  render::VideoOptions options;
  options.path = dir + "/clip.mp4";
  options.fps = {24, 1};
  options.audio = dir + "/click.wav";
  options.timecode = "01:00:00:00";
  write_clip(options, 60);  // 2.5 s: GOPs of 24 frames

  EXPECT_EQ(probe(options.path, "v:0", "stream=codec_name,pix_fmt"), "h264\nyuv420p");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_range"), "tv");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_space"), "bt709");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_transfer"), "bt709");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_primaries"), "bt709");
  EXPECT_EQ(probe(options.path, "a:0", "stream=codec_name"), "aac");
  EXPECT_EQ(probe(options.path, "v:0", "stream_tags=timecode"), "01:00:00:00");
  // One second of frames per GOP, no scene-cut keyframes in between.
  EXPECT_EQ(key_frames(options.path), (std::vector<int>{0, 24, 48}));
  // +faststart: the index (moov) before the media (mdat).
  const std::vector<std::string> atoms = top_level_atoms(options.path);
  ASSERT_LT(index_of(atoms, "mdat"), atoms.size());
  EXPECT_LT(index_of(atoms, "moov"), index_of(atoms, "mdat"));
  // AAC is lossy and framed: the click within a millisecond of its sample.
  EXPECT_NEAR(click_sample(options.path), kClick, 48);
}

TEST(RenderMedia, MovHasPcmSoundAndATimecodeTrack) {
  if (!have_ffmpeg()) GTEST_SKIP() << "needs ffmpeg and ffprobe (apt-get install ffmpeg)";
  const std::string dir = render_test::output_dir("media_mov");
  audio_test::write_click_wav(dir + "/click.wav", 3.0, kClick / 48000.0);
  render::VideoOptions options;
  options.path = dir + "/clip.mov";
  options.fps = {25, 1};
  options.audio = dir + "/click.wav";
  options.timecode = "10:00:00:12";
  write_clip(options, 30);

  EXPECT_EQ(probe(options.path, "v:0", "format_tags=major_brand"), "qt  ");
  EXPECT_EQ(probe(options.path, "v:0", "stream=codec_name,pix_fmt"), "h264\nyuv420p");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_primaries"), "bt709");
  EXPECT_EQ(probe(options.path, "a:0", "stream=codec_name,sample_rate"), "pcm_s16le\n48000");
  EXPECT_EQ(probe(options.path, "d:0", "stream=codec_tag_string"), "tmcd");
  EXPECT_EQ(probe(options.path, "d:0", "stream_tags=timecode"), "10:00:00:12");
  EXPECT_EQ(key_frames(options.path), (std::vector<int>{0, 25}));
  const std::vector<std::string> atoms = top_level_atoms(options.path);
  EXPECT_LT(index_of(atoms, "moov"), index_of(atoms, "mdat"));
  // PCM is exact: the click at its very sample.
  EXPECT_EQ(click_sample(options.path), kClick);

  // A 24-bit source keeps its depth.
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + dir + "/click.wav' -c:a pcm_s24le '" + dir +
                         "/click24.wav'")
                            .c_str()),
            0);
  options.path = dir + "/deep.mov";
  options.audio = dir + "/click24.wav";
  write_clip(options, 30);
  EXPECT_EQ(probe(options.path, "a:0", "stream=codec_name"), "pcm_s24le");
  EXPECT_EQ(click_sample(options.path), kClick);
}

TEST(RenderMedia, ProresIs422HqTenBitInAMov) {
  if (!have_ffmpeg()) GTEST_SKIP() << "needs ffmpeg and ffprobe (apt-get install ffmpeg)";
  const std::string dir = render_test::output_dir("media_prores");
  audio_test::write_click_wav(dir + "/click.wav", 1.0, kClick / 48000.0);
  render::VideoOptions options;
  options.path = dir + "/edit.mov";
  options.codec = "prores";
  options.fps = {24, 1};
  options.audio = dir + "/click.wav";
  options.timecode = "00:59:59:00";
  write_clip(options, 12);  // 0.5 s
  EXPECT_EQ(probe(options.path, "v:0", "stream=codec_name,profile,pix_fmt"),
            "prores\nHQ\nyuv422p10le");
  EXPECT_EQ(probe(options.path, "v:0", "stream=codec_tag_string"), "apch");
  EXPECT_EQ(probe(options.path, "v:0", "stream=color_space"), "bt709");
  EXPECT_EQ(probe(options.path, "a:0", "stream=codec_name"), "pcm_s16le");
  EXPECT_EQ(probe(options.path, "d:0", "stream_tags=timecode"), "00:59:59:00");
  EXPECT_EQ(key_frames(options.path),
            (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));  // intra-only
  EXPECT_EQ(click_sample(options.path), kClick);
  render::VideoReader reader(options.path);
  render::Image image;
  ASSERT_TRUE(reader.read_frame(3, image));
  EXPECT_GT(image.pixel(3 * 8 + 4, 32)[2], 200);
  EXPECT_LT(image.pixel(4 * 8 + 4, 32)[2], 60);
}

TEST(RenderMedia, ProresIntoAnMp4AndUnknownCodecsAreRefused) {
  render::VideoOptions options;
  options.path = render_test::output_dir("media_refused") + "/edit.mp4";
  options.codec = "prores";
  try {
    render::make_video_sink(32, 32, options);
    FAIL() << "ProRes into an MP4 was accepted";
  } catch (const rigmap::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a .mov path"), std::string::npos) << e.what();
  }
  options.codec = "dnxhd";
  EXPECT_NE(render::video_codec_problem(options.codec).find("expected h264 or prores"),
            std::string::npos);
  EXPECT_THROW(render::make_video_sink(32, 32, options), rigmap::InputError);
  EXPECT_EQ(render::video_codec_problem("prores", "a/b.MOV"), "");
  EXPECT_EQ(render::video_codec_problem("h264", "a/b.mov"), "");
}
