// Frame-suggestion strategies, method auto, temporal smoothing, the generated artist rigs and
// examples files in any frame order: on cases whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "base/parallel.h"
#include "retarget/artist_rigs.h"
#include "retarget/auto_method.h"
#include "retarget/metrics.h"
#include "retarget/smoothing.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "rig/builtin_performance.h"
#include "sequence/csv.h"
#include "sequence/error.h"

namespace {

std::vector<int> suggest(const Eigen::MatrixXd& X, int k, const std::string& strategy,
                         const std::vector<uint8_t>& valid = {},
                         const std::vector<int>& existing = {}) {
  retarget::SuggestOptions o;
  o.strategy = retarget::parse_strategy(strategy);
  return retarget::suggest_frames(X, k, valid, existing, o);
}

// Three tight 2-D clusters of 50, 30 and 20 frames around (0,0), (10,0) and (0,10); in each, the
// centre itself is one of the frames (row 0, 50 and 80) and the rest lie on a small ring.
Eigen::MatrixXd clusters() {
  Eigen::MatrixXd X(100, 2);
  const double cx[3] = {0, 10, 0}, cy[3] = {0, 0, 10};
  const int start[3] = {0, 50, 80}, size[3] = {50, 30, 20};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < size[c]; ++i) {
      const double a = 2 * M_PI * i / (size[c] - 1);
      const double r = i == 0 ? 0.0 : 0.5;
      X.row(start[c] + i) << cx[c] + r * std::cos(a), cy[c] + r * std::sin(a);
    }
  }
  return X;
}

}  // namespace

TEST(SuggestStrategies, MedoidsPicksOneFrameOfEachClusterBiggestFirst) {
  const std::vector<int> r = suggest(clusters(), 3, "medoids");
  ASSERT_EQ(r.size(), 3u);
  // The first is the 1-medoid of all the frames: in the big cluster (pulled toward the others, so
  // not necessarily its centre); then the centres of the other two, bigger first.
  EXPECT_LT(r[0], 50);
  EXPECT_EQ(r[1], 50);
  EXPECT_EQ(r[2], 80);
}

TEST(SuggestStrategies, OneDimensionalAnswers) {
  // Values 0..10 in one channel.
  Eigen::MatrixXd X(11, 1);
  for (int i = 0; i < 11; ++i) X(i, 0) = i;
  // ted on one channel: the score z^2 C / (z^2 + mu) grows with |z|, so the first pick is an end
  // (0 and 10 tie; the lower row wins).
  const std::vector<int> t = suggest(X, 1, "ted");
  EXPECT_EQ(t, (std::vector<int>{0}));
  // coverage: farthest from the median (5): 0 (tie with 10, lower row), then 10, then 5.
  EXPECT_EQ(suggest(X, 3, "coverage"), (std::vector<int>{0, 10, 5}));
  // farthest: from the mean 5: 0, then 10, then 5.
  EXPECT_EQ(suggest(X, 3, "farthest"), (std::vector<int>{0, 10, 5}));
}

TEST(SuggestStrategies, NeverInvalidNeverLabelledAndExtendTheExamples) {
  const retarget::Sequence perf = rig::builtin_performance();
  std::vector<uint8_t> valid(static_cast<size_t>(perf.num_frames()), 1);
  for (int i = 100; i < 160; ++i) valid[static_cast<size_t>(i)] = 0;
  const std::vector<int> existing = {3, 40, 200};
  for (const std::string& s : retarget::strategy_names()) {
    const std::vector<int> r = suggest(perf.values, 12, s, valid, existing);
    ASSERT_EQ(r.size(), 12u) << s;
    std::set<int> seen(existing.begin(), existing.end());
    for (int row : r) {
      EXPECT_TRUE(valid[static_cast<size_t>(row)]) << s << " suggested invalid row " << row;
      EXPECT_TRUE(seen.insert(row).second) << s << " repeated row " << row;
    }
    // Deterministic, and the same whatever the thread count.
    rigmap::set_worker_threads(1);
    EXPECT_EQ(suggest(perf.values, 12, s, valid, existing), r) << s;
    rigmap::set_worker_threads(3);
    EXPECT_EQ(suggest(perf.values, 12, s, valid, existing), r) << s;
    rigmap::set_worker_threads(0);
  }
  EXPECT_THROW(retarget::parse_strategy("best"), retarget::InputError);
}

