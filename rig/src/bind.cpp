#include "rig/bind.h"

#include <algorithm>
#include <limits>

#include "base/error.h"

namespace rig {

std::string BoundTrack::summary(const Rig& rig) const {
  std::string line = "drives " + std::to_string(num_bound()) + " of " +
                     std::to_string(rig.parameter_names().size()) + " parameters of " + rig.source;
  const std::vector<std::string>& unmatched = unmatched_channels();
  if (unmatched.empty()) return line;
  line += "; channels that drive nothing:";
  const size_t shown = std::min<size_t>(unmatched.size(), 12);
  for (size_t i = 0; i < shown; ++i) line += " " + unmatched[i];
  if (shown < unmatched.size())
    line += " and " + std::to_string(unmatched.size() - shown) + " more";
  return line;
}

BoundTrack bind_track(const retarget::Sequence& track, const Rig& rig,
                      const std::string& track_name) {
  const std::vector<std::string>& names = rig.parameter_names();
  BoundTrack bound;
  bound.binding = retarget::bind_channels(track.channels, names);
  if (bound.num_bound() == 0) {
    throw rigmap::InputError(
        track_name, "",
        "none of its channels names a parameter of the rig '" + rig.source + "' (channels " +
            (track.channels.empty() ? "none" : track.channels.front() + ", ...") + "; parameters " +
            (names.empty() ? "none" : names.front() + ", ...") + ")");
  }
  const Eigen::VectorXd defaults = rig.default_parameters();
  bound.parameters.resize(track.num_frames(), defaults.size());
  for (Eigen::Index p = 0; p < defaults.size(); ++p) {
    const int channel = bound.binding.source_of_target[static_cast<size_t>(p)];
    if (channel >= 0) {
      bound.parameters.col(p) = track.values.col(channel);
    } else {
      bound.parameters.col(p).setConstant(defaults[p]);
    }
  }
  return bound;
}

ChannelRanges channel_ranges(const Rig& rig, const std::vector<std::string>& channels) {
  const retarget::ChannelBinding binding = retarget::bind_channels(rig.parameter_names(), channels);
  ChannelRanges ranges;
  const double big = std::numeric_limits<double>::max();
  for (size_t j = 0; j < channels.size(); ++j) {
    const int p = binding.source_of_target[j];
    ranges.min.push_back(p >= 0 ? rig.parameter_min()[static_cast<size_t>(p)] : -big);
    ranges.max.push_back(p >= 0 ? rig.parameter_max()[static_cast<size_t>(p)] : big);
    ranges.bound += p >= 0 ? 1 : 0;
  }
  return ranges;
}

}  // namespace rig
