#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "retarget_sequence_test_util.h"
#include "sequence/channel_names.h"
#include "sequence/livelinkface.h"
#include "sequence/sequence_io.h"
#include "test_names.h"

using retarget::parse_livelinkface_timecode;

TEST(LiveLinkFace, ParsesTimecodesWithSixtyFramesPerSecond) {
  double t = 0;
  ASSERT_TRUE(parse_livelinkface_timecode("16:48:39:43.245", t));
  EXPECT_NEAR(t, 16 * 3600 + 48 * 60 + 39 + 43.245 / 60, 1e-9);
  ASSERT_TRUE(parse_livelinkface_timecode("00:00:01:30", t));
  EXPECT_DOUBLE_EQ(t, 1.5);
  EXPECT_FALSE(parse_livelinkface_timecode("00:00:01:60.000", t));  // FF counts 0..59
  EXPECT_FALSE(parse_livelinkface_timecode("00:61:01:00.000", t));
  EXPECT_FALSE(parse_livelinkface_timecode("00:00:01", t));
  EXPECT_FALSE(parse_livelinkface_timecode("ab:00:01:00.0", t));
  EXPECT_EQ(retarget::format_livelinkface_timecode(16 * 3600 + 48 * 60 + 39 + 43.245 / 60),
            "16:48:39:43.245");
}

TEST(LiveLinkFace, InfersTheFrameRate) {
  std::vector<double> t;
  for (int i = 0; i < 100; ++i) t.push_back(i * (1.0 - 0.0002) / 30.0);  // drifting clock
  std::string note;
  EXPECT_EQ(retarget::infer_fps(t, &note), 30.0);
  EXPECT_NE(note.find("rounded to 30"), std::string::npos) << note;
  t.clear();
  for (int i = 0; i < 10; ++i) t.push_back(i / 37.0);
  EXPECT_NEAR(retarget::infer_fps(t), 37.0, 1e-9);  // no standard rate near: kept as measured
}

TEST(LiveLinkFace, SmallTakeKeepsLostRowsAndGaps) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("llf_small.csv"));
  EXPECT_EQ(s.format, "livelinkface");
  EXPECT_EQ(s.channels,
            (std::vector<std::string>{"EyeBlinkLeft", "JawOpen", "CheekPuff", "HeadYaw"}));
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2, 4, 5}));  // a dropped frame after row 3
  EXPECT_EQ(s.valid, (std::vector<uint8_t>{1, 1, 0, 1, 1}));
  EXPECT_EQ(s.values.row(2).cwiseAbs().sum(), 0.0);
  EXPECT_EQ(s.values(3, 3), -0.2);
  ASSERT_EQ(s.timecodes.size(), 5u);
  EXPECT_NEAR(s.timecodes[3] - s.timecodes[0], 8.0 / 60.0, 1e-9);
}

TEST(LiveLinkFace, TimecodesPassMidnight) {
  const retarget::Sequence s = retarget::parse_livelinkface(
      "Timecode,BlendShapeCount,A\n23:59:59:58.000,1,0.5\n00:00:00:00.000,1,0.25\n"
      "00:00:00:02.000,1,0.125\n",
      "m.csv");
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_NEAR(s.timecodes[1] - s.timecodes[0], 2.0 / 60.0, 1e-9);
}

TEST(LiveLinkFace, FpsOptionOverridesTheInferredRate) {
  retarget::ReadOptions ro;
  ro.fps = 60;
  const retarget::Sequence s = retarget::read_sequence(seq_data("llf_small.csv"), ro);
  EXPECT_EQ(s.fps, 60);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 2, 4, 8, 10}));
}

