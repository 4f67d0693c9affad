#pragma once
// Exact k nearest neighbours of every row of X among the other rows (retarget/README.md,
// "Neighbourhood graph"): squared distances are sums of squared differences accumulated in
// coordinate order (never |x|^2 + |z|^2 - 2 x.z), so duplicate frames are at exactly 0 and ties
// are exact; a row is excluded from its own list by index (a duplicate row is a neighbour);
// ties go to the lower index. The answer is the same as the brute force's, bit for bit, whatever
// the thread count.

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
