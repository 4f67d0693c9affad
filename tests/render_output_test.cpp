// Image sinks, the threaded sink, the H.264 sink (checked with ffprobe) and the video reader.
#include <gtest/gtest.h>
#include <sched.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>

#include "base/error.h"
#include "render/frame_sink.h"
#include "render/image_io.h"
#include "render_test_util.h"

namespace fs = std::filesystem;

namespace {

using render_test::card;

std::string run(const std::string& cmd) { return render_test::command_output(cmd); }

// ffprobe's value for `entry` of the first video stream (e.g. "codec_name", "nb_read_frames").
std::string probe(const std::string& path, const std::string& entry, bool count = false) {
  std::string out = run(std::string("ffprobe -v error -select_streams v:0 ") +
                        (count ? "-count_frames " : "") + "-show_entries stream=" + entry +
                        " -of default=noprint_wrappers=1:nokey=1 '" + path + "' 2>/dev/null");
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

bool any_temporary(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  }
  return false;
}

TEST(RenderFps, Rationals) {
  EXPECT_EQ(render::fps_to_rational(30.0).num, 30);
  EXPECT_EQ(render::fps_to_rational(30.0).den, 1);
  EXPECT_EQ(render::fps_to_rational(29.97).num, 30000);
  EXPECT_EQ(render::fps_to_rational(29.97).den, 1001);
  EXPECT_EQ(render::fps_to_rational(59.94).num, 60000);
  EXPECT_EQ(render::fps_to_rational(12.5).num, 25);
  EXPECT_EQ(render::fps_to_rational(12.5).den, 2);
  EXPECT_THROW(render::fps_to_rational(0.0), rigmap::InputError);
}

TEST(RenderImageIo, PngExrJpegRoundTripAndAtomicNames) {
  const std::string dir = render_test::output_dir("image_io");
  const render::Image image = card(40, 30, 2);
  render::write_image(image, dir + "/card.png");
  const render::Image back = render::read_image(dir + "/card.png");
  EXPECT_EQ(back.pixels, image.pixels);  // PNG is lossless, 8-bit
  render::write_image(image, dir + "/card.jpg");
  const render::Image jpg = render::read_image(dir + "/card.jpg");
  ASSERT_EQ(jpg.width, 40);
  EXPECT_NEAR(jpg.pixel(20, 15)[0], image.pixel(20, 15)[0], 12);
  render::write_image(image, dir + "/card.exr");
  EXPECT_EQ(probe(dir + "/card.exr", "codec_name"), "exr");
  const render::Image exr = render::read_image(dir + "/card.exr");
  ASSERT_EQ(exr.height, 30);
  // EXR holds linear values: mid-grey display 128 is about 0.22 linear (-> 56 as 8-bit).
  EXPECT_LT(exr.pixel(20, 15)[0], image.pixel(20, 15)[0]);
  EXPECT_FALSE(any_temporary(dir));
  EXPECT_THROW(render::write_image(image, dir + "/card.bmpx"), rigmap::InputError);
  EXPECT_THROW(render::read_image(dir + "/missing.png"), std::exception);
}

TEST(RenderImageIo, PngCompressionLevelIsApplied) {
  // Its own folder: ctest runs tests side by side, and the round trip above checks that its
  // folder holds no temporary file.
  const std::string dir = render_test::output_dir("png_compression");
  render::Image image = card(256, 256, 3);
  render::ImageWriteOptions fast, small;
  fast.png_compression = 0;
  small.png_compression = 9;
  render::write_image(image, dir + "/level0.png", fast);
  render::write_image(image, dir + "/level9.png", small);
  EXPECT_GT(fs::file_size(dir + "/level0.png"), 2 * fs::file_size(dir + "/level9.png"));
  EXPECT_EQ(render::read_image(dir + "/level0.png").pixels,
            render::read_image(dir + "/level9.png").pixels);
}

TEST(RenderSinks, ImageSequenceUsesRealFrameNumbersOnItsThread) {
  const std::string dir = render_test::output_dir("sequence");
  for (const auto& e : fs::directory_iterator(dir)) fs::remove(e.path());
  render::ImageSequenceOptions options;
  options.directory = dir;
  options.write.png_compression = 1;
  auto sink = render::make_threaded_sink(render::make_image_sequence_sink(options), 2);
  for (int f = 12; f < 20; f += 2) sink->write(card(32, 24, f), f);
  sink->finish();
  for (int f = 12; f < 20; f += 2) {
    const std::string path = dir + "/" + render::format_frame_name("frame_%05lld.png", f);
    ASSERT_TRUE(fs::exists(path)) << path;
    EXPECT_EQ(render::read_image(path).pixels, card(32, 24, f).pixels);
  }
  EXPECT_TRUE(fs::exists(dir + "/frame_00012.png"));
  EXPECT_FALSE(fs::exists(dir + "/frame_00013.png"));
  EXPECT_FALSE(any_temporary(dir));
  options.pattern = "frame.png";
  EXPECT_THROW(render::make_image_sequence_sink(options), rigmap::InputError);
  options.pattern = "frame_%05d.tif";
  EXPECT_THROW(render::make_image_sequence_sink(options), rigmap::InputError);
}

TEST(RenderSinks, ThreadedSinkRethrowsWorkerErrors) {
  struct Failing : render::FrameSink {
    void write(const render::Image&, int64_t frame) override {
      if (frame == 2) throw std::runtime_error("disk full at frame 2");
    }
    void finish() override {}
  };
  auto sink = render::make_threaded_sink(std::make_unique<Failing>(), 1);
  bool thrown = false;
  try {
    for (int f = 0; f < 50; ++f) sink->write(card(8, 8, f), f);
    sink->finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("frame 2"), std::string::npos);
  }
  EXPECT_TRUE(thrown);
}

