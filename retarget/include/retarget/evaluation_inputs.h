#pragma once
// Preparing the inputs of an evaluation (retarget/evaluation.h) from sequences: a thinned take,
// the truth aligned with the take's frames, and which channels count as mouth or brow for the
// cross-talk measure.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sequence/sequence.h"

namespace retarget {

// Every k-th frame of `take` (k >= 1; k = 1 gives the take itself), renumbered 0, 1, 2, ... so
// that roughness and cross-talk pairs see neighbours; the frame rate divided by k, timecodes
// dropped.
Sequence every_kth_frame(const Sequence& take, int k);

// truth's rows for each frame of `source` (N x truth channels). Throws InputError naming
// truth_file when a frame of the source has no truth row or a value is not finite.
Eigen::MatrixXd truth_for_frames(const Sequence& source, const Sequence& truth,
                                 const std::string& truth_file);

// Indices of the names whose canonical form (retarget/channel_names.h) is a mouth or jaw channel
// (brow = false) or holds "brow" (brow = true).
std::vector<int> mouth_or_brow_channels(const std::vector<std::string>& names, bool brow);

}  // namespace retarget
