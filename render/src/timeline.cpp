#include "render/timeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace render {

ClipTimeline timeline_of(const retarget::Sequence& track) {
  ClipTimeline timeline;
  timeline.frames = track.frames;
  timeline.timecodes = track.timecodes;
  timeline.fps = track.fps;
  return timeline;
}

std::vector<int> spread_rows(const std::vector<int>& rows, int count) {
  std::vector<int> spread;
  const int n = std::min<int>(count, static_cast<int>(rows.size()));
  for (int k = 0; k < n; ++k) {
    spread.push_back(rows[static_cast<size_t>(
        n == 1 ? 0 : std::lround(double(k) * (rows.size() - 1) / (n - 1)))]);
  }
  return spread;
}

double row_seconds(const ClipTimeline& take, int row) {
  const size_t r = static_cast<size_t>(row);
  if (take.timecodes.size() == take.frames.size() && r < take.timecodes.size())
    return take.timecodes[r];
  return r < take.frames.size() ? static_cast<double>(take.frames[r]) / take.fps : 0.0;
}

std::string row_timecode(const ClipTimeline& take, int row, double fps) {
  return format_timecode(std::fmod(std::max(0.0, row_seconds(take, row)), 86400.0), fps);
}

long timecode_rate(double fps) { return std::max(1L, std::lround(fps > 0 ? fps : 30.0)); }

std::string format_timecode(double seconds, double fps) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) seconds = 0.0;
  if (!(fps > 0.0)) fps = 30.0;
  const auto whole = static_cast<long long>(std::floor(seconds + 1e-9));
  int ff = static_cast<int>(std::floor((seconds - static_cast<double>(whole)) * fps + 1e-6));
  const int max_ff = static_cast<int>(std::ceil(fps)) - 1;
  if (ff > max_ff) ff = max_ff;
  char s[48];
  std::snprintf(s, sizeof s, "%02lld:%02lld:%02lld:%02d", whole / 3600, (whole / 60) % 60,
                whole % 60, ff);
  return s;
}

bool parse_timecode(const std::string& text, double fps, long long& frames) {
  int h = 0, m = 0, s = 0, f = 0;
  char sep1 = 0, sep2 = 0, sep3 = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%d%c%d%c", &h, &sep1, &m, &sep2, &s, &sep3, &f, &tail) !=
          7 ||
      h < 0 || m < 0 || s < 0 || f < 0)
    return false;
  frames = ((h * 60LL + m) * 60LL + s) * timecode_rate(fps) + f;
  return true;
}

std::string timecode_frames_before(const std::string& timecode, int frames, double fps) {
  long long n = 0;
  if (frames == 0 || !parse_timecode(timecode, fps, n)) return timecode;
  const long long rate = timecode_rate(fps), day = 86400LL * rate;
  n = ((n - frames) % day + day) % day;
  char text[96];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld:%02lld", n / (3600 * rate),
                n / (60 * rate) % 60, n / rate % 60, n % rate);
  return text;
}

}  // namespace render
