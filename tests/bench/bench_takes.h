#pragma once
// What the benchmarks share about takes.

#include "sequence/sequence.h"

namespace bench {

// Every `every`th frame of `src` (every >= 1), renumbered 0, 1, ..., at fps / every; a kept
// frame keeps its valid flag; timecodes are dropped.
inline retarget::Sequence every_nth(const retarget::Sequence& src, int every) {
  if (every <= 1) return src;
  retarget::Sequence s = src;
  const int n = (src.num_frames() + every - 1) / every;
  s.values.resize(n, src.num_channels());
  s.frames.resize(static_cast<size_t>(n));
  s.valid.assign(static_cast<size_t>(n), 1);
  s.timecodes.clear();
  for (int i = 0; i < n; ++i) {
    s.values.row(i) = src.values.row(i * every);
    s.frames[static_cast<size_t>(i)] = i;
    s.valid[static_cast<size_t>(i)] = src.is_valid(i * every) ? 1 : 0;
  }
  s.fps = src.fps / every;
  return s;
}

}  // namespace bench
