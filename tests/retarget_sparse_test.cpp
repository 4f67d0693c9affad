// The sparse linear fits (retarget/sparse.h): the elastic net path against scikit-learn's Lasso
// and ElasticNet (tests/reference/sparse_reference.py; skips loudly without python3-sklearn),
// leave-one-out residuals against brute-force refits, and the penalty choice.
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

#include "retarget/sparse.h"
#include "sequence/error.h"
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

struct Problem {
  std::string name;
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  retarget::ElasticNetOptions options;
  std::vector<double> lambdas;
};

// Rows of correlated channels in [0, 1] like tracker curves (pairs that move together), a target
// that follows two or three of them, a little noise.
Problem make_problem(const std::string& name, int l, int D, double l1_ratio, bool positive,
                     uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.02);
  Problem p;
  p.name = name;
  p.X.resize(l, D);
  for (int i = 0; i < l; ++i) {
    for (int k = 0; k < D; ++k) {
      p.X(i, k) = k % 3 == 1 ? std::clamp(p.X(i, k - 1) + 0.3 * (u(rng) - 0.5), 0.0, 1.0) : u(rng);
    }
  }
  p.y.resize(l);
  for (int i = 0; i < l; ++i) {
    p.y(i) =
        0.9 * p.X(i, 0) + 0.3 * p.X(i, 2) - (positive ? 0.0 : 0.4 * p.X(i, D - 1)) + 0.05 + g(rng);
  }
  p.options.l1_ratio = l1_ratio;
  p.options.nonnegative = positive;
  p.options.tol = 1e-13;
  p.options.max_sweeps = 10000000;
  p.lambdas = retarget::elastic_net_penalties(p.X, p.y, p.options, 6, 1e-2);
  return p;
}

std::vector<Problem> problems() {
  return {make_problem("lasso_tall", 30, 8, 1.0, false, 11),
          make_problem("lasso_wide", 10, 24, 1.0, false, 12),
          make_problem("enet_wide", 12, 20, 0.5, false, 13),
          make_problem("enet_positive", 15, 10, 0.7, true, 14),
          make_problem("lasso_positive_wide", 8, 16, 1.0, true, 15)};
}

struct Reference {
  fs::path out;
  std::vector<Problem> problems;
  bool ready = false;
  std::string skip;
};

const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    r.problems = problems();
    const std::string py = python_with("numpy, sklearn");
    if (py.empty()) {
      r.skip = "python3 with NumPy and scikit-learn not found (tried /usr/bin/python3 and " +
               std::string(RIGMAP_PYTHON) + "): install python3-sklearn";
      return r;
    }
    const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "sparse_reference" /
                         ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir / "in");
    fs::create_directories(dir / "out");
    std::ofstream list(dir / "in" / "problems.txt");
    for (const Problem& p : r.problems) {
      list << p.name << " " << std::setprecision(17) << p.options.l1_ratio << " "
           << (p.options.nonnegative ? 1 : 0) << "\n";
      save(dir / "in" / (p.name + "_X.txt"), p.X);
      save(dir / "in" / (p.name + "_y.txt"), p.y);
      save(
          dir / "in" / (p.name + "_lambdas.txt"),
          Eigen::Map<const Eigen::VectorXd>(p.lambdas.data(), static_cast<long>(p.lambdas.size())));
    }
    list.close();
    const std::string cmd = py + " " + RIGMAP_TESTS_DIR + "/reference/sparse_reference.py " +
                            (dir / "in").string() + " " + (dir / "out").string();
    if (std::system(cmd.c_str()) != 0) {
      r.skip = "FAILED to run: " + cmd;
      return r;
    }
    r.out = dir / "out";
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

}  // namespace