TEST(RenderVideo, H264Mp4AgreesWithFfprobe) {
  if (run("ffprobe -version 2>/dev/null").empty()) GTEST_SKIP() << "ffprobe not installed";
  const std::string dir = render_test::output_dir("video");
  const std::string path = dir + "/clip.mp4";
  fs::remove(path);
  render::VideoOptions options;
  options.path = path;
  options.fps = render::fps_to_rational(29.97);
  options.crf = 20;
  const int frames = 45;
  {
    auto sink = render::make_threaded_sink(render::make_video_sink(96, 64, options));
    for (int f = 0; f < frames; ++f) sink->write(card(96, 64, f), 100 + f);
    EXPECT_TRUE(any_temporary(dir));  // in progress under a temporary name
    sink->finish();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(any_temporary(dir));
  EXPECT_EQ(probe(path, "codec_name"), "h264");
  EXPECT_EQ(probe(path, "pix_fmt"), "yuv420p");
  EXPECT_EQ(probe(path, "width"), "96");
  EXPECT_EQ(probe(path, "height"), "64");
  EXPECT_EQ(probe(path, "r_frame_rate"), "30000/1001");
  EXPECT_EQ(probe(path, "avg_frame_rate"), "30000/1001");
  EXPECT_EQ(probe(path, "nb_read_frames", true), std::to_string(frames));
  const double duration = std::stod(probe(path, "duration"));
  EXPECT_NEAR(duration, frames * 1001.0 / 30000.0, 1e-3);
  // Every frame's pts is consecutive: decoded frame i looks like card i.
  render::VideoReader reader(path);
  EXPECT_EQ(reader.width(), 96);
  EXPECT_EQ(reader.fps().num, 30000);
  render::Image image;
  int decoded = 0;
  auto mean_error = [](const render::Image& a, const render::Image& b) {
    double err = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) err += std::abs(a.pixels[i] - b.pixels[i]);
    return err / a.pixels.size();
  };
  while (reader.read(image)) {
    // Close to its own card (lossy), closer than to the next frame's card (order kept).
    const double own = mean_error(image, card(96, 64, decoded));
    EXPECT_LT(own, 10.0) << "frame " << decoded;
    EXPECT_LT(own, mean_error(image, card(96, 64, decoded + 1))) << "frame " << decoded;
    ++decoded;
  }
  EXPECT_EQ(decoded, frames);
  ASSERT_TRUE(reader.read_frame(7, image));  // reopens and decodes forward
  EXPECT_GT(image.pixel(7 * 8 + 4, 32)[2], 180);
  EXPECT_LT(image.pixel(8 * 8 + 4, 32)[2], 100);
}

TEST(RenderVideo, OddSizesArePaddedToEven) {
  const std::string dir = render_test::output_dir("video_odd");  // see PngCompressionLevelIsApplied
  const std::string path = dir + "/odd.mp4";
  render::VideoOptions options;
  options.path = path;
  options.fps = {25, 1};
  auto sink = render::make_video_sink(33, 21, options);
  for (int f = 0; f < 5; ++f) sink->write(card(33, 21, f), f);
  EXPECT_THROW(sink->write(card(32, 20, 0), 5), std::runtime_error);
  sink->finish();
  EXPECT_EQ(probe(path, "width"), "34");
  EXPECT_EQ(probe(path, "height"), "22");
  EXPECT_EQ(probe(path, "nb_read_frames", true), "5");
}

// Encodes 12 test cards with the calling thread (and so the encoder's) limited to `cpus` CPUs.
std::string encode_on_cpus(const std::string& path, int cpus) {
  cpu_set_t all, some;
  EXPECT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  CPU_ZERO(&some);
  for (int c = 0, taken = 0; c < CPU_SETSIZE && taken < cpus; ++c)
    if (CPU_ISSET(c, &all)) {
      CPU_SET(c, &some);
      ++taken;
    }
  EXPECT_EQ(sched_setaffinity(0, sizeof some, &some), 0);
  render::VideoOptions options;
  options.path = path;
  options.fps = {30, 1};
  auto sink = render::make_video_sink(96, 64, options);
  for (int f = 0; f < 12; ++f) sink->write(card(96, 64, f), f);
  sink->finish();
  sched_setaffinity(0, sizeof all, &all);
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(RenderVideo, TheSameFramesGiveTheSameBytesOnAnyNumberOfCores) {
  // x264 picks its thread count from the CPUs it may use, and writes it into the stream: a fixed
  // count (VideoOptions::threads) keeps a clip's bytes the same on a laptop and a farm node.
  const std::string dir = render_test::output_dir("video_cores");
  const std::string one = encode_on_cpus(dir + "/one.mp4", 1);
  const std::string all = encode_on_cpus(dir + "/all.mp4", CPU_SETSIZE);
  ASSERT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == all) << "the encoded bytes depend on the CPUs the encoder may use";
}

TEST(RenderVideo, UnfinishedVideoLeavesNoFile) {
  const std::string dir = render_test::output_dir("video_unfinished");
  for (const auto& e : fs::directory_iterator(dir)) fs::remove(e.path());
  render::VideoOptions options;
  options.path = dir + "/never.mp4";
  {
    auto sink = render::make_video_sink(32, 32, options);
    sink->write(card(32, 32, 0), 0);
  }  // destroyed without finish(): a failed run
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(render::VideoReader(dir + "/never.mp4"), std::exception);
}

}  // namespace
