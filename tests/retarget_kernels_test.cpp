// Kernels and Nystroem features (retarget/kernels.h, retarget/features.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numeric>
#include <random>

#include "retarget/features.h"
#include "retarget/graph.h"
#include "retarget/kernels.h"
#include "retarget/knn.h"
#include "retarget/rls.h"
#include "sequence/error.h"

namespace {

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = u(rng);
  return M;
}

}  // namespace

TEST(Kernels, MatchTheirDefinitions) {
  const Eigen::MatrixXd A = random_matrix(7, 4, 1), B = random_matrix(5, 4, 2);
  retarget::KernelParams k;
  k.gamma = 0.7;
  k.coef0 = 0.5;
  k.degree = 3;
  for (auto type :
       {retarget::KernelType::kLinear, retarget::KernelType::kRbf, retarget::KernelType::kPoly}) {
    k.type = type;
    const Eigen::MatrixXd K = retarget::kernel_matrix(A, B, k);
    ASSERT_EQ(K.rows(), 7);
    ASSERT_EQ(K.cols(), 5);
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 5; ++j) {
        double dot = 0, d2 = 0;
        for (int d = 0; d < 4; ++d) {
          dot += A(i, d) * B(j, d);
          d2 += (A(i, d) - B(j, d)) * (A(i, d) - B(j, d));
        }
        const double expected = type == retarget::KernelType::kLinear ? dot
                                : type == retarget::KernelType::kRbf  ? std::exp(-0.7 * d2)
                                                                     : std::pow(0.7 * dot + 0.5, 3);
        EXPECT_NEAR(K(i, j), expected, 1e-14) << retarget::kernel_name(type);
      }
    }
  }
}

TEST(Kernels, ScaleGammaIsScikitLearns) {
  Eigen::MatrixXd X(2, 2);
  X << 0, 1, 2, 3;  // mean 1.5, population variance 1.25
  EXPECT_DOUBLE_EQ(retarget::scale_gamma(X), 1.0 / (2 * 1.25));
  EXPECT_EQ(retarget::scale_gamma(Eigen::MatrixXd::Constant(3, 2, 4.0)), 1.0);
}

TEST(Kernels, NamesRoundTripAndBadNamesThrow) {
  for (auto type :
       {retarget::KernelType::kLinear, retarget::KernelType::kRbf, retarget::KernelType::kPoly}) {
    EXPECT_EQ(retarget::parse_kernel(retarget::kernel_name(type)), type);
  }
  EXPECT_THROW(retarget::parse_kernel("gauss"), retarget::InputError);
}

