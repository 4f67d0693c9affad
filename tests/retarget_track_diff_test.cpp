// Parameter tracks compared channel by channel with a tolerance: the largest difference, its
// frame, the first frame over the tolerance, and what is missing or extra.
#include <gtest/gtest.h>

#include "retarget/track_diff.h"

namespace {

retarget::Sequence track(const std::vector<std::string>& channels, int frames, double offset = 0) {
  retarget::Sequence s;
  s.channels = channels;
  s.values.resize(frames, static_cast<Eigen::Index>(channels.size()));
  for (int i = 0; i < frames; ++i) {
    s.frames.push_back(10 + i);
    for (size_t c = 0; c < channels.size(); ++c) {
      s.values(i, static_cast<Eigen::Index>(c)) = 0.1 * i + 0.01 * static_cast<double>(c) + offset;
    }
  }
  return s;
}

}  // namespace

TEST(TrackDiff, IdenticalTracksPass) {
  const retarget::Sequence a = track({"jawOpen", "smile"}, 6);
  const retarget::TrackDiff d = retarget::diff_tracks(a, a, 0.0);
  EXPECT_TRUE(d.passed) << d.reason;
  EXPECT_EQ(d.first_failing_frame, -1);
  ASSERT_EQ(d.channels.size(), 2u);
  EXPECT_EQ(d.channels[0].max_abs, 0.0);
}

TEST(TrackDiff, FirstFailingFrameAndLargestDifferencePerChannel) {
  const retarget::Sequence e = track({"jawOpen", "smile"}, 6);
  retarget::Sequence a = e;
  a.values(2, 1) += 1e-3;  // frame 12, smile: over 1e-4
  a.values(4, 1) += 5e-3;  // frame 14, smile: the largest
  a.values(3, 0) += 1e-5;  // frame 13, jawOpen: within 1e-4
  const retarget::TrackDiff d = retarget::diff_tracks(e, a, 1e-4);
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(d.first_failing_frame, 12);
  EXPECT_EQ(d.first_failing_channel, "smile");
  EXPECT_NEAR(d.channels[1].max_abs, 5e-3, 1e-12);
  EXPECT_EQ(d.channels[1].max_frame, 14);
  EXPECT_EQ(d.channels[1].first_failing_frame, 12);
  EXPECT_NEAR(d.channels[0].max_abs, 1e-5, 1e-12);
  EXPECT_EQ(d.channels[0].first_failing_frame, -1);
  EXPECT_NE(d.reason.find("first at frame 12 (smile)"), std::string::npos) << d.reason;
  EXPECT_TRUE(retarget::diff_tracks(e, a, 1e-2).passed) << "within a looser tolerance";
}

TEST(TrackDiff, MissingChannelsAndFramesAreReported) {
  const retarget::Sequence e = track({"jawOpen", "smile"}, 6);
  const retarget::Sequence a = track({"jawOpen", "brow"}, 5);
  const retarget::TrackDiff d = retarget::diff_tracks(e, a, 1e-6);
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(d.missing_channels, std::vector<std::string>{"smile"});
  EXPECT_EQ(d.extra_channels, std::vector<std::string>{"brow"});
  EXPECT_EQ(d.missing_frames, std::vector<int64_t>{15});
  EXPECT_EQ(d.first_failing_frame, -1) << "the shared channel agrees";
}