TEST(SparseReference, PathMatchesScikitLearn) {
  REQUIRE_REFERENCE();
  for (const Problem& p : ref.problems) {
    SCOPED_TRACE(p.name);
    const retarget::ElasticNetProblem en(p.X);
    const retarget::ElasticNetPath path = en.path(p.y, p.lambdas, p.options);
    const Eigen::MatrixXd W = load(ref.out / (p.name + "_W.txt"));  // K x D
    const Eigen::MatrixXd b = load(ref.out / (p.name + "_b.txt"));  // K x 1
    const Eigen::MatrixXd F = load(ref.out / (p.name + "_F.txt"));  // K x l
    ASSERT_EQ(W.rows(), static_cast<long>(p.lambdas.size()));
    ASSERT_EQ(W.cols(), p.X.cols());
    int nonzero = 0, zero = 0;
    for (long k = 0; k < W.rows(); ++k) {
      for (long d = 0; d < W.cols(); ++d) {
        EXPECT_NEAR(path.w(d, k), W(k, d), 1e-7) << "lambda " << p.lambdas[k] << " coef " << d;
        // The same support: a coefficient scikit-learn leaves at 0 is 0 here too.
        if (W(k, d) == 0.0) {
          EXPECT_EQ(path.w(d, k), 0.0) << "lambda " << p.lambdas[k] << " coef " << d;
          ++zero;
        } else {
          ++nonzero;
        }
        if (p.options.nonnegative) {
          EXPECT_GE(path.w(d, k), 0.0);
        }
      }
      EXPECT_NEAR(path.b(k), b(k, 0), 1e-7);
      const Eigen::VectorXd f =
          p.X * path.w.col(k) + Eigen::VectorXd::Constant(p.X.rows(), path.b(k));
      EXPECT_LT((f - F.row(k).transpose()).cwiseAbs().maxCoeff(), 1e-8);
    }
    // The path is sparse at its large penalties and not empty at its small ones.
    EXPECT_GT(zero, 0);
    EXPECT_GT(nonzero, 0);
    EXPECT_EQ(path.w.col(0).cwiseAbs().maxCoeff(), 0.0) << "lambda_max gives w = 0";
  }
}

TEST(SparseReference, LeaveOneOutMatchesScikitLearnRefits) {
  REQUIRE_REFERENCE();
  for (const Problem& p : ref.problems) {
    SCOPED_TRACE(p.name);
    const retarget::ElasticNetProblem en(p.X);
    const Eigen::MatrixXd loo = en.loo_residuals(p.y, p.lambdas, p.options);
    const Eigen::MatrixXd R = load(ref.out / (p.name + "_loo.txt"));
    ASSERT_EQ(R.rows(), loo.rows());
    ASSERT_EQ(R.cols(), loo.cols());
    EXPECT_LT((loo - R).cwiseAbs().maxCoeff(), 1e-7);
  }
}

namespace {

// The leave-one-out residuals of p's path against refits on the other rows from scratch.
void expect_loo_equals_brute_force(const Problem& p) {
  const retarget::ElasticNetProblem en(p.X);
  const Eigen::MatrixXd loo = en.loo_residuals(p.y, p.lambdas, p.options);
  const long l = p.X.rows();
  for (long i = 0; i < l; ++i) {
    Eigen::MatrixXd Xi(l - 1, p.X.cols());
    Eigen::VectorXd yi(l - 1);
    for (long r = 0, o = 0; r < l; ++r) {
      if (r == i) continue;
      Xi.row(o) = p.X.row(r);
      yi(o++) = p.y(r);
    }
    const retarget::ElasticNetPath path =
        retarget::ElasticNetProblem(Xi).path(yi, p.lambdas, p.options);
    for (long k = 0; k < static_cast<long>(p.lambdas.size()); ++k) {
      const double brute = p.y(i) - (p.X.row(i).dot(path.w.col(k)) + path.b(k));
      // The same computation on the same rows in the same order: the same bits.
      EXPECT_EQ(loo(i, k), brute) << "row " << i << " lambda " << k;
    }
  }
}

}  // namespace

