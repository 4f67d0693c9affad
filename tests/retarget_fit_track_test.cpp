// The user's loop in one call (retarget/fit_track.h): the same model as the solver called
// directly, what the notes record, and the track's invalid frames and smoothing.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "retarget/auto_method.h"
#include "retarget/fit_track.h"
#include "retarget/model.h"

namespace {

retarget::Sequence take(int frames) {
  retarget::Sequence s;
  s.channels = {"jawOpen", "mouthSmileLeft", "browInnerUp"};
  s.values.resize(frames, 3);
  for (int i = 0; i < frames; ++i) {
    const double t = 6.0 * i / frames;
    s.values(i, 0) = 0.5 + 0.5 * std::sin(t);
    s.values(i, 1) = 0.5 + 0.4 * std::cos(1.7 * t);
    s.values(i, 2) = 0.1 * t;
    s.frames.push_back(i);
  }
  s.valid.assign(static_cast<size_t>(frames), 1);
  s.fps = 30;
  return s;
}

const std::vector<int> kRows = {3, 17, 30, 44, 58, 71, 85, 99};

Eigen::MatrixXd labels_of(const retarget::Sequence& s) {
  Eigen::MatrixXd Y(static_cast<long>(kRows.size()), 2);
  for (size_t i = 0; i < kRows.size(); ++i) {
    const int r = kRows[i];
    Y(static_cast<long>(i), 0) = 2 * s.values(r, 0) - s.values(r, 1);
    Y(static_cast<long>(i), 1) = s.values(r, 2) * s.values(r, 0);
  }
  return Y;
}

}  // namespace

TEST(FitTrack, AutoIsTheSameModelAsTheSolverCalledDirectly) {
  const retarget::Sequence s = take(100);
  const Eigen::MatrixXd Y = labels_of(s);
  const retarget::FittedMethod fitted = retarget::fit_method(s, kRows, Y, {"a", "b"}, {});
  std::vector<retarget::AutoChoice> choices;
  const retarget::Model direct = retarget::fit_auto(s.values, kRows, Y, s.valid, {}, &choices);
  ASSERT_TRUE(fitted.model.is_auto());
  EXPECT_TRUE(fitted.model.apply(s.values) == direct.apply(s.values)) << "bit for bit";
  ASSERT_EQ(fitted.choices.size(), 2u);
  EXPECT_EQ(fitted.choices[0].candidate, choices[0].candidate);
  EXPECT_EQ(fitted.model.input_channels, s.channels);
  EXPECT_EQ(fitted.model.output_channels, (std::vector<std::string>{"a", "b"}));
  const retarget::ModelFileNotes notes = retarget::model_notes(fitted, 0.25, "mine");
  EXPECT_EQ(notes.auto_choices.size(), 2u);
  EXPECT_EQ(notes.auto_choices[1], choices[1].candidate);
  EXPECT_EQ(notes.smooth_seconds, 0.25);
  EXPECT_EQ(notes.caption, "mine");
  EXPECT_FALSE(notes.selection.has_value());
}

TEST(FitTrack, AContractMethodAndItsLeaveOneOutSelection) {
  const retarget::Sequence s = take(100);
  const Eigen::MatrixXd Y = labels_of(s);
  retarget::FitSpec spec;
  spec.method = "rls-none-linear";
  const retarget::FittedMethod plain = retarget::fit_method(s, kRows, Y, {"a", "b"}, spec);
  EXPECT_FALSE(plain.model.is_auto());
  EXPECT_EQ(plain.model.method(), "rls-none-linear");
  EXPECT_FALSE(plain.selection.has_value());
  spec.select_loo = true;
  const retarget::FittedMethod tuned = retarget::fit_method(s, kRows, Y, {"a", "b"}, spec);
  ASSERT_TRUE(tuned.selection.has_value());
  EXPECT_GT(tuned.selection->candidates, 1);
  ASSERT_TRUE(tuned.selection->chosen.has_value());
  EXPECT_EQ(tuned.selection->chosen->alpha, tuned.model.options.alpha);
  spec.method = "no-such-method";
  EXPECT_ANY_THROW(retarget::fit_method(s, kRows, Y, {"a", "b"}, spec));
}

TEST(FitTrack, InvalidFramesTakeTheNearestValidResultAndSmoothingIsOptIn) {
  retarget::Sequence s = take(100);
  const Eigen::MatrixXd Y = labels_of(s);
  retarget::FitSpec spec;
  spec.method = "rls-none-linear";
  const retarget::Model model = retarget::fit_method(s, kRows, Y, {"a", "b"}, spec).model;
  const Eigen::MatrixXd raw = model.apply(s.values);
  EXPECT_TRUE(retarget::apply_to_track(model, s.values, s, 0.0) == raw) << "0 s: not smoothed";

  s.valid[50] = 0;
  s.values.row(50).setConstant(1e6);  // what a lost frame may hold
  const Eigen::MatrixXd filled = retarget::apply_to_track(model, s.values, s, 0.0);
  EXPECT_TRUE(filled.row(50) == filled.row(49) || filled.row(50) == filled.row(51));

  s.valid[50] = 1;
  s.values = take(100).values;
  for (int i = 0; i < 100; i += 2) s.values(i, 0) += 0.05;  // jitter
  const Eigen::MatrixXd jittery = retarget::apply_to_track(model, s.values, s, 0.0);
  const Eigen::MatrixXd smoothed = retarget::apply_to_track(model, s.values, s, 0.2);
  auto roughness = [](const Eigen::MatrixXd& F) {
    double sum = 0;
    for (int i = 1; i + 1 < F.rows(); ++i) {
      sum += (F.row(i + 1) - 2 * F.row(i) + F.row(i - 1)).cwiseAbs().sum();
    }
    return sum;
  };
  EXPECT_LT(roughness(smoothed), 0.5 * roughness(jittery));
}
