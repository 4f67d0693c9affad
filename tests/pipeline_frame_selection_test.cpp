#include <gtest/gtest.h>

#include <numeric>

#include "pipeline/frame_selection.h"
#include "pipeline/global.h"

using pipeline::FrameSelection;

TEST(FrameSelection, ParsesRangesAndShards) {
  FrameSelection s;
  pipeline::parse_frame_range("10-20", s);
  EXPECT_EQ(s.first, 10);
  EXPECT_EQ(s.last, 20);
  pipeline::parse_frame_range("7", s);
  EXPECT_EQ(s.first, 7);
  EXPECT_EQ(s.last, 7);
  pipeline::parse_shard("3/8", s);
  EXPECT_EQ(s.shard, 3);
  EXPECT_EQ(s.shards, 8);
  for (const char* bad : {"", "a-b", "5-2", "-3", "1-", "1-2-3"}) {
    EXPECT_THROW(pipeline::parse_frame_range(bad, s), pipeline::UsageError) << bad;
  }
  for (const char* bad : {"", "8/8", "1", "-1/4", "1/0", "x/2"}) {
    EXPECT_THROW(pipeline::parse_shard(bad, s), pipeline::UsageError) << bad;
  }
}

TEST(FrameSelection, ShardsCoverEverySelectedFrameExactlyOnce) {
  std::vector<int64_t> frames(103);
  std::iota(frames.begin(), frames.end(), 5);  // frames 5..107
  FrameSelection all;
  all.first = 10;
  all.last = 99;
  all.every = 2;
  const auto whole = select_rows(frames, all);
  ASSERT_EQ(whole.size(), 45u);
  EXPECT_EQ(frames[whole.front()], 10);
  EXPECT_EQ(frames[whole.back()], 98);
  std::vector<int> joined;
  for (int i = 0; i < 4; ++i) {
    FrameSelection s = all;
    s.shard = i;
    s.shards = 4;
    const auto part = select_rows(frames, s);
    EXPECT_GE(part.size(), 11u);
    EXPECT_LE(part.size(), 12u);
    joined.insert(joined.end(), part.begin(), part.end());
  }
  EXPECT_EQ(joined, whole);
}

TEST(FrameSelection, MoreShardsThanFramesLeavesSomeEmpty) {
  const std::vector<int64_t> frames = {0, 1, 2};
  int total = 0;
  for (int i = 0; i < 5; ++i) {
    FrameSelection s;
    s.shard = i;
    s.shards = 5;
    total += static_cast<int>(select_rows(frames, s).size());
  }
  EXPECT_EQ(total, 3);
}
