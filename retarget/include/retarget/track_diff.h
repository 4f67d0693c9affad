#pragma once
// Comparing two parameter tracks (`rigmap diff expected.csv actual.csv`): pixels may change with
// the Mesa version, the numbers a mapping writes must not. Channels are paired by exact name and
// frames by frame number; a channel passes when every paired frame is within `tolerance`
// (absolute) of the expected value.

#include <cstdint>
#include <string>
#include <vector>

#include "sequence/sequence.h"

namespace retarget {

struct TrackChannelDiff {
  std::string channel;
  double max_abs = 0.0;              // largest |expected - actual| over the paired frames
  int64_t max_frame = -1;            // the frame where it is (-1 when no frame is paired)
  int64_t first_failing_frame = -1;  // the first frame over the tolerance, -1 when none
};

struct TrackDiff {
  double tolerance = 0.0;
  std::vector<TrackChannelDiff> channels;     // the channels both have, in the expected order
  std::vector<std::string> missing_channels;  // only in expected
  std::vector<std::string> extra_channels;    // only in actual
  std::vector<int64_t> missing_frames;        // only in expected
  std::vector<int64_t> extra_frames;          // only in actual
  std::vector<int64_t> validity_changed;      // paired frames valid on one side only
  int64_t first_failing_frame = -1;           // over all channels (-1 when none)
  std::string first_failing_channel;          // a channel over the tolerance at that frame
  bool passed = true;  // no channel over the tolerance, nothing missing, extra or changed
  std::string reason;  // why it did not pass ("" when it passed)
};

// Compares `actual` with `expected`. A frame marked invalid on both sides is not compared (its
// values are placeholders). tolerance >= 0.
TrackDiff diff_tracks(const Sequence& expected, const Sequence& actual, double tolerance);

}  // namespace retarget
