#pragma once
// Strategies for suggesting which frames to pose (rigmap suggest --strategy NAME). Every one is
// deterministic (ties to the lower row), extends a set of frames already labelled, never picks
// an invalid row or a labelled one, and returns the new rows in the order chosen (most useful
// first). Validation of the arguments is suggest_frames' (retarget/suggest.h).
//
//   farthest  farthest-point sampling in X (retarget/farthest_point.h): each next frame is the one
//             farthest from all chosen so far. Covers the extremes; blind to how often a pose
//             occurs and to which directions a linear fit already determines.
//   medoids   greedy facility location (k-medoids objective): each next frame is the one that most
//             lowers sum over frames of the distance to their nearest chosen frame. Representative
//             frames; at N > 2000 the candidates and the frames summed over are every
//             ceil(N/2000)-th valid row (a deterministic stride), so it stays under a second.
//   ted       transductive experimental design (Yu, Bi & Tresp, ICML 2006), sequential form, on
//             the linear kernel of the range-scaled, centred frames (the features `auto` fits
//             on): pick x maximizing |K_{:,x}|^2 / (k(x,x) + mu), then deflate
//             K <- K - K_{:,x} K_{x,:} / (k(x,x) + mu). In feature space K = Z A Z^T with A
//             (D x D) starting at I, so each step is O(N D^2). mu = ted_mu x the mean of |z|^2.
//             Picks the frames that most reduce the predictive variance of a ridge fit on every
//             frame: informative and representative at once.
//   coverage  per-channel range coverage: each next frame maximizes the sum over channels of the
//             distance (in units of that channel's range over the valid frames) from its value to
//             the nearest value of that channel among the chosen frames; the first one the sum of
//             distances to the channels' medians. Constant channels count for nothing.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace retarget {

enum class SuggestStrategy { kFarthest, kMedoids, kTed, kCoverage };

std::string strategy_name(SuggestStrategy s);
// Throws InputError("--strategy") for an unknown name.
SuggestStrategy parse_strategy(const std::string& name);
std::vector<std::string> strategy_names();

// The strategies' own parameters.
struct SuggestOptions {
  SuggestStrategy strategy = SuggestStrategy::kMedoids;  // the default (docs/benchmarks.md)
  double ted_mu = 0.01;  // ted: mu relative to the mean squared norm of the centred features
};

// Rows to add (k of them), given `labelled` (rows already labelled, 0/1 per row) and valid flags
// (N, 1 = usable). Assumes the arguments were checked (k <= number of eligible rows).
std::vector<int> suggest_with_strategy(const Eigen::MatrixXd& X, int k,
                                       const std::vector<uint8_t>& valid,
                                       const std::vector<int>& existing,
                                       const SuggestOptions& options);

// Per-column scale: 1 / (max - min) over the valid rows, 0 for a column constant there. The
// range scaling of `auto` and of `ted`.
Eigen::RowVectorXd range_scale(const Eigen::MatrixXd& X, const std::vector<uint8_t>& valid);

}  // namespace retarget
