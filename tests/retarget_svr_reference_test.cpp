// fit_svr against scikit-learn's SVR(kernel="precomputed") (libsvm) on the same kernel matrices:
// the contract's tolerance, 1e-4 absolute on the predictions, with tol = 1e-6.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "retarget/svr.h"
#include "test_files.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Case {
  std::string name;
  Eigen::MatrixXd K;       // l x l
  Eigen::MatrixXd K_test;  // m x l: kernel between new points and the training points
  Eigen::VectorXd y;
  double C;
  double epsilon;
  bool unique_coef;  // K positive definite: the dual coefficients are unique too
};

Eigen::MatrixXd rbf(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double gamma) {
  Eigen::MatrixXd K(A.rows(), B.rows());
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < B.rows(); ++j)
      K(i, j) = std::exp(-gamma * (A.row(i) - B.row(j)).squaredNorm());
  return K;
}

std::vector<Case> make_cases() {
  std::vector<Case> cases;
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> u(0, 1);
  auto random_matrix = [&](int rows, int cols) {
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = u(rng);
    return M;
  };
  auto target = [&](const Eigen::MatrixXd& X) {
    Eigen::VectorXd y(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      y[i] = 0.5 + 0.4 * std::sin(4 * X(i, 0)) * X(i, 1) + 0.05 * (u(rng) - 0.5);
    return y;
  };
  const std::vector<std::pair<double, double>> params = {
      {1.0, 0.01}, {10.0, 0.1}, {0.1, 0.01}, {100.0, 0.001}, {1.0, 0.0}};
  for (int l : {8, 20, 60}) {
    const Eigen::MatrixXd X = random_matrix(l, 5);
    const Eigen::MatrixXd Xt = random_matrix(7, 5);
    const Eigen::VectorXd y = target(X);
    for (double gamma : {0.5, 4.0}) {
      for (const auto& [C, eps] : params) {
        Case c;
        c.name = "rbf l " + std::to_string(l) + " gamma " + std::to_string(gamma) + " C " +
                 std::to_string(C) + " eps " + std::to_string(eps);
        c.K = rbf(X, X, gamma);
        c.K_test = rbf(Xt, X, gamma);
        c.y = y;
        c.C = C;
        c.epsilon = eps;
        c.unique_coef = true;
        cases.push_back(c);
      }
    }
  }
  // Positive semi-definite and singular: a linear kernel of rank 3 over 20 samples, with a
  // duplicated sample. Predictions are unique (the primal w is), the dual coefficients are not.
  {
    Eigen::MatrixXd X = random_matrix(20, 3);
    X.row(5) = X.row(2);
    const Eigen::MatrixXd Xt = random_matrix(7, 3);
    const Eigen::VectorXd y = target(X);
    for (const auto& [C, eps] : params) {
      Case c;
      c.name = "linear rank 3 C " + std::to_string(C) + " eps " + std::to_string(eps);
      c.K = X * X.transpose();
      c.K_test = Xt * X.transpose();
      c.y = y;
      c.C = C;
      c.epsilon = eps;
      c.unique_coef = false;
      cases.push_back(c);
    }
  }
  return cases;
}

json to_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

TEST(SvrReference, MatchesScikitLearn) {
  const std::string py = python_with("numpy, sklearn.svm");
  if (py.empty()) {
    GTEST_SKIP() << "no python3 that imports numpy and sklearn.svm (Debian: python3-sklearn; "
                    "looked for /usr/bin/python3 and RIGMAP_PYTHON); the reference would have "
                    "been scikit-learn's SVR(kernel=\"precomputed\")";
  }
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "svr_reference";
  fs::create_directories(dir);
  const std::vector<Case> cases = make_cases();
  json spec;
  spec["cases"] = json::array();
  for (const Case& c : cases) {
    json jc;
    jc["K"] = to_json(c.K);
    jc["K_test"] = to_json(c.K_test);
    jc["y"] = std::vector<double>(c.y.data(), c.y.data() + c.y.size());
    jc["C"] = c.C;
    jc["epsilon"] = c.epsilon;
    jc["tol"] = 1e-6;
    spec["cases"].push_back(jc);
  }
  const fs::path in = dir / "in.json";
  const fs::path out = dir / "out.json";
  fs::remove(out);
  std::ofstream(in) << spec.dump();
  const std::string script = std::string(RIGMAP_TESTS_DIR) + "/reference/svr_reference.py";
  const std::string cmd = py + " '" + script + "' '" + in.string() + "' '" + out.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  json ref;
  std::ifstream(out) >> ref;
  ASSERT_EQ(ref["cases"].size(), cases.size());
  std::cout << "reference: scikit-learn " << ref["sklearn"].get<std::string>() << ", "
            << cases.size() << " problems\n";

  double worst_pred = 0;
  double worst_coef = 0;
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    SCOPED_TRACE(c.name);
    retarget::SvrOptions o;
    o.C = c.C;
    o.epsilon = c.epsilon;
    o.tol = 1e-6;
    const retarget::SvrSolution s = retarget::fit_svr(c.K, c.y, o);
    ASSERT_TRUE(s.converged);
    const json& r = ref["cases"][k];
    const std::vector<double> coef = r["coef"].get<std::vector<double>>();
    const std::vector<double> train = r["train"].get<std::vector<double>>();
    const std::vector<double> test = r["test"].get<std::vector<double>>();
    const Eigen::VectorXd f = (c.K * s.coef).array() + s.bias;
    const Eigen::VectorXd ft = (c.K_test * s.coef).array() + s.bias;
    for (Eigen::Index i = 0; i < f.size(); ++i) {
      EXPECT_NEAR(f[i], train[i], 1e-4) << "training sample " << i;
      worst_pred = std::max(worst_pred, std::abs(f[i] - train[i]));
    }
    for (Eigen::Index i = 0; i < ft.size(); ++i) {
      EXPECT_NEAR(ft[i], test[i], 1e-4) << "new point " << i;
      worst_pred = std::max(worst_pred, std::abs(ft[i] - test[i]));
    }
    if (c.unique_coef) {
      // Both solvers stop at a KKT gap of 1e-6, which bounds the error of f, but that of the
      // coefficients only through K's smallest eigenvalue: allow 1e-6 + 10 tol / lambda_min
      // (the largest seen is 1.4 tol / lambda_min, at l = 60, C = 100).
      const double lambda_min =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c.K).eigenvalues()[0];
      const double coef_tol = 1e-6 + 10 * o.tol / lambda_min;
      double d = 0;
      for (Eigen::Index i = 0; i < s.coef.size(); ++i) {
        EXPECT_NEAR(s.coef[i], coef[i], coef_tol) << "coef " << i;
        d = std::max(d, std::abs(s.coef[i] - coef[i]));
      }
      worst_coef = std::max(worst_coef, d);
    }
  }
  std::cout << "worst |f - f_ref| " << worst_pred << ", worst |coef - coef_ref| " << worst_coef
            << "\n";
}

}  // namespace
