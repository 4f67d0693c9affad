// fit_svr against problems whose solution is known by hand, and the KKT conditions of the dual.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "retarget/svr.h"
#include "sequence/error.h"

namespace {

using retarget::fit_svr;
using retarget::SvrOptions;
using retarget::SvrSolution;

Eigen::MatrixXd linear_kernel(const Eigen::MatrixXd& X) { return X * X.transpose(); }

Eigen::MatrixXd rbf_kernel(const Eigen::MatrixXd& X, double gamma) {
  Eigen::MatrixXd K(X.rows(), X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.rows(); ++j)
      K(i, j) = std::exp(-gamma * (X.row(i) - X.row(j)).squaredNorm());
  return K;
}

SvrOptions options(double C, double epsilon) {
  SvrOptions o;
  o.C = C;
  o.epsilon = epsilon;
  return o;
}

// The optimality conditions of epsilon-SVR, with r = y - f on the training set:
// beta = 0 -> |r| <= eps; 0 < beta < C -> r = eps; beta = C -> r >= eps (and mirrored for
// beta < 0); sum(beta) = 0; |beta| <= C.
void expect_kkt(const Eigen::MatrixXd& K, const Eigen::VectorXd& y, const SvrOptions& o,
                const SvrSolution& s, double slack) {
  ASSERT_TRUE(s.converged);
  EXPECT_LT(s.gap, o.tol);
  EXPECT_NEAR(s.coef.sum(), 0.0, 1e-10);
  const Eigen::VectorXd r =
      y - (K * s.coef).array().matrix() - Eigen::VectorXd::Constant(y.size(), s.bias);
  const double C = o.C;
  const double eps = o.epsilon;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double b = s.coef[i];
    SCOPED_TRACE("sample " + std::to_string(i) + ", coef " + std::to_string(b) + ", residual " +
                 std::to_string(r[i]));
    EXPECT_LE(std::abs(b), C);
    if (b == 0) {
      EXPECT_LE(std::abs(r[i]), eps + slack);
    } else if (b > 0 && b < C) {
      EXPECT_NEAR(r[i], eps, slack);
    } else if (b >= C) {
      EXPECT_GE(r[i], eps - slack);
    } else if (b < 0 && b > -C) {
      EXPECT_NEAR(r[i], -eps, slack);
    } else {
      EXPECT_LE(r[i], -eps + slack);
    }
  }
}

// Two points x = 1, 2 with y = 1, 3 and a linear kernel: f(x) = w x + b, w = sum beta_i x_i.
// With a large C the flattest function inside the tube touches both tube edges:
// w = (3 - 1 - 2 eps) / (2 - 1) = 1.5 for eps = 0.25, b = 1 + eps - w = -0.25, and from
// sum(beta) = 0, beta = (-1.5, 1.5); both are free (|beta| < C), so the bias rule is exact.
TEST(Svr, TwoPointsInsideTheBoxMatchTheHandSolution) {
  Eigen::MatrixXd X(2, 1);
  X << 1, 2;
  Eigen::VectorXd y(2);
  y << 1, 3;
  const SvrOptions o = options(10.0, 0.25);
  const SvrSolution s = fit_svr(linear_kernel(X), y, o);
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(s.coef[0], -1.5, 1e-9);
  EXPECT_NEAR(s.coef[1], 1.5, 1e-9);
  EXPECT_NEAR(s.bias, -0.25, 1e-9);
  const Eigen::VectorXd f = linear_kernel(X) * s.coef + Eigen::VectorXd::Constant(2, s.bias);
  EXPECT_NEAR(f[0], 1.25, 1e-9);  // y_0 + eps
  EXPECT_NEAR(f[1], 2.75, 1e-9);  // y_1 - eps
}