TEST(Nystroem, OnAllFramesReproducesTheKernel) {
  const Eigen::MatrixXd X = random_matrix(30, 3, 3);
  std::vector<int> all(30);
  std::iota(all.begin(), all.end(), 0);
  retarget::KernelParams k;
  k.gamma = 0.5;
  const retarget::FeatureMap map = retarget::nystroem_feature_map(X, all, k);
  const Eigen::MatrixXd Phi = map.features(X);
  const Eigen::MatrixXd K = retarget::kernel_matrix(X, X, k);
  EXPECT_EQ(map.dim(), 30);  // rbf on distinct points: full rank
  EXPECT_LT((Phi * Phi.transpose() - K).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Nystroem, CutsTinyEigenvaluesOfDuplicateLandmarks) {
  Eigen::MatrixXd X = random_matrix(6, 2, 4);
  X.row(5) = X.row(1);  // a held pose: K_SS is singular
  retarget::KernelParams k;
  k.gamma = 1.0;
  const retarget::FeatureMap map = retarget::nystroem_feature_map(X, {0, 1, 2, 3, 4, 5}, k);
  EXPECT_EQ(map.dim(), 5);
  EXPECT_GT(map.eigenvalues.minCoeff(), 1e-10 * map.eigenvalues.maxCoeff());
  const Eigen::MatrixXd Phi = map.features(X);
  EXPECT_TRUE(Phi.allFinite());
  EXPECT_LT((Phi * Phi.transpose() - retarget::kernel_matrix(X, X, k)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Nystroem, PolyOnLowRankKernelKeepsItsRank) {
  // poly degree 1 in 2-D: k(x,z) = g x.z + 1 has rank 3.
  const Eigen::MatrixXd X = random_matrix(10, 2, 5);
  retarget::KernelParams k;
  k.type = retarget::KernelType::kPoly;
  k.gamma = 0.5;
  k.degree = 1;
  std::vector<int> all(10);
  std::iota(all.begin(), all.end(), 0);
  const retarget::FeatureMap map = retarget::nystroem_feature_map(X, all, k);
  EXPECT_EQ(map.dim(), 3);
}

TEST(Nystroem, LandmarksStartWithTheLabelsThenFarthestPoints) {
  Eigen::MatrixXd X(6, 1);
  X << 0.0, 0.1, 0.2, 5.0, 2.0, 0.15;
  const std::vector<int> s = retarget::nystroem_landmarks(X, {1, 2}, 4);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], 1);
  EXPECT_EQ(s[1], 2);
  EXPECT_EQ(s[2], 3);  // 5.0 is farthest from {0.1, 0.2}
  EXPECT_EQ(s[3], 4);  // then 2.0
  // m = min(N, max(landmarks, l)).
  EXPECT_EQ(retarget::nystroem_landmarks(X, {1, 2, 3}, 1).size(), 3u);
  EXPECT_EQ(retarget::nystroem_landmarks(X, {1, 2}, 100).size(), 6u);
}

// The Cholesky basis (taken where nothing would be cut) and the contract's eigenvector basis span
// the same features: the same kernel approximation, and the same rls fit with a graph term.
TEST(Nystroem, CholeskyAndEigenBasesGiveTheSameFit) {
  const Eigen::MatrixXd X = random_matrix(240, 5, 21);
  std::vector<int> landmarks(120);
  std::iota(landmarks.begin(), landmarks.end(), 0);
  const std::vector<int> labelled = {0, 3, 7, 11, 19, 23, 31, 40, 52, 66, 80, 99};
  Eigen::MatrixXd Y(12, 2);
  for (int i = 0; i < 12; ++i) {
    Y(i, 0) = std::sin(2 * X(labelled[i], 0)) + X(labelled[i], 1);
    Y(i, 1) = X(labelled[i], 2) * X(labelled[i], 3);
  }
  retarget::KernelParams k;
  k.gamma = 0.4;
  const retarget::FeatureMap chol = retarget::nystroem_feature_map(X, landmarks, k);
  const retarget::FeatureMap eig =
      retarget::nystroem_feature_map(X, landmarks, k, 1e-10, retarget::NystroemBasis::kEigen);
  ASSERT_TRUE(chol.triangular);
  ASSERT_FALSE(eig.triangular);
  ASSERT_EQ(chol.dim(), eig.dim());
  const Eigen::MatrixXd Pc = chol.features(X), Pe = eig.features(X);
  EXPECT_LT((Pc * Pc.transpose() - Pe * Pe.transpose()).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::MatrixXd H = [&] {
    const Eigen::MatrixXd IW =
        Eigen::MatrixXd::Identity(240, 240) -
        Eigen::MatrixXd(retarget::lle_weights(X, retarget::nearest_neighbours(X, 8)));
    return Eigen::MatrixXd(IW.transpose() * IW);
  }();
  auto fit = [&](const Eigen::MatrixXd& Phi) {
    Eigen::MatrixXd PL(12, Phi.cols());
    for (int i = 0; i < 12; ++i) PL.row(i) = Phi.row(labelled[i]);
    const Eigen::MatrixXd G = Phi.transpose() * H * Phi;
    const retarget::RlsSolution s = retarget::solve_rls(PL, Y, G, 1e-3, 0.1 * 12 / 240.0);
    return Eigen::MatrixXd((Phi * s.w).rowwise() + s.b);
  };
  const Eigen::MatrixXd Fc = fit(Pc), Fe = fit(Pe);
  EXPECT_LT((Fc - Fe).cwiseAbs().maxCoeff(), 1e-8 * Fe.cwiseAbs().maxCoeff());
  // Where an eigenvalue must be cut (a duplicate landmark), the eigenvector basis is used.
  Eigen::MatrixXd Xd = X;
  Xd.row(5) = Xd.row(2);
  EXPECT_FALSE(retarget::nystroem_feature_map(Xd, landmarks, k).triangular);
}
