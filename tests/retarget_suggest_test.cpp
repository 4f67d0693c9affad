// farthest_point_sampling and suggest_frames on small point sets worked by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "retarget/farthest_point.h"
#include "retarget/suggest.h"
#include "sequence/error.h"

namespace {

using retarget::farthest_point_sampling;
using retarget::suggest_frames;
using V = std::vector<int>;

Eigen::MatrixXd column(std::initializer_list<double> values) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) X(i++, 0) = v;
  return X;
}

// x = 0, 1, 2, 3, 10: the mean is 3.2, so row 4 (10) comes first; then 0 (100 away); then 3
// (9 from 0); then rows 1 and 2 are both 1 away from the chosen set: the tie goes to row 1.
TEST(FarthestPoint, LineWorkedByHand) {
  const Eigen::MatrixXd X = column({0, 1, 2, 3, 10});
  EXPECT_EQ(farthest_point_sampling(X, {}, 5), (V{4, 0, 3, 1, 2}));
  EXPECT_EQ(farthest_point_sampling(X, {}, 2), (V{4, 0}));
  EXPECT_EQ(farthest_point_sampling(X, {}, 9), (V{4, 0, 3, 1, 2}));  // all eligible rows
  EXPECT_EQ(farthest_point_sampling(X, {}, 0), V{});
}

// Squared distances are sums over the coordinates: the rectangle corners (0,0), (3,0), (0,4),
// (3,4) and an inner point (1,1). Mean (1.4, 1.8): (3,4) is 7.4 away, the farthest. Then (0,0)
// at 25; then (3,0) and (0,4) are both 9 from the chosen set (tie: row 1); then (0,4) (9) before
// (1,1) (2).
TEST(FarthestPoint, RectangleWorkedByHand) {
  Eigen::MatrixXd X(5, 2);
  X << 0, 0, 3, 0, 0, 4, 3, 4, 1, 1;
  EXPECT_EQ(farthest_point_sampling(X, {}, 5), (V{3, 0, 1, 2, 4}));
}

// With row 4 invalid the mean of the eligible rows is 1.5: rows 0 and 3 tie (lower index: 0).
TEST(FarthestPoint, InvalidRowsAreSkipped) {
  const Eigen::MatrixXd X = column({0, 1, 2, 3, 10});
  const std::vector<uint8_t> valid = {1, 1, 1, 1, 0};
  EXPECT_EQ(farthest_point_sampling(X, {}, 5, valid), (V{0, 3, 1, 2}));
  // An invalid row may hold NaN (untracked frames): it is neither chosen nor in the mean.
  Eigen::MatrixXd Xn = X;
  Xn(4, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(farthest_point_sampling(Xn, {}, 5, valid), (V{0, 3, 1, 2}));
  EXPECT_EQ(farthest_point_sampling(X, {}, 3, std::vector<uint8_t>(5, 0)), V{});
}

// Starting from {2}: row 4 (64 away), then row 0 (4), then rows 1 and 3 tie at 1: row 1.
TEST(FarthestPoint, ExtendsASelection) {
  const Eigen::MatrixXd X = column({0, 1, 2, 3, 10});
  EXPECT_EQ(farthest_point_sampling(X, {2}, 4), (V{2, 4, 0, 1}));
  EXPECT_EQ(farthest_point_sampling(X, {2, 0}, 1), (V{2, 0}));  // already enough
}

// Duplicates are at distance 0 from their twin: chosen last, in row order, but chosen.
TEST(FarthestPoint, DuplicatesComeLast) {
  const Eigen::MatrixXd X = column({0, 0, 5, 5, 5});
  EXPECT_EQ(farthest_point_sampling(X, {}, 5), (V{0, 2, 1, 3, 4}));
  EXPECT_EQ(farthest_point_sampling(Eigen::MatrixXd::Ones(4, 3), {}, 4), (V{0, 1, 2, 3}));
}

// A million rows: each chosen row's distance to the rows before it is the largest over the rows
// not yet chosen (checked by a separate brute force), and the first is the farthest from the mean.
TEST(FarthestPoint, MillionRows) {
  const Eigen::Index N = 1000000;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd X(N, 3);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  const V chosen = farthest_point_sampling(X, {}, 5);
  ASSERT_EQ(chosen.size(), 5u);
  const Eigen::RowVector3d mean = X.colwise().mean();
  Eigen::Index first = 0;
  (X.rowwise() - mean).rowwise().squaredNorm().maxCoeff(&first);
  EXPECT_EQ(chosen[0], first);
  Eigen::VectorXd min_d = Eigen::VectorXd::Constant(N, std::numeric_limits<double>::infinity());
  for (size_t k = 0; k + 1 < chosen.size(); ++k) {
    min_d = min_d.cwiseMin((X.rowwise() - X.row(chosen[k])).rowwise().squaredNorm());
    for (size_t j = 0; j <= k; ++j) min_d[chosen[j]] = -1;
    Eigen::Index best = 0;
    min_d.maxCoeff(&best);
    EXPECT_EQ(chosen[k + 1], best) << "step " << k + 1;
  }
}

// The plain O(N m D) algorithm, written the obvious way: the pruned implementation must choose
// the same rows in the same order, bit for bit (it measures every row that could change with
// the same sum, so the minimum distances are the same numbers).
V plain_farthest_points(const Eigen::MatrixXd& X, V selected, int count,
                        const std::vector<uint8_t>& valid) {
  const Eigen::Index N = X.rows();
  auto d2 = [&](Eigen::Index a, const Eigen::RowVectorXd& p) {
    double s = 0.0;
    for (Eigen::Index d = 0; d < X.cols(); ++d) s += (X(a, d) - p[d]) * (X(a, d) - p[d]);
    return s;
  };
  std::vector<char> out(static_cast<size_t>(N), 0);
  long eligible = 0;
  for (Eigen::Index r = 0; r < N; ++r) {
    out[r] = !valid.empty() && !valid[r];
    eligible += !out[r];
  }
  std::vector<double> md(static_cast<size_t>(N), std::numeric_limits<double>::infinity());
  auto take = [&](Eigen::Index s) {
    const Eigen::RowVectorXd p = X.row(s);
    for (Eigen::Index r = 0; r < N; ++r) md[r] = std::min(md[r], d2(r, p));
    if (!out[s]) --eligible;
    out[s] = 1;
  };
  for (int s : selected) take(s);
  if (selected.empty() && eligible > 0) {
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(X.cols());
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!out[r]) mean += X.row(r);
    }
    mean /= static_cast<double>(eligible);
    Eigen::Index first = -1;
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!out[r] && (first < 0 || d2(r, mean) > d2(first, mean))) first = r;
    }
    selected.push_back(static_cast<int>(first));
    take(first);
  }
  while (static_cast<long>(selected.size()) < count && eligible > 0) {
    Eigen::Index best = -1;
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!out[r] && (best < 0 || md[r] > md[best])) best = r;
    }
    selected.push_back(static_cast<int>(best));
    take(best);
  }
  return selected;
}

