// The sound and timecode of rendered videos, measured with FFmpeg's own tools on the encoded
// file: a click written at a known frame's time lands within one frame of that frame in the MP4
// (by timecode, by an explicit offset, from a --frames range, through a job's shards and
// `rigmap encode`), the first frame's timecode reads back, and bad audio is exit 2 naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "audio_test_util.h"
#include "cli_test_util.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;

using audio_test::kRate;
using audio_test::write_click_wav;
constexpr double kFps = 30.0;

// A Live Link Face take of `frames` frames at 30 fps from 10:00:00:00 (timecodes count 60
// subframes a second).
void write_take(const fs::path& path, int frames) {
  std::ofstream out(path);
  out << "Timecode,BlendshapeCount,EyeBlinkLeft,JawOpen,MouthSmileLeft\n";
  for (int k = 0; k < frames; ++k) {
    char line[128];
    std::snprintf(line, sizeof line, "10:00:%02d:%02d.000,3,%.3f,%.3f,0.2\n", k / 30, (k % 30) * 2,
                  0.1 + 0.01 * k, 0.5 + 0.05 * (k % 8));
    out << line;
  }
}

bool have_ffmpeg() {
  static const bool found = cli_test::shell("ffprobe -version && ffmpeg -version").status == 0;
  return found;
}

// The audio of `video` decoded by the ffmpeg CLI (mono, 48 kHz, 16-bit).
std::vector<int16_t> decoded_audio(const fs::path& video) {
  const std::string command =
      "ffmpeg -v error -i '" + video.string() + "' -map 0:a -f s16le -ac 1 -ar 48000 - 2>/dev/null";
  std::vector<int16_t> samples;
  std::FILE* p = popen(command.c_str(), "r");
  if (!p) return samples;
  int16_t buf[4096];
  size_t n;
  while ((n = std::fread(buf, sizeof buf[0], 4096, p)) > 0)
    samples.insert(samples.end(), buf, buf + n);
  pclose(p);
  return samples;
}

// Seconds into `video` of the first loud sample, or -1.
double click_seconds(const fs::path& video) {
  const std::vector<int16_t> samples = decoded_audio(video);
  for (size_t i = 0; i < samples.size(); ++i)
    if (std::abs(samples[i]) > 10000) return static_cast<double>(i) / kRate;
  return -1;
}

// What ffprobe reads as the video stream's timecode (the tmcd track's).
std::string probe_timecode(const fs::path& video) {
  cli_test::RunResult r = cli_test::shell(
      "ffprobe -v error -select_streams v:0 -show_entries stream_tags=timecode "
      "-of default=nw=1:nk=1 '" +
      video.string() + "'");
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == '\r'))
    r.output.pop_back();
  return r.output;
}

// Seconds of the audio stream, as ffprobe reads the container.
double probe_audio_seconds(const fs::path& video) {
  const cli_test::RunResult r = cli_test::shell(
      "ffprobe -v error -select_streams a:0 -show_entries stream=duration "
      "-of default=nw=1:nk=1 '" +
      video.string() + "'");
  return r.status == 0 ? std::atof(r.output.c_str()) : -1;
}

class Audio : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_ffmpeg())
      GTEST_SKIP() << "needs the ffmpeg and ffprobe tools (apt-get install ffmpeg)";
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "audio" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    take_ = (dir_ / "take.csv").string();
    write_take(take_, 32);
  }
  // Renders frames 8-23 of the take (16 frames) with `audio_args` into NAME.mp4.
  cli_test::RunResult render(const std::string& name, const std::string& audio_args) {
    return rigmap("render --rig builtin:actor --params '" + take_ +
                  "' --size 64x64 --frames 8-23 --no-frames -q -o '" + (dir_ / "frames").string() +
                  "' --video '" + (dir_ / (name + ".mp4")).string() + "' " + audio_args);
  }
  fs::path dir_;
  std::string take_;
};

}  // namespace

