#include "pipeline/frame_selection.h"

#include <cerrno>
#include <cstdlib>

#include "pipeline/global.h"

namespace pipeline {
namespace {

bool parse_int(const std::string& text, int64_t& out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  out = value;
  return true;
}

}  // namespace

void parse_frame_range(const std::string& text, FrameSelection& selection) {
  // A leading '-' would be a negative number; frame numbers here are >= 0, so split on the
  // first '-' after position 0.
  const size_t dash = text.find('-', 1);
  int64_t first = 0, last = 0;
  const bool parsed = dash == std::string::npos ? parse_int(text, first) && (last = first, true)
                                                : parse_int(text.substr(0, dash), first) &&
                                                      parse_int(text.substr(dash + 1), last);
  if (!parsed || first < 0 || last < first) {
    throw UsageError("--frames '" + text + "': expected A-B with 0 <= A <= B (or one frame A)");
  }
  selection.first = first;
  selection.last = last;
}

void parse_shard(const std::string& text, FrameSelection& selection) {
  const size_t slash = text.find('/');
  int64_t shard = 0, shards = 0;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), shard) ||
      !parse_int(text.substr(slash + 1), shards) || shards < 1 || shard < 0 || shard >= shards ||
      shards > 100000) {
    throw UsageError("--shard '" + text + "': expected I/N with 0 <= I < N (e.g. 3/8)");
  }
  selection.shard = static_cast<int>(shard);
  selection.shards = static_cast<int>(shards);
}

std::vector<int> select_rows(const std::vector<int64_t>& frames, const FrameSelection& selection) {
  std::vector<int> chosen;
  const int every = selection.every < 1 ? 1 : selection.every;
  int counted = 0;
  for (size_t row = 0; row < frames.size(); ++row) {
    if (frames[row] < selection.first || frames[row] > selection.last) continue;
    if (counted++ % every == 0) chosen.push_back(static_cast<int>(row));
  }
  const size_t count = chosen.size();
  const size_t shards = static_cast<size_t>(selection.shards < 1 ? 1 : selection.shards);
  const size_t begin = count * static_cast<size_t>(selection.shard) / shards;
  const size_t end = count * (static_cast<size_t>(selection.shard) + 1) / shards;
  return std::vector<int>(chosen.begin() + begin, chosen.begin() + end);
}

}  // namespace pipeline