// Smooth takes with holds (exact duplicates) and noise, clustered points, points on a grid (many
// exact ties), with and without a starting selection and invalid rows.
TEST(FarthestPoint, PrunedEqualsPlainOnVariedData) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int c = 0; c < 6; ++c) {
    const Eigen::Index N = 700 + 150 * c, D = 1 + 4 * c;
    Eigen::MatrixXd X(N, D);
    for (Eigen::Index t = 0; t < N; ++t) {
      const Eigen::Index tt = (t % 100 < 15) ? t - t % 100 : t;  // holds
      for (Eigen::Index d = 0; d < D; ++d) {
        switch (c % 3) {
          case 0:
            X(t, d) = std::sin(0.01 * (d + 1) * tt + d) + (tt == t ? 0.01 * g(rng) : 0.0);
            break;
          case 1:
            X(t, d) = static_cast<double>((t * 7 + d * 3) % 5) + 0.2 * (t % 4);  // clusters
            break;
          default:
            X(t, d) = static_cast<double>((t / (d + 1)) % 6);  // a grid: exact ties
        }
      }
    }
    std::vector<uint8_t> valid;
    if (c >= 3) {
      valid.assign(static_cast<size_t>(N), 1);
      for (Eigen::Index t = 5; t < N; t += 37) valid[t] = 0;
    }
    const V start = c % 2 ? V{3, 40} : V{};
    for (int count : {1, 25, 300}) {
      EXPECT_EQ(farthest_point_sampling(X, start, count, valid),
                plain_farthest_points(X, start, count, valid))
          << "case " << c << ", " << count << " rows";
    }
  }
}

TEST(Suggest, ReturnsOnlyTheNewFrames) {
  const Eigen::MatrixXd X = column({0, 1, 2, 3, 10});
  EXPECT_EQ(suggest_frames(X, 3, {}), (V{4, 0, 3}));
  EXPECT_EQ(suggest_frames(X, 3, {}, {2}), (V{4, 0, 1}));
  EXPECT_EQ(suggest_frames(X, 2, {1, 1, 1, 1, 0}, {3}), (V{0, 1}));
  // Every frame not yet labelled.
  EXPECT_EQ(suggest_frames(X, 4, {}, {2}), (V{4, 0, 1, 3}));
}

TEST(Suggest, RejectsBadRequests) {
  const Eigen::MatrixXd X = column({0, 1, 2, 3, 10});
  const std::vector<uint8_t> valid = {1, 1, 0, 1, 1};
  EXPECT_THROW(suggest_frames(X, 0, {}), retarget::InputError);
  EXPECT_THROW(suggest_frames(X, 6, {}), retarget::InputError);
  EXPECT_THROW(suggest_frames(X, 5, valid), retarget::InputError);       // 4 valid rows
  EXPECT_THROW(suggest_frames(X, 4, {}, {1, 2}), retarget::InputError);  // 3 unlabelled
  EXPECT_THROW(suggest_frames(X, 1, {}, {5}), retarget::InputError);     // out of range
  EXPECT_THROW(suggest_frames(X, 1, {}, {-1}), retarget::InputError);    // out of range
  EXPECT_THROW(suggest_frames(X, 1, {}, {1, 1}), retarget::InputError);  // repeated
  EXPECT_THROW(suggest_frames(X, 1, valid, {2}), retarget::InputError);  // invalid frame
  Eigen::MatrixXd Xn = X;
  Xn(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(suggest_frames(Xn, 1, {}), retarget::InputError);  // NaN, valid row
  EXPECT_EQ(suggest_frames(Xn, 2, {1, 0, 1, 1, 1}), (V{4, 0}));   // NaN, invalid row
  try {
    suggest_frames(X, 7, valid);
    FAIL() << "expected an InputError";
  } catch (const retarget::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("7"), std::string::npos) << what;
    EXPECT_NE(what.find("only 4"), std::string::npos) << what;
  }
}

}  // namespace
