// Agreement with an independent NumPy / scikit-learn reference (tests/reference/
// retarget_reference.py) for every one of the 18 methods, to the tolerances of
// retarget/README.md. Skips loudly when python3, NumPy or scikit-learn is missing.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "retarget/graph.h"
#include "retarget/knn.h"
#include "retarget/model.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

void save(const fs::path& path, const Eigen::MatrixXd& M) {
  std::ofstream out(path);
  out << std::setprecision(17);
  for (long i = 0; i < M.rows(); ++i) {
    for (long j = 0; j < M.cols(); ++j) out << (j ? " " : "") << M(i, j);
    out << "\n";
  }
}

Eigen::MatrixXd load(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::vector<double> r;
    double v;
    while (s >> v) r.push_back(v);
    if (!r.empty()) rows.push_back(r);
  }
  Eigen::MatrixXd M(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) M(i, j) = rows[i][j];
  return M;
}

struct Reference {
  fs::path dir;
  Eigen::MatrixXd X, Y;
  std::vector<int> labels;
  retarget::MethodOptions base;
  bool ready = false;
  std::string skip;
};

constexpr int kN = 60;
constexpr int kSmallLandmarks = 20;

const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    const std::string py = python_with("numpy, sklearn");
    if (py.empty()) {
      r.skip = "python3 with NumPy and scikit-learn not found (tried /usr/bin/python3 and " +
               std::string(RIGMAP_PYTHON) + "): install python3-sklearn";
      return r;
    }
    // A folder per test: ctest runs each test in its own process, at the same time as others.
    r.dir = fs::path(RIGMAP_TEST_OUTPUT) / "retarget_reference" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(r.dir / "in");
    fs::create_directories(r.dir / "out");
    // A smooth 2-D performance embedded in 5 channels, with noise and a held pose.
    std::mt19937 rng(20261213);
    std::normal_distribution<double> g(0.0, 0.03);
    r.X.resize(kN, 5);
    for (int i = 0; i < kN; ++i) {
      const double t = 2 * M_PI * i / kN, u = std::sin(3 * t);
      r.X.row(i) << 0.5 + 0.4 * std::sin(t) + g(rng), 0.5 + 0.3 * std::cos(t) * u + g(rng),
          0.2 + 0.2 * u * u + g(rng), 0.6 * std::sin(t + u) + g(rng), 0.1 * t + g(rng);
    }
    r.X.row(31) = r.X.row(30);
    r.labels = {2, 9, 16, 24, 30, 38, 45, 53};
    r.Y.resize(r.labels.size(), 3);
    for (size_t i = 0; i < r.labels.size(); ++i) {
      const auto x = r.X.row(r.labels[i]);
      r.Y.row(i) << std::tanh(2 * x(0) - x(1)), x(2) * x(3) + 0.2, std::exp(-x(4)) * x(0);
    }
    r.base.alpha = 1e-2;
    r.base.beta = 0.5;
    r.base.neighbors = 6;
    r.base.C = 1.0;
    r.base.epsilon = 0.01;
    r.base.tol = 1e-6;
    r.base.degree = 3;
    r.base.coef0 = 1.0;
    r.base.landmarks = kN;
    save(r.dir / "in" / "X.txt", r.X);
    save(r.dir / "in" / "Y.txt", r.Y);
    {
      std::ofstream l(r.dir / "in" / "labelled.txt");
      for (int i : r.labels) l << i << "\n";
      std::ofstream p(r.dir / "in" / "params.txt");
      p << std::setprecision(17) << "alpha " << r.base.alpha << "\nbeta " << r.base.beta
        << "\nneighbors " << r.base.neighbors << "\nC " << r.base.C << "\nepsilon "
        << r.base.epsilon << "\ntol " << r.base.tol << "\ndegree " << r.base.degree << "\ncoef0 "
        << r.base.coef0 << "\nlandmarks_small " << kSmallLandmarks << "\n";
    }
    const std::string cmd = py + " " + RIGMAP_TESTS_DIR + "/reference/retarget_reference.py " +
                            (r.dir / "in").string() + " " + (r.dir / "out").string();
    if (std::system(cmd.c_str()) != 0) {
      r.skip = "FAILED to run: " + cmd;  // reported as a failure below, not a skip
      return r;
    }
    r.ready = true;
    return r;
  }();
  return ref;
}

