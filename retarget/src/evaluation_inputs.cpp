#include "retarget/evaluation_inputs.h"

#include "sequence/channel_names.h"
#include "sequence/error.h"

namespace retarget {

Sequence every_kth_frame(const Sequence& take, int k) {
  if (k <= 1) return take;
  Sequence thinned = take;
  std::vector<int> rows;
  for (int r = 0; r < take.num_frames(); r += k) rows.push_back(r);
  thinned.values.resize(static_cast<Eigen::Index>(rows.size()), take.num_channels());
  thinned.frames.clear();
  thinned.valid.clear();
  thinned.timecodes.clear();
  for (size_t i = 0; i < rows.size(); ++i) {
    thinned.values.row(static_cast<Eigen::Index>(i)) = take.values.row(rows[i]);
    thinned.frames.push_back(static_cast<int64_t>(i));
    if (!take.valid.empty()) thinned.valid.push_back(take.valid[static_cast<size_t>(rows[i])]);
  }
  thinned.fps = take.fps / k;
  return thinned;
}

Eigen::MatrixXd truth_for_frames(const Sequence& source, const Sequence& truth,
                                 const std::string& truth_file) {
  Eigen::MatrixXd aligned(source.num_frames(), truth.num_channels());
  for (int r = 0; r < source.num_frames(); ++r) {
    const int64_t frame = source.frames.empty() ? r : source.frames[static_cast<size_t>(r)];
    const int truth_row = truth.row_of_frame(frame);
    if (truth_row < 0) {
      throw InputError(truth_file, 0, 0,
                       "has no frame " + std::to_string(frame) +
                           ", expected a truth value for every frame of the source");
    }
    aligned.row(r) = truth.values.row(truth_row);
  }
  if (!aligned.allFinite()) throw InputError(truth_file, 0, 0, "holds a non-finite value");
  return aligned;
}

std::vector<int> mouth_or_brow_channels(const std::vector<std::string>& names, bool brow) {
  std::vector<int> out;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string c = canonical_channel_name(names[i]);
    const bool is_brow = c.find("brow") != std::string::npos;
    const bool is_mouth = c.rfind("mouth", 0) == 0 || c.rfind("jaw", 0) == 0;
    if (brow ? is_brow : is_mouth) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace retarget