// The same points with C = 0.5 < 1.5: both multipliers hit the box, beta = (-0.5, 0.5), w = 0.5.
// No variable is free, so the bias is the midpoint of what the KKT conditions allow:
// point 0 below the tube needs 1 <= 0.5 + b - eps, i.e. b >= 0.75; point 1 above it needs
// 3 >= 1 + b + eps, i.e. b <= 1.75; the midpoint is 1.25 (libsvm's rule).
TEST(Svr, BoxBoundActiveGivesTheMidpointBias) {
  Eigen::MatrixXd X(2, 1);
  X << 1, 2;
  Eigen::VectorXd y(2);
  y << 1, 3;
  const SvrOptions o = options(0.5, 0.25);
  const SvrSolution s = fit_svr(linear_kernel(X), y, o);
  ASSERT_TRUE(s.converged);
  EXPECT_DOUBLE_EQ(s.coef[0], -0.5);
  EXPECT_DOUBLE_EQ(s.coef[1], 0.5);
  EXPECT_NEAR(s.bias, 1.25, 1e-12);
}

// Three points on a line through the origin with a linear kernel: x = -1, 0, 1, y = -1, 0, 1,
// eps = 0.1, large C. The flattest line in the tube: w = 0.9 with the end points on the edges
// (beta = (-0.45, 0, 0.45) gives w = sum beta_i x_i = 0.9), b = 0; the middle point lies inside
// the tube (|0 - 0| < eps) and has beta = 0.
TEST(Svr, ThreePointsMiddleInsideTheTube) {
  Eigen::MatrixXd X(3, 1);
  X << -1, 0, 1;
  Eigen::VectorXd y(3);
  y << -1, 0, 1;
  const SvrOptions o = options(100.0, 0.1);
  const SvrSolution s = fit_svr(linear_kernel(X), y, o);
  ASSERT_TRUE(s.converged);
  EXPECT_NEAR(s.coef[0], -0.45, 1e-9);
  EXPECT_NEAR(s.coef[1], 0.0, 1e-9);
  EXPECT_NEAR(s.coef[2], 0.45, 1e-9);
  EXPECT_NEAR(s.bias, 0.0, 1e-9);
}

// Every target within eps of the others: the zero function plus a constant fits in the tube, so
// beta = 0, nothing moves, and the bias is the midpoint (max y + min y) / 2 of the allowed range.
TEST(Svr, TargetsInsideTheTubeGiveAConstant) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd X(5, 2);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  Eigen::VectorXd y(5);
  y << 0.1, 0.3, 0.2, 0.25, 0.15;
  const SvrSolution s = fit_svr(rbf_kernel(X, 1.0), y, options(1.0, 0.5));
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.coef, Eigen::VectorXd::Zero(5));
  EXPECT_NEAR(s.bias, 0.2, 1e-15);
}

// A noiseless linear target with a tiny tube and a large C: the linear kernel recovers the line.
TEST(Svr, LinearKernelRecoversALine) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const int l = 25;
  Eigen::MatrixXd X(l, 3);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  const Eigen::Vector3d w_true(2.0, -1.0, 0.5);
  const double b_true = 0.3;
  const Eigen::VectorXd y = (X * w_true).array() + b_true;
  const SvrOptions o = options(100.0, 1e-4);
  const Eigen::MatrixXd K = linear_kernel(X);
  const SvrSolution s = fit_svr(K, y, o);
  expect_kkt(K, y, o, s, 1e-5);
  const Eigen::Vector3d w = X.transpose() * s.coef;
  EXPECT_LT((w - w_true).cwiseAbs().maxCoeff(), 1e-3) << w.transpose();
  EXPECT_NEAR(s.bias, b_true, 1e-3);
  // Every training residual is within the tube (plus the solver's tolerance).
  const Eigen::VectorXd f = (K * s.coef).array() + s.bias;
  EXPECT_LT((f - y).cwiseAbs().maxCoeff(), o.epsilon + 1e-6);
}

// Random rbf problems over a range of C and epsilon satisfy the optimality conditions.
TEST(Svr, RandomRbfProblemsSatisfyKkt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int l : {3, 12, 30, 100}) {
    Eigen::MatrixXd X(l, 4);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
    Eigen::VectorXd y(l);
    for (int i = 0; i < l; ++i) y[i] = std::sin(3 * X(i, 0)) + X(i, 1) * X(i, 2) + 0.1 * u(rng);
    const Eigen::MatrixXd K = rbf_kernel(X, 2.0);
    for (double C : {0.1, 1.0, 10.0, 1000.0}) {
      for (double eps : {0.0, 0.01, 0.1}) {
        SCOPED_TRACE("l " + std::to_string(l) + " C " + std::to_string(C) + " eps " +
                     std::to_string(eps));
        const SvrOptions o = options(C, eps);
        expect_kkt(K, y, o, fit_svr(K, y, o), 1e-5);
      }
    }
  }
}

