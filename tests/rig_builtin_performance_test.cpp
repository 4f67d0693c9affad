#include <gtest/gtest.h>

#include <cctype>

#include "rig/builtin_performance.h"
#include "rig/error.h"
#include "rig/sequence_source.h"
#include "sequence/error.h"

using rig::builtin_artist_pose;
using rig::builtin_performance;

TEST(BuiltinPerformance, IsDeterministicBoundedAndMovesEveryChannel) {
  const auto a = builtin_performance();
  const auto b = builtin_performance();
  ASSERT_EQ(a.num_frames(), 240);
  EXPECT_EQ(a.values, b.values);
  EXPECT_GE(a.values.minCoeff(), 0.0);
  EXPECT_LE(a.values.maxCoeff(), 1.0);
  for (int j = 0; j < a.num_channels(); ++j) {
    EXPECT_GT(a.values.col(j).maxCoeff(), 0.3) << a.channels[j] << " never moves";
  }
  rig::BuiltinPerformanceOptions other;
  other.seed = 2;
  EXPECT_NE(builtin_performance(other).values, a.values) << "the seed must change the noise";
  other.noise = 0.0;
  other.seconds = 1.0;
  const auto clean = builtin_performance(other);
  EXPECT_EQ(clean.num_frames(), 30);
  EXPECT_EQ(clean.values.row(0).sum(), 0.0) << "the take starts at rest";
}

TEST(BuiltinArtist, MapsCoefficientsToTheCharactersControls) {
  rig::BuiltinPerformanceOptions quiet;
  quiet.noise = 0.0;
  auto perf = builtin_performance(quiet);
  const int row = 3;
  perf.values.row(row).setZero();
  perf.values(row, perf.channel_index("jawOpen")) = 0.5;
  perf.values(row, perf.channel_index("mouthSmileLeft")) = 0.5;
  perf.values(row, perf.channel_index("mouthSmileRight")) = 0.5;
  perf.values(row, perf.channel_index("browDownLeft")) = 0.4;
  perf.values(row, perf.channel_index("browDownRight")) = 0.2;
  perf.values(row, perf.channel_index("eyeLookOutLeft")) = 0.6;
  perf.values(row, perf.channel_index("eyeLookInRight")) = 0.6;
  perf.values(row, perf.channel_index("mouthPucker")) = 1.0;
  const auto pose = builtin_artist_pose(perf, {row});
  ASSERT_EQ(pose.num_frames(), 1);
  EXPECT_EQ(pose.frames[0], row);
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("mouth_open")), 0.75);  // 1 - (1 - 0.5)^2
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("smile")), 0.5);        // smoothstep(0.5)
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("brows")), -0.3);
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("eyes_x")), -0.6);  // to the actor's left
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("blink_L")), 0.0);
  EXPECT_DOUBLE_EQ(pose.values(0, pose.channel_index("pucker")), 1.0);

  const auto unordered = builtin_artist_pose(perf, {9, row, 5});
  EXPECT_EQ(unordered.frames, (std::vector<int64_t>{row, 5, 9})) << "poses come in frame order";

  const auto all = builtin_artist_pose(perf);
  EXPECT_EQ(all.num_frames(), perf.num_frames());
  EXPECT_GE(all.values.minCoeff(), -1.0);
  EXPECT_LE(all.values.maxCoeff(), 1.0);
}

TEST(BuiltinArtist, FindsChannelsByCanonicalName) {
  auto perf = builtin_performance();
  const auto expected = builtin_artist_pose(perf);
  for (auto& name : perf.channels) {
    name[0] = static_cast<char>(std::toupper(name[0]));  // ARKit PascalCase, as Live Link Face
  }
  EXPECT_EQ(builtin_artist_pose(perf).values, expected.values);
}

TEST(BuiltinArtist, RejectsATakeWithoutItsChannels) {
  retarget::Sequence s;
  s.channels = {"jawOpen"};
  s.values = Eigen::MatrixXd::Zero(2, 1);
  EXPECT_THROW(builtin_artist_pose(s), retarget::InputError);
}

TEST(SequenceSource, NamesTheBuiltinTakeAndReadsFilesOtherwise) {
  const retarget::Sequence take = rig::load_sequence("builtin:performance");
  const retarget::Sequence direct = builtin_performance();
  EXPECT_EQ(take.channels, direct.channels);
  EXPECT_TRUE(take.values == direct.values);
  EXPECT_TRUE(rig::is_builtin_sequence("builtin:performance"));
  EXPECT_FALSE(rig::is_builtin_sequence("builtin:actor"));
  try {
    rig::load_sequence("builtin:take");
    ADD_FAILURE() << "an unknown built-in name was accepted";
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.file(), "builtin:take");
    EXPECT_NE(std::string(e.what()).find("expected builtin:performance"), std::string::npos);
  }
  // A file goes to the sequence readers, which name it.
  EXPECT_THROW(rig::load_sequence("/nonexistent/take.csv"), rig::InputError);
}
