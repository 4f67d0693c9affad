// The face trackers' exports (retarget/trackers.h): Audio2Face JSON, OpenFace CSV, MediaPipe
// JSON, read from samples written from their documented layouts, their sniffing by content, the
// value scale rule, and the refusals of bad input with file, line and column.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "retarget_sequence_test_util.h"
#include "sequence/channel_names.h"
#include "sequence/livelinkface.h"
#include "sequence/sequence_io.h"
#include "sequence/trackers.h"
#include "test_names.h"

namespace {

bool has_note(const retarget::Sequence& s, const std::string& part) {
  return std::any_of(s.notes.begin(), s.notes.end(),
                     [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

std::string notes_of(const retarget::Sequence& s) {
  std::string all;
  for (const std::string& n : s.notes) all += n + "\n";
  return all;
}

// A copy of a sample under another name, to show that content, not the extension, decides.
std::string renamed_copy(const std::string& sample, const std::string& name) {
  const std::string path = test_output(name);
  std::filesystem::copy_file(seq_data(sample), path,
                             std::filesystem::copy_options::overwrite_existing);
  return path;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Audio2Face

TEST(Audio2Face, ReadsWeightsAtTheExportRate) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("a2f_small.json"));
  EXPECT_EQ(s.format, "audio2face");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"eyeBlinkLeft", "jawOpen", "mouthSmileRight"}));
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(s.num_valid(), 4);
  EXPECT_EQ(s.values(1, 1), 0.375);
  EXPECT_EQ(s.values(2, 2), -0.0625);  // as written: no clamping
  EXPECT_EQ(s.values(3, 2), 1.25);
  EXPECT_TRUE(has_note(s, "joint transforms left out (3 joint(s): jaw, eye_L, eye_R)"))
      << notes_of(s);
  retarget::ReadOptions o;
  o.fps = 60;
  EXPECT_EQ(retarget::read_sequence(seq_data("a2f_small.json"), o).fps, 60);
}

TEST(Audio2Face, NamesBindToAnArkitRig) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("a2f_small.json"));
  const retarget::ChannelBinding b =
      retarget::bind_channels(s.channels, retarget::arkit_blendshape_names());
  EXPECT_EQ(b.num_bound(), 3);
  EXPECT_TRUE(b.unmatched_source.empty());
}

struct BadInput {
  std::string name, text;
  int line, column;
  std::string message;
};
// ctest lists each case by its name (not a dump of the struct's bytes).
void PrintTo(const BadInput& p, std::ostream* os) { *os << p.name; }

