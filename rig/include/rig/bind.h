#pragma once
// A track drives a rig: its channels bound to the rig's parameters by canonical name
// (retarget::bind_channels: case, separators and ARKit sides do not matter), one row of
// parameters per frame of the track. Parameters no channel drives stay at their defaults.
//
//   const rig::BoundTrack bound = rig::bind_track(track, rig, "take.csv");
//   evaluator.evaluate(bound.parameters.row(i).transpose());

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rig/rig.h"
#include "sequence/channel_names.h"
#include "sequence/sequence.h"

namespace rig {

struct BoundTrack {
  // #frames x #P, in rig.parameter_names() order (values as the track holds them: the evaluator
  // clamps them to the ranges).
  Eigen::MatrixXd parameters;
  // For each parameter, the track channel that drives it, or -1; which channels drive nothing and
  // which parameters no channel drives (the binding's report).
  retarget::ChannelBinding binding;

  int num_bound() const { return binding.num_bound(); }
  const std::vector<std::string>& unmatched_channels() const { return binding.unmatched_source; }
  const std::vector<std::string>& undriven_parameters() const { return binding.unmatched_target; }
  // "drives 12 of 53 parameters of builtin:character", then "; channels that drive nothing:"
  // and the first 12 of them ("and N more") when there are any, for a verbose line.
  std::string summary(const Rig& rig) const;
};

// Binds `track` to `rig`. `track_name` names the track in the error (its file, or what it is,
// such as "method rls"). Throws rigmap::InputError naming `track_name` when no channel names a
// parameter of the rig.
BoundTrack bind_track(const retarget::Sequence& track, const Rig& rig,
                      const std::string& track_name);

// The rig's range of each of `channels` (a channel names a parameter as bind_track binds them),
// for retarget::AutoOptions::rig_min / rig_max. A channel that names no parameter gets
// [-max double, max double] (no clamp); `bound` counts the others.
struct ChannelRanges {
  std::vector<double> min, max;
  int bound = 0;
};
ChannelRanges channel_ranges(const Rig& rig, const std::vector<std::string>& channels);

}  // namespace rig