TEST_F(Audio, AClickLandsOnItsFrameFromTheFirstRenderedFrame) {
  // No timecode in the WAV: it starts with the take. The click is at frame 20; the video starts
  // at frame 8, so the click is 12 frames in.
  write_click_wav(dir_ / "click.wav", 2.0, 20 / kFps);
  const cli_test::RunResult r = render("clip", "--audio '" + (dir_ / "click.wav").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(click_seconds(dir_ / "clip.mp4"), 12 / kFps, 1 / kFps);
  // The take's timecode of frame 8, at the clip's rate.
  EXPECT_EQ(probe_timecode(dir_ / "clip.mp4"), "10:00:00:08");
  // Trimmed to the 16 frames.
  EXPECT_NEAR(probe_audio_seconds(dir_ / "clip.mp4"), 16 / kFps, 1 / kFps);
}

TEST_F(Audio, ASlateDelaysTheSoundAndTheTimecodeByItsFrame) {
  // The slate is the video's first frame: frame 8 is the second, with its own sound and timecode.
  write_click_wav(dir_ / "click.wav", 2.0, 20 / kFps);
  const std::string audio = "--audio '" + (dir_ / "click.wav").string() + "'";
  cli_test::RunResult r = render("plain", audio);
  ASSERT_EQ(r.status, 0) << r.output;
  r = render("slate", audio + " --slate --shot sync");
  ASSERT_EQ(r.status, 0) << r.output;
  const double plain = click_seconds(dir_ / "plain.mp4"), slate = click_seconds(dir_ / "slate.mp4");
  EXPECT_NEAR(plain, 12 / kFps, 0.25 / kFps);
  EXPECT_NEAR(slate - plain, 1 / kFps, 0.1 / kFps);
  EXPECT_EQ(probe_timecode(dir_ / "slate.mp4"), "10:00:00:07");
  EXPECT_NEAR(probe_audio_seconds(dir_ / "slate.mp4"), 17 / kFps, 1 / kFps);
}

TEST_F(Audio, ABroadcastWavIsPlacedByItsTimecodeUnlessAnOffsetIsGiven) {
  // The WAV starts at 10:00:00.5 (frame 15 of the take); its click 0.2 s in is frame 21.
  write_click_wav(dir_ / "bwf.wav", 1.0, 0.2, 36000.5);
  const std::string audio = "--audio '" + (dir_ / "bwf.wav").string() + "'";
  cli_test::RunResult r = render("timecode", audio);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(click_seconds(dir_ / "timecode.mp4"), (21 - 8) / kFps, 1 / kFps);
  // An explicit offset wins: the audio starts 0.1 s (3 frames) after the take's first frame, so
  // its click is at frame 9, 1 frame into the video.
  r = render("offset", audio + " --audio-offset 0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(click_seconds(dir_ / "offset.mp4"), (9 - 8) / kFps, 1 / kFps);
}

TEST_F(Audio, ASourceVideoGivesItsOwnSoundPlacedByItsTimecode) {
  // A .mov as Live Link Face records one: video, sound and a tmcd track (10:00:00:05, frame 5 of
  // the take). Its click 0.5 s in is frame 20, 12 frames into the clip of frames 8-23.
  write_click_wav(dir_ / "click.wav", 1.2, 0.5);
  const fs::path mov = dir_ / "take.mov";
  const cli_test::RunResult made = cli_test::shell(
      "ffmpeg -v error -y -f lavfi -i color=c=gray:s=32x32:r=30:d=1.2 -i '" +
      (dir_ / "click.wav").string() +
      "' -c:v libx264 -preset ultrafast -c:a aac -timecode 10:00:00:05 -shortest '" + mov.string() +
      "'");
  ASSERT_EQ(made.status, 0) << made.output;
  const cli_test::RunResult r =
      rigmap("compare --source '" + mov.string() + "' --panel 'A=builtin:actor:" + take_ +
             "' --size 64x64 --frames 8-23 --no-frames -q -o '" + (dir_ / "frames").string() +
             "' --video '" + (dir_ / "compare.mp4").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(click_seconds(dir_ / "compare.mp4"), 12 / kFps, 1 / kFps);
  EXPECT_EQ(probe_timecode(dir_ / "compare.mp4"), "10:00:00:08");
}

TEST_F(Audio, BadAudioIsExitTwoNamingTheFile) {
  const std::string missing = (dir_ / "missing.wav").string();
  cli_test::RunResult r = render("missing", "--audio '" + missing + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;

  // A file FFmpeg opens that holds no sound: a PNG.
  const std::string image = std::string(RIGMAP_GOLDEN_DIR) + "/actor_neutral_front.png";
  ASSERT_TRUE(fs::exists(image)) << image;
  r = render("silent", "--audio '" + image + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(image), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no audio stream"), std::string::npos) << r.output;

  // An offset that puts the whole 1 s of sound before the clip's first frame.
  write_click_wav(dir_ / "click.wav", 1.0, 0.5);
  r = render("early", "--audio '" + (dir_ / "click.wav").string() + "' --audio-offset -5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("click.wav"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("before the clip's first frame"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "early.mp4"));
}

TEST_F(Audio, AJobsSoundSurvivesShardsAndEncode) {
  // builtin:performance has no timecodes: frame / fps; the audio starts 2 frames after frame 0,
  // so the click 0.4 s into the WAV is frame 14, 6 frames into a clip of frames 8-23.
  write_click_wav(dir_ / "click.wav", 1.5, 0.4);
  nlohmann::json job = {{"source",
                         {{"sequence", "builtin:performance"},
                          {"rig", "builtin:actor"},
                          {"audio", "click.wav"},
                          {"audio_offset", 2 / kFps}}},
                        {"character", "builtin:character"},
                        {"examples", {{"suggest", 4}, {"artist", "builtin:artist"}}},
                        {"methods", {"rls-lle-linear"}},
                        {"outputs", {{"sheet", ""}}},
                        {"render", {{"size", {64, 64}}, {"frames", "8-23"}}}};
  const std::string path = (dir_ / "job.json").string();
  std::ofstream(path) << job.dump(2);
  const std::string out = (dir_ / "run").string();
  cli_test::RunResult r = rigmap("run '" + path + "' -o '" + out + "' --stage fit -q");
  ASSERT_EQ(r.status, 0) << r.output;
  // The manifest records the audio with its checksum, as every input.
  const nlohmann::json manifest =
      nlohmann::json::parse(cli_test::slurp(out + "/manifest-fit.json"));
  bool recorded = false;
  for (const auto& input : manifest["inputs"]) {
    recorded = recorded || (input.value("role", "") == "audio" &&
                            input.value("sha256", std::string()).size() == 64);
  }
  EXPECT_TRUE(recorded);
  for (const char* shard : {"0/2", "1/2"}) {
    r = rigmap("run '" + path + "' -o '" + out + "' --stage render -q --shard " + shard);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const fs::path joined = dir_ / "joined.mp4";
  r = rigmap("encode '" + out + "' -q -o '" + joined.string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NEAR(click_seconds(joined), (14 - 8) / kFps, 1 / kFps);
  EXPECT_EQ(probe_timecode(joined), "00:00:00:08");

  // A job whose audio is missing is refused before any work, the key and file named.
  job["source"]["audio"] = "nope.wav";
  std::ofstream(path) << job.dump(2);
  r = rigmap("run '" + path + "' -o '" + (dir_ / "bad").string() + "'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("source.audio"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nope.wav"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "clip.json"));
}

TEST_F(Audio, AMovHasPcmSoundAndItsTimecodeAndProresIsForMovsOnly) {
  // The click at frame 20; the clip of frames 8-23 starts at 10:00:00:08.
  write_click_wav(dir_ / "click.wav", 2.0, 20 / kFps);
  const std::string args = "render --rig builtin:actor --params '" + take_ +
                           "' --size 64x64 --frames 8-23 --no-frames -q -o '" +
                           (dir_ / "frames").string() + "' --audio '" +
                           (dir_ / "click.wav").string() + "' --video '";
  for (const std::string codec : {"h264", "prores"}) {
    const fs::path mov = dir_ / (codec + ".mov");
    const cli_test::RunResult r = rigmap(args + mov.string() + "' --codec " + codec);
    ASSERT_EQ(r.status, 0) << r.output;
    const cli_test::RunResult audio = cli_test::shell(
        "ffprobe -v error -select_streams a:0 -show_entries stream=codec_name "
        "-of default=nw=1:nk=1 '" +
        mov.string() + "'");
    EXPECT_EQ(audio.output, "pcm_s16le\n") << codec;
    const cli_test::RunResult video = cli_test::shell(
        "ffprobe -v error -select_streams v:0 -show_entries stream=codec_name "
        "-of default=nw=1:nk=1 '" +
        mov.string() + "'");
    EXPECT_EQ(video.output, (codec == "h264" ? "h264\n" : "prores\n")) << codec;
    EXPECT_EQ(probe_timecode(mov), "10:00:00:08") << codec;
    // PCM: the click 12 frames in, to the sample.
    EXPECT_NEAR(click_seconds(mov), 12 / kFps, 1.0 / kRate) << codec;
  }
  const fs::path mp4 = dir_ / "prores.mp4";
  const cli_test::RunResult r = rigmap(args + mp4.string() + "' --codec prores");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected a .mov path"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(mp4));
}
