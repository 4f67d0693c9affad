// auto's sparse candidates (retarget/auto_method.h, retarget/sparse.h) on a tracker-like take: a
// control that follows two curves is learnt as a two-term map from 15 labels, the model file
// round-trips bit for bit, the numbers do not depend on the thread count, and the readable map
// line (retarget/model_map.h) says what was learnt.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/parallel.h"
#include "retarget/auto_method.h"
#include "retarget/metrics.h"
#include "retarget/model_io.h"
#include "retarget/model_map.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "sequence/channel_names.h"
#include "sequence/sequence.h"

namespace {

// Three artist-style controls of a tracker-like take (24 channels in [0, 1], pairs of them
// moving together as ARKit's left/right curves do): two sparse maps and one two-sided slider.
struct Sparse {
  retarget::Sequence perf;
  int jaw = 0, smile = 2, brow = 6;
  Eigen::MatrixXd T;
  std::vector<int> rows;
  Eigen::MatrixXd Y;
  explicit Sparse(int l) {
    const long N = 300, D = 24;
    perf.values.resize(N, D);
    uint64_t state = 12345;
    auto uniform = [&state] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (long i = 0; i < N; ++i) {
      for (long k = 0; k < D; ++k) {
        perf.values(i, k) =
            k % 2 == 1 ? std::clamp(perf.values(i, k - 1) + 0.2 * (uniform() - 0.5), 0.0, 1.0)
                       : uniform();
      }
    }
    for (long k = 0; k < D; ++k) perf.channels.push_back("c" + std::to_string(k));
    perf.channels[0] = "jawOpen";
    perf.channels[2] = "mouthSmileLeft";
    perf.channels[6] = "browInnerUp";
    T.resize(N, 3);
    T.col(0) = (0.9 * perf.values.col(jaw) + 0.3 * perf.values.col(smile)).array() + 0.02;
    T.col(1) = 0.8 * perf.values.col(brow);
    T.col(2) = 0.7 * perf.values.col(smile) - 0.5 * perf.values.col(jaw);
    rows = retarget::suggest_frames(perf.values, l, {}, {}, retarget::SuggestOptions{});
    Y.resize(l, 3);
    for (int i = 0; i < l; ++i) Y.row(i) = T.row(rows[static_cast<size_t>(i)]);
  }
};

}  // namespace

TEST(AutoSparse, LearnsAFewTermMapFromFifteenLabels) {
  const Sparse s(15);
  std::vector<retarget::AutoChoice> choices;
  // The switch at one standard error: with 15 labels the default's 3 standard errors of the
  // paired squared-error differences keep ridge even against an exact fit (a squared residual's
  // mean is about 0.7 of its standard deviation, so the test needs about 18 labels).
  retarget::AutoOptions o;
  o.sparse_switch_se = 1;
  retarget::Model m = retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &choices);
  m.input_channels = s.perf.channels;
  m.output_channels = {"mouth_open", "brow_up", "smile_frown"};
  ASSERT_EQ(choices.size(), 3u);
  for (const auto& c : choices) {
    EXPECT_TRUE(c.candidate.rfind("lasso", 0) == 0 || c.candidate.rfind("elastic net", 0) == 0)
        << c.candidate;
  }
  // 24 channels, 15 labels: ridge spreads each control over the correlated channels; the sparse
  // fit finds the two (or one) it follows.
  const Eigen::MatrixXd F = m.apply(s.perf.values);
  const retarget::Model ridge =
      retarget::fit(s.perf.values, s.rows, s.Y, retarget::parse_method("rls-none-linear"));
  const Eigen::MatrixXd R = ridge.apply(s.perf.values);
  for (long j = 0; j < 3; ++j) {
    EXPECT_LT(retarget::rmse(F.col(j), s.T.col(j)), 0.5 * retarget::rmse(R.col(j), s.T.col(j)))
        << j;
  }
  const std::string line = retarget::output_map_line(m, 0);
  EXPECT_EQ(line.rfind("mouth_open = 0.", 0), 0u) << line;
  EXPECT_NE(line.find(" jawOpen"), std::string::npos) << line;
  EXPECT_NE(line.find(" mouthSmileLeft"), std::string::npos) << line;
  EXPECT_LT(line.find(" jawOpen"), line.find(" mouthSmileLeft")) << "largest weight first";
  EXPECT_EQ(line.find("..."), std::string::npos) << "a sparse map prints whole: " << line;
  const std::string slider = retarget::output_map_line(m, 2);
  EXPECT_NE(slider.find(" - 0."), std::string::npos) << slider;
}

TEST(AutoSparse, ModelFileRoundTripsAndApplyIsBitForBit) {
  const Sparse s(10);
  retarget::AutoOptions o;
  o.rig_min = {0, 0, -1};
  o.rig_max = {1, 1, 1};
  o.sparse_prior = true;
  o.output_names = {"mouth_open", "browInnerUp", "smile_frown"};  // output 1 has a prior
  retarget::Model m =
      retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, nullptr, s.perf.channels);
  m.input_channels = s.perf.channels;
  m.output_channels = o.output_names;
  const std::string text = retarget::model_to_json_text(m);
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  EXPECT_EQ(retarget::model_to_json_text(back), text);
  EXPECT_TRUE(back.apply(s.perf.values) == m.apply(s.perf.values));
  EXPECT_EQ(retarget::output_map_lines(back), retarget::output_map_lines(m));
  // The rig's clamp shows in the line.
  EXPECT_NE(retarget::output_map_line(back, 2).find("[clamped to -1..1]"), std::string::npos)
      << retarget::output_map_line(back, 2);
}