TEST(Sparse, LeaveOneOutEqualsBruteForceRefits) {
  for (const Problem& p : problems()) {
    SCOPED_TRACE(p.name);
    expect_loo_equals_brute_force(p);
  }
}

TEST(Sparse, LassoRecoversTheChannelsATargetFollows) {
  // 40 rows, 12 channels; y = 0.8 x0 + 0.3 x5 + 0.1 exactly. At a small penalty the lasso keeps
  // those two and (nearly) nothing else; the bias is unpenalized.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd X(40, 12);
  for (long i = 0; i < X.rows(); ++i)
    for (long k = 0; k < X.cols(); ++k) X(i, k) = u(rng);
  const Eigen::VectorXd y = 0.8 * X.col(0) + 0.3 * X.col(5) + Eigen::VectorXd::Constant(40, 0.1);
  const retarget::ElasticNetPath p =
      retarget::ElasticNetProblem(X).path(y, {1e-5}, retarget::ElasticNetOptions{});
  EXPECT_NEAR(p.w(0, 0), 0.8, 1e-3);
  EXPECT_NEAR(p.w(5, 0), 0.3, 1e-3);
  EXPECT_NEAR(p.b(0), 0.1, 1e-3);
  for (long k = 0; k < 12; ++k) {
    if (k != 0 && k != 5) {
      EXPECT_LT(std::abs(p.w(k, 0)), 1e-4) << k;
    }
  }
}

