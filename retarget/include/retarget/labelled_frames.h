#pragma once
// The one validation of labelled frames (an examples file: frame,<param>,... rows that an artist
// posed), used by everything that takes examples: `rigmap retarget`, `rigmap suggest
// --examples`, a job's fit stage.
//
// The rules, each an InputError naming the examples file and the example (1-based, with its
// frame number):
//   - the examples hold at least one rig parameter column (when labels are required at all);
//   - each frame is labelled once;
//   - no example row is marked invalid;
//   - every value is finite (no NaN, no infinity);
//   - the frame is a frame of the source, and the source tracks it (it is valid there);
//   - there are at least `min_labels` examples.

#include <cstddef>
#include <string>
#include <vector>

#include "sequence/sequence.h"

namespace retarget {

// The source row of each example, in the examples' order. `examples_file` and `source_file`
// name the two in messages.
std::vector<int> labelled_rows(const Sequence& source, const Sequence& examples,
                               const std::string& examples_file, const std::string& source_file,
                               size_t min_labels = 2);

}  // namespace retarget
