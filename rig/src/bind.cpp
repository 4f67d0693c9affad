#include "rig/bind.h"

#include "rigmap/error.h"

namespace rig {

std::string BoundTrack::summary(const Rig& rig) const {
  return "drives " + std::to_string(num_bound()) + " of " +
         std::to_string(rig.parameter_names().size()) + " parameters of " + rig.source;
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

}  // namespace rig