// `parse(text, file)` must refuse p.text naming the file, p.line, p.column and p.message.
template <class Parse>
void expect_refused(const BadInput& p, Parse parse) {
  const CaughtError e = catch_input_error([&] { parse(p.text, "bad.input"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, "bad.input");
  EXPECT_EQ(e.line, p.line) << e.message;
  EXPECT_EQ(e.column, p.column) << e.message;
  EXPECT_NE(e.message.find(p.message), std::string::npos) << e.message;
}

class Audio2FaceBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(Audio2FaceBadInput, IsRefusedWithLineAndColumn) {
  expect_refused(GetParam(), [](const std::string& t, const std::string& f) {
    retarget::parse_audio2face(t, f);
  });
}

const char kA2fHead[] = "{\"exportFps\": 30, \"numPoses\": 2, \"numFrames\": 2,\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, Audio2FaceBadInput,
    ::testing::Values(
        BadInput{"short_row",
                 std::string(kA2fHead) +
                     "\"facsNames\": [\"a\", \"b\"],\n\"weightMat\": [[0, 1],\n  [0.5]]}",
                 4, 3, "weightMat row 1 holds 1 weights, expected 2"},
        BadInput{"num_frames",
                 std::string(kA2fHead) + "\"facsNames\": [\"a\", \"b\"],\n\"weightMat\": [[0, 1]]}",
                 1, 47, "numFrames is 2 but weightMat holds 1 rows"},
        BadInput{"num_poses",
                 std::string(kA2fHead) + "\"facsNames\": [\"a\"],\n\"weightMat\": [[0], [1]]}", 1,
                 31, "numPoses is 2 but facsNames holds 1 names"},
        BadInput{"not_a_number",
                 std::string(kA2fHead) +
                     "\"facsNames\": [\"a\", \"b\"],\n\"weightMat\": [[0, 1], [\"x\", 1]]}",
                 3, 24, "weightMat[1][0]: expected a number, found a string"},
        BadInput{"nan",
                 std::string(kA2fHead) +
                     "\"facsNames\": [\"a\", \"b\"],\n\"weightMat\": [[0, 1], [NaN, 1]]}",
                 3, 24, "not finite"},
        BadInput{"trailing_comma",
                 std::string(kA2fHead) + "\"facsNames\": [\"a\", \"b\",],\n\"weightMat\": []}", 2,
                 24, "trailing ','"},
        BadInput{"duplicate_name",
                 std::string(kA2fHead) + "\"facsNames\": [\"a\", \"a\"],\n\"weightMat\": []}", 2,
                 20, "duplicate name 'a'"},
        BadInput{"duplicate_key", "{\"exportFps\": 30,\n \"exportFps\": 24}", 2, 15,
                 "key 'exportFps' appears twice"},
        BadInput{"zero_fps", "{\"exportFps\": 0}", 1, 15, "expected a frame rate above 0"},
        BadInput{"no_weights", "{\"exportFps\": 30, \"facsNames\": [\"a\"]}", 1, 1,
                 "no weightMat key"},
        BadInput{"unclosed", std::string(kA2fHead) + "\"facsNames\": [\"a\", \"b\"", 2, 23,
                 "expected ',' or ']'"},
        BadInput{"deep", "{\"x\": " + std::string(100, '[') + std::string(100, ']') + "}", 1, 70,
                 "nested deeper than 64 levels"}),
    test_names::by<BadInput>([](const BadInput& p) { return p.name; }));

// ---------------------------------------------------------------------------------------------
// OpenFace

TEST(OpenFace, ReadsTheFirstFaceWithInvalidFramesMarked) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("openface_small.csv"));
  EXPECT_EQ(s.format, "openface");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"gaze_angle_x", "gaze_angle_y", "pose_Rx",
                                                  "pose_Ry", "pose_Rz", "AU01", "AU12", "AU45"}));
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2, 3, 4}));  // OpenFace counts from 1
  // Frame 3: success 0; frame 4: confidence 0.60 < 0.8.
  EXPECT_EQ(s.valid, (std::vector<uint8_t>{1, 1, 0, 0, 1}));
  EXPECT_EQ(s.values.row(3).cwiseAbs().sum(), 0.0);
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.values(1, 6), 5.0);  // read_sequence without a scale: as written
  EXPECT_EQ(s.values(0, 2), 0.1);
  EXPECT_TRUE(has_note(s, "several faces: face_id 0 (5 rows), 1 (2 rows); read face 0"))
      << notes_of(s);
  EXPECT_TRUE(has_note(s, "1 row(s) with success 0 and 1 with confidence below 0.8"))
      << notes_of(s);
  EXPECT_TRUE(has_note(s, "left out: 4 AU presence and 4 other columns")) << notes_of(s);
}

TEST(OpenFace, OptionsPickTheFaceAndTheConfidence) {
  retarget::ReadOptions o;
  o.face = 1;
  const retarget::Sequence one = retarget::read_sequence(seq_data("openface_small.csv"), o);
  EXPECT_EQ(one.frames, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(one.values(1, 7), 4.5);
  o.face = 7;
  const CaughtError e =
      catch_input_error([&] { retarget::read_sequence(seq_data("openface_small.csv"), o); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("no rows of face 7; the file has face_id 0 (5 rows), 1 (2 rows)"),
            std::string::npos)
      << e.message;
  o.face = -1;
  o.min_confidence = 0.5;
  EXPECT_EQ(retarget::read_sequence(seq_data("openface_small.csv"), o).valid,
            (std::vector<uint8_t>{1, 1, 0, 1, 1}));
}

TEST(OpenFace, AutoScaleBringsIntensitiesToOneButNotTheAngles) {
  retarget::ReadOptions o;
  o.scale = retarget::kAutoScale;
  const retarget::Sequence s = retarget::read_sequence(seq_data("openface_small.csv"), o);
  EXPECT_DOUBLE_EQ(s.values(1, 6), 1.0);  // AU12 5.00 -> 1
  EXPECT_DOUBLE_EQ(s.values(0, 5), 0.1);  // AU01 0.50 -> 0.1
  EXPECT_EQ(s.values(0, 2), 0.1);         // pose_Rx in radians, untouched
  EXPECT_TRUE(has_note(s, "OpenFace AU intensities are 0-5: 3 shape channel(s) x 0.2"))
      << notes_of(s);
}

TEST(OpenFace, SniffedByContentWhateverTheName) {
  const std::string path = renamed_copy("openface_small.csv", "openface_take.txt");
  EXPECT_EQ(retarget::sniff_sequence_format(path), retarget::SequenceFormat::kOpenFace);
  EXPECT_EQ(retarget::read_sequence(path).format, "openface");
  EXPECT_TRUE(retarget::is_openface_header("frame,face_id,timestamp,confidence,success,AU01_r"));
  EXPECT_TRUE(retarget::is_openface_header("frame, timestamp, confidence, success, AU01_r"));
  EXPECT_FALSE(retarget::is_openface_header("frame,jawOpen"));
}

TEST(OpenFace, ReadsTheOpenFaceOneHeaderWithoutFaceIds) {
  const retarget::Sequence s = retarget::parse_openface(
      "frame, timestamp, confidence, success, AU06_r\n1, 0.0, 0.9, 1, 1.5\n2, 0.04, 0.9, 1, 2.5\n"
      "3, 0.08, 0.9, 1, 0.5\n",
      "of1.csv");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"AU06"}));
  EXPECT_EQ(s.fps, 25);
  EXPECT_EQ(s.values(1, 0), 2.5);
}

