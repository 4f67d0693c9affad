// The rls closed form, its dense cross-check, LOO, invalid frames, model application
// (retarget/rls.h, retarget/model.h, retarget/select.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "base/parallel.h"
#include "retarget/features.h"
#include "retarget/graph.h"
#include "retarget/knn.h"
#include "retarget/model.h"
#include "retarget/rls.h"
#include "retarget/select.h"
#include "sequence/error.h"

namespace {

// A smooth curve in 4-D with a little noise: what a take looks like.
Eigen::MatrixXd take(int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.02);
  Eigen::MatrixXd X(N, 4);
  for (int i = 0; i < N; ++i) {
    const double t = 6.0 * i / N;
    X(i, 0) = std::sin(t) + g(rng);
    X(i, 1) = std::cos(1.3 * t) + g(rng);
    X(i, 2) = 0.5 * std::sin(2.1 * t + 0.3) + g(rng);
    X(i, 3) = 0.3 * t + g(rng);
  }
  return X;
}

Eigen::MatrixXd targets(const Eigen::MatrixXd& X, const std::vector<int>& rows) {
  Eigen::MatrixXd Y(static_cast<long>(rows.size()), 2);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto x = X.row(rows[i]);
    Y(i, 0) = std::tanh(x(0) + 0.5 * x(1) * x(2));
    Y(i, 1) = x(3) * x(3) - x(0);
  }
  return Y;
}

const std::vector<int> kLabels = {3, 11, 20, 27, 35, 44, 52, 58};

Eigen::MatrixXd dense_M(const Eigen::MatrixXd& X, retarget::Regularizer reg, int k) {
  const long N = X.rows();
  if (reg == retarget::Regularizer::kNone) return Eigen::MatrixXd::Zero(N, N);
  const auto nb = retarget::nearest_neighbours(X, k);
  if (reg == retarget::Regularizer::kLaplacian)
    return Eigen::MatrixXd(retarget::graph_laplacian(nb));
  const Eigen::MatrixXd IW =
      Eigen::MatrixXd::Identity(N, N) - Eigen::MatrixXd(retarget::lle_weights(X, nb));
  return IW.transpose() * IW;
}

// The contract's dense cross-check: [J K + alpha I + b' M K, J 1; 1^T J K, l] [a; b] = [J Y; 1^T J
// Y].
Eigen::MatrixXd dense_rls(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M,
                          const std::vector<int>& L, const Eigen::MatrixXd& YL, double alpha,
                          double beta_eff) {
  const long N = K.rows();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(N, N);
  Eigen::MatrixXd JY = Eigen::MatrixXd::Zero(N, YL.cols());
  for (size_t i = 0; i < L.size(); ++i) {
    J(L[i], L[i]) = 1;
    JY.row(L[i]) = YL.row(i);
  }
  Eigen::MatrixXd A(N + 1, N + 1);
  A.topLeftCorner(N, N) = J * K + alpha * Eigen::MatrixXd::Identity(N, N) + beta_eff * M * K;
  A.topRightCorner(N, 1) = J * Eigen::VectorXd::Ones(N);
  A.bottomLeftCorner(1, N) = Eigen::RowVectorXd::Ones(N) * J * K;
  A(N, N) = static_cast<double>(L.size());
  Eigen::MatrixXd rhs(N + 1, YL.cols());
  rhs.topRows(N) = JY;
  rhs.row(N) = Eigen::RowVectorXd::Ones(N) * JY;
  const Eigen::MatrixXd s = A.fullPivLu().solve(rhs);
  return (K * s.topRows(N)).rowwise() + s.row(N);
}

