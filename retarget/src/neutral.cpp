// A take's neutral and the calibration of one take onto another (retarget/neutral.h).
#include "retarget/neutral.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sequence/error.h"

namespace retarget {

std::string NeutralSpec::text() const {
  switch (kind) {
    case Kind::kAuto:
      return "auto";
    case Kind::kFrame:
      return std::to_string(frame);
    case Kind::kNone:
      break;
  }
  return "";
}

NeutralSpec parse_neutral(const std::string& text, const std::string& where) {
  NeutralSpec spec;
  spec.where = where;
  if (text == "auto") {
    spec.kind = NeutralSpec::Kind::kAuto;
    return spec;
  }
  // A frame number: digits only (no sign, no fraction, no exponent), small enough for int64.
  const bool digits =
      !text.empty() && text.size() <= 18 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) {
    throw InputError("", where,
                     "expected \"auto\" or a frame number (an integer >= 0), found '" + text + "'");
  }
  spec.kind = NeutralSpec::Kind::kFrame;
  spec.frame = std::stoll(text);
  return spec;
}

Eigen::RowVectorXd estimate_neutral(const Eigen::MatrixXd& X, const std::vector<uint8_t>& valid,
                                    const NeutralOptions& options) {
  std::vector<int> rows;
  for (int i = 0; i < static_cast<int>(X.rows()); ++i) {
    if (valid.empty() || valid[static_cast<size_t>(i)]) rows.push_back(i);
  }
  if (rows.empty()) throw InputError("no valid frame to estimate the neutral from");
  const Eigen::VectorXd activity = X.cwiseAbs().rowwise().sum();
  std::stable_sort(rows.begin(), rows.end(),
                   [&](int a, int b) { return activity(a) < activity(b); });
  const double share = std::clamp(options.rest_fraction, 0.0, 1.0);
  const size_t k = std::max<size_t>(
      1, std::min(rows.size(),
                  static_cast<size_t>(std::ceil(share * static_cast<double>(rows.size())))));
  const size_t at = static_cast<size_t>(
      std::floor(std::clamp(options.quantile, 0.0, 1.0) * static_cast<double>(k - 1)));
  Eigen::RowVectorXd neutral(X.cols());
  std::vector<double> column(k);
  for (long j = 0; j < X.cols(); ++j) {
    for (size_t r = 0; r < k; ++r) column[r] = X(rows[r], j);
    std::nth_element(column.begin(), column.begin() + static_cast<long>(at), column.end());
    neutral(j) = column[at];
  }
  return neutral;
}

Eigen::RowVectorXd take_neutral(const Eigen::MatrixXd& X, const Sequence& take,
                                const NeutralSpec& spec, const std::string& take_file) {
  if (spec.kind == NeutralSpec::Kind::kAuto) {
    return estimate_neutral(X, take.valid);
  }
  const int row = take.row_of_frame(spec.frame);
  if (row < 0) {
    throw InputError("", spec.where,
                     "frame " + spec.text() + " is not a frame of " + take_file + " (frames " +
                         (take.frames.empty() ? std::string("none")
                                              : std::to_string(take.frames.front()) + ".." +
                                                    std::to_string(take.frames.back())) +
                         ")");
  }
  if (!take.is_valid(row)) {
    throw InputError("", spec.where,
                     "frame " + spec.text() + " of " + take_file +
                         " is a frame where tracking was lost: name a valid frame, or auto");
  }
  return X.row(row);
}

Eigen::MatrixXd calibrate(const Eigen::MatrixXd& X, const Eigen::RowVectorXd& take_neutral,
                          const Eigen::RowVectorXd& fit_neutral) {
  const Eigen::RowVectorXd delta = fit_neutral - take_neutral;
  return X.rowwise() + delta;
}

Eigen::MatrixXd calibrated_inputs(const Model& model, const Eigen::MatrixXd& X,
                                  const Sequence& take, const NeutralSpec& spec,
                                  const std::string& take_file) {
  if (!spec.enabled()) return X;
  if (model.neutral.size() != X.cols()) {
    throw InputError("", spec.where,
                     spec.text() +
                         ": the model records no neutral of its fit take (fit it with --neutral, "
                         "a job's source.neutral or fit(neutral=...))");
  }
  return calibrate(X, take_neutral(X, take, spec, take_file), model.neutral);
}

}  // namespace retarget