TEST(Sparse, PenaltiesStartWhereEverythingIsZero) {
  const Problem p = make_problem("grid", 12, 9, 1.0, false, 7);
  const std::vector<double> lambdas = retarget::elastic_net_penalties(p.X, p.y, p.options, 5, 1e-2);
  ASSERT_EQ(lambdas.size(), 5u);
  EXPECT_NEAR(lambdas.back() / lambdas.front(), 1e-2, 1e-12);
  for (size_t k = 1; k < lambdas.size(); ++k) EXPECT_LT(lambdas[k], lambdas[k - 1]);
  const retarget::ElasticNetProblem en(p.X);
  // At lambda_max nothing enters; just below it one coefficient does.
  const retarget::ElasticNetPath path =
      en.path(p.y, {lambdas[0], lambdas[0] * 0.999, lambdas[0] * 0.9}, p.options);
  EXPECT_EQ(path.w.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(path.b(0), p.y.mean(), 1e-15);
  EXPECT_GT(path.w.col(1).cwiseAbs().maxCoeff(), 0.0);
  // A constant target: every penalty gives w = 0 and b = the constant.
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(12, 0.25);
  const std::vector<double> flat = retarget::elastic_net_penalties(p.X, c, p.options, 3);
  const retarget::ElasticNetPath pc = en.path(c, flat, p.options);
  EXPECT_EQ(pc.w.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(pc.b(2), 0.25);
}

TEST(Sparse, OneStandardErrorRulePicksTheLargestPenaltyWithinReach) {
  // Residuals of 4 rows at 3 penalties (descending): the least mean is column 2; column 1 is
  // within one standard error of it, column 0 is not.
  Eigen::MatrixXd loo(4, 3);
  loo << 1.0, 0.29, 0.1,  //
      1.0, 0.29, 0.4,     //
      1.0, 0.29, 0.1,     //
      1.0, 0.29, 0.2;
  const std::vector<double> lambdas = {1.0, 0.1, 0.01};
  EXPECT_EQ(retarget::choose_penalty(loo, lambdas, 0.0), 2);
  EXPECT_EQ(retarget::choose_penalty(loo, lambdas, 1.0), 1);
  EXPECT_EQ(retarget::choose_penalty(loo, lambdas, 100.0), 0);
}

TEST(Sparse, BadInputIsAnError) {
  const Eigen::MatrixXd two = Eigen::MatrixXd::Ones(2, 3);
  EXPECT_THROW(retarget::ElasticNetProblem{two}, retarget::InputError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(4, 3);
  nan(1, 1) = std::nan("");
  EXPECT_THROW(retarget::ElasticNetProblem{nan}, retarget::InputError);
  const retarget::ElasticNetProblem en(Eigen::MatrixXd::Random(5, 3));
  retarget::ElasticNetOptions bad;
  bad.l1_ratio = 0;
  EXPECT_THROW(en.path(Eigen::VectorXd::Zero(5), {0.1}, bad), retarget::InputError);
  EXPECT_THROW(en.path(Eigen::VectorXd::Zero(4), {0.1}, {}), retarget::InputError);
  EXPECT_THROW(en.path(Eigen::VectorXd::Zero(5), {-1.0}, {}), retarget::InputError);
}

namespace {

// A problem with groups: columns 0-3, 4-6 and 7-11 in three groups, 12 and 13 alone; the target
// follows columns 0, 1 and 8.
Problem group_problem(const std::string& name, int l, double l1_ratio, bool positive,
                      uint32_t seed) {
  Problem p = make_problem(name, l, 14, 1.0, positive, seed);
  for (int i = 0; i < l; ++i) p.y(i) += 0.5 * p.X(i, 1) + 0.4 * p.X(i, 8);
  p.options.groups = {0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2, 2, -1, -1};
  p.options.l1_ratio = l1_ratio;
  p.lambdas = retarget::elastic_net_penalties(p.X, p.y, p.options, 6, 1e-2);
  return p;
}

std::vector<Problem> group_problems() {
  return {group_problem("group_lasso_tall", 30, 0.0, false, 21),
          group_problem("group_lasso_wide", 10, 0.0, false, 22),
          group_problem("sparse_group_wide", 12, 0.5, false, 23),
          group_problem("group_lasso_positive", 15, 0.0, true, 24),
          group_problem("sparse_group_positive_wide", 8, 0.3, true, 25)};
}

}  // namespace

TEST(SparseGroup, PathSatisfiesTheOptimalityConditions) {
  // KKT of 1/2 w'Gw - c'w + lambda (r |w|_1 + (1 - r) sum_g sqrt(p_g) |w_g|), q = c - G w:
  //   a group at 0:   |S_{lambda r}(q_g)| <= lambda (1 - r) sqrt(p_g)  (S: soft threshold; with
  //                   non-negativity its positive part)
  //   a group not 0:  q_k = lambda r sign(w_k) + lambda (1 - r) sqrt(p_g) w_k / |w_g| where
  //                   w_k != 0, and |q_k| <= lambda r (q_k <= lambda r with non-negativity) where
  //                   w_k = 0.
  for (const Problem& p : group_problems()) {
    SCOPED_TRACE(p.name);
    const long l = p.X.rows();
    const Eigen::RowVectorXd mean = p.X.colwise().mean();
    const Eigen::MatrixXd Xc = p.X.rowwise() - mean;
    const Eigen::MatrixXd G = Xc.transpose() * Xc / static_cast<double>(l);
    const Eigen::VectorXd c = Xc.transpose() * (p.y.array() - p.y.mean()).matrix() / l;
    const retarget::ElasticNetPath path =
        retarget::ElasticNetProblem(p.X).path(p.y, p.lambdas, p.options);
    const double r = p.options.l1_ratio, tol = 1e-8;
    const std::vector<std::vector<long>> groups = {
        {0, 1, 2, 3}, {4, 5, 6}, {7, 8, 9, 10, 11}, {12}, {13}};
    int active_groups = 0, zero_groups = 0;
    for (size_t k = 0; k < p.lambdas.size(); ++k) {
      const double lambda = p.lambdas[k];
      const Eigen::VectorXd w = path.w.col(static_cast<long>(k));
      const Eigen::VectorXd q = c - G * w;
      EXPECT_NEAR(path.b(static_cast<long>(k)), p.y.mean() - mean.dot(w), 1e-12);
      for (const std::vector<long>& g : groups) {
        const double root_p = std::sqrt(static_cast<double>(g.size()));
        double wn = 0, sn = 0;
        for (long i : g) {
          wn += w(i) * w(i);
          const double v = p.options.nonnegative ? std::max(0.0, q(i) - lambda * r)
                                                 : std::max(0.0, std::abs(q(i)) - lambda * r);
          sn += v * v;
        }
        wn = std::sqrt(wn);
        sn = std::sqrt(sn);
        if (wn == 0) {
          ++zero_groups;
          EXPECT_LE(sn, lambda * (1 - r) * root_p + tol) << "lambda " << lambda;
          continue;
        }
        ++active_groups;
        for (long i : g) {
          if (p.options.nonnegative) {
            EXPECT_GE(w(i), 0.0);
          }
          if (w(i) != 0) {
            const double s = w(i) > 0 ? 1.0 : -1.0;
            EXPECT_NEAR(q(i), lambda * r * s + lambda * (1 - r) * root_p * w(i) / wn, tol)
                << "lambda " << lambda << " coef " << i;
          } else if (p.options.nonnegative) {
            EXPECT_LE(q(i), lambda * r + tol) << "lambda " << lambda << " coef " << i;
          } else {
            EXPECT_LE(std::abs(q(i)), lambda * r + tol) << "lambda " << lambda << " coef " << i;
          }
        }
      }
    }
    // The path runs from nothing to several groups.
    EXPECT_EQ(path.w.col(0).cwiseAbs().maxCoeff(), 0.0) << "lambda_max gives w = 0";
    EXPECT_GT(active_groups, 0);
    EXPECT_GT(zero_groups, 0);
    // Just below lambda_max something enters.
    const retarget::ElasticNetPath below =
        retarget::ElasticNetProblem(p.X).path(p.y, {p.lambdas[0] * 0.99}, p.options);
    EXPECT_GT(below.w.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SparseGroup, GroupsOfOneAreTheLasso) {
  // Every column alone: the penalty is lambda (r + 1 - r) |w|_1 whatever r, the lasso's.
  Problem lasso = make_problem("singletons", 12, 10, 1.0, false, 31);
  Problem grouped = lasso;
  grouped.options.groups.assign(10, -1);
  grouped.options.l1_ratio = 0.4;
  const std::vector<double> lg =
      retarget::elastic_net_penalties(grouped.X, grouped.y, grouped.options, 6, 1e-2);
  ASSERT_EQ(lg.size(), lasso.lambdas.size());
  for (size_t k = 0; k < lg.size(); ++k) EXPECT_NEAR(lg[k], lasso.lambdas[k], 1e-15 * lg[0]);
  const retarget::ElasticNetProblem en(lasso.X);
  const retarget::ElasticNetPath a = en.path(lasso.y, lasso.lambdas, lasso.options);
  const retarget::ElasticNetPath b = en.path(grouped.y, lasso.lambdas, grouped.options);
  EXPECT_LT((a.w - b.w).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.b - b.b).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SparseGroup, LeaveOneOutEqualsBruteForceRefits) {
  for (const Problem& p : group_problems()) {
    SCOPED_TRACE(p.name);
    expect_loo_equals_brute_force(p);
  }
}

TEST(SparseGroup, BadGroupsAreAnError) {
  const retarget::ElasticNetProblem en(Eigen::MatrixXd::Random(5, 3));
  retarget::ElasticNetOptions o;
  o.groups = {0, 0};  // 3 columns
  EXPECT_THROW(en.path(Eigen::VectorXd::Zero(5), {0.1}, o), retarget::InputError);
  o.groups = {0, 0, 1};
  o.l1_ratio = 0;  // allowed with groups
  EXPECT_NO_THROW(en.path(Eigen::VectorXd::Zero(5), {0.1}, o));
  o.l1_ratio = -0.1;
  EXPECT_THROW(en.path(Eigen::VectorXd::Zero(5), {0.1}, o), retarget::InputError);
}
