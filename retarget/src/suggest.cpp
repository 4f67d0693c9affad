#include "retarget/suggest.h"

#include <stdexcept>
#include <string>

#include "retarget/suggest_strategies.h"
#include "sequence/error.h"

namespace retarget {

std::vector<int> suggest_frames(const Eigen::MatrixXd& X, int k, const std::vector<uint8_t>& valid,
                                const std::vector<int>& existing_labels) {
  SuggestOptions farthest;
  farthest.strategy = SuggestStrategy::kFarthest;
  return suggest_frames(X, k, valid, existing_labels, farthest);
}

std::vector<int> suggest_frames(const Eigen::MatrixXd& X, int k, const std::vector<uint8_t>& valid,
                                const std::vector<int>& existing_labels,
                                const SuggestOptions& options) {
  const Eigen::Index N = X.rows();
  if (!valid.empty() && static_cast<Eigen::Index>(valid.size()) != N) {
    throw std::invalid_argument("suggest_frames: valid has " + std::to_string(valid.size()) +
                                " entries for " + std::to_string(N) + " rows");
  }
  auto is_valid = [&](Eigen::Index r) { return valid.empty() || valid[r] != 0; };
  if (k < 1) {
    throw InputError("-k", 0, 0, "found " + std::to_string(k) + ", expected at least 1 frame");
  }
  std::vector<uint8_t> labelled(static_cast<size_t>(N), 0);
  for (size_t i = 0; i < existing_labels.size(); ++i) {
    const int r = existing_labels[i];
    const std::string where =
        "existing label " + std::to_string(i + 1) + " (row " + std::to_string(r) + ")";
    if (r < 0 || r >= N) {
      throw InputError(
          "examples", 0, 0,
          where + ": outside the source's rows, expected 0 to " + std::to_string(N - 1));
    }
    if (labelled[r]) throw InputError("examples", 0, 0, where + ": labelled twice");
    if (!is_valid(r)) {
      throw InputError("examples", 0, 0,
                       where + ": an invalid (untracked) frame, expected a valid one");
    }
    labelled[r] = 1;
  }
  Eigen::Index candidates = 0;
  for (Eigen::Index r = 0; r < N; ++r) {
    if (!is_valid(r)) continue;
    if (!X.row(r).allFinite()) {
      throw InputError("source", 0, 0,
                       "row " + std::to_string(r) + " is valid but holds a non-finite value");
    }
    if (!labelled[r]) ++candidates;
  }
  if (k > candidates) {
    throw InputError("-k", 0, 0,
                     "found " + std::to_string(k) + ", but only " + std::to_string(candidates) +
                         " valid frames are not labelled yet (of " + std::to_string(N) +
                         " frames)");
  }
  return suggest_with_strategy(X, k, valid, existing_labels, options);
}

}  // namespace retarget