#define REQUIRE_REFERENCE()                                             \
  const Reference& ref = reference();                                   \
  if (!ref.ready) {                                                     \
    if (ref.skip.rfind("FAILED", 0) == 0) FAIL() << ref.skip;           \
    GTEST_SKIP() << "SKIPPED (no independent reference): " << ref.skip; \
  }

double max_abs(const Eigen::MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(Reference, GraphWeightsMatchNumPy) {
  REQUIRE_REFERENCE();
  const auto nb = retarget::nearest_neighbours(ref.X, ref.base.neighbors);
  const Eigen::MatrixXd Wl = retarget::heat_weights(nb);
  const Eigen::MatrixXd Wlle = retarget::lle_weights(ref.X, nb);
  const Eigen::MatrixXd Rl = load(ref.dir / "out" / "W_laplacian.txt");
  const Eigen::MatrixXd Rlle = load(ref.dir / "out" / "W_lle.txt");
  ASSERT_EQ(Rl.rows(), kN);
  ASSERT_EQ(Rlle.rows(), kN);
  std::printf("graph W max |C++ - NumPy|: laplacian %.3g, lle %.3g\n", max_abs(Wl - Rl),
              max_abs(Wlle - Rlle));
  EXPECT_LE(max_abs(Wl - Rl), 1e-12);
  EXPECT_LE(max_abs(Wlle - Rlle), 1e-12);
}

TEST(Reference, EveryMethodMatches) {
  REQUIRE_REFERENCE();
  for (const std::string& name : retarget::method_names()) {
    const retarget::MethodOptions o = retarget::parse_method(name, ref.base);
    const retarget::Model model = retarget::fit(ref.X, ref.labels, ref.Y, o);
    const Eigen::MatrixXd F = model.apply(ref.X);
    const Eigen::MatrixXd R = load(ref.dir / "out" / ("F_" + name + ".txt"));
    ASSERT_EQ(R.rows(), kN) << name;
    ASSERT_EQ(R.cols(), 3) << name;
    const double err = max_abs(F - R);
    if (o.solver == retarget::Solver::kRls) {
      std::printf("%-22s max|F-F_ref| %.3g relative %.3g\n", name.c_str(), err, err / max_abs(R));
      EXPECT_LE(err, 1e-8 * max_abs(R)) << name;
      if (o.kernel == retarget::KernelType::kRbf) {
        const Eigen::MatrixXd U = load(ref.dir / "out" / ("F_" + name + "_untruncated.txt"));
        const double eu = max_abs(F - U);
        std::printf("%-22s vs untruncated K: relative %.3g\n", name.c_str(), eu / max_abs(U));
        EXPECT_LE(eu, 1e-6 * max_abs(U)) << name;
      }
    } else {
      std::printf("%-22s max|F-F_sklearn| %.3g (converged %d)\n", name.c_str(), err,
                  model.svr_converged);
      EXPECT_LE(err, 1e-4) << name;
      EXPECT_TRUE(model.svr_converged) << name;
    }
  }
}

TEST(Reference, NystroemOnFarthestPointLandmarks) {
  REQUIRE_REFERENCE();
  retarget::MethodOptions o = retarget::parse_method("rls-none-rbf", ref.base);
  o.landmarks = kSmallLandmarks;
  const retarget::Model model = retarget::fit(ref.X, ref.labels, ref.Y, o);
  const Eigen::MatrixXd S =
      load(ref.dir / "out" / ("landmarks_m" + std::to_string(kSmallLandmarks) + ".txt"));
  ASSERT_EQ(S.rows(), kSmallLandmarks);
  for (int s = 0; s < kSmallLandmarks; ++s) {
    EXPECT_TRUE(model.landmarks.row(s) == ref.X.row(static_cast<int>(S(s, 0)))) << "landmark " << s;
  }
  const Eigen::MatrixXd R =
      load(ref.dir / "out" / ("F_rls-none-rbf-m" + std::to_string(kSmallLandmarks) + ".txt"));
  const Eigen::MatrixXd F = model.apply(ref.X);
  EXPECT_LE(max_abs(F - R), 1e-8 * max_abs(R));
}
