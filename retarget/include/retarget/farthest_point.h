#pragma once
// Farthest-point sampling over the rows of X: the example-frame suggestion and the Nystroem
// landmark rule of the math contract.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace retarget {

// Extends `selected` (row indices of X, N x D) until it holds `count` indices (or every eligible
// row): each step adds the row whose minimum squared distance (a sum of squared differences) to
// the selected rows is largest, ties to the lower index. When `selected` is empty the first row is
// the one farthest from the mean of the eligible rows. Rows with valid[i] == 0 are never added
// (valid empty = all eligible). Returns the selected indices in the order they were chosen.
std::vector<int> farthest_point_sampling(const Eigen::MatrixXd& X, std::vector<int> selected,
                                         int count, const std::vector<uint8_t>& valid = {});

}  // namespace retarget
