// The tracker formats through the commands, as a user runs them: info, convert, retarget, apply
// and a job read Audio2Face, OpenFace and MediaPipe takes whatever their file names; the read
// options (--scale, --min-confidence, --face) reach the loader; bad input is exit 2 with the file
// and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_test_util.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

using cli_test::rigmap;
using cli_test::RunResult;

std::string data(const std::string& name) {
  return std::string(RIGMAP_TEST_DATA) + "/sequence/" + name;
}
std::string out_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "cli_trackers";
  fs::create_directories(d);
  return d.string();
}
std::string q(const std::string& s) { return "'" + s + "'"; }
void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(CliTrackers, InfoNamesEachFormatWhateverTheFileIsCalled) {
  const std::string dir = out_dir();
  const struct {
    const char* sample;
    const char* copy;
    const char* format;
  } cases[] = {{"a2f_small.json", "a2f_export.txt", "NVIDIA Audio2Face JSON"},
               {"openface_small.csv", "openface_take", "OpenFace CSV"},
               {"mediapipe_small.json", "mp.dump", "MediaPipe Face Landmarker JSON"},
               {"mediapipe_lines.jsonl", "mp_lines.jsonl", "MediaPipe Face Landmarker JSON"}};
  for (const auto& c : cases) {
    const std::string path = dir + "/" + c.copy;
    fs::copy_file(data(c.sample), path, fs::copy_options::overwrite_existing);
    const RunResult r = rigmap("info " + q(path));
    EXPECT_EQ(r.status, 0) << c.copy << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, std::string("format:       ") + c.format)) << c.copy << "\n"
                                                                              << r.output;
  }
}

TEST(CliTrackers, InfoScalesOpenFaceIntensitiesAndSaysSo) {
  RunResult r = rigmap("info " + q(data("openface_small.csv")));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "note:         scale: OpenFace AU intensities are 0-5"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "valid frames: 3 (2 marked invalid")) << r.output;
  // AU12 peaks at 5.00 in the file: 1 after the auto scale, 5 with --scale 1.
  auto au12_max = [](const std::string& out) {
    const size_t at = out.find("\n  AU12 ");
    if (at == std::string::npos) return -1.0;
    std::istringstream row(out.substr(at + 1, out.find('\n', at + 1) - at - 1));
    std::string name;
    double min = 0, max = -1;
    row >> name >> min >> max;
    return max;
  };
  EXPECT_DOUBLE_EQ(au12_max(r.output), 1.0) << r.output;
  r = rigmap("info " + q(data("openface_small.csv")) + " --scale 1 --face 1 --min-confidence 0.95");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "valid frames: 0 (2 marked invalid")) << r.output;
  r = rigmap("info " + q(data("openface_small.csv")) + " --scale 1 --face 1 --min-confidence 0.5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "frames:       2 (frame 0 to 1)")) << r.output;
  EXPECT_FALSE(contains(r.output, "scale:")) << r.output;
}

TEST(CliTrackers, ConvertWritesAGenericCsvOfTheFaceAskedFor) {
  const std::string out = out_dir() + "/face1.csv";
  fs::remove(out);
  const RunResult r =
      rigmap("convert " + q(data("openface_small.csv")) + " " + q(out) + " --face 1 --scale 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence s = retarget::read_sequence(out);
  ASSERT_EQ(s.num_frames(), 2);
  EXPECT_EQ(s.values(1, s.channel_index("AU45")), 4.5);
  EXPECT_EQ(s.values(1, s.channel_index("AU01")), 1.25);
}

TEST(CliTrackers, ConvertScalesZeroToHundredAndPrintsTheNote) {
  const std::string in = out_dir() + "/ifm.csv", out = out_dir() + "/ifm_01.csv";
  write(in, "frame,eyeBlink_L,jawOpen,headYaw\n0,0,12.5,-20\n1,100,50,30\n");
  RunResult r = rigmap("convert " + q(in) + " " + q(out));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "scale: shape values reach 100: read as 0-100")) << r.output;
  retarget::Sequence s = retarget::read_sequence(out);
  EXPECT_DOUBLE_EQ(s.values(1, 0), 1.0);
  EXPECT_EQ(s.values(1, 2), 30);
  r = rigmap("convert " + q(in) + " " + q(out) + " --scale 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(retarget::read_sequence(out).values(1, 0), 100);
  r = rigmap("convert " + q(in) + " " + q(out) + " --scale zero");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "expected auto or a factor above 0")) << r.output;
}

