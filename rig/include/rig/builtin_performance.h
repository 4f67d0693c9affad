#pragma once
// The built-in performance and the built-in "artist": what `rigmap demo` runs with no files.
//
// builtin_performance() is a deterministic few-second take of ARKit coefficients (ARKit's camelCase
// names, as the built-in actor's blendshapes are named) that exercises the jaw, smile and frown,
// pucker and funnel, brows, blinks and eye looks, with a little seeded tracker noise.
//
// builtin_artist_pose() stands in for the artist who poses the built-in character on example
// frames: a fixed, smooth, nonlinear mapping from those coefficients to the character's controls
// (mouth_open, smile, brows, blink_L, blink_R, eyes_x, eyes_y, pucker). Channels are looked up
// by canonical name (retarget/channel_names.h), so a Live Link Face take works as well. It is also
// a ground-truth track for every frame, which `rigmap eval` can score methods against.
//
// Both live beside the built-in faces (rig/builtin.h) because they are written for them: the take
// drives builtin_actor() by name, the artist poses builtin_character()'s controls. Commands reach
// the take as "builtin:performance" through rig::load_sequence() (rig/sequence_source.h).

#include <cstdint>
#include <vector>

#include "sequence/sequence.h"

namespace rig {

struct BuiltinPerformanceOptions {
  double seconds = 8.0;  // duration
  double fps = 30.0;     // frame rate
  double noise = 0.01;   // amplitude of the uniform tracker noise added to every channel
  uint64_t seed = 1;     // seed of that noise (SplitMix64)
};

// N x C ARKit coefficients in [0, 1], N = round(seconds * fps), every frame valid.
retarget::Sequence builtin_performance(const BuiltinPerformanceOptions& options = {});

// The character's control values for the given rows of `performance` (which must hold the
// channels of builtin_performance()): a sequence with a `frame` index per row, the
// performance's frame indices of those rows, in increasing order (rows are sorted and repeats
// dropped). rows empty = every frame.
retarget::Sequence builtin_artist_pose(const retarget::Sequence& performance,
                                       const std::vector<int>& rows = {});

}  // namespace rig