TEST(LiveLinkFace, BadInputNamesLineAndColumn) {
  std::string path = seq_data("llf_bad_timecode.csv");
  CaughtError e = catch_input_error([&] { retarget::read_sequence(path); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 1);
  EXPECT_NE(e.message.find("10:00:00:61.000"), std::string::npos) << e.message;
  path = seq_data("llf_bad_value.csv");
  e = catch_input_error([&] { retarget::read_sequence(path); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 23);
  EXPECT_NE(e.message.find("channel 'JawOpen': found 'x'"), std::string::npos) << e.message;
  const std::string h = "Timecode,BlendShapeCount,A,B\n";
  e = catch_input_error([&] { retarget::parse_livelinkface(h + "00:00:00:00.0,2,1\n", "m.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("found 1 values, expected 2"), std::string::npos) << e.message;
  e = catch_input_error([&] {
    retarget::parse_livelinkface(h + "00:00:00:02.0,2,1,2\n00:00:00:01.0,2,1,2\n", "m.csv");
  });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 3);
  EXPECT_NE(e.message.find("not later"), std::string::npos) << e.message;
  e = catch_input_error([&] { retarget::parse_livelinkface(h, "m.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("no data rows"), std::string::npos) << e.message;
}

// The six real takes.
struct Take {
  const char* name;
  int lost;
  int gaps;  // dropped frames: timecode steps of 2/30 s, counted with awk over the files
};
// ctest lists each case by this (not a dump of the struct's bytes).
void PrintTo(const Take& c, std::ostream* os) { *os << c.name; }

class LiveLinkFaceTake : public ::testing::TestWithParam<Take> {};

static int count_data_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int n = -1;  // the header
  while (std::getline(in, line)) {
    if (!line.empty()) ++n;
  }
  return n;
}

TEST_P(LiveLinkFaceTake, ReadsEveryRow) {
  const Take& take = GetParam();
  const std::string path = shared_data(std::string("livelinkface/") + take.name + ".csv");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const retarget::Sequence s = retarget::read_sequence(path);
  const int rows = count_data_rows(path);
  EXPECT_EQ(s.format, "livelinkface");
  ASSERT_EQ(s.num_frames(), rows);
  EXPECT_EQ(s.num_channels(), 61);
  EXPECT_EQ(s.channels.front(), "EyeBlinkLeft");
  EXPECT_EQ(s.channels[51], "TongueOut");
  EXPECT_EQ(s.channels.back(), "RightEyeRoll");
  // The first 52 channels are the ARKit shapes in their usual order.
  EXPECT_EQ(std::vector<std::string>(s.channels.begin(), s.channels.begin() + 52),
            retarget::arkit_blendshape_names());
  EXPECT_EQ(s.num_frames() - s.num_valid(), take.lost);
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames.front(), 0);
  EXPECT_EQ(s.frames.back(), rows - 1 + take.gaps);
  for (size_t i = 1; i < s.frames.size(); ++i) ASSERT_GT(s.frames[i], s.frames[i - 1]);
  // Invalid rows hold zeros; valid ones hold blendshape weights in [0, 1] (ARKit overshoots 1
  // by a few percent at the extremes).
  for (int r = 0; r < s.num_frames(); ++r) {
    if (!s.is_valid(r)) {
      ASSERT_EQ(s.values.row(r).cwiseAbs().maxCoeff(), 0.0) << r;
    } else {
      ASSERT_GE(s.values.row(r).head(52).minCoeff(), 0.0) << r;
      ASSERT_LE(s.values.row(r).head(52).maxCoeff(), 1.1) << r;
    }
  }
  const double duration = s.timecodes.back() - s.timecodes.front();
  EXPECT_NEAR(duration * s.fps, static_cast<double>(s.frames.back()), 2.0);
}

INSTANTIATE_TEST_SUITE_P(SharedData, LiveLinkFaceTake,
                         ::testing::Values(Take{"S07-001", 0, 2}, Take{"S88-001", 277, 3},
                                           Take{"alex_rom_3", 0, 3}, Take{"alex_rom_4", 0, 2},
                                           Take{"apfel", 35, 2}, Take{"facial", 0, 1}),
                         test_names::by<Take>([](const Take& t) { return t.name; }));

TEST(LiveLinkFace, TakeConvertsToCsvAndBackWithItsMask) {
  const std::string path = shared_data("livelinkface/S88-001.csv");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const retarget::Sequence s = retarget::read_sequence(path);
  const std::string out = test_output("S88-001.csv");
  retarget::write_sequence(s, out);
  retarget::ReadOptions ro;
  ro.fps = s.fps;
  const retarget::Sequence r = retarget::read_sequence(out, ro);
  EXPECT_EQ(r.format, "csv");
  EXPECT_EQ(r.channels, s.channels);
  EXPECT_EQ(r.frames, s.frames);
  EXPECT_EQ(r.valid, s.valid);
  EXPECT_TRUE(r.values == s.values);
}
