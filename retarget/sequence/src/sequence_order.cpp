#include <algorithm>
#include <numeric>

#include "sequence/sequence.h"

namespace retarget {

void sort_by_frame(Sequence& s) {
  const size_t n = s.frames.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return s.frames[a] < s.frames[b]; });
  if (std::is_sorted(order.begin(), order.end())) return;
  Sequence out = s;
  for (size_t i = 0; i < n; ++i) {
    const size_t from = order[i];
    out.frames[i] = s.frames[from];
    out.values.row(static_cast<long>(i)) = s.values.row(static_cast<long>(from));
    if (s.valid.size() == n) out.valid[i] = s.valid[from];
    if (s.timecodes.size() == n) out.timecodes[i] = s.timecodes[from];
  }
  s = std::move(out);
}

}  // namespace retarget
