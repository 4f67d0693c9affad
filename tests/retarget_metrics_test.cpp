// rmse, max_abs_error, compare_rows and roughness on values worked by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "retarget/metrics.h"
#include "sequence/error.h"

namespace {

using namespace retarget;

TEST(Metrics, ErrorsOverASetOfRows) {
  Eigen::MatrixXd F(4, 2), R(4, 2);
  F << 0, 0, 1, 1, 2, 2, 3, 3;
  R << 0, 0, 1, 3, 2, 2, 4, 3;
  // Differences: row 1 column 1 is -2, row 3 column 0 is -1, the rest 0.
  EXPECT_DOUBLE_EQ(rmse(F, R), std::sqrt(5.0 / 8.0));
  EXPECT_DOUBLE_EQ(max_abs_error(F, R), 2.0);
  EXPECT_DOUBLE_EQ(rmse(F, R, {0, 2}), 0.0);
  EXPECT_DOUBLE_EQ(rmse(F, R, {3}), std::sqrt(1.0 / 2.0));
  EXPECT_DOUBLE_EQ(max_abs_error(F, R, {0, 2, 3}), 1.0);
  const ErrorStats s = compare_rows(F, R, {3, 1});
  EXPECT_EQ(s.worst_row, 1);
  EXPECT_EQ(s.worst_column, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(5.0 / 4.0));
  const ErrorStats none = compare_rows(F, R, {});
  EXPECT_EQ(none.count, 0);
  EXPECT_EQ(none.rmse, 0.0);
  EXPECT_EQ(none.worst_row, -1);
}

TEST(Metrics, ErrorsRejectBadInput) {
  const Eigen::MatrixXd F = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(rmse(F, Eigen::MatrixXd::Zero(3, 3)), retarget::InputError);
  EXPECT_THROW(rmse(F, F, {3}), std::invalid_argument);
  Eigen::MatrixXd G = F;
  G(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(rmse(F, G), InputError);
  EXPECT_NO_THROW(rmse(F, G, {0, 2}));  // the NaN row is not compared
}

// f = t^2 has second difference 2 everywhere; a line has 0; a sign flip -1, 1, -1, 1 has 4.
TEST(Metrics, RoughnessWorkedByHand) {
  Eigen::MatrixXd F(5, 3);
  for (int t = 0; t < 5; ++t) {
    F(t, 0) = t * t;
    F(t, 1) = 3 - 0.5 * t;
    F(t, 2) = t % 2 ? 1 : -1;
  }
  EXPECT_DOUBLE_EQ(roughness(F.col(0)), 2.0);
  EXPECT_DOUBLE_EQ(roughness(F.col(1)), 0.0);
  EXPECT_DOUBLE_EQ(roughness(F.col(2)), 4.0);
  EXPECT_DOUBLE_EQ(roughness(F), 2.0);  // (2 + 0 + 4) / 3
  // Row 2 invalid: no triple t-1, t, t+1 of valid rows is left in 5 rows.
  EXPECT_DOUBLE_EQ(roughness(F, {1, 1, 0, 1, 1}), 0.0);
  // Row 4 invalid: triples centred on rows 1 and 2 remain.
  Eigen::MatrixXd G(5, 1);
  G << 0, 1, 0, 0, 100;
  EXPECT_DOUBLE_EQ(roughness(G, {1, 1, 1, 1, 0}), (2.0 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(roughness(G), (2.0 + 1.0 + 100.0) / 3.0);
  // A gap in the frame numbers (0, 1, 2, 5, 6) leaves only the triple 0, 1, 2.
  EXPECT_DOUBLE_EQ(roughness(G, {}, {0, 1, 2, 5, 6}), 2.0);
  EXPECT_DOUBLE_EQ(roughness(Eigen::MatrixXd::Zero(2, 4)), 0.0);
}

TEST(Metrics, RoughnessRejectsBadInput) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(4, 1);
  EXPECT_THROW(roughness(F, {1, 1}), std::invalid_argument);
  EXPECT_THROW(roughness(F, {}, {0, 1}), std::invalid_argument);
  F(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(roughness(F), InputError);
  EXPECT_DOUBLE_EQ(roughness(F, {1, 1, 1, 0}), 0.0);  // the infinite value is never used
}

}  // namespace