TEST(AutoSparse, SameBitsWhateverTheThreadCount) {
  const Sparse s(12);
  retarget::AutoOptions o;
  o.sparse_nonnegative = true;
  o.rig_min = {0, 0, -1};
  o.rig_max = {1, 1, 1};
  std::vector<retarget::AutoChoice> c1, c3;
  rigmap::set_worker_threads(1);
  const retarget::Model m1 = retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &c1);
  rigmap::set_worker_threads(3);
  const retarget::Model m3 = retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &c3);
  rigmap::set_worker_threads(0);
  EXPECT_TRUE(m1.apply(s.perf.values) == m3.apply(s.perf.values));
  ASSERT_EQ(c1.size(), c3.size());
  for (size_t j = 0; j < c1.size(); ++j) {
    EXPECT_EQ(c1[j].candidate, c3[j].candidate);
    EXPECT_EQ(c1[j].loo_mse, c3[j].loo_mse);
  }
  EXPECT_EQ(retarget::model_to_json_text(m1), retarget::model_to_json_text(m3));
}

TEST(AutoSparse, SparseRulesKeepTheBaselineWhenAsked) {
  const Sparse s(8);
  retarget::AutoOptions o;
  o.sparse_switch_se = 1e9;  // no sparse candidate can pass
  std::vector<retarget::AutoChoice> choices;
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &choices);
  for (const auto& c : choices) EXPECT_EQ(c.candidate, "raw rls-none-linear alpha=0.001");
  o = {};
  o.sparse_raw = o.sparse_scaled = false;  // no sparse candidates at all
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &choices);
  for (const auto& c : choices) EXPECT_EQ(c.candidate, "raw rls-none-linear alpha=0.001");
}

TEST(ModelMap, ReadableLineOfALinearMap) {
  retarget::Model m;
  m.options = retarget::parse_method("rls-none-linear");
  m.input_channels = {"JawOpen", "MouthLowerDownLeft", "BrowInnerUp", "EyeBlinkLeft"};
  m.output_channels = {"mouth_open", "blink"};
  m.weights = Eigen::MatrixXd::Zero(4, 2);
  m.weights(0, 0) = 0.93;
  m.weights(1, 0) = 0.21;
  m.weights(2, 0) = -0.05;
  m.weights(3, 1) = 1.0;
  m.bias = Eigen::RowVectorXd(2);
  m.bias << 0.02, -0.1;
  m.input_mean = Eigen::RowVectorXd::Zero(4);
  m.input_std = Eigen::RowVectorXd::Ones(4);
  EXPECT_EQ(retarget::output_map_line(m, 0),
            "mouth_open = 0.93 JawOpen + 0.21 MouthLowerDownLeft - 0.05 BrowInnerUp + 0.02");
  EXPECT_EQ(retarget::output_map_line(m, 1), "blink = 1 EyeBlinkLeft - 0.1");
  EXPECT_EQ(retarget::output_map_line(m, 0, 2),
            "mouth_open = 0.93 JawOpen + 0.21 MouthLowerDownLeft + ... (1 more terms, each |w| "
            "<= 0.05) + 0.02");
  m.output_lower = Eigen::RowVectorXd::Constant(2, 0.0);
  m.output_upper = Eigen::RowVectorXd::Constant(2, 1.0);
  EXPECT_EQ(retarget::output_map_line(m, 1), "blink = 1 EyeBlinkLeft - 0.1  [clamped to 0..1]");
  EXPECT_THROW(retarget::output_map_line(m, 2), std::out_of_range);
}

TEST(AutoSparse, GroupLassoByFaceRegionIsACandidate) {
  const Sparse s(15);
  // ARKit names, so that the channels fall into face regions (eyes, jaw, mouth, ...).
  std::vector<std::string> names(retarget::arkit_blendshape_names().begin(),
                                 retarget::arkit_blendshape_names().begin() + 24);
  retarget::AutoOptions o;
  o.sparse_l1_ratios = {};  // the group candidates only
  o.sparse_group_l1_ratios = {0.0, 0.5};
  o.sparse_switch_se = 1;
  std::vector<retarget::AutoChoice> choices;
  retarget::Model m = retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &choices, names);
  int grouped = 0;
  for (const auto& c : choices) grouped += c.candidate.find("group lasso") != std::string::npos;
  EXPECT_GT(grouped, 0);
  m.input_channels = names;
  m.output_channels = {"a", "b", "c"};
  const std::string text = retarget::model_to_json_text(m);
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  EXPECT_TRUE(back.apply(s.perf.values) == m.apply(s.perf.values));
  // Without names there are no regions, hence no group candidates.
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &choices);
  for (const auto& c : choices) EXPECT_EQ(c.candidate.find("group"), std::string::npos);
}

TEST(AutoSparse, DisagreementCapKeepsRidgeWhereTheFitsDisagree) {
  const Sparse s(15);
  retarget::AutoOptions o;
  std::vector<retarget::AutoChoice> free_choice, capped, loose;
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &free_choice);
  o.sparse_max_disagreement = 0;  // the fits would have to agree exactly
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &capped);
  o.sparse_max_disagreement = 1e9;
  retarget::fit_auto(s.perf.values, s.rows, s.Y, {}, o, &loose);
  ASSERT_EQ(capped.size(), free_choice.size());
  for (size_t j = 0; j < capped.size(); ++j) {
    EXPECT_EQ(capped[j].candidate.find("lasso"), std::string::npos) << capped[j].candidate;
    EXPECT_EQ(capped[j].candidate.find("elastic"), std::string::npos) << capped[j].candidate;
    EXPECT_EQ(loose[j].candidate, free_choice[j].candidate);
  }
}
