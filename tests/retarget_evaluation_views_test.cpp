// The error views' choices (retarget/evaluation_views.h) and the evaluation run they reproduce
// (retarget::evaluation_run): the same labels and prediction as evaluate_methods scored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "retarget/evaluation.h"
#include "retarget/evaluation_report.h"
#include "retarget/evaluation_views.h"
#include "retarget/metrics.h"
#include "sequence/error.h"

namespace {

// N frames of 3 source channels and a nonlinear 2-column truth (so methods differ).
Eigen::MatrixXd source(int N) {
  Eigen::MatrixXd X(N, 3);
  for (int t = 0; t < N; ++t) {
    X(t, 0) = 0.5 + 0.5 * std::sin(0.37 * t);
    X(t, 1) = 0.5 + 0.4 * std::cos(0.23 * t);
    X(t, 2) = 0.3 * std::cos(0.11 * t) + 0.01 * (t % 7);
  }
  return X;
}

Eigen::MatrixXd truth(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd T(X.rows(), 2);
  T.col(0) = X.col(0).array().square() + 0.2 * X.col(2).array();
  T.col(1) = (2.0 * X.col(1).array()).sin();
  return T;
}

TEST(EvaluationViews, TheRunReproducesWhatEvaluateMethodsScored) {
  const Eigen::MatrixXd X = source(90), T = truth(X);
  retarget::EvaluationSetup setup;
  setup.label_counts = {5, 9};
  setup.seeds = 2;
  setup.methods = {"rls-none-linear", "rls-lle-rbf", "label-mean"};
  setup.valid.assign(90, 1);
  setup.valid[40] = 0;
  const auto rows = retarget::evaluate_methods(X, T, setup);
  ASSERT_EQ(rows.size(), 2u * 3u * 3u);
  for (const retarget::EvaluationRow& row : rows) {
    ASSERT_TRUE(row.ok) << row.error;
    const retarget::EvaluationRun run =
        retarget::evaluation_run(X, T, setup, row.method, row.selection, row.labels, row.seed);
    ASSERT_EQ(run.labelled.size(), static_cast<size_t>(row.labels));
    std::vector<int> unlabelled;
    for (int r = 0; r < 90; ++r)
      if (r != 40 && std::find(run.labelled.begin(), run.labelled.end(), r) == run.labelled.end())
        unlabelled.push_back(r);
    EXPECT_EQ(run.unlabelled, unlabelled);
    const retarget::ErrorStats e = retarget::compare_rows(run.predicted, T, unlabelled);
    EXPECT_DOUBLE_EQ(e.rmse, row.rmse) << row.method << " " << row.selection << " " << row.labels;
    EXPECT_DOUBLE_EQ(e.max_abs, row.max_error) << row.method;
  }
  EXPECT_THROW(retarget::evaluation_run(X, T, setup, "rls-none-linear", "farthest", 5, 0),
               retarget::InputError);
  EXPECT_THROW(retarget::evaluation_run(X, T, setup, "rls-none-linear", "random", 89, 1),
               retarget::InputError);
}

retarget::EvaluationSummary summary(const std::string& method, const std::string& selection,
                                    int labels, double rmse, int runs = 1) {
  retarget::EvaluationSummary s;
  s.method = method;
  s.selection = selection;
  s.labels = labels;
  s.runs = runs;
  s.mean = {rmse, 0, 0, 0, 0};
  s.stddev = {0, 0, 0, 0, 0};
  return s;
}

TEST(EvaluationViews, ChoosesTheLabelCountNearTwelveAndTheBestMethods) {
  retarget::EvaluationSetup setup;
  setup.label_counts = {4, 10, 14, 30};
  setup.selections = {"random", "suggested"};
  const std::vector<retarget::EvaluationSummary> summaries = {
      summary("a", "suggested", 10, 0.5),
      summary("b", "suggested", 10, 0.2),
      summary("label-mean", "suggested", 10, 0.01),
      summary("c", "suggested", 10, 0.3),
      summary("d", "suggested", 10, 0.1, 0),  // every run failed
      summary("e", "suggested", 14, 0.0),     // another label count
      summary("f", "random", 10, 0.0)};       // another selection
  // 10 and 14 are both 2 from 12: the smaller.
  retarget::EvaluationView view = retarget::choose_view(summaries, setup, retarget::kRmse, {}, 2);
  EXPECT_EQ(view.labels, 10);
  EXPECT_EQ(view.selection, "suggested");
  EXPECT_EQ(view.seed, 0u);
  EXPECT_EQ(view.methods, (std::vector<std::string>{"b", "c"}));
  view = retarget::choose_view(summaries, setup, retarget::kRmse, {}, 10);
  EXPECT_EQ(view.methods, (std::vector<std::string>{"b", "c", "a"}));
  view = retarget::choose_view(summaries, setup, retarget::kRmse, {"a", "label-mean"}, 2);
  EXPECT_EQ(view.methods, (std::vector<std::string>{"a", "label-mean"}));
  EXPECT_THROW(retarget::choose_view(summaries, setup, retarget::kRmse, {"e"}, 2),
               retarget::InputError);  // not evaluated at the view's label count
  setup.selections = {"random"};
  setup.first_seed = 7;
  view = retarget::choose_view(summaries, setup, retarget::kRmse, {}, 2);
  EXPECT_EQ(view.selection, "random");
  EXPECT_EQ(view.seed, 7u);
  EXPECT_EQ(view.methods, std::vector<std::string>{"f"});
}

TEST(EvaluationViews, FarthestRowsAreTheWorstFramesSpreadApart) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(40, 2), F = T;
  F(10, 0) = 5.0;  // the worst frame
  F(11, 0) = 4.0;  // next to it: too close to take as well
  F(30, 1) = 3.0;
  F(2, 0) = 1.0;
  std::vector<int> candidates;
  for (int r = 0; r < 40; ++r) candidates.push_back(r);
  // Gap 40 / (2 * 3) = 6 rows.
  EXPECT_EQ(retarget::farthest_rows(F, T, candidates, 3), (std::vector<int>{2, 10, 30}));
  EXPECT_EQ(retarget::farthest_rows(F, T, candidates, 1), std::vector<int>{10});
  // Only candidates count: without row 10, row 11 is the worst.
  candidates.erase(candidates.begin() + 10);
  EXPECT_EQ(retarget::farthest_rows(F, T, candidates, 1), std::vector<int>{11});
  EXPECT_TRUE(retarget::farthest_rows(F, T, {}, 3).empty());
  EXPECT_THROW(retarget::farthest_rows(F, Eigen::MatrixXd::Zero(40, 3), candidates, 1),
               retarget::InputError);
}

}  // namespace
