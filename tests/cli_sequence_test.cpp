// `rigmap info` and `rigmap convert`, run as a user would: the built binary, its exit status, its
// messages, and the files it leaves.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>

#include "cli_test_util.h"
#include "sequence/sequence_io.h"
#include "test_names.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;
using cli_test::RunResult;
using cli_test::slurp;

std::string data(const std::string& name) {
  return std::string(RIGMAP_TEST_DATA) + "/sequence/" + name;
}
std::string out_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "cli_sequence";
  fs::create_directories(d);
  return d.string();
}
std::string q(const std::string& s) { return "'" + s + "'"; }
int files_in(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

}  // namespace

TEST(CliSequence, HelpDescribesCommandsAndOptions) {
  RunResult r = rigmap("convert --help");
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* s : {"--node", "--fps", "--drop-invalid", "--keep-invalid", "--channels"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  }
  r = rigmap("info --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("valid frames"), std::string::npos) << r.output;
}

TEST(CliSequence, InfoDescribesASequence) {
  RunResult r = rigmap("info " + q(data("llf_small.csv")));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Live Link Face CSV"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames:       5 (frame 0 to 5, 1 missing in between)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("valid frames: 4 (1 marked invalid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("channels:     4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame rate:   30 fps"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("duration:     0.200 s"), std::string::npos) << r.output;
  // The value range excludes the lost frame's zeros: EyeBlinkLeft spans 0.1 .. 0.5.
  EXPECT_NE(r.output.find("EyeBlinkLeft            0.1            0.5"), std::string::npos)
      << r.output;
  r = rigmap("info " + q(data("tangents.anim")));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("Maya .anim"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frame rate:   24 fps"), std::string::npos) << r.output;
}

TEST(CliSequence, InfoOnARealTake) {
  const std::string take = std::string(RIGMAP_SHARED_DATA) + "/livelinkface/S88-001.csv";
  if (!fs::exists(take)) GTEST_SKIP() << "would describe " << take;
  const RunResult r = rigmap("info " + q(take));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("valid frames: 1662 (277 marked invalid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("channels:     61"), std::string::npos) << r.output;
}

TEST(CliSequence, InfoOnSomethingElseSaysSo) {
  const std::string path = out_dir() + "/notes.xyz";
  std::ofstream(path) << "hello\n";
  const RunResult r = rigmap("info " + q(path));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a sequence, mesh or rig"), std::string::npos) << r.output;
}

// `info` on a rig whose meshes are "data:" paths resolves them under --data-root, as the
// commands that load rigs do.
TEST(CliSequence, InfoOnARigTakesTheDataRoot) {
  const std::string rig = out_dir() + "/data_paths.rig.json";
  std::ofstream(rig) << R"({"neutral": "data:objset/neutral.obj",)"
                     << R"( "shapes": [{"name": "up", "mesh": "data:objset/up.obj"}]})";
  const std::string root = std::string(RIGMAP_TEST_DATA) + "/rig";
  RunResult r = rigmap("info " + q(rig) + " --data-root " + q(root));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(rig + ": rig"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shapes     1"), std::string::npos) << r.output;
  r = rigmap("info " + q(rig) + " --data-root " + q(out_dir() + "/no_such_root"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("objset/neutral.obj"), std::string::npos) << r.output;
}

// Each bad-input case: exit 2, one message naming the file and the line (and column
// or channel), and no output file.
struct BadCase {
  const char* input;
  const char* where;  // what must follow the file name in the message
  const char* says;
};
// ctest lists each case by this (not a dump of the struct's bytes).
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.input; }

class CliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInput, ExitsTwoWithTheMessageAndLeavesNoFile) {
  const BadCase& c = GetParam();
  const std::string input = data(c.input);
  const std::string dir = out_dir() + "/bad_" + fs::path(c.input).stem().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* ext : {".csv", ".anim"}) {
    const std::string output = dir + "/out" + ext;
    const RunResult r = rigmap("convert " + q(input) + " " + q(output));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("rigmap: error: " + input + c.where), std::string::npos)
        << "expected '" << input << c.where << "' in: " << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    EXPECT_EQ(files_in(dir), 0) << "a file was left behind in " << dir;
  }
  const RunResult info = rigmap("info " + q(input));
  EXPECT_EQ(info.status, 2) << info.output;
  EXPECT_NE(info.output.find(c.says), std::string::npos) << info.output;
}

INSTANTIATE_TEST_SUITE_P(
    BadSequences, CliBadInput,
    ::testing::Values(BadCase{"empty.csv", ": ", "file is empty"},
                      BadCase{"missing_header.csv", ":1:1: ", "header row was expected"},
                      BadCase{"non_numeric.csv",
                              ":3:3: ", "channel 'jawOpen': found 'abc', expected a finite number"},
                      BadCase{"wrong_columns.csv", ":3:6: ", "found 2 cells, expected 3"},
                      BadCase{"duplicate_frame.csv", ":4:1: ", "duplicate frame index 1"},
                      BadCase{"decreasing_frame.csv", ":4:1: ", "is not greater than 5"},
                      BadCase{"nan.csv",
                              ":3:7: ", "channel 'mouthSmile_L': found 'NaN' (not finite)"},
                      BadCase{"inf.csv", ":3:3: ", "channel 'jawOpen': found 'inf' (not finite)"},
                      BadCase{"truncated.anim", ":13: ", "the file is truncated"},
                      BadCase{"unknown_timeunit.anim", ":2:10: ", "unknown timeUnit 'fortnight'"},
                      BadCase{"fixed_missing_fields.anim", ":11:", "has 7 fields, expected 11"},
                      BadCase{"llf_bad_value.csv", ":3:23: ", "channel 'JawOpen': found 'x'"},
                      BadCase{"does_not_exist.csv", ": ", "file does not exist"}),
    test_names::by<BadCase>([](const BadCase& c) { return c.input; }));

TEST(CliSequence, DirectoryGivenAsAFile) {
  const std::string dir = out_dir() + "/a_directory.csv";
  fs::create_directories(dir);
  RunResult r = rigmap("convert " + q(dir) + " " + q(out_dir() + "/x.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(dir + ": is a directory, expected a file"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out_dir() + "/x.csv"));
  r = rigmap("convert " + q(data("frames.csv")) + " " + q(dir));
  EXPECT_EQ(r.status, 2) << r.output;
}

TEST(CliSequence, FailedConvertKeepsAnExistingOutput) {
  const std::string dir = out_dir() + "/keep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string output = dir + "/out.csv";
  std::ofstream(output) << "precious";
  const RunResult r = rigmap("convert " + q(data("nan.csv")) + " " + q(output));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(slurp(output), "precious");
  EXPECT_EQ(files_in(dir), 1);
}

TEST(CliSequence, RefusesToOverwriteTheInput) {
  const std::string path = out_dir() + "/self.csv";
  fs::copy_file(data("frames.csv"), path, fs::copy_options::overwrite_existing);
  const RunResult r = rigmap("convert " + q(path) + " " + q(path));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(slurp(path), slurp(data("frames.csv")));
}

TEST(CliSequence, OptionErrors) {
  RunResult r = rigmap("convert --drop-invalid --keep-invalid " + q(data("frames.csv")) + " " +
                       q(out_dir() + "/o.csv"));
  EXPECT_EQ(r.status, 1) << r.output;
  r = rigmap("convert --fps -24 " + q(data("frames.csv")) + " " + q(out_dir() + "/o.csv"));
  EXPECT_EQ(r.status, 1) << r.output;
  r = rigmap("convert " + q(data("frames.csv")) + " " + q(out_dir() + "/o.txt"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected a .csv or .anim"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out_dir() + "/o.txt"));
  r = rigmap("convert --channels jawOpen,nope " + q(data("frames.csv")) + " " +
             q(out_dir() + "/o.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--channels: no channel named 'nope'"), std::string::npos) << r.output;
  r = rigmap("convert --fps 30.37 " + q(data("frames.csv")) + " " + q(out_dir() + "/o.anim"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("no Maya timeUnit"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out_dir() + "/o.anim"));
}

TEST(CliSequence, ConvertRoundTrips) {
  const std::string dir = out_dir() + "/roundtrip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // csv -> anim -> csv, with --fps 24 choosing the timeUnit.
  RunResult r =
      rigmap("convert --fps 24 --node face " + q(data("noframe.csv")) + " " + q(dir + "/a.anim"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(slurp(dir + "/a.anim").find("timeUnit film;"), std::string::npos);
  EXPECT_NE(slurp(dir + "/a.anim").find("anim jawOpen jawOpen face"), std::string::npos);
  r = rigmap("convert " + q(dir + "/a.anim") + " " + q(dir + "/b.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  retarget::ReadOptions ro;
  ro.fps = 24;
  const retarget::Sequence original = retarget::read_sequence(data("noframe.csv"), ro);
  const retarget::Sequence back = retarget::read_sequence(dir + "/b.csv", ro);
  EXPECT_EQ(back.channels, original.channels);
  EXPECT_EQ(back.frames, original.frames);
  EXPECT_TRUE(back.values == original.values);

  // Live Link Face -> csv keeps the lost frame (valid column) or drops it.
  r = rigmap("convert " + q(data("llf_small.csv")) + " " + q(dir + "/keep.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence kept = retarget::read_sequence(dir + "/keep.csv");
  EXPECT_EQ(kept.frames, (std::vector<int64_t>{0, 1, 2, 4, 5}));
  EXPECT_EQ(kept.num_valid(), 4);
  r = rigmap("convert --drop-invalid --channels JawOpen,eyeBlink_L " + q(data("llf_small.csv")) +
             " " + q(dir + "/drop.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(dir + "/drop.csv"),
            "frame,JawOpen,EyeBlinkLeft\n0,0.2,0.1\n1,0.3,0.2\n4,0.5,0.4\n5,0.6,0.5\n");
  // Live Link Face -> anim at its inferred 30 fps.
  r = rigmap("convert --drop-invalid " + q(data("llf_small.csv")) + " " + q(dir + "/llf.anim"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(slurp(dir + "/llf.anim").find("timeUnit ntsc;"), std::string::npos);
  const retarget::Sequence anim = retarget::read_sequence(dir + "/llf.anim");
  EXPECT_EQ(anim.num_channels(), 4);
  EXPECT_EQ(anim.frames.back(), 5);
  // Frame 2 was dropped: the linear keys at frames 1 (0.3) and 4 (0.5) give a third of the way.
  EXPECT_NEAR(anim.values(2, anim.channel_index("JawOpen")), 0.3 + 0.2 / 3, 1e-12);
  // Nothing but the outputs in the folder.
  EXPECT_EQ(files_in(dir), 5);
}

TEST(CliSequence, InfoDescribesTheBuiltinPerformance) {
  RunResult r = rigmap("info builtin:performance");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("format:       built-in (generated in code)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("frames:       240 (frame 0 to 239)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("channels:     22"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("jawOpen"), std::string::npos) << r.output;
  // It converts like a file.
  const std::string out = out_dir() + "/builtin_performance.csv";
  r = rigmap("convert builtin:performance " + q(out));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(retarget::read_sequence(out).num_frames(), 240);
}

// --mirror and --swap on the commands that read a source (here convert and info): the values
// trade places, the notes say so, and a swap naming no channel is exit 2 naming file and channel.
TEST(CliSequence, MirrorAndSwapTradeChannels) {
  const std::string dir = out_dir() + "/handedness";
  fs::create_directories(dir);
  const std::string input = dir + "/take.csv";
  std::ofstream(input) << "frame,EyeBlinkLeft,EyeBlinkRight,MouthLeft,MouthRight,HeadYaw\n"
                          "0,0.1,0.2,0.3,0.4,0.5\n";
  const std::string mirrored = dir + "/mirrored.csv";
  RunResult r = rigmap("convert --mirror -v " + q(input) + " " + q(mirrored));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("mirror: traded 2 left/right pairs; negated HeadYaw"), std::string::npos)
      << r.output;
  retarget::Sequence s = retarget::read_sequence(mirrored);
  EXPECT_DOUBLE_EQ(s.values(0, s.channel_index("EyeBlinkLeft")), 0.2);
  EXPECT_DOUBLE_EQ(s.values(0, s.channel_index("MouthRight")), 0.3);
  EXPECT_DOUBLE_EQ(s.values(0, s.channel_index("HeadYaw")), -0.5);

  const std::string swapped = dir + "/swapped.csv";
  r = rigmap("convert --swap MouthLeft,MouthRight " + q(input) + " " + q(swapped));
  ASSERT_EQ(r.status, 0) << r.output;
  s = retarget::read_sequence(swapped);
  EXPECT_DOUBLE_EQ(s.values(0, s.channel_index("MouthLeft")), 0.4);
  EXPECT_DOUBLE_EQ(s.values(0, s.channel_index("EyeBlinkLeft")), 0.1);

  r = rigmap("info --swap MouthLeft,MouthSide " + q(input));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(input + ": swap MouthLeft,MouthSide: no channel MouthSide"),
            std::string::npos)
      << r.output;
  r = rigmap("info --swap MouthLeft " + q(input));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected two channel names, A,B"), std::string::npos) << r.output;
}
