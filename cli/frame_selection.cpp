#include "frame_selection.h"

#include <cerrno>
#include <cstdlib>

#include "commands.h"

namespace cli {
namespace {

bool parse_int(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  out = v;
  return true;
}

}  // namespace

void parse_frame_range(const std::string& text, FrameSelection& selection) {
  // A leading '-' would be a negative number; frame numbers here are >= 0, so split on the
  // first '-' after position 0.
  const size_t dash = text.find('-', 1);
  int64_t a = 0, b = 0;
  const bool ok = dash == std::string::npos
                      ? parse_int(text, a) && (b = a, true)
                      : parse_int(text.substr(0, dash), a) && parse_int(text.substr(dash + 1), b);
  if (!ok || a < 0 || b < a) {
    throw UsageError("--frames '" + text + "': expected A-B with 0 <= A <= B (or one frame A)");
  }
  selection.first = a;
  selection.last = b;
}

void parse_shard(const std::string& text, FrameSelection& selection) {
  const size_t slash = text.find('/');
  int64_t i = 0, n = 0;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), i) ||
      !parse_int(text.substr(slash + 1), n) || n < 1 || i < 0 || i >= n || n > 100000) {
    throw UsageError("--shard '" + text + "': expected I/N with 0 <= I < N (e.g. 3/8)");
  }
  selection.shard = static_cast<int>(i);
  selection.shards = static_cast<int>(n);
}

std::vector<int> select_rows(const std::vector<int64_t>& frames, const FrameSelection& s) {
  std::vector<int> chosen;
  const int every = s.every < 1 ? 1 : s.every;
  int counted = 0;
  for (size_t r = 0; r < frames.size(); ++r) {
    if (frames[r] < s.first || frames[r] > s.last) continue;
    if (counted++ % every == 0) chosen.push_back(static_cast<int>(r));
  }
  const size_t n = chosen.size(), shards = static_cast<size_t>(s.shards < 1 ? 1 : s.shards);
  const size_t begin = n * static_cast<size_t>(s.shard) / shards;
  const size_t end = n * (static_cast<size_t>(s.shard) + 1) / shards;
  return std::vector<int>(chosen.begin() + begin, chosen.begin() + end);
}

}  // namespace cli
