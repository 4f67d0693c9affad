#pragma once
// Between sequences and a fitted mapping (retarget/model.h): the model's inputs taken from a
// performance by channel name, and its outputs written back as a track with the performance's
// frames.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retarget/model.h"
#include "sequence/sequence.h"

namespace retarget {

// The performance's valid flags, one per frame (all 1 when it marks none).
std::vector<uint8_t> valid_flags(const Sequence& performance);

// N x D: the columns of `performance` that the model was fitted on, by name and in the model's
// order (a model without channel names takes the performance's columns as they are). Throws
// InputError naming `performance_file` when channels are missing or their number differs.
Eigen::MatrixXd model_inputs(const Model& model, const Sequence& performance,
                             const std::string& performance_file);

// The track of `values` (N x channels) on the performance's frames, frame rate and timecodes,
// every frame valid (invalid frames were filled with the nearest valid frame's result).
Sequence output_track(const Sequence& performance, const Eigen::MatrixXd& values,
                      const std::vector<std::string>& channels);

}  // namespace retarget