const char kOpenFaceHeader[] = "frame, face_id, timestamp, confidence, success, AU01_r, AU01_c\n";

class OpenFaceBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(OpenFaceBadInput, IsRefusedWithLineAndColumn) {
  expect_refused(GetParam(), [](const std::string& t, const std::string& f) {
    retarget::parse_openface(t, f);
  });
}

INSTANTIATE_TEST_SUITE_P(
    Cases, OpenFaceBadInput,
    ::testing::Values(
        BadInput{"presence_not_binary",
                 std::string(kOpenFaceHeader) +
                     "1, 0, 0.0, 0.9, 1, 1.0, 1.0\n2, 0, 0.03, 0.9, 1, 1.0, 0.5\n",
                 3, 26, "expected 0 or 1"},
        BadInput{"short_row", std::string(kOpenFaceHeader) + "1, 0, 0.0, 0.9, 1, 1.0\n", 2, 23,
                 "found 6 cells, expected 7"},
        BadInput{"not_a_number", std::string(kOpenFaceHeader) + "1, 0, 0.0, 0.9, 1, abc, 1\n", 2,
                 20, "column 'AU01_r': found 'abc'"},
        BadInput{
            "frames_back",
            std::string(kOpenFaceHeader) + "2, 0, 0.0, 0.9, 1, 1, 1\n1, 0, 0.1, 0.9, 1, 1, 1\n", 3,
            1, "frame 1 of face 0 is not after frame 2 on line 2"},
        BadInput{"frame_zero", std::string(kOpenFaceHeader) + "0, 0, 0.0, 0.9, 1, 1, 1\n", 2, 1,
                 "frame '0' is not an integer >= 1"},
        BadInput{"success_two", std::string(kOpenFaceHeader) + "1, 0, 0.0, 0.9, 2, 1, 1\n", 2, 17,
                 "success is '2', expected 0 or 1"},
        BadInput{"no_channels",
                 "frame, face_id, timestamp, confidence, success, x_0, y_0\n1, 0, 0, 1, 1, 2, 3\n",
                 1, 0, "no AU intensity"},
        BadInput{"no_rows", kOpenFaceHeader, 1, 0, "no data rows"}),
    test_names::by<BadInput>([](const BadInput& p) { return p.name; }));

// ---------------------------------------------------------------------------------------------
// MediaPipe

TEST(MediaPipe, ReadsAnArrayOfFramesWithoutNeutral) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("mediapipe_small.json"));
  EXPECT_EQ(s.format, "mediapipe");
  ASSERT_EQ(s.num_channels(), 51);  // 52 categories less _neutral
  EXPECT_EQ(s.channels.front(), "browDownLeft");
  EXPECT_EQ(s.channel_index("_neutral"), -1);
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(s.valid, (std::vector<uint8_t>{1, 1, 0, 1}));  // frame 2 found no face
  // Score of category i (0 = _neutral) in frame f: ((7 i + 3 f) mod 16) / 16; frame 3 lists the
  // categories in reverse order.
  for (int f : {0, 1, 3}) {
    for (int j = 0; j < 51; ++j) {
      EXPECT_EQ(s.values(f, j), ((7 * (j + 1) + 3 * f) % 16) / 16.0) << f << " " << j;
    }
  }
  EXPECT_TRUE(has_note(s, "1 frame(s) without blendshapes")) << notes_of(s);
}

