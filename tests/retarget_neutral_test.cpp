// The neutral of a take (retarget/neutral.h): the auto estimator, a frame, the calibration of one
// take onto another, and the model's neutral through its JSON file.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "retarget/fit_track.h"
#include "retarget/model_io.h"
#include "retarget/neutral.h"
#include "sequence/error.h"

namespace {

// 40 frames x 3 channels: a rest pose (0.05, 0.10, 0.00) held on frames 0..9 with a little
// jitter, then expressions well above it.
retarget::Sequence take_with_rest() {
  retarget::Sequence s;
  s.channels = {"jawOpen", "mouthSmileLeft", "browInnerUp"};
  s.values.resize(40, 3);
  for (int i = 0; i < 40; ++i) {
    s.frames.push_back(i);
    if (i < 10) {
      const double j = 0.001 * (i % 3);  // 0, 0.001, 0.002
      s.values.row(i) << 0.05 + j, 0.10 + j, 0.0 + j;
    } else {
      s.values.row(i) << 0.3 + 0.01 * i, 0.2 + 0.005 * i, 0.1 + 0.002 * i;
    }
  }
  return s;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const retarget::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(Neutral, AutoIsALowQuantileOfTheLeastActiveFrames) {
  const retarget::Sequence s = take_with_rest();
  // 10% of 40 valid frames = 4 resting frames: rows 0, 3, 6, 9 (jitter 0) are the least active,
  // ties kept in row order; their 5% quantile (the least of 4) per channel is the rest pose.
  const Eigen::RowVectorXd n = retarget::estimate_neutral(s.values, {});
  ASSERT_EQ(n.size(), 3);
  EXPECT_DOUBLE_EQ(n(0), 0.05);
  EXPECT_DOUBLE_EQ(n(1), 0.10);
  EXPECT_DOUBLE_EQ(n(2), 0.0);
  // Half the frames resting (rows 0..9 and the 10 least active expressions): the median (the
  // lower of the two middle values) of channel 0 over 20 frames is the largest resting value;
  // the default quantile, 0.05, the order statistic floor(0.05 x 19) = 0, the least.
  retarget::NeutralOptions half;
  half.rest_fraction = 0.5;
  EXPECT_DOUBLE_EQ(retarget::estimate_neutral(s.values, {}, half)(0), 0.05);
  half.quantile = 0.5;
  EXPECT_DOUBLE_EQ(retarget::estimate_neutral(s.values, {}, half)(0), 0.05 + 0.002);
  half.quantile = 0.25;  // floor(0.25 x 19) = 4: past the four values 0.05, at the first 0.051
  EXPECT_DOUBLE_EQ(retarget::estimate_neutral(s.values, {}, half)(0), 0.05 + 0.001);
  // The lowest quantile is the least value over the resting frames.
  retarget::NeutralOptions low;
  low.rest_fraction = 0.5;
  low.quantile = 0.0;
  EXPECT_DOUBLE_EQ(retarget::estimate_neutral(s.values, {}, low)(1), 0.10);
  // Deterministic: the same bits on the same input, whatever the row order of ties.
  EXPECT_TRUE(retarget::estimate_neutral(s.values, {}) == n);
}

TEST(Neutral, AutoLeavesOutInvalidFramesAndCountsSignedChannelsByMagnitude) {
  retarget::Sequence s = take_with_rest();
  // Invalid frames hold 0 and would be the least active of all: they must not count.
  s.values.row(20).setZero();
  s.values.row(21).setZero();
  std::vector<uint8_t> valid(40, 1);
  valid[20] = valid[21] = 0;
  const Eigen::RowVectorXd n = retarget::estimate_neutral(s.values, valid);
  EXPECT_DOUBLE_EQ(n(0), 0.05);
  EXPECT_DOUBLE_EQ(n(1), 0.10);
  // A head angle far below 0 is activity, not rest: negative values count by magnitude.
  Eigen::MatrixXd X = s.values;
  X.row(30) << -0.9, -0.9, -0.9;
  EXPECT_DOUBLE_EQ(retarget::estimate_neutral(X, valid)(0), 0.05);
  EXPECT_THROW(retarget::estimate_neutral(X, std::vector<uint8_t>(40, 0)), retarget::InputError);
}

TEST(Neutral, ParsesAutoAndFrameNumbersAndRefusesTheRest) {
  EXPECT_EQ(retarget::parse_neutral("auto", "--neutral").kind, retarget::NeutralSpec::Kind::kAuto);
  const retarget::NeutralSpec f = retarget::parse_neutral("12", "--neutral");
  EXPECT_EQ(f.kind, retarget::NeutralSpec::Kind::kFrame);
  EXPECT_EQ(f.frame, 12);
  EXPECT_EQ(f.text(), "12");
  EXPECT_EQ(f.where, "--neutral");
  for (const char* bad : {"abc", "-3", "1.5", "", "1e3", "Auto", "12x"}) {
    const std::string msg = message_of([&] { retarget::parse_neutral(bad, "--neutral"); });
    EXPECT_NE(msg.find("--neutral"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::string("'") + bad + "'"), std::string::npos) << msg;
  }
}

TEST(Neutral, AFrameMustBeAValidFrameOfTheTake) {
  retarget::Sequence s = take_with_rest();
  s.valid.assign(40, 1);
  s.valid[7] = 0;
  const Eigen::RowVectorXd n =
      retarget::take_neutral(s.values, s, retarget::parse_neutral("3", "--neutral"), "take.csv");
  EXPECT_TRUE(n == s.values.row(3));
  std::string msg = message_of([&] {
    retarget::take_neutral(s.values, s, retarget::parse_neutral("400", "--neutral"), "take.csv");
  });
  EXPECT_NE(msg.find("--neutral: frame 400 is not a frame of take.csv"), std::string::npos) << msg;
  msg = message_of([&] {
    retarget::take_neutral(s.values, s, retarget::parse_neutral("7", "source.neutral"), "take.csv");
  });
  EXPECT_NE(msg.find("source.neutral: frame 7"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tracking was lost"), std::string::npos) << msg;
}

TEST(Neutral, CalibrationMovesTheTakeOntoTheFitNeutral) {
  const retarget::Sequence s = take_with_rest();
  Eigen::RowVectorXd fit(3), take(3);
  fit << 0.02, 0.0, 0.1;
  take << 0.5, 0.03, 0.0;
  const Eigen::MatrixXd X = retarget::calibrate(s.values, take, fit);
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(X(i, 0), s.values(i, 0) - 0.48, 1e-15);
    EXPECT_NEAR(X(i, 1), s.values(i, 1) - 0.03, 1e-15);
    EXPECT_NEAR(X(i, 2), s.values(i, 2) + 0.1, 1e-15);
  }
  // Not clamped: values may leave [0, 1].
  EXPECT_LT(X(0, 0), 0.0);
  // Onto its own neutral: bit-identical.
  EXPECT_TRUE(retarget::calibrate(s.values, take, take) == s.values);
}

TEST(Neutral, FitRecordsItAndApplyCalibratesOntoIt) {
  const retarget::Sequence a = take_with_rest();
  const std::vector<int> rows = {0, 15, 25, 39};
  Eigen::MatrixXd Y(4, 1);
  for (int r = 0; r < 4; ++r) Y(r, 0) = 2 * a.values(rows[r], 0) - a.values(rows[r], 2);
  retarget::FitSpec spec;
  spec.method = "rls-none-linear";
  spec.neutral = retarget::parse_neutral("auto", "--neutral");
  const retarget::FittedMethod fitted = retarget::fit_method(a, rows, Y, {"ctrl"}, spec);
  ASSERT_EQ(fitted.model.neutral.size(), 3);
  EXPECT_DOUBLE_EQ(fitted.model.neutral(0), 0.05);

  // Take B: take A with every channel 0.04 higher (the tracker's rest drifted).
  retarget::Sequence b = a;
  b.values.array() += 0.04;
  const Eigen::MatrixXd calibrated =
      retarget::calibrated_inputs(fitted.model, b.values, b, spec.neutral, "b.csv");
  EXPECT_LT((calibrated - a.values).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((fitted.model.apply(calibrated) - fitted.model.apply(a.values)).cwiseAbs().maxCoeff(),
            1e-9);
  // No spec: unchanged. A model without a neutral: refused, naming the flag.
  EXPECT_TRUE(retarget::calibrated_inputs(fitted.model, b.values, b, {}, "b.csv") == b.values);
  retarget::Model plain = fitted.model;
  plain.neutral.resize(0);
  const std::string msg =
      message_of([&] { retarget::calibrated_inputs(plain, b.values, b, spec.neutral, "b.csv"); });
  EXPECT_NE(msg.find("--neutral"), std::string::npos) << msg;
  EXPECT_NE(msg.find("records no neutral"), std::string::npos) << msg;
}

TEST(Neutral, TheModelFileKeepsItAndOldFilesLoadWithout) {
  const retarget::Sequence a = take_with_rest();
  const std::vector<int> rows = {0, 15, 25, 39};
  Eigen::MatrixXd Y(4, 1);
  for (int r = 0; r < 4; ++r) Y(r, 0) = a.values(rows[r], 0);
  retarget::FitSpec spec;
  spec.method = "rls-none-linear";
  const retarget::Model plain = retarget::fit_method(a, rows, Y, {"ctrl"}, spec).model;
  const std::string plain_text = retarget::model_to_json_text(plain, {});
  EXPECT_EQ(plain_text.find("neutral"), std::string::npos);
  EXPECT_NE(plain_text.find("\"version\": 1"), std::string::npos);
  EXPECT_EQ(retarget::model_from_json_text(plain_text, "m.json").neutral.size(), 0);

  spec.neutral = retarget::parse_neutral("5", "--neutral");
  const retarget::Model with = retarget::fit_method(a, rows, Y, {"ctrl"}, spec).model;
  EXPECT_TRUE(with.neutral == a.values.row(5));
  const std::string text = retarget::model_to_json_text(with, {});
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  EXPECT_TRUE(back.neutral == with.neutral);
  EXPECT_EQ(retarget::model_to_json_text(back, {}), text);  // save -> load -> save: same bytes
  // The same for method auto, whose neutral sits beside its parts.
  spec.method = "auto";
  const retarget::Model automatic = retarget::fit_method(a, rows, Y, {"ctrl"}, spec).model;
  const retarget::Model auto_back =
      retarget::model_from_json_text(retarget::model_to_json_text(automatic, {}), "m.json");
  EXPECT_TRUE(auto_back.neutral == a.values.row(5));

  // A neutral of the wrong length is refused with its key.
  std::string bad = text;
  const size_t at = bad.find("\"neutral\"");
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, 9, "\"neutral\": [1],\n \"unused\"");
  const std::string msg = message_of([&] { retarget::model_from_json_text(bad, "m.json"); });
  EXPECT_NE(msg.find("key 'neutral'"), std::string::npos) << msg;
}
