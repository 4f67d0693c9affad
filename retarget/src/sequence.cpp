#include "retarget/sequence.h"

#include <algorithm>

namespace retarget {

int Sequence::num_valid() const {
  if (valid.empty()) return num_frames();
  return static_cast<int>(values.rows()) -
         static_cast<int>(std::count(valid.begin(), valid.end(), uint8_t{0}));
}

int Sequence::channel_index(const std::string& name) const {
  auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : static_cast<int>(it - channels.begin());
}

int Sequence::row_of_frame(int64_t frame) const {
  auto it = std::lower_bound(frames.begin(), frames.end(), frame);
  return (it == frames.end() || *it != frame) ? -1 : static_cast<int>(it - frames.begin());
}

}  // namespace retarget
