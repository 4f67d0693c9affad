// Exact kNN, heat-weight Laplacian, LLE weights (retarget/knn.h, retarget/graph.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "retarget/graph.h"
#include "retarget/knn.h"

namespace {

// Integer coordinates on a small grid: many exact ties and duplicate rows.
Eigen::MatrixXd grid_points(int rows, int cols, int levels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, levels - 1);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = 0.25 * u(rng);
  return M;
}

}  // namespace

TEST(Knn, TreeEqualsBruteForceWithTiesAndDuplicates) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Eigen::MatrixXd X = grid_points(600, 4, 4, seed);  // 256 cells for 600 rows
    const auto tree = retarget::nearest_neighbours(X, 10);
    const auto brute = retarget::nearest_neighbours_brute_force(X, 10);
    ASSERT_EQ(tree.index.rows(), 600);
    EXPECT_TRUE(tree.index == brute.index) << "seed " << seed;
    EXPECT_TRUE(tree.distance2 == brute.distance2) << "seed " << seed;
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd X(800, 12);
  for (int i = 0; i < X.size(); ++i) X.data()[i] = g(rng);
  const auto tree = retarget::nearest_neighbours(X, 7);
  const auto brute = retarget::nearest_neighbours_brute_force(X, 7);
  EXPECT_TRUE(tree.index == brute.index);
  EXPECT_TRUE(tree.distance2 == brute.distance2);
}

TEST(Knn, SelfExcludedByIndexDuplicatesAtZeroTiesToLowerIndex) {
  Eigen::MatrixXd X(5, 1);
  X << 0.0, 1.0, 0.0, 2.0, 1.0;
  const auto nb = retarget::nearest_neighbours(X, 2);
  // Row 0: its duplicate row 2 at 0, then rows 1 and 4 tie at 1: row 1.
  EXPECT_EQ(nb.index(0, 0), 2);
  EXPECT_EQ(nb.distance2(0, 0), 0.0);
  EXPECT_EQ(nb.index(0, 1), 1);
  // Row 1: duplicate row 4, then rows 0, 2, 3 tie at 1: row 0.
  EXPECT_EQ(nb.index(1, 0), 4);
  EXPECT_EQ(nb.index(1, 1), 0);
  // Row 3: row 1 and row 4 tie at 1: 1 first.
  EXPECT_EQ(nb.index(3, 0), 1);
  EXPECT_EQ(nb.index(3, 1), 4);
  // k larger than the take: every other row.
  EXPECT_EQ(retarget::nearest_neighbours(X, 10).k(), 4);
}

TEST(Laplacian, PathGraph) {
  Eigen::MatrixXd X(4, 1);
  X << 0.0, 1.0, 2.0, 3.0;
  // k = 1: 0->1, 1->0 (tie with 2), 2->1 (tie with 3), 3->2: edges {01, 12, 23}; t = 1.
  double t = 0;
  const auto nb = retarget::nearest_neighbours(X, 1);
  const Eigen::MatrixXd W = retarget::heat_weights(nb, &t);
  EXPECT_EQ(t, 1.0);
  const double e = std::exp(-0.5);
  Eigen::MatrixXd expected_W = Eigen::MatrixXd::Zero(4, 4);
  expected_W(0, 1) = expected_W(1, 0) = expected_W(1, 2) = expected_W(2, 1) = e;
  expected_W(2, 3) = expected_W(3, 2) = e;
  EXPECT_LT((W - expected_W).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::MatrixXd L = retarget::graph_laplacian(nb);
  Eigen::MatrixXd expected_L(4, 4);
  expected_L << 1, -1, 0, 0, -1, 2, -1, 0, 0, -1, 2, -1, 0, 0, -1, 1;
  EXPECT_LT((L - e * expected_L).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Laplacian, SymmetricRowsSumToZeroAndDuplicatesWeighOne) {
  const Eigen::MatrixXd X = grid_points(200, 3, 3, 11);
  const auto nb = retarget::nearest_neighbours(X, 10);
  const Eigen::MatrixXd L = retarget::graph_laplacian(nb);
  EXPECT_LT((L - L.transpose()).cwiseAbs().maxCoeff(), 0.0 + 1e-300);
  EXPECT_LT((L * Eigen::VectorXd::Ones(200)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-10);
  // A duplicate neighbour is at distance 0: weight exactly 1.
  ASSERT_EQ(nb.distance2(0, 0), 0.0);
  EXPECT_EQ(L(0, nb.index(0, 0)), -1.0);
}

TEST(Lle, WeightOnThreePoints) {
  Eigen::MatrixXd X(3, 2);
  X << 0, 0, 1, 0, 0, 2;
  const auto nb = retarget::nearest_neighbours(X, 2);
  const Eigen::MatrixXd W = retarget::lle_weights(X, nb, 1e-3);
  // Row 0: C = [1 0; 0 2], G = diag(1, 4), trace 5: w ~ (1/1.005, 1/4.005), normalized.
  const double w1 = 1 / 1.005, w2 = 1 / 4.005;
  EXPECT_NEAR(W(0, 1), w1 / (w1 + w2), 1e-15);
  EXPECT_NEAR(W(0, 2), w2 / (w1 + w2), 1e-15);
  EXPECT_EQ(W(0, 0), 0.0);
  // Row 1: C = [-1 0; -1 2], G = [1 1; 1 5], trace 6; solve (G + 0.006 I) w = 1.
  Eigen::Matrix2d G;
  G << 1.006, 1, 1, 5.006;
  const Eigen::Vector2d w = G.inverse() * Eigen::Vector2d::Ones();
  EXPECT_NEAR(W(1, 0), w(0) / w.sum(), 1e-14);
  EXPECT_NEAR(W(1, 2), w(1) / w.sum(), 1e-14);
  EXPECT_LT((W * Eigen::VectorXd::Ones(3) - Eigen::VectorXd::Ones(3)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Lle, AllNeighboursDuplicateGivesUniformWeights) {
  Eigen::MatrixXd X(5, 2);
  X << 1, 1, 1, 1, 1, 1, 1, 1, 7, 7;
  const auto nb = retarget::nearest_neighbours(X, 3);
  const Eigen::MatrixXd W = retarget::lle_weights(X, nb, 1e-3);
  EXPECT_TRUE(W.allFinite());
  for (int j = 1; j < 4; ++j) EXPECT_DOUBLE_EQ(W(0, j), 1.0 / 3);
  const Eigen::MatrixXd IW = retarget::identity_minus(retarget::lle_weights(X, nb, 1e-3));
  const Eigen::MatrixXd H = IW.transpose() * IW;
  EXPECT_LT((H * Eigen::VectorXd::Ones(5)).cwiseAbs().maxCoeff(), 1e-14);
}