// Duplicate rows (the same pose labelled twice, once with a different target) and a rank-
// deficient linear kernel (10 samples in 2-D): the curvature along some pairs is 0, so the solver
// falls back to tau, and must still converge to a KKT point.
TEST(Svr, DegenerateKernelConverges) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd X(10, 2);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  X.row(3) = X.row(1);
  X.row(7) = X.row(1);
  Eigen::VectorXd y(10);
  for (int i = 0; i < 10; ++i) y[i] = X(i, 0) - 2 * X(i, 1) * X(i, 1);
  y[7] = y[1] + 0.5;  // same input, conflicting target
  y[3] = y[1];        // same input, same target
  const Eigen::MatrixXd K = linear_kernel(X);
  for (double C : {0.5, 10.0}) {
    const SvrOptions o = options(C, 0.01);
    const SvrSolution s = fit_svr(K, y, o);
    SCOPED_TRACE("C " + std::to_string(C));
    expect_kkt(K, y, o, s, 1e-5);
  }
  // An all-equal kernel (every sample the same point): only the bias can fit.
  const Eigen::MatrixXd K1 = Eigen::MatrixXd::Ones(6, 6);
  Eigen::VectorXd y1(6);
  y1 << 0, 1, 2, 3, 4, 5;
  const SvrOptions o1 = options(1.0, 0.1);
  const SvrSolution s1 = fit_svr(K1, y1, o1);
  expect_kkt(K1, y1, o1, s1, 1e-5);
  const Eigen::VectorXd f1 = (K1 * s1.coef).array() + s1.bias;
  // f is the constant b; sum_i max(0, |y_i - b| - eps) has slope 0 on [2 + eps, 3 - eps], the
  // optimal set.
  EXPECT_NEAR(f1.maxCoeff() - f1.minCoeff(), 0.0, 1e-12);
  EXPECT_GE(f1[0], 2.1 - 1e-6);
  EXPECT_LE(f1[0], 2.9 + 1e-6);
}

TEST(Svr, IsDeterministic) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd X(40, 3);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  Eigen::VectorXd y = X.col(0).array().sin() + X.col(1).array();
  const Eigen::MatrixXd K = rbf_kernel(X, 3.0);
  const SvrSolution a = fit_svr(K, y, options(5.0, 0.01));
  const SvrSolution b = fit_svr(K, y, options(5.0, 0.01));
  EXPECT_EQ(a.coef, b.coef);
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(Svr, IterationCapReportsNotConverged) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd X(30, 3);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
  const Eigen::VectorXd y = 5 * X.col(0).array().sin();
  SvrOptions o = options(100.0, 0.001);
  o.max_iterations = 3;
  const SvrSolution s = fit_svr(rbf_kernel(X, 2.0), y, o);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 3);
  EXPECT_GT(s.gap, o.tol);
}

TEST(Svr, RejectsBadOptionsAndValues) {
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(fit_svr(K, y, options(0.0, 0.1)), retarget::InputError);
  EXPECT_THROW(fit_svr(K, y, options(1.0, -0.1)), retarget::InputError);
  EXPECT_THROW(fit_svr(K, y, options(std::nan(""), 0.1)), retarget::InputError);
  SvrOptions o = options(1.0, 0.1);
  o.tol = 0;
  EXPECT_THROW(fit_svr(K, y, o), retarget::InputError);
  Eigen::VectorXd ynan = y;
  ynan[1] = std::nan("");
  EXPECT_THROW(fit_svr(K, ynan, options(1.0, 0.1)), retarget::InputError);
  EXPECT_THROW(fit_svr(Eigen::MatrixXd::Identity(2, 2), y, options(1.0, 0.1)),
               std::invalid_argument);
  try {
    fit_svr(K, y, options(-2.0, 0.1));
    FAIL() << "expected an InputError";
  } catch (const retarget::InputError& e) {
    EXPECT_EQ(e.file(), "--C");
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

}  // namespace
