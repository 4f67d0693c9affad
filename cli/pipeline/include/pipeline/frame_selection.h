#pragma once
// Which frames of a clip a run renders: `--frames A-B`, `--every N`, `--shard I/N`.
// Shards are contiguous, deterministic slices of the selected frames, so a farm's job array
// (Slurm, OpenCue, Deadline) renders each frame exactly once and `rigmap encode` joins them.

#include <cstdint>
#include <string>
#include <vector>

namespace pipeline {

struct FrameSelection {
  int64_t first = INT64_MIN;  // inclusive frame numbers (not rows)
  int64_t last = INT64_MAX;
  int every = 1;   // every Nth selected frame, counted from the first selected
  int shard = 0;   // this shard, 0-based
  int shards = 1;  // how many shards
};

// "A-B" (or "A" alone) into selection.first / last; throws UsageError on bad text.
void parse_frame_range(const std::string& text, FrameSelection& selection);
// "I/N" with 0 <= I < N; throws UsageError on bad text.
void parse_shard(const std::string& text, FrameSelection& selection);

// Rows of `frames` (strictly increasing frame numbers) that this run handles, in order.
std::vector<int> select_rows(const std::vector<int64_t>& frames, const FrameSelection& selection);

}  // namespace pipeline