TEST(MediaPipe, BindsToEveryArkitShapeButTongueOut) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("mediapipe_small.json"));
  const retarget::ChannelBinding b =
      retarget::bind_channels(s.channels, retarget::arkit_blendshape_names());
  EXPECT_EQ(b.num_bound(), 51);
  EXPECT_EQ(b.unmatched_target, (std::vector<std::string>{"TongueOut"}));
  EXPECT_TRUE(b.unmatched_source.empty());
}

TEST(MediaPipe, ReadsJsonLinesWithMillisecondTimestamps) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("mediapipe_lines.jsonl"));
  EXPECT_EQ(s.format, "mediapipe");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"browDownLeft", "browDownRight", "browInnerUp"}));
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_TRUE(has_note(s, "timestamps read as milliseconds")) << notes_of(s);
  const retarget::Sequence k = retarget::parse_mediapipe(
      "{\"timestamp_ms\": 0, \"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0.5}]}\n"
      "{\"timestamp_ms\": 40, \"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": "
      "0.25}]}\n"
      "{\"timestamp_ms\": 120, \"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 1}]}\n"
      "{\"timestamp_ms\": 160, \"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0}]}\n",
      "ms.jsonl");
  EXPECT_EQ(k.fps, 25);
  EXPECT_EQ(k.frames, (std::vector<int64_t>{0, 1, 3, 4}));  // a frame skipped at 80 ms
  EXPECT_EQ(k.values(1, 0), 0.25);
}

TEST(MediaPipe, WithoutTimestampsFramesCountFromZero) {
  retarget::ReadOptions o;
  o.fps = 24;
  const retarget::Sequence s = retarget::parse_mediapipe(
      "[{\"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0.5}]},\n"
      " {\"blendshapes\": [{\"categoryName\": \"jawOpen\", \"score\": 0.75}]}]",
      "n.json", o);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(s.fps, 24);
}

TEST(MediaPipe, LiveLinkFaceLayoutLeavesOutNeutral) {
  const retarget::Sequence s = retarget::read_sequence(seq_data("mediapipe_llf.csv"));
  EXPECT_EQ(s.format, "livelinkface");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"eyeBlinkLeft", "jawOpen", "mouthSmileLeft"}));
  EXPECT_EQ(s.values(2, 1), 0.4);
  EXPECT_EQ(s.values(2, 2), 0.1);
  EXPECT_TRUE(has_note(s, "column '_neutral'")) << notes_of(s);
}

TEST(MediaPipe, SniffedByContentWhateverTheName) {
  const std::string path = renamed_copy("mediapipe_small.json", "mediapipe_take");
  EXPECT_EQ(retarget::sniff_sequence_format(path), retarget::SequenceFormat::kMediaPipe);
  const std::string a2f = renamed_copy("a2f_small.json", "a2f_take.txt");
  EXPECT_EQ(retarget::sniff_sequence_format(a2f), retarget::SequenceFormat::kAudio2Face);
  EXPECT_EQ(retarget::read_sequence(a2f).format, "audio2face");
  // Other JSON (a rig, a job) is not taken for a tracker's.
  EXPECT_FALSE(retarget::looks_like_mediapipe("{\"version\": 1, \"source\": \"a.csv\"}"));
  EXPECT_FALSE(retarget::looks_like_audio2face("[{\"categoryName\": \"x\"}]"));
}

const char kShape[] = "{\"categoryName\": \"jawOpen\", \"score\": 0.5}";

class MediaPipeBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(MediaPipeBadInput, IsRefusedWithLineAndColumn) {
  expect_refused(GetParam(), [](const std::string& t, const std::string& f) {
    retarget::parse_mediapipe(t, f);
  });
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MediaPipeBadInput,
    ::testing::Values(
        BadInput{"missing_category",
                 "[{\"timestamp\": 0, \"blendshapes\": [" + std::string(kShape) +
                     ", {\"categoryName\": \"eyeBlinkLeft\", \"score\": 0}]},\n"
                     " {\"timestamp\": 0.04, \"blendshapes\": [" +
                     kShape + "]}]",
                 2, 2, "category 'eyeBlinkLeft' is missing"},
        BadInput{"unknown_category",
                 "[{\"timestamp\": 0, \"blendshapes\": [" + std::string(kShape) +
                     "]},\n {\"timestamp\": 0.04, \"blendshapes\": [{\"categoryName\": \"x\", "
                     "\"score\": 0}]}]",
                 2, 38, "category 'x' is not one of the first frame's (line 1)"},
        BadInput{"time_back",
                 "{\"timestamp\": 1, \"blendshapes\": [" + std::string(kShape) +
                     "]}\n{\"timestamp\": 0.5, \"blendshapes\": [" + kShape + "]}\n",
                 2, 15, "is not after the previous frame's 1"},
        BadInput{"no_blendshapes", "[{\"timestamp\": 0}]", 1, 2, "no \"blendshapes\" list"},
        BadInput{"score_missing", "[{\"blendshapes\": [{\"categoryName\": \"jawOpen\"}]}]", 1, 19,
                 "expected {\"categoryName\": ..., \"score\": ...}"},
        BadInput{"mixed_timestamps",
                 "{\"timestamp\": 0, \"blendshapes\": [" + std::string(kShape) +
                     "]}\n{\"blendshapes\": [" + kShape + "]}\n",
                 2, 1, "has no timestamp but frame 0 (line 1) has one"},
        BadInput{"bad_json", "[{\"blendshapes\": [" + std::string(kShape) + "]}\n, oops]", 2, 3,
                 "frame 1: expected an object"},
        BadInput{"not_json", "hello", 1, 1, "expected a JSON array of frames"},
        BadInput{"no_face_anywhere", "[{\"blendshapes\": []}]", 1, 1, "no frame has blendshapes"}),
    test_names::by<BadInput>([](const BadInput& p) { return p.name; }));

// ---------------------------------------------------------------------------------------------
// The scale rule

TEST(SequenceScale, AutoReadsZeroToHundredShapesButNotTheAngles) {
  const std::string path = test_output("ifacialmocap.csv");
  write_text(path, "frame,eyeBlink_L,jawOpen,headYaw\n0,0,12.5,-20\n1,100,50,30\n");
  retarget::ReadOptions o;
  o.scale = retarget::kAutoScale;
  const retarget::Sequence s = retarget::read_sequence(path, o);
  EXPECT_DOUBLE_EQ(s.values(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(s.values(0, 1), 0.125);
  EXPECT_EQ(s.values(1, 2), 30);  // not a blendshape: as written
  EXPECT_TRUE(has_note(s, "shape values reach 100: read as 0-100 (iFacialMocap)")) << notes_of(s);
  o.scale = 1;
  EXPECT_EQ(retarget::read_sequence(path, o).values(1, 0), 100);
  o.scale = 0.5;
  EXPECT_EQ(retarget::read_sequence(path, o).values(1, 0), 50);
}

TEST(SequenceScale, AutoLeavesZeroToOneAndRigTracksAlone) {
  retarget::ReadOptions o;
  o.scale = retarget::kAutoScale;
  const retarget::Sequence llf = retarget::read_sequence(seq_data("llf_small.csv"), o);
  EXPECT_EQ(llf.values, retarget::read_sequence(seq_data("llf_small.csv")).values);
  const std::string rig = test_output("rig_track.csv");
  write_text(rig, "frame,headTurn,jaw_ctrl\n0,45,3\n1,-30,2\n");
  EXPECT_EQ(retarget::read_sequence(rig, o).values(0, 0), 45);  // no shape names: no guess
  const std::string units = test_output("aus.csv");
  write_text(units, "frame,AU01_r,AU12_r\n0,4.5,2\n1,0,1\n");
  const retarget::Sequence au = retarget::read_sequence(units, o);
  EXPECT_DOUBLE_EQ(au.values(0, 0), 0.9);
  EXPECT_TRUE(has_note(au, "read as AU intensities 0-5")) << notes_of(au);
  const std::string huge = test_output("huge_shapes.csv");
  write_text(huge, "frame,jawOpen\n0,500\n");
  const retarget::Sequence h = retarget::read_sequence(huge, o);
  EXPECT_EQ(h.values(0, 0), 500);
  EXPECT_TRUE(has_note(h, "left as written")) << notes_of(h);
}

TEST(SequenceScale, AFactorWithoutShapeChannelsScalesEveryChannel) {
  const std::string rig = test_output("rig_track_scaled.csv");
  write_text(rig, "frame,headTurn,jaw_ctrl\n0,45,3\n");
  retarget::ReadOptions o;
  o.scale = 0.1;
  const retarget::Sequence s = retarget::read_sequence(rig, o);
  EXPECT_DOUBLE_EQ(s.values(0, 0), 4.5);
  EXPECT_DOUBLE_EQ(s.values(0, 1), 0.3);
}