TEST(CliTrackers, RetargetAndApplyTakeAnAudio2FaceSource) {
  const std::string dir = out_dir();
  const std::string examples = dir + "/a2f_examples.csv", track = dir + "/a2f_track.csv",
                    model = dir + "/a2f_model.json", applied = dir + "/a2f_applied.csv";
  write(examples, "frame,jaw,smile\n0,0.1,0.5\n2,1,0\n3,0.5,1.2\n");
  RunResult r = rigmap("retarget --source " + q(data("a2f_small.json")) + " --examples " +
                       q(examples) + " -o " + q(track) + " --model-out " + q(model) +
                       " --method rls-none-linear --smooth 0");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence t = retarget::read_sequence(track);
  EXPECT_EQ(t.num_frames(), 4);
  EXPECT_EQ(t.channels, (std::vector<std::string>{"jaw", "smile"}));
  r = rigmap("apply --model " + q(model) + " --source " + q(data("a2f_small.json")) + " -o " +
             q(applied) + " --smooth 0");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence a = retarget::read_sequence(applied);
  EXPECT_TRUE(a.values.isApprox(t.values, 1e-12)) << a.values << "\n" << t.values;
}

TEST(CliTrackers, BadTrackerFilesAreExitTwoWithFileAndLine) {
  const std::string dir = out_dir();
  const struct {
    const char* name;
    const char* text;
    const char* where;
  } cases[] = {
      {"short.json",
       "{\"exportFps\": 30, \"facsNames\": [\"a\", \"b\"],\n\"weightMat\": [[0, 1],\n [2]]}",
       "short.json:3:2: weightMat row 1 holds 1 weights, expected 2"},
      {"presence.csv",
       "frame, face_id, timestamp, confidence, success, AU01_r, AU01_c\n1, 0, 0, 0.9, 1, 1, 2\n",
       "presence.csv:2:21: column 'AU01_c' holds '2', expected 0 or 1"},
      {"mp.jsonl",
       "{\"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0.5}]}\n"
       "{\"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0.5}\n",
       "mp.jsonl:3:1: expected ',' or ']' after an array item, found the end of the file"},
  };
  for (const auto& c : cases) {
    const std::string path = dir + "/" + c.name;
    write(path, c.text);
    for (const std::string command : {"info ", "convert "}) {
      const RunResult r =
          rigmap(command + q(path) + (command == "convert " ? " " + q(dir + "/never.csv") : ""));
      EXPECT_EQ(r.status, 2) << command << c.name << "\n" << r.output;
      EXPECT_TRUE(contains(r.output, c.where)) << command << c.name << "\n" << r.output;
    }
  }
  EXPECT_FALSE(fs::exists(dir + "/never.csv"));
}

TEST(CliTrackers, AJobReadsItsSourceWithTheSourceOptions) {
  const std::string dir = out_dir() + "/job";
  fs::create_directories(dir);
  write(dir + "/examples.csv", "frame,smile\n0,0\n1,1\n4,0.5\n");
  fs::copy_file(data("openface_small.csv"), dir + "/take.csv",
                fs::copy_options::overwrite_existing);
  write(dir + "/bad.job.json",
        "{\"source\": {\"sequence\": \"take.csv\", \"scale\": \"big\", \"face\": -1, "
        "\"min_confidence\": 2},\n \"character\": \"builtin:character\", \"examples\": "
        "{\"file\": \"examples.csv\"}, \"methods\": [\"rls-none-linear\"]}");
  RunResult r =
      rigmap("run " + q(dir + "/bad.job.json") + " -o " + q(dir + "/out_bad") + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  for (const char* problem : {"source.scale: expected \"auto\" or a factor above 0",
                              "source.face: expected a face_id", "source.min_confidence"}) {
    EXPECT_TRUE(contains(r.output, problem)) << problem << "\n" << r.output;
  }
  write(dir + "/take.job.json",
        "{\"source\": {\"sequence\": \"take.csv\", \"face\": 0, \"min_confidence\": 0.5},\n"
        " \"character\": \"builtin:character\", \"examples\": {\"file\": \"examples.csv\"},\n"
        " \"methods\": [\"rls-none-linear\"]}");
  r = rigmap("run " + q(dir + "/take.job.json") + " -o " + q(dir + "/out") + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "5 frames (4 valid)")) << r.output;
  EXPECT_TRUE(contains(r.output, "source: scale: OpenFace AU intensities are 0-5")) << r.output;
}
