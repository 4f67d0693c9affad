#pragma once
// Example-frame suggestion: which frames should the artist pose next?

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace retarget {

// Returns the k NEW rows of X (N x D, one frame per row, e.g. Sequence::values) to label next, in
// the order chosen, by farthest-point sampling in X (squared distances as sums of squared
// differences, ties to the lower row):
//  - with no existing labels, the first is the valid row farthest from the mean of the valid rows;
//  - each next one is the valid row whose minimum distance to the rows chosen so far (the
//    existing labels included) is largest.
// Rows with valid[r] == 0 are never suggested (valid empty = all valid; else N entries).
// existing_labels: rows already labelled (e.g. Sequence::row_of_frame of an examples file's
// frames); the suggestion extends that set. A valid row identical to a labelled one can still be
// suggested, but only once every row farther away is taken.
// The result holds row indices, not frame numbers: map them with Sequence::frames.
// Throws retarget::InputError (file "-k" or "examples") when k < 1, when k is larger than the
// number of valid rows not already labelled, when an existing label is out of range, repeated or
// on an invalid row, or when a valid row holds a non-finite value.
std::vector<int> suggest_frames(const Eigen::MatrixXd& X, int k, const std::vector<uint8_t>& valid,
                                const std::vector<int>& existing_labels = {});

struct SuggestOptions;  // retarget/suggest_strategies.h
// The same checks and errors, with a strategy of retarget/suggest_strategies.h (the overload
// above is the `farthest` strategy, the one `rigmap eval`'s "suggested" selection uses).
std::vector<int> suggest_frames(const Eigen::MatrixXd& X, int k, const std::vector<uint8_t>& valid,
                                const std::vector<int>& existing_labels,
                                const SuggestOptions& options);

}  // namespace retarget
