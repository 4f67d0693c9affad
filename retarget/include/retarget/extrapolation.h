#pragma once
// The extrapolation flag: how far each frame lies outside what the labelled frames cover.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace retarget {

// The labels' spread s: for each labelled row i of X (N x D), the Euclidean distance (square root
// of the sum of squared differences) to the nearest OTHER labelled row at a nonzero distance;
// s = the median of these values over the labelled rows that have one (the mean of the two middle
// values when their number is even). Labelled rows with identical content (held poses) therefore
// do not shrink s to 0.
// labels: row indices into X. Throws retarget::InputError (file "examples") when a label is out of
// range or repeated, or when fewer than 2 labelled rows differ (no spread to measure).
double label_spread(const Eigen::MatrixXd& X, const std::vector<int>& labels);

// Per row r of X: e_r = min over labelled rows j of |x_r - x_j| / s, with s = label_spread(X,
// labels). e = 0 on a labelled frame; e > 1 means "farther from every example than the examples
// typically are from each other": the mapping is extrapolating there.
// Rows with valid[r] == 0 (valid empty = all valid; else N entries) get the value of the nearest
// valid row in row order (ties to the earlier row), as the retargeted output does for them.
// Returns an N-vector, finite everywhere.
// Throws retarget::InputError as label_spread does, and when a label is on an invalid row or a
// valid row holds a non-finite value.
Eigen::VectorXd extrapolation(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                              const std::vector<uint8_t>& valid = {});

}  // namespace retarget
