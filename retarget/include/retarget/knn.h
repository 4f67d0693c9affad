#pragma once
// Exact k nearest neighbours of every row of X among the other rows (docs/retarget-math.md,
// "Neighbourhood graph"): squared distances are sums of squared differences accumulated in
// coordinate order (never |x|^2 + |z|^2 - 2 x.z), so duplicate frames are at exactly 0 and ties
// are exact; a row is excluded from its own list by index (a duplicate row is a neighbour);
// ties go to the lower index. The answer is the same as the brute force's, bit for bit.
//
// Found with a k-d tree built on the (up to 16) principal axes of X (median splits on the widest
// axis; a box's distance there is a lower bound on the true distance, and a box is skipped only
// when it exceeds the current k-th distance by a margin of 1e-9 x the data's squared extent, far
// above any rounding) and partial-distance early exit; the distances themselves are always the
// exact sums on X. Each query first offers the k frames on either side of it in time (a take is a
// time series, so these are usually close and give a tight bound at once); every row is offered
// exactly once, so the order changes nothing but the work. Queries run on worker threads and are
// independent of each other.

#include <Eigen/Core>

namespace retarget {

struct Neighbours {
  // N x k, row i: the neighbours of row i, nearest first (ties by lower index).
  Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> index;
  // N x k, the squared distances that go with `index`.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> distance2;
  int k() const { return static_cast<int>(index.cols()); }
};

// X: N x D. k is clamped to N - 1 (a take with fewer than k + 1 frames uses all the others).
Neighbours nearest_neighbours(const Eigen::MatrixXd& X, int k);

// The O(N^2 D) reference (same rules), for tests and small N.
Neighbours nearest_neighbours_brute_force(const Eigen::MatrixXd& X, int k);

}  // namespace retarget
