// label_spread and extrapolation on point sets worked by hand.

#include <gtest/gtest.h>

#include <limits>

#include "retarget/extrapolation.h"
#include "sequence/error.h"

namespace {

using retarget::extrapolation;
using retarget::label_spread;

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) X(i++, 0) = v;
  return X;
}

// Labels at x = 0, 1, 3 (rows 0, 1, 2): nearest-label distances 1, 1, 2, median 1. The other
// frames, 0.5, 5 and -2, are 0.5, 2 and 2 from the nearest label.
TEST(Extrapolation, LineWorkedByHand) {
  const Eigen::MatrixXd X = column({0, 1, 3, 0.5, 5, -2});
  const std::vector<int> labels = {0, 1, 2};
  EXPECT_DOUBLE_EQ(label_spread(X, labels), 1.0);
  Eigen::VectorXd expected(6);
  expected << 0, 0, 0, 0.5, 2, 2;
  EXPECT_EQ(extrapolation(X, labels), expected);
}

// An even number of labels: 0, 1, 3, 7 give 1, 1, 2, 4; the median is (1 + 2) / 2.
TEST(Extrapolation, EvenCountTakesTheMiddleMean) {
  const Eigen::MatrixXd X = column({0, 1, 3, 7, 10});
  EXPECT_DOUBLE_EQ(label_spread(X, {0, 1, 2, 3}), 1.5);
  EXPECT_DOUBLE_EQ(extrapolation(X, {0, 1, 2, 3})[4], 3.0 / 1.5);
  // Label order does not matter.
  EXPECT_DOUBLE_EQ(label_spread(X, {3, 1, 0, 2}), 1.5);
}

// Euclidean, not squared: labels (0,0) and (3,4) are 5 apart; (6,8) is 5 from (3,4): ratio 1;
// (3,0) is 3 from (0,0): 0.6.
TEST(Extrapolation, EuclideanDistances) {
  Eigen::MatrixXd X(4, 2);
  X << 0, 0, 3, 4, 6, 8, 3, 0;
  EXPECT_DOUBLE_EQ(label_spread(X, {0, 1}), 5.0);
  const Eigen::VectorXd e = extrapolation(X, {0, 1});
  EXPECT_DOUBLE_EQ(e[2], 1.0);
  EXPECT_DOUBLE_EQ(e[3], 0.6);
}

// Two labels holding the same pose do not make the spread 0: each uses its nearest label at a
// nonzero distance. Labels x = 0, 0, 2, 5: 2, 2, 2, 3; median 2.
TEST(Extrapolation, IdenticalLabelPosesAreSkippedInTheSpread) {
  const Eigen::MatrixXd X = column({0, 0, 2, 5, 9});
  EXPECT_DOUBLE_EQ(label_spread(X, {0, 1, 2, 3}), 2.0);
  EXPECT_DOUBLE_EQ(extrapolation(X, {0, 1, 2, 3})[4], 2.0);
}

// Invalid frames (which may hold NaN) take the value of the nearest valid row, ties earlier.
TEST(Extrapolation, InvalidFramesTakeTheNearestValidFrame) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd X = column({nan, 0, 4, nan, nan, 1, nan, 8, nan});
  const std::vector<uint8_t> valid = {0, 1, 1, 0, 0, 1, 0, 1, 0};
  // labels 0 and 1 (rows 1, 5): spread 1. Valid rows: 1 -> 0, 2 -> 3, 5 -> 0, 7 -> 7.
  const Eigen::VectorXd e = extrapolation(X, {1, 5}, valid);
  Eigen::VectorXd expected(9);
  expected << 0, 0, 3, 3, 0, 0, 0, 7, 7;
  // Row 3 is 1 from row 2 and 2 from row 5 -> row 2; row 4 is 1 from row 5 -> row 5;
  // row 6 ties between rows 5 and 7 -> row 5.
  EXPECT_EQ(e, expected);
  EXPECT_TRUE(e.allFinite());
}

TEST(Extrapolation, RejectsBadLabels) {
  const Eigen::MatrixXd X = column({0, 1, 2, 2});
  EXPECT_THROW(label_spread(X, {0}), retarget::InputError);                    // one label
  EXPECT_THROW(label_spread(X, {2, 3}), retarget::InputError);                 // one distinct pose
  EXPECT_THROW(label_spread(X, {0, 4}), retarget::InputError);                 // out of range
  EXPECT_THROW(label_spread(X, {0, 1, 0}), retarget::InputError);              // repeated
  EXPECT_THROW(extrapolation(X, {0, 1}, {1, 0, 1, 1}), retarget::InputError);  // invalid label
  Eigen::MatrixXd Xn = X;
  Xn(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(extrapolation(Xn, {0, 1}), retarget::InputError);  // NaN on a valid row
  EXPECT_NO_THROW(extrapolation(Xn, {0, 1}, {1, 1, 0, 1}));
}

}  // namespace
