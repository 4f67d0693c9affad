#include "retarget/labelled_frames.h"

#include <cstdint>
#include <set>

#include "sequence/error.h"

namespace retarget {

std::vector<int> labelled_rows(const Sequence& source, const Sequence& examples,
                               const std::string& examples_file, const std::string& source_file,
                               size_t min_labels) {
  if (min_labels > 0 && examples.num_channels() < 1) {
    throw InputError(examples_file, 0, 0,
                     "found no rig parameter columns, expected frame,<param>,...");
  }
  std::vector<int> rows;
  std::set<int64_t> seen;
  for (int i = 0; i < examples.num_frames(); ++i) {
    const int64_t frame = examples.frames[static_cast<size_t>(i)];
    const std::string where =
        "example " + std::to_string(i + 1) + " (frame " + std::to_string(frame) + ")";
    if (!seen.insert(frame).second) {
      throw InputError(examples_file, where,
                       "found the frame twice, expected each labelled frame once");
    }
    if (!examples.is_valid(i)) {
      throw InputError(examples_file, where, "marked invalid, expected a posed frame");
    }
    if (!examples.values.row(i).allFinite()) {
      throw InputError(examples_file, where, "found NaN or infinity, expected numbers");
    }
    const int row = source.row_of_frame(frame);
    if (row < 0) {
      throw InputError(examples_file, where,
                       "not a frame of " + source_file + ", expected a frame in " +
                           (source.frames.empty() ? std::string("(none)")
                                                  : std::to_string(source.frames.front()) + ".." +
                                                        std::to_string(source.frames.back())));
    }
    if (!source.is_valid(row)) {
      throw InputError(examples_file, where,
                       "tracking is lost (invalid) on that frame of " + source_file +
                           ", expected a valid frame");
    }
    rows.push_back(row);
  }
  if (rows.size() < min_labels) {
    throw InputError(examples_file, 0, 0,
                     "found " + std::to_string(rows.size()) +
                         " labelled frame(s), expected at least " + std::to_string(min_labels));
  }
  return rows;
}

}  // namespace retarget