double relative(const Eigen::MatrixXd& F, const Eigen::MatrixXd& ref) {
  return (F - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

}  // namespace

TEST(Rls, EqualsRidgeWithUnpenalizedBiasWhenBetaIsZero) {
  const Eigen::MatrixXd X = take(60, 1);
  const Eigen::MatrixXd Y = targets(X, kLabels);
  retarget::MethodOptions o;
  o.kernel = retarget::KernelType::kLinear;
  o.regularizer = retarget::Regularizer::kNone;
  o.alpha = 0.05;
  const retarget::Model model = retarget::fit(X, kLabels, Y, o);
  // Ridge on centred data: w = (Xc^T Xc + alpha I)^{-1} Xc^T Yc, b = ybar - xbar w.
  Eigen::MatrixXd XL(kLabels.size(), 4);
  for (size_t i = 0; i < kLabels.size(); ++i) XL.row(i) = X.row(kLabels[i]);
  const Eigen::RowVectorXd xbar = XL.colwise().mean(), ybar = Y.colwise().mean();
  const Eigen::MatrixXd Xc = XL.rowwise() - xbar, Yc = Y.rowwise() - ybar;
  const Eigen::MatrixXd w = (Xc.transpose() * Xc + 0.05 * Eigen::MatrixXd::Identity(4, 4))
                                .ldlt()
                                .solve(Xc.transpose() * Yc);
  const Eigen::RowVectorXd b = ybar - xbar * w;
  EXPECT_LT((model.weights - w).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((model.bias - b).cwiseAbs().maxCoeff(), 1e-12);
  // The same with beta set: regularizer none ignores it.
  o.beta = 50;
  EXPECT_LT((retarget::fit(X, kLabels, Y, o).weights - w).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Rls, MatchesTheDenseFormulaForEveryRegularizerAndKernel) {
  Eigen::MatrixXd X = take(60, 2);
  X.row(41) = X.row(40);  // a held pose
  const Eigen::MatrixXd Y = targets(X, kLabels);
  for (auto reg : {retarget::Regularizer::kNone, retarget::Regularizer::kLaplacian,
                   retarget::Regularizer::kLle}) {
    for (auto kernel :
         {retarget::KernelType::kLinear, retarget::KernelType::kRbf, retarget::KernelType::kPoly}) {
      retarget::MethodOptions o;
      o.regularizer = reg;
      o.kernel = kernel;
      o.landmarks = 60;  // m = N
      o.beta = 0.5;
      const retarget::Model model = retarget::fit(X, kLabels, Y, o);
      const Eigen::MatrixXd F = model.apply(X);
      // K truncated like the features: U_r Lam_r U_r^T of the full kernel matrix.
      retarget::KernelParams kp;
      kp.type = kernel;
      kp.gamma = model.options.gamma;
      Eigen::MatrixXd K = retarget::kernel_matrix(X, X, kp);
      if (kernel != retarget::KernelType::kLinear) {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
        Eigen::VectorXd lam = eig.eigenvalues();
        for (long i = 0; i < lam.size(); ++i)
          if (!(lam(i) > 1e-10 * lam.maxCoeff())) lam(i) = 0;
        K = eig.eigenvectors() * lam.asDiagonal() * eig.eigenvectors().transpose();
      }
      const double beta_eff = reg == retarget::Regularizer::kNone ? 0.0 : 0.5 * 8 / 60.0;
      const Eigen::MatrixXd ref = dense_rls(K, dense_M(X, reg, 10), kLabels, Y, o.alpha, beta_eff);
      EXPECT_LT(relative(F, ref), 1e-8) << retarget::method_name(o);
      EXPECT_TRUE(F.allFinite());
    }
  }
}

TEST(Rls, FDoesNotDependOnLandmarkOrder) {
  const Eigen::MatrixXd X = take(50, 3);
  const std::vector<int> L = {2, 9, 17, 30, 44};
  const Eigen::MatrixXd Y = targets(X, L);
  const Eigen::MatrixXd M = dense_M(X, retarget::Regularizer::kLle, 10);
  retarget::KernelParams kp;
  kp.gamma = retarget::scale_gamma(X);
  std::vector<int> S = retarget::nystroem_landmarks(X, L, 25);
  Eigen::MatrixXd first;
  for (int trial = 0; trial < 3; ++trial) {
    const retarget::FeatureMap map = retarget::nystroem_feature_map(X, S, kp);
    const Eigen::MatrixXd Phi = map.features(X);
    Eigen::MatrixXd PhiL(L.size(), Phi.cols());
    for (size_t i = 0; i < L.size(); ++i) PhiL.row(i) = Phi.row(L[i]);
    const Eigen::MatrixXd G = Phi.transpose() * M * Phi;
    const retarget::RlsSolution s = retarget::solve_rls(PhiL, Y, G, 1e-3, 0.1 * 5 / 50.0);
    const Eigen::MatrixXd F = (Phi * s.w).rowwise() + s.b;
    if (trial == 0) {
      first = F;
    } else {
      EXPECT_LT(relative(F, first), 1e-9) << "trial " << trial;
    }
    std::mt19937 rng(trial + 10);
    std::shuffle(S.begin(), S.end(), rng);
  }
}

TEST(Rls, ClosedFormLooEqualsRefits) {
  const Eigen::MatrixXd X = take(40, 4);
  const std::vector<int> L = {1, 6, 13, 19, 25, 33, 38};
  const Eigen::MatrixXd Y = targets(X, L);
  const Eigen::MatrixXd M = dense_M(X, retarget::Regularizer::kLaplacian, 5);
  const Eigen::MatrixXd G = X.transpose() * M * X;
  Eigen::MatrixXd XL(L.size(), 4);
  for (size_t i = 0; i < L.size(); ++i) XL.row(i) = X.row(L[i]);
  const retarget::RlsSolution full = retarget::solve_rls(XL, Y, G, 0.01, 0.3, true);
  for (size_t out = 0; out < L.size(); ++out) {
    Eigen::MatrixXd XLo(L.size() - 1, 4), Yo(L.size() - 1, 2);
    for (size_t i = 0, r = 0; i < L.size(); ++i) {
      if (i == out) continue;
      XLo.row(r) = XL.row(i);
      Yo.row(r++) = Y.row(i);
    }
    const retarget::RlsSolution s = retarget::solve_rls(XLo, Yo, G, 0.01, 0.3);
    const Eigen::RowVectorXd e = Y.row(out) - (XL.row(out) * s.w + s.b);
    EXPECT_LT((e - full.loo_residual.row(out)).cwiseAbs().maxCoeff(), 1e-10) << out;
  }
}

TEST(Model, ApplyIsRowWiseAndNeedsNoRefit) {
  const Eigen::MatrixXd X = take(80, 5);
  const Eigen::MatrixXd Y = targets(X, kLabels);
  retarget::MethodOptions o;  // rls-lle-rbf
  o.landmarks = 30;
  const retarget::Model model = retarget::fit(X, kLabels, Y, o);
  EXPECT_EQ(model.landmarks.rows(), 30);
  EXPECT_GT(model.options.gamma, 0.0);
  const Eigen::MatrixXd F = model.apply(X);
  const Eigen::MatrixXd part = model.apply(X.middleRows(17, 9));
  EXPECT_TRUE(part == F.middleRows(17, 9));
  // Deterministic: a second fit is identical.
  EXPECT_TRUE(retarget::fit(X, kLabels, Y, o).apply(X) == F);
  EXPECT_THROW(model.apply(Eigen::MatrixXd::Zero(3, 5)), retarget::InputError);
}

TEST(Model, InvalidFramesAreLeftOutOfTheFitAndFilledFromTheNearestValidOne) {
  const Eigen::MatrixXd X = take(70, 6);
  std::vector<uint8_t> valid(70, 1);
  for (int i : {0, 5, 6, 7, 69}) valid[i] = 0;
  Eigen::MatrixXd Xbad = X;
  for (int i = 0; i < 70; ++i)
    if (!valid[i]) Xbad.row(i).setZero();
  std::vector<int> keep;
  for (int i = 0; i < 70; ++i)
    if (valid[i]) keep.push_back(i);
  Eigen::MatrixXd Xv(keep.size(), 4);
  for (size_t i = 0; i < keep.size(); ++i) Xv.row(i) = X.row(keep[i]);
  const std::vector<int> L = {3, 12, 30, 50, 61};
  std::vector<int> Lv;
  for (int r : L)
    Lv.push_back(static_cast<int>(std::find(keep.begin(), keep.end(), r) - keep.begin()));
  const Eigen::MatrixXd Y = targets(X, L);
  retarget::MethodOptions o;
  o.regularizer = retarget::Regularizer::kLaplacian;
  const retarget::Model a = retarget::fit(Xbad, L, Y, o, valid);
  const retarget::Model b = retarget::fit(Xv, Lv, Y, o);
  EXPECT_EQ(a.fit_frames, 65);
  EXPECT_TRUE(a.weights == b.weights);
  Eigen::MatrixXd F = a.apply(Xbad);
  retarget::fill_invalid_rows(F, valid);
  EXPECT_TRUE(F.row(0) == F.row(1));
  EXPECT_TRUE(F.row(5) == F.row(4));
  EXPECT_TRUE(F.row(6) == F.row(4));  // tie between rows 4 and 8: the earlier
  EXPECT_TRUE(F.row(7) == F.row(8));
  EXPECT_TRUE(F.row(69) == F.row(68));
  // A label on an invalid frame is an error.
  EXPECT_THROW(retarget::fit(Xbad, {5, 12}, targets(X, {5, 12}), o, valid), retarget::InputError);
}

TEST(Model, BadLabelsAreInputErrors) {
  const Eigen::MatrixXd X = take(30, 7);
  retarget::MethodOptions o;
  EXPECT_THROW(retarget::fit(X, {4}, targets(X, {4}), o), retarget::InputError);
  EXPECT_THROW(retarget::fit(X, {4, 4}, targets(X, {4, 4}), o), retarget::InputError);
  EXPECT_THROW(retarget::fit(X, {4, 30}, targets(X, {4, 4}), o), retarget::InputError);
  Eigen::MatrixXd Y = targets(X, {1, 2});
  Y(1, 1) = std::nan("");
  EXPECT_THROW(retarget::fit(X, {1, 2}, Y, o), retarget::InputError);
  o.alpha = 0;
  EXPECT_THROW(retarget::fit(X, {1, 2}, targets(X, {1, 2}), o), retarget::InputError);
}

TEST(Select, LooPicksTheGridPointWithTheLeastLooError) {
  const Eigen::MatrixXd X = take(60, 8);
  const Eigen::MatrixXd Y = targets(X, kLabels);
  for (auto solver : {retarget::Solver::kRls, retarget::Solver::kSvr}) {
    retarget::MethodOptions o;
    o.solver = solver;
    o.landmarks = 60;
    const retarget::Selection s = retarget::select_loo(X, kLabels, Y, o);
    EXPECT_EQ(s.candidates, solver == retarget::Solver::kRls ? 5 * 5 * 4 : 5 * 4 * 9);
    EXPECT_TRUE(std::isfinite(s.loo_mse));
    // The chosen model is the fit with the chosen options.
    EXPECT_TRUE(retarget::fit(X, kLabels, Y, s.options).apply(X) == s.model.apply(X));
    if (solver == retarget::Solver::kRls) {
      // Recompute the closed-form LOO error independently (dense M, public pieces) at the chosen
      // point and at the defaults: the chosen one is it, and no worse than the defaults.
      auto loo = [&](const retarget::MethodOptions& p) {
        retarget::KernelParams kp;
        kp.gamma = p.gamma > 0 ? p.gamma : retarget::scale_gamma(X);
        std::vector<int> all(60);
        std::iota(all.begin(), all.end(), 0);
        const retarget::FeatureMap map = retarget::nystroem_feature_map(X, all, kp);
        const Eigen::MatrixXd Phi = map.features(X);
        Eigen::MatrixXd PhiL(kLabels.size(), Phi.cols());
        for (size_t i = 0; i < kLabels.size(); ++i) PhiL.row(i) = Phi.row(kLabels[i]);
        const Eigen::MatrixXd G = Phi.transpose() * dense_M(X, p.regularizer, 10) * Phi;
        const auto r = retarget::solve_rls(PhiL, Y, G, p.alpha, p.beta * 8 / 60.0, true);
        return r.loo_residual.squaredNorm() / r.loo_residual.size();
      };
      EXPECT_NEAR(loo(s.options), s.loo_mse, 1e-8 * s.loo_mse);
      EXPECT_LE(s.loo_mse, loo(o) * (1 + 1e-9));
    }
  }
}

// Determinism: the same fit, to the bit, whatever the number of threads. N = 5000 puts every
// parallel piece (kNN queries, graph Gram row blocks, kernel rows, Cholesky inverse and
// congruence column blocks, apply) over several chunks.
TEST(Model, SameNumbersWhateverTheThreadCount) {
  const Eigen::MatrixXd X = take(5000, 17);
  const std::vector<int> labels = {10, 400, 900, 1500, 2100, 2600, 3300, 3900, 4400, 4950};
  const Eigen::MatrixXd Y = targets(X, labels);
  for (const char* name :
       {"rls-lle-rbf", "rls-laplacian-poly", "svr-laplacian-rbf", "rls-lle-linear"}) {
    retarget::MethodOptions o = retarget::parse_method(name);
    o.landmarks = 300;
    std::vector<Eigen::MatrixXd> F;
    for (int threads : {1, 2, 3, 7}) {
      rigmap::set_worker_threads(threads);
      F.push_back(retarget::fit(X, labels, Y, o).apply(X));
    }
    rigmap::set_worker_threads(0);
    for (size_t i = 1; i < F.size(); ++i) {
      EXPECT_TRUE(F[i] == F[0]) << name << ": run " << i << " differs by "
                                << (F[i] - F[0]).cwiseAbs().maxCoeff();
    }
  }
}
