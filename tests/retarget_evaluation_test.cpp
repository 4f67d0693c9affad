// The parameter protocol of `rigmap eval`: exact recovery of a linear truth, cross-talk on
// separated and coupled mappings, label selections, determinism, summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "retarget/evaluation.h"
#include "retarget/suggest.h"
#include "sequence/error.h"

namespace {

// N frames, D = 3 source channels: 0 = mouth, 1 = brow, 2 = other. The brow is piecewise
// constant (steps of 0.5 every 20 frames) while the mouth oscillates, so every frame pair over
// which the brow moves at all moves it by 0.5.
Eigen::MatrixXd source(int N) {
  Eigen::MatrixXd X(N, 3);
  for (int t = 0; t < N; ++t) {
    X(t, 0) = 0.5 + 0.5 * std::sin(0.37 * t);
    X(t, 1) = ((t / 20) % 2) * 0.5;
    X(t, 2) = 0.3 * std::cos(0.11 * t) + 0.01 * (t % 7);
  }
  return X;
}

retarget::EvaluationSetup small_setup() {
  retarget::EvaluationSetup s;
  s.label_counts = {6, 12};
  s.seeds = 2;
  s.methods = {"rls-none-linear", "label-mean"};
  s.crosstalk.mouth_columns = {0};
  s.crosstalk.brow_columns = {1};
  s.crosstalk.brow_outputs = {1};
  return s;
}

TEST(RetargetEvaluation, SplitMix64MatchesTheReferenceSequence) {
  // First outputs of Vigna's splitmix64.c seeded with 0.
  retarget::SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(g.next(), 0x6E789E6AA1B965F4ull);
  retarget::SplitMix64 h(5);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(h.below(7), 7u);
}

TEST(RetargetEvaluation, RandomLabelRowsArePermutationsOfTheValidRows) {
  std::vector<uint8_t> valid(50, 1);
  valid[3] = valid[17] = 0;
  const auto a = retarget::random_label_rows(50, valid, 9);
  const auto b = retarget::random_label_rows(50, valid, 9);
  const auto c = retarget::random_label_rows(50, valid, 10);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_EQ(a.size(), 48u);
  const std::set<int> s(a.begin(), a.end());
  EXPECT_EQ(s.size(), 48u);
  EXPECT_EQ(s.count(3), 0u);
  EXPECT_EQ(s.count(17), 0u);
}

TEST(RetargetEvaluation, LinearTruthIsRecoveredExactlyByALinearMethod) {
  const int N = 120;
  const Eigen::MatrixXd X = source(N);
  Eigen::MatrixXd A(3, 2);
  A << 2.0, -0.5, 0.3, 3.0, -1.0, 0.7;
  Eigen::RowVector2d b(0.1, -0.2);
  const Eigen::MatrixXd T = (X * A).rowwise() + b;
  retarget::EvaluationSetup s = small_setup();
  s.base.alpha = 1e-12;
  const auto rows = retarget::evaluate_methods(X, T, s);
  // 2 label counts x (1 suggested + 2 random) x 2 methods.
  ASSERT_EQ(rows.size(), 12u);
  for (const auto& r : rows) {
    ASSERT_TRUE(r.ok) << r.error;
    if (r.method == "rls-none-linear") {
      EXPECT_LT(r.rmse, 1e-6) << r.selection << " l=" << r.labels;
      EXPECT_LT(r.max_error, 1e-5);
    } else {
      EXPECT_GT(r.rmse, 0.1);  // the floor is far from the truth
    }
    EXPECT_GE(r.fit_seconds, 0.0);
  }
  EXPECT_EQ(rows[0].selection, "suggested");
  EXPECT_EQ(rows[0].seed, 0u);
  EXPECT_EQ(rows[2].selection, "random");
  EXPECT_EQ(rows[2].seed, 1u);
  EXPECT_EQ(rows[4].seed, 2u);
  EXPECT_EQ(rows[6].labels, 12);
}

TEST(RetargetEvaluation, CrosstalkIsZeroForSeparatedRegionsAndPositiveWhenCoupled) {
  const int N = 200;
  const Eigen::MatrixXd X = source(N);
  // Separated: output 0 follows the mouth, output 1 the brow only.
  Eigen::MatrixXd T(N, 2);
  T.col(0) = 2.0 * X.col(0);
  T.col(1) = 1.5 * X.col(1);
  retarget::EvaluationSetup s = small_setup();
  s.base.alpha = 1e-12;
  const auto pairs = retarget::crosstalk_pairs(X, s.crosstalk);
  ASSERT_GT(pairs.size(), 20u);
  for (const auto& [a, b] : pairs) {
    EXPECT_EQ(b - a, 5);
    EXPECT_EQ(X(a, 1), X(b, 1));
    EXPECT_GE(std::abs(X(b, 0) - X(a, 0)), 0.1);
  }
  EXPECT_EQ(retarget::truth_row(X, T, s).crosstalk, 0.0);
  for (const auto& r : retarget::evaluate_methods(X, T, s)) {
    if (r.method == "rls-none-linear") {
      EXPECT_LT(r.crosstalk, 1e-8);
    }
  }
  // Coupled: the brow output also follows the mouth by 0.4.
  Eigen::MatrixXd C = T;
  C.col(1) += 0.4 * X.col(0);
  double expect = 0.0;
  for (const auto& [a, b] : pairs) expect += 0.4 * std::abs(X(b, 0) - X(a, 0));
  expect /= static_cast<double>(pairs.size());
  EXPECT_NEAR(retarget::crosstalk(C, pairs, {1}), expect, 1e-12);
  EXPECT_GT(expect, 0.04);
  // A gap in the frame numbers breaks a pair.
  std::vector<int64_t> frames(static_cast<size_t>(N));
  for (int t = 0; t < N; ++t) frames[static_cast<size_t>(t)] = t < 110 ? t : t + 1;
  EXPECT_LT(retarget::crosstalk_pairs(X, s.crosstalk, {}, frames).size(), pairs.size());
}

TEST(RetargetEvaluation, DeterministicGivenTheSeeds) {
  const int N = 150;
  const Eigen::MatrixXd X = source(N);
  Eigen::MatrixXd T(N, 2);
  T.col(0) = X.col(0).array().square();
  T.col(1) = (X.col(1).array() + X.col(2).array()).tanh();
  retarget::EvaluationSetup s = small_setup();
  s.methods = {"rls-lle-rbf", "svr-laplacian-rbf", "rls-none-poly-loo", "label-mean"};
  s.valid.assign(static_cast<size_t>(N), 1);
  s.valid[40] = 0;
  const auto a = retarget::evaluate_methods(X, T, s);
  const auto b = retarget::evaluate_methods(X, T, s);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].ok) << a[i].method << ": " << a[i].error;
    EXPECT_EQ(a[i].method, b[i].method);
    EXPECT_EQ(a[i].rmse, b[i].rmse) << a[i].method;
    EXPECT_EQ(a[i].max_error, b[i].max_error);
    EXPECT_EQ(a[i].roughness, b[i].roughness);
    EXPECT_EQ(a[i].crosstalk, b[i].crosstalk);
  }
  // Another seed draws other labels, so other errors.
  retarget::EvaluationSetup s2 = s;
  s2.first_seed = 7;
  s2.selections = {"random"};
  const auto c = retarget::evaluate_methods(X, T, s2);
  EXPECT_NE(c[0].rmse, a[4].rmse);
}

