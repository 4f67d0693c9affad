#include "retarget/track_diff.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace retarget {

namespace {

std::string list_frames(const std::vector<int64_t>& frames) {
  std::string s;
  for (size_t i = 0; i < frames.size() && i < 5; ++i)
    s += (i ? ", " : "") + std::to_string(frames[i]);
  if (frames.size() > 5) s += ", ...";
  return s;
}

}  // namespace

TrackDiff diff_tracks(const Sequence& expected, const Sequence& actual, double tolerance) {
  TrackDiff d;
  d.tolerance = tolerance;
  std::vector<Eigen::Index> expected_column, actual_column;
  for (const std::string& c : expected.channels) {
    const int k = actual.channel_index(c);
    if (k < 0) {
      d.missing_channels.push_back(c);
    } else {
      d.channels.push_back({c, 0.0, -1, -1});
      expected_column.push_back(expected.channel_index(c));
      actual_column.push_back(k);
    }
  }
  for (const std::string& c : actual.channels) {
    if (expected.channel_index(c) < 0) d.extra_channels.push_back(c);
  }
  // Rows paired by frame number (both lists increase).
  size_t i = 0, j = 0;
  const auto& fe = expected.frames;
  const auto& fa = actual.frames;
  while (i < fe.size() || j < fa.size()) {
    if (j >= fa.size() || (i < fe.size() && fe[i] < fa[j])) {
      d.missing_frames.push_back(fe[i++]);
      continue;
    }
    if (i >= fe.size() || fa[j] < fe[i]) {
      d.extra_frames.push_back(fa[j++]);
      continue;
    }
    const int re = static_cast<int>(i), ra = static_cast<int>(j);
    const int64_t frame = fe[i];
    ++i;
    ++j;
    const bool ve = expected.is_valid(re), va = actual.is_valid(ra);
    if (ve != va) d.validity_changed.push_back(frame);
    if (!ve && !va) continue;
    for (size_t c = 0; c < d.channels.size(); ++c) {
      double diff =
          std::abs(expected.values(re, expected_column[c]) - actual.values(ra, actual_column[c]));
      if (std::isnan(diff)) diff = INFINITY;  // a NaN on one side is as far as it gets
      TrackChannelDiff& ch = d.channels[c];
      if (ch.max_frame < 0 || diff > ch.max_abs) {
        ch.max_abs = diff;
        ch.max_frame = frame;
      }
      if (diff > tolerance && ch.first_failing_frame < 0) {
        ch.first_failing_frame = frame;
        if (d.first_failing_frame < 0 || frame < d.first_failing_frame) {
          d.first_failing_frame = frame;
          d.first_failing_channel = ch.channel;
        }
      }
    }
  }
  char b[256];
  if (d.first_failing_frame >= 0) {
    double worst = 0.0;
    std::string worst_channel;
    int over = 0;
    for (const auto& ch : d.channels) {
      if (ch.first_failing_frame >= 0) ++over;
      if (ch.max_abs > worst) {
        worst = ch.max_abs;
        worst_channel = ch.channel;
      }
    }
    std::snprintf(b, sizeof b,
                  "%d channel%s over the tolerance %g, first at frame %lld (%s); largest "
                  "|diff| %g (%s)",
                  over, over == 1 ? "" : "s", tolerance,
                  static_cast<long long>(d.first_failing_frame), d.first_failing_channel.c_str(),
                  worst, worst_channel.c_str());
    d.reason = b;
  }
  auto add = [&](const std::string& r) { d.reason += (d.reason.empty() ? "" : "; ") + r; };
  if (!d.missing_channels.empty()) {
    add(std::to_string(d.missing_channels.size()) + " channels missing from actual (" +
        d.missing_channels.front() + (d.missing_channels.size() > 1 ? ", ...)" : ")"));
  }
  if (!d.extra_channels.empty()) {
    add(std::to_string(d.extra_channels.size()) + " channels only in actual (" +
        d.extra_channels.front() + (d.extra_channels.size() > 1 ? ", ...)" : ")"));
  }
  if (!d.missing_frames.empty()) {
    add(std::to_string(d.missing_frames.size()) + " frames missing from actual (" +
        list_frames(d.missing_frames) + ")");
  }
  if (!d.extra_frames.empty()) {
    add(std::to_string(d.extra_frames.size()) + " frames only in actual (" +
        list_frames(d.extra_frames) + ")");
  }
  if (!d.validity_changed.empty()) {
    add(std::to_string(d.validity_changed.size()) + " frames valid on one side only (" +
        list_frames(d.validity_changed) + ")");
  }
  d.passed = d.reason.empty();
  return d;
}

}  // namespace retarget
