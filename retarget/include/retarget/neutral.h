#pragma once
// A take's neutral (its rest pose, 1 x D) and the calibration of one take onto another.
//
// A tracker's resting values drift between sessions by a few hundredths per curve. A model fitted
// on take A records A's neutral (Model::neutral); applied to take B with a neutral, B's inputs are
// moved so that B's neutral lands on A's, per channel, before the model runs:
//
//   X'(i, j) = X(i, j) + (neutral_fit(j) - neutral_take(j))
//
// (written as one added delta, so a take calibrated onto its own neutral is left bit-identical).
// Not clamped: see docs/retargeting.md, "Calibrating the neutral across takes".
//
// The neutral is either a frame of the take (`--neutral 120`: the actor held the rest pose there)
// or `auto`, estimate_neutral() below.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retarget/model.h"
#include "sequence/sequence.h"

namespace retarget {

// What a door asked for: nothing, a frame number of the take, or auto.
struct NeutralSpec {
  enum class Kind { kNone, kFrame, kAuto };
  Kind kind = Kind::kNone;
  int64_t frame = 0;  // kFrame: a frame number of the take (as an examples file names frames)
  std::string where;  // the flag, key or keyword as the user wrote it, for messages

  bool enabled() const { return kind != Kind::kNone; }
  std::string text() const;  // "auto", the frame number, or "" for none
};

// "auto" or a frame number (an integer >= 0). Throws InputError(where, ...) naming the value
// otherwise: "--neutral: expected \"auto\" or a frame number (an integer >= 0), found 'x'".
NeutralSpec parse_neutral(const std::string& text, const std::string& where);

// The auto estimator's constants, chosen on the tuning half of the fidelity benchmark's
// cross-take cases (docs/benchmarks.md): a low quantile follows a tracker's offset and is stable
// across takes of one actor, where the median of the resting frames follows what they express.
struct NeutralOptions {
  double rest_fraction = 0.1;  // the share of the valid frames that counts as resting
  double quantile = 0.05;      // per channel, this quantile over the resting frames
};

// The auto estimator. Each valid frame's activity is the sum of its values' magnitudes (a
// tracker's coefficients grow from 0 with expression, its head and eye angles from 0 straight
// ahead: ARKit, Live Link Face, MediaPipe); the resting frames are the ceil(rest_fraction x valid)
// frames of least activity (ties: the earlier row), and the neutral of channel j is the
// `quantile` of channel j over them (the order statistic at floor(quantile x (k - 1)) of the k
// sorted values). Deterministic. X: N x D; valid: N flags (empty = all valid). Throws InputError
// when no frame is valid.
Eigen::RowVectorXd estimate_neutral(const Eigen::MatrixXd& X, const std::vector<uint8_t>& valid,
                                    const NeutralOptions& options = {});

// The neutral of a take whose model inputs are X (N x D, rows as take's frames): the row of
// spec.frame, or estimate_neutral(). Throws InputError naming spec.where and the value when the
// frame is not a frame of the take or is a frame where tracking was lost.
Eigen::RowVectorXd take_neutral(const Eigen::MatrixXd& X, const Sequence& take,
                                const NeutralSpec& spec, const std::string& take_file);

// X with each row moved by fit_neutral - take_neutral (see the top of this file).
Eigen::MatrixXd calibrate(const Eigen::MatrixXd& X, const Eigen::RowVectorXd& take_neutral,
                          const Eigen::RowVectorXd& fit_neutral);

// What `apply` does with --neutral: X unchanged when the spec is none; else X calibrated from the
// take's neutral onto model.neutral. Throws InputError naming spec.where when the model records
// no neutral (fit without --neutral).
Eigen::MatrixXd calibrated_inputs(const Model& model, const Eigen::MatrixXd& X,
                                  const Sequence& take, const NeutralSpec& spec,
                                  const std::string& take_file);

}  // namespace retarget