TEST(RetargetEvaluation, BadSetupsAreRejected) {
  const Eigen::MatrixXd X = source(30);
  const Eigen::MatrixXd T = X.leftCols(2);
  retarget::EvaluationSetup s = small_setup();
  s.methods = {"rls-lle-cubic"};
  EXPECT_THROW(retarget::evaluate_methods(X, T, s), retarget::InputError);
  s = small_setup();
  s.label_counts = {30};
  EXPECT_THROW(retarget::evaluate_methods(X, T, s), retarget::InputError);
  s = small_setup();
  s.selections = {"best"};
  EXPECT_THROW(retarget::evaluate_methods(X, T, s), retarget::InputError);
  s = small_setup();
  EXPECT_THROW(retarget::evaluate_methods(X, T.topRows(29), s), retarget::InputError);
  EXPECT_EQ(retarget::default_evaluation_methods().size(), 38u);
  EXPECT_EQ(retarget::default_evaluation_methods().front(), "auto");
}

TEST(RetargetEvaluation, SuggestedIsSuggestsDefaultAndAutoIsAMethod) {
  const int N = 150;
  const Eigen::MatrixXd X = source(N);
  Eigen::MatrixXd T(N, 2);
  T.col(0) = 0.9 * X.col(0);
  T.col(1) = (0.5 * X.col(1).array() + 0.1).matrix();
  retarget::EvaluationSetup s = small_setup();
  s.selections = {"suggested"};
  s.methods = {"auto", "rls-none-linear"};
  const auto rows = retarget::evaluate_methods(X, T, s);
  ASSERT_EQ(rows.size(), 4u);
  // The suggested labels are `suggest`'s default strategy (medoids), as `rigmap suggest` prints.
  const int l = rows[0].labels;
  const retarget::EvaluationRun run = retarget::evaluation_run(X, T, s, "auto", "suggested", l, 0);
  EXPECT_EQ(run.labelled, retarget::suggest_frames(X, l, {}, {}, retarget::SuggestOptions{}));
  EXPECT_NE(run.labelled, retarget::suggest_frames(X, l, {}));  // not farthest-point sampling
  // auto ran and says what it chose per output; the linear truth is recovered.
  ASSERT_TRUE(rows[0].ok) << rows[0].error;
  EXPECT_EQ(rows[0].method, "auto");
  ASSERT_EQ(rows[0].auto_choices.size(), 2u);
  for (const std::string& c : rows[0].auto_choices) EXPECT_FALSE(c.empty());
  EXPECT_TRUE(rows[1].auto_choices.empty());
  EXPECT_LT(rows[0].rmse, 0.01);
  // Another strategy on request.
  s.suggest.strategy = retarget::SuggestStrategy::kFarthest;
  EXPECT_EQ(retarget::evaluation_run(X, T, s, "auto", "suggested", l, 0).labelled,
            retarget::suggest_frames(X, l, {}));
}

TEST(RetargetEvaluation, SummaryHasMeanAndSpreadOverSeeds) {
  std::vector<retarget::EvaluationRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[static_cast<size_t>(i)].method = "m";
    rows[static_cast<size_t>(i)].selection = "random";
    rows[static_cast<size_t>(i)].labels = 4;
    rows[static_cast<size_t>(i)].seed = static_cast<uint64_t>(i + 1);
    rows[static_cast<size_t>(i)].rmse = 1.0 + i;  // 1, 2, 3
  }
  rows[2].ok = false;
  const auto s = retarget::summarize(rows);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].runs, 2);
  EXPECT_EQ(s[0].failed, 1);
  EXPECT_DOUBLE_EQ(s[0].mean[0], 1.5);
  EXPECT_DOUBLE_EQ(s[0].stddev[0], 0.5);
}

}  // namespace
