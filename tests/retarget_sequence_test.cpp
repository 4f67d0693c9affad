#include <gtest/gtest.h>

#include "retarget/sequence.h"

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
}
