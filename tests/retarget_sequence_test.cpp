#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "base/atomic_file.h"
#include "retarget_sequence_test_util.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

TEST(Sequence, LooksUpChannelsAndFrames) {
  retarget::Sequence s;
  s.channels = {"jawOpen", "browInnerUp"};
  s.values = Eigen::MatrixXd::Zero(3, 2);
  s.frames = {0, 2, 5};
  s.valid = {1, 0, 1};
  EXPECT_EQ(s.channel_index("browInnerUp"), 1);
  EXPECT_EQ(s.channel_index("nope"), -1);
  EXPECT_EQ(s.row_of_frame(5), 2);
  EXPECT_EQ(s.row_of_frame(3), -1);
  EXPECT_EQ(s.num_valid(), 2);
  EXPECT_FALSE(s.is_valid(1));
  s.valid.clear();
  EXPECT_EQ(s.num_valid(), 3);
}

static retarget::Sequence small_sequence() {
  retarget::Sequence s;
  s.channels = {"jawOpen", "mouthSmile_L", "browInnerUp"};
  s.values.resize(4, 3);
  s.values << 0.1, 1.0 / 3.0, -2.5e-17, 0.2, 0.7, 1e300, 0.3, -0.123456789012345678, 0, 0.4, 5, 6;
  s.frames = {0, 1, 3, 4};
  s.valid = {1, 1, 0, 1};
  s.fps = 24;
  return s;
}

TEST(SequenceIo, DispatchesByContentAndExtension) {
  EXPECT_EQ(retarget::sniff_sequence_format(seq_data("frames.csv")),
            retarget::SequenceFormat::kCsv);
  EXPECT_EQ(retarget::sniff_sequence_format(seq_data("llf_small.csv")),
            retarget::SequenceFormat::kLiveLinkFace);
  EXPECT_EQ(retarget::sniff_sequence_format(seq_data("tangents.anim")),
            retarget::SequenceFormat::kAnim);
  // An .anim under another name is still recognized by its first line.
  const std::string renamed = test_output("anim_as.txt");
  fs::copy_file(seq_data("tangents.anim"), renamed, fs::copy_options::overwrite_existing);
  EXPECT_EQ(retarget::read_sequence(renamed).format, "anim");
  const std::string obj = test_output("mesh.obj");
  write_text(obj, "v 0 0 0\n");
  EXPECT_EQ(retarget::sniff_sequence_format(obj), retarget::SequenceFormat::kUnknown);
  const CaughtError e = catch_input_error([&] { retarget::read_sequence(obj); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, obj);
}

TEST(SequenceIo, MissingFileAndDirectoryAreReported) {
  const std::string missing = seq_data("does_not_exist.csv");
  CaughtError e = catch_input_error([&] { retarget::read_sequence(missing); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, missing);
  EXPECT_NE(e.message.find("does not exist"), std::string::npos) << e.message;
  e = catch_input_error(
      [&] { retarget::read_sequence(std::string(RIGMAP_TEST_DATA) + "/sequence"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("is a directory"), std::string::npos) << e.message;
}

TEST(SequenceIo, CsvRoundTripIsExactAndKeepsValidity) {
  const retarget::Sequence s = small_sequence();
  const std::string path = test_output("roundtrip.csv");
  retarget::write_sequence(s, path);
  retarget::ReadOptions ro;
  ro.fps = 24;
  const retarget::Sequence r = retarget::read_sequence(path, ro);
  EXPECT_EQ(r.channels, s.channels);
  EXPECT_EQ(r.frames, s.frames);
  EXPECT_EQ(r.valid, s.valid);
  ASSERT_EQ(r.values.rows(), 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(r.values(i, j), s.values(i, j)) << i << "," << j;
  EXPECT_EQ(leftover_temporaries(path), 0);
}

TEST(SequenceIo, DropInvalidAndPickChannels) {
  const retarget::Sequence s = small_sequence();
  retarget::WriteOptions wo;
  wo.drop_invalid = true;
  wo.channels = {"browInnerUp", "MouthSmileLeft"};  // the second by its ARKit spelling
  const retarget::Sequence p = retarget::select_for_writing(s, wo);
  EXPECT_EQ(p.channels, (std::vector<std::string>{"browInnerUp", "mouthSmile_L"}));
  EXPECT_EQ(p.frames, (std::vector<int64_t>{0, 1, 4}));
  EXPECT_EQ(p.values(2, 0), 6);
  EXPECT_EQ(p.values(1, 1), 0.7);
  wo.channels = {"tongueOut"};
  const CaughtError e = catch_input_error([&] { retarget::select_for_writing(s, wo); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("tongueOut"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("--channels"), std::string::npos) << e.message;
}

TEST(SequenceIo, RefusesNonFiniteAndUnknownExtensionWithoutLeavingAFile) {
  retarget::Sequence s = small_sequence();
  s.values(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string path = test_output("nan_out.csv");
  fs::remove(path);
  CaughtError e = catch_input_error([&] { retarget::write_sequence(s, path); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("browInnerUp"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("frame 1"), std::string::npos) << e.message;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(leftover_temporaries(path), 0);
  e = catch_input_error([&] { retarget::write_sequence(small_sequence(), test_output("x.json")); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find(".json"), std::string::npos) << e.message;
  // A directory that does not exist.
  e = catch_input_error(
      [&] { retarget::write_sequence(small_sequence(), test_output("no/such/dir/out.csv")); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("does not exist"), std::string::npos) << e.message;
}

TEST(AtomicFile, RenamesWhenCompleteAndRemovesOnFailure) {
  const std::string path = test_output("atomic.txt");
  write_text(path, "old");
  try {
    rigmap::write_file_atomically(path, [&](std::ostream& out) {
      out << "half";
      throw std::runtime_error("stage failed");
    });
    FAIL() << "expected the writer's exception";
  } catch (const std::runtime_error&) {
  }
  {
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, "old");  // untouched until a complete write
  }
  EXPECT_EQ(leftover_temporaries(path), 0);
  {
    rigmap::AtomicFile f(path);
    f.stream() << "new";
    EXPECT_TRUE(fs::exists(f.temporary_path()));
    EXPECT_EQ(fs::path(f.temporary_path()).parent_path(), fs::path(path).parent_path());
    f.commit();
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "new");
  EXPECT_EQ(leftover_temporaries(path), 0);
  const CaughtError e = catch_input_error([&] { rigmap::AtomicFile dir(RIGMAP_TEST_OUTPUT); });
  EXPECT_TRUE(e.thrown);
}

TEST(SequenceIo, AnimRoundTripSamplesTheWrittenValues) {
  retarget::Sequence s = small_sequence();
  s.valid.assign(4, 1);
  const std::string path = test_output("roundtrip.anim");
  retarget::WriteOptions wo;
  wo.node = "face";
  retarget::write_sequence(s, path, wo);
  const retarget::Sequence r = retarget::read_sequence(path);
  EXPECT_EQ(r.format, "anim");
  EXPECT_EQ(r.fps, 24);
  EXPECT_EQ(r.channels, s.channels);
  // Frame 2 is not in the source: the linear keys make it the midpoint of frames 1 and 3.
  ASSERT_EQ(r.frames, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  const int src_row[] = {0, 1, -1, 2, 3};
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (src_row[i] >= 0) {
        EXPECT_EQ(r.values(i, j), s.values(src_row[i], j)) << i << "," << j;
      } else {
        EXPECT_NEAR(r.values(i, j), 0.5 * (s.values(1, j) + s.values(2, j)),
                    1e-12 * std::max(1.0, std::abs(s.values(1, j))));
      }
    }
  }
}