TEST(AutoMethod, RecoversLinearAndConstantOutputsAndClamps) {
  const retarget::Sequence perf = rig::builtin_performance();
  const Eigen::MatrixXd& X = perf.values;
  const long N = X.rows();
  // Output 0: exactly linear in two channels; 1: constant; 2: a saturating response of jawOpen.
  Eigen::MatrixXd T(N, 3);
  for (long i = 0; i < N; ++i) {
    T(i, 0) = 0.7 * X(i, 0) - 0.4 * X(i, 7) + 0.1;
    T(i, 1) = 0.35;
    T(i, 2) = std::tanh(3 * X(i, 0));
  }
  // More labels than channels (22 + bias), so the linear map is determined.
  const std::vector<int> rows = retarget::suggest_frames(X, 30, {});
  Eigen::MatrixXd Y(30, 3);
  for (int i = 0; i < 30; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  std::vector<retarget::AutoChoice> choices;
  retarget::AutoOptions clamped;
  clamped.clamp_margin = 0.25;
  const retarget::Model m = retarget::fit_auto(X, rows, Y, {}, clamped, &choices);
  ASSERT_TRUE(m.is_auto());
  ASSERT_EQ(choices.size(), 3u);
  EXPECT_EQ(m.method(), "auto");
  const Eigen::MatrixXd F = m.apply(X);
  // A linear map is recovered (the LOO error of a linear candidate is ~0).
  {
    // Wherever the truth is inside the clamp (the labels' range +- 25%), that is.
    const double lo = Y.col(0).minCoeff(), hi = Y.col(0).maxCoeff(), s = hi - lo;
    double worst = 0;
    for (long i = 0; i < N; ++i) {
      if (T(i, 0) >= lo - 0.25 * s && T(i, 0) <= hi + 0.25 * s)
        worst = std::max(worst, std::abs(F(i, 0) - T(i, 0)));
    }
    EXPECT_LT(worst, 0.02);
    EXPECT_LT(retarget::rmse(F.col(0), T.col(0)), 5e-3);
  }
  EXPECT_LT(choices[0].loo_mse, 1e-5);
  // A constant output is that constant everywhere.
  EXPECT_LT((F.col(1).array() - 0.35).abs().maxCoeff(), 1e-12);
  // Every output stays within the labels' range +- 25% of it.
  for (long j = 0; j < 3; ++j) {
    const double lo = Y.col(j).minCoeff(), hi = Y.col(j).maxCoeff(), s = hi - lo;
    EXPECT_GE(F.col(j).minCoeff(), lo - 0.25 * s - 1e-12);
    EXPECT_LE(F.col(j).maxCoeff(), hi + 0.25 * s + 1e-12);
  }
  // The nonlinear output is fitted far better than the label mean.
  const Eigen::MatrixXd mean = Y.colwise().mean().replicate(N, 1);
  EXPECT_LT(retarget::rmse(F.col(2), T.col(2)), 0.5 * retarget::rmse(mean.col(2), T.col(2)));
}

TEST(AutoMethod, BaselineKeptUnlessAnotherIsClearlyBetter) {
  // With switch_margin 1 nothing can beat the baseline: auto is exactly rls-none-linear.
  const retarget::Sequence perf = rig::builtin_performance();
  const std::vector<int> rows = retarget::suggest_frames(perf.values, 8, {});
  const Eigen::MatrixXd T = rig::builtin_artist_pose(perf).values;
  Eigen::MatrixXd Y(8, T.cols());
  for (int i = 0; i < 8; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  retarget::AutoOptions o;
  o.switch_margin = 1;
  o.sparse_switch_margin = 1;
  o.clamp_margin = -1;
  std::vector<retarget::AutoChoice> choices;
  const retarget::Model m = retarget::fit_auto(perf.values, rows, Y, {}, o, &choices);
  const retarget::Model ridge =
      retarget::fit(perf.values, rows, Y, retarget::parse_method("rls-none-linear"));
  EXPECT_LT((m.apply(perf.values) - ridge.apply(perf.values)).cwiseAbs().maxCoeff(), 1e-12);
  for (const auto& c : choices) EXPECT_EQ(c.candidate, "raw rls-none-linear alpha=0.001");
}

TEST(AutoMethod, SameBitsWhateverTheThreadCount) {
  const retarget::Sequence perf = rig::builtin_performance();
  const std::vector<int> rows = retarget::suggest_frames(perf.values, 12, {});
  const Eigen::MatrixXd T = rig::builtin_artist_pose(perf).values;
  Eigen::MatrixXd Y(12, T.cols());
  for (int i = 0; i < 12; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  rigmap::set_worker_threads(1);
  const Eigen::MatrixXd F1 = retarget::fit_auto(perf.values, rows, Y).apply(perf.values);
  rigmap::set_worker_threads(3);
  const Eigen::MatrixXd F3 = retarget::fit_auto(perf.values, rows, Y).apply(perf.values);
  rigmap::set_worker_threads(0);
  EXPECT_TRUE(F1 == F3);
}

TEST(Smoothing, KnownAnswers) {
  const long N = 300;
  Eigen::MatrixXd F(N, 2);
  for (long i = 0; i < N; ++i) {
    F(i, 0) = 0.4;                           // constant: unchanged
    F(i, 1) = 0.5 + ((i % 2) ? 0.1 : -0.1);  // frame-to-frame jitter around 0.5
  }
  const Eigen::MatrixXd off = retarget::smooth_track(F, 30, {0.0});
  EXPECT_TRUE(off == F);
  const Eigen::MatrixXd S = retarget::smooth_track(F, 30, {0.2});
  EXPECT_LT((S.col(0).array() - 0.4).abs().maxCoeff(), 1e-12);
  EXPECT_LT((S.col(1).segment(20, N - 40).array() - 0.5).abs().maxCoeff(), 0.02);
  // The parameter is in seconds: a slow 0.5 Hz sine passes at 30 and at 120 fps alike.
  for (double fps : {30.0, 120.0}) {
    const long n = static_cast<long>(4 * fps);
    Eigen::MatrixXd s(n, 1);
    for (long i = 0; i < n; ++i) s(i, 0) = std::sin(2 * M_PI * 0.5 * i / fps);
    const Eigen::MatrixXd out = retarget::smooth_track(s, fps, {0.02});
    // Away from the ends (the last frame is the forward filter's estimate: it lags a little).
    EXPECT_LT((out - s).middleRows(n / 10, n - n / 5).cwiseAbs().maxCoeff(), 0.01) << fps;
    EXPECT_LT((out - s).cwiseAbs().maxCoeff(), 0.06) << fps;
  }
}

TEST(ArtistRigs, SeededSparseAndVaried) {
  const retarget::Sequence perf = rig::builtin_performance();
  const retarget::ArtistRig a = retarget::generate_artist_rig(perf.channels, 3);
  const retarget::ArtistRig b = retarget::generate_artist_rig(perf.channels, 3);
  EXPECT_EQ(a.names(), b.names());
  EXPECT_TRUE(a.evaluate(perf.values) == b.evaluate(perf.values));
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const retarget::ArtistRig r = retarget::generate_artist_rig(perf.channels, seed);
    EXPECT_GE(r.controls.size(), 6u) << seed;
    EXPECT_LE(r.controls.size(), 16u) << seed;
    std::set<std::string> kinds;
    for (const auto& c : r.controls) kinds.insert(c.kind);
    EXPECT_TRUE(kinds.count("dead") && kinds.count("constant")) << seed;
    const Eigen::MatrixXd T = r.evaluate(perf.values);
    EXPECT_TRUE(T.allFinite());
    for (size_t j = 0; j < r.controls.size(); ++j) {
      if (r.controls[j].kind == "dead") {
        EXPECT_EQ(T.col(static_cast<long>(j)).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
  EXPECT_NE(retarget::generate_artist_rig(perf.channels, 1).describe(perf.channels),
            retarget::generate_artist_rig(perf.channels, 2).describe(perf.channels));
}

TEST(ExamplesOrder, AnyOrderSortedRepeatsStillNamed) {
  // In the order suggest prints them (most useful first), not by frame.
  const std::string text = "frame,a,b\n3647,0.1,0.2\n3621,0.3,0.4\n12,0.5,0.6\n";
  retarget::ReadOptions o;
  o.any_frame_order = true;
  const retarget::Sequence s = retarget::parse_csv(text, "ex.csv", o);
  EXPECT_EQ(s.frames, (std::vector<int64_t>{12, 3621, 3647}));
  EXPECT_EQ(s.values(0, 0), 0.5);
  EXPECT_EQ(s.values(2, 1), 0.2);
  // Without the option the order is still enforced (takes must increase).
  EXPECT_THROW(retarget::parse_csv(text, "ex.csv", {}), retarget::InputError);
  try {
    retarget::parse_csv("frame,a\n5,1\n2,2\n5,3\n", "ex.csv", o);
    FAIL() << "a repeated frame was accepted";
  } catch (const retarget::InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("ex.csv:4:"), std::string::npos) << w;
    EXPECT_NE(w.find("also on line 2"), std::string::npos) << w;
  }
}

namespace {

// The built-in take, its first l suggested frames and truth T's rows at them.
struct Labelled {
  retarget::Sequence perf = rig::builtin_performance();
  std::vector<int> rows;
  Eigen::MatrixXd Y;
  Labelled(const Eigen::MatrixXd& T, int l) {
    rows = retarget::suggest_frames(perf.values, l, {});
    Y.resize(l, T.cols());
    for (int i = 0; i < l; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  }
};

int column_of(const retarget::Sequence& s, const std::string& name) {
  const auto it = std::find(s.channels.begin(), s.channels.end(), name);
  return it == s.channels.end() ? -1 : static_cast<int>(it - s.channels.begin());
}

}  // namespace

TEST(AutoMethod, NameMatchedPriorIsUsedWhereTheNamesMatch) {
  const retarget::Sequence perf = rig::builtin_performance();
  const int jaw = column_of(perf, "jawOpen"), smile = column_of(perf, "mouthSmileLeft");
  ASSERT_GE(jaw, 0);
  ASSERT_GE(smile, 0);
  // Output 0 is the source's jawOpen itself, output 1 its mouthSmileLeft scaled, output 2 a
  // control no channel names. With 6 labels ridge cannot pin 22 weights down; the prior can.
  const long N = perf.num_frames();
  Eigen::MatrixXd T(N, 3);
  T.col(0) = perf.values.col(jaw);
  T.col(1) = 0.8 * perf.values.col(smile);
  T.col(2) = (0.5 * perf.values.col(jaw).array() + 0.2).matrix();
  const Labelled L(T, 6);
  retarget::AutoOptions o;
  o.clamp_margin = -1;
  // Other spellings of the same curves: they bind by canonical name.
  o.output_names = {"jaw_open", "MouthSmile_L", "mouth_open"};
  std::vector<retarget::AutoChoice> choices;
  const retarget::Model m =
      retarget::fit_auto(perf.values, L.rows, L.Y, {}, o, &choices, perf.channels);
  ASSERT_EQ(choices.size(), 3u);
  EXPECT_EQ(choices[0].candidate, "prior: the source channel of the same name");
  EXPECT_LT(choices[0].loo_mse, 1e-20);
  EXPECT_EQ(choices[1].candidate.rfind("prior", 0), 0u) << choices[1].candidate;
  EXPECT_EQ(choices[2].candidate.find("prior"), std::string::npos) << choices[2].candidate;
  const Eigen::MatrixXd F = m.apply(perf.values);
  EXPECT_LT((F.col(0) - T.col(0)).cwiseAbs().maxCoeff(), 1e-12);
  // Shrinking toward the prior beats shrinking toward 0 on the scaled smile.
  o.prior = false;
  std::vector<retarget::AutoChoice> without;
  const Eigen::MatrixXd G =
      retarget::fit_auto(perf.values, L.rows, L.Y, {}, o, &without, perf.channels)
          .apply(perf.values);
  for (const auto& c : without) EXPECT_EQ(c.candidate.find("prior"), std::string::npos);
  EXPECT_LT(retarget::rmse(F.col(0), T.col(0)), 0.1 * retarget::rmse(G.col(0), T.col(0)));
  EXPECT_LT(retarget::rmse(F.col(1), T.col(1)), retarget::rmse(G.col(1), T.col(1)));
  // Without the source's names there is no prior.
  o.prior = true;
  std::vector<retarget::AutoChoice> unnamed;
  retarget::fit_auto(perf.values, L.rows, L.Y, {}, o, &unnamed);
  for (const auto& c : unnamed) EXPECT_EQ(c.candidate.find("prior"), std::string::npos);
}

TEST(AutoMethod, OutputsClampToTheRigsRanges) {
  const retarget::Sequence perf = rig::builtin_performance();
  const long N = perf.num_frames();
  // Linear outputs that leave [0, 0.5] (output 0) and [-0.2, 1] (output 1) on many frames.
  Eigen::MatrixXd T(N, 2);
  T.col(0) = 1.5 * perf.values.col(0);
  T.col(1) = (2.0 * perf.values.col(1).array() - 0.5).matrix();
  const Labelled L(T, 12);
  retarget::AutoOptions o;
  o.clamp_margin = -1;
  o.rig_min = {0.0, -0.2};
  o.rig_max = {0.5, 1.0};
  const retarget::Model m = retarget::fit_auto(perf.values, L.rows, L.Y, {}, o);
  const Eigen::MatrixXd F = m.apply(perf.values);
  o.clamp_to_rig = false;
  const Eigen::MatrixXd U = retarget::fit_auto(perf.values, L.rows, L.Y, {}, o).apply(perf.values);
  ASSERT_GT(U.col(0).maxCoeff(), 0.5);  // unclamped, the fit leaves the range
  ASSERT_LT(U.col(1).minCoeff(), -0.2);
  for (long j = 0; j < 2; ++j) {
    EXPECT_GE(F.col(j).minCoeff(), o.rig_min[static_cast<size_t>(j)]);
    EXPECT_LE(F.col(j).maxCoeff(), o.rig_max[static_cast<size_t>(j)]);
    // Inside the range the clamped fit is the unclamped one.
    for (long i = 0; i < N; ++i) {
      const double u = U(i, j);
      const double expected =
          std::clamp(u, o.rig_min[static_cast<size_t>(j)], o.rig_max[static_cast<size_t>(j)]);
      EXPECT_EQ(F(i, j), expected) << i << " " << j;
    }
  }
  // With the labels' margin too: the intersection of the two ranges.
  o.clamp_to_rig = true;
  o.clamp_margin = 0.25;
  const retarget::Model both = retarget::fit_auto(perf.values, L.rows, L.Y, {}, o);
  for (long j = 0; j < 2; ++j) {
    const double lo = L.Y.col(j).minCoeff(), hi = L.Y.col(j).maxCoeff(), s = hi - lo;
    EXPECT_EQ(both.output_lower(j), std::max(lo - 0.25 * s, o.rig_min[static_cast<size_t>(j)]));
    EXPECT_EQ(both.output_upper(j), std::min(hi + 0.25 * s, o.rig_max[static_cast<size_t>(j)]));
  }
  // Ranges for the wrong number of outputs are refused.
  o.rig_min = {0.0};
  EXPECT_THROW(retarget::fit_auto(perf.values, L.rows, L.Y, {}, o), retarget::InputError);
}

TEST(AutoMethod, SafetyRulesKeepTheBaseline) {
  const retarget::Sequence perf = rig::builtin_performance();
  const Labelled L(rig::builtin_artist_pose(perf).values, 8);
  const retarget::Model ridge =
      retarget::fit(perf.values, L.rows, L.Y, retarget::parse_method("rls-none-linear"));
  // A standard-error rule no candidate can pass, or a search that starts above l: ridge.
  for (int rule = 0; rule < 2; ++rule) {
    retarget::AutoOptions o;
    o.sparse_raw = o.sparse_scaled = false;  // the sparse rules: rig_auto_sparse_test.cpp
    o.clamp_margin = -1;
    o.switch_margin = 0;
    o.switch_se = rule == 0 ? 1e9 : 0.0;
    o.min_labels_for_search = rule == 1 ? 9 : 0;
    std::vector<retarget::AutoChoice> choices;
    const retarget::Model m = retarget::fit_auto(perf.values, L.rows, L.Y, {}, o, &choices);
    EXPECT_LT((m.apply(perf.values) - ridge.apply(perf.values)).cwiseAbs().maxCoeff(), 1e-12);
    for (const auto& c : choices) EXPECT_EQ(c.candidate, "raw rls-none-linear alpha=0.001");
  }
  // Without the rules, some output leaves the baseline on these labels (so the rules matter).
  retarget::AutoOptions free;
  free.switch_margin = 0;
  free.switch_se = 0;
  free.min_labels_for_search = 0;
  std::vector<retarget::AutoChoice> choices;
  retarget::fit_auto(perf.values, L.rows, L.Y, {}, free, &choices);
  bool left = false;
  for (const auto& c : choices) left = left || c.candidate != "raw rls-none-linear alpha=0.001";
  EXPECT_TRUE(left);
}

TEST(ArtistRigs, BrowControlsAndRangesHoldTheTruth) {
  const retarget::Sequence perf = rig::builtin_performance();
  size_t brows = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const retarget::ArtistRig rig = retarget::generate_artist_rig(perf.channels, seed);
    const Eigen::MatrixXd T = rig.evaluate(perf.values);
    std::vector<double> lo, hi;
    rig.ranges(lo, hi);
    ASSERT_EQ(lo.size(), rig.controls.size());
    for (size_t j = 0; j < rig.controls.size(); ++j) {
      EXPECT_LT(lo[j], hi[j]) << rig.controls[j].name;
      EXPECT_GE(T.col(static_cast<long>(j)).minCoeff(), lo[j] - 1e-12) << rig.controls[j].name;
      EXPECT_LE(T.col(static_cast<long>(j)).maxCoeff(), hi[j] + 1e-12) << rig.controls[j].name;
    }
    // Brow controls read brow curves only.
    brows += rig.brow_controls().size();
    for (int j : rig.brow_controls()) {
      for (const auto& t : rig.controls[static_cast<size_t>(j)].terms) {
        for (int in : t.inputs) {
          EXPECT_NE(perf.channels[static_cast<size_t>(in)].find("brow"), std::string::npos)
              << rig.controls[static_cast<size_t>(j)].name;
        }
      }
    }
  }
  EXPECT_GT(brows, 0u);  // the seeds have some
}
