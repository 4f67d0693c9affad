#include "sequence/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sequence/error.h"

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

void check_solver_range(const Sequence& s, const std::string& file, double limit) {
  for (int r = 0; r < s.num_frames(); ++r) {
    if (!s.is_valid(r)) continue;
    for (int c = 0; c < s.num_channels(); ++c) {
      const double v = s.values(r, c);
      if (std::isfinite(v) && std::abs(v) <= limit) continue;
      char value[64];
      std::snprintf(value, sizeof value, "%.6g", v);
      const std::string channel =
          c < static_cast<int>(s.channels.size()) ? s.channels[c] : std::to_string(c);
      const std::string frame =
          r < static_cast<int>(s.frames.size()) ? std::to_string(s.frames[r]) : std::to_string(r);
      char range[32];
      std::snprintf(range, sizeof range, "%g", limit);
      throw InputError(file, 0, 0,
                       "channel '" + channel + "', frame " + frame + ": found " + value +
                           ", expected a finite value within +-" + range +
                           " (larger values overflow the fit's squared distances)");
    }
  }
}

}  // namespace retarget
