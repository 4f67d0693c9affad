#include "diff.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "base/atomic_file.h"
#include "render/clip_diff.h"
#include "render/diff_report.h"
#include "retarget/track_diff.h"
#include "sequence/sequence_io.h"

namespace cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool is_track_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const std::string ext = fs::path(path).extension().string();
  if (ext != ".csv" && ext != ".anim") return false;
  return retarget::sniff_sequence_format(path) != retarget::SequenceFormat::kUnknown;
}

render::DiffReportTrack compare_track(const std::string& name, const std::string& expected,
                                      const std::string& actual, const DiffOptions& o) {
  render::DiffReportTrack t;
  t.name = name;
  t.tolerance = o.tolerance;
  const retarget::TrackDiff d = retarget::diff_tracks(retarget::read_sequence(expected),
                                                      retarget::read_sequence(actual), o.tolerance);
  for (const auto& c : d.channels) {
    t.channels.push_back({c.channel, c.max_abs, c.max_frame, c.first_failing_frame});
  }
  t.reason = d.reason;
  const bool only_frames_or_missing = d.first_failing_frame < 0 && d.validity_changed.empty() &&
                                      d.missing_channels.empty() && d.extra_channels.empty();
  t.verdict = d.passed                                      ? render::Verdict::pass
              : (only_frames_or_missing && !o.fail_missing) ? render::Verdict::warn
                                                            : render::Verdict::fail;
  return t;
}

void copy_file(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw UsageError(from + ": cannot be read");
  rigmap::write_file_atomically(to, [&](std::ostream& out) { out << in.rdbuf(); });
}

std::string describe(const render::FrameDiff& f) {
  char b[256];
  if (f.status != render::FrameStatus::compared || f.stats.size_mismatch) {
    std::snprintf(b, sizeof b, "frame %lld: %s: %s", static_cast<long long>(f.frame),
                  render::verdict_name(f.verdict), f.reason.c_str());
  } else {
    std::snprintf(
        b, sizeof b,
        "frame %lld: %s: RMS %.4g, max %.4g at (%d, %d), %.3g%% over -fail, SSIM %.4f%s%s",
        static_cast<long long>(f.frame), render::verdict_name(f.verdict), f.stats.rms_error,
        f.stats.max_error, f.stats.max_x, f.stats.max_y, 100.0 * f.stats.fail_share, f.stats.ssim,
        f.reason.empty() ? "" : ": ", f.reason.c_str());
  }
  return b;
}

}  // namespace

render::Verdict run_diff(const DiffOptions& o, const GlobalOptions& global) {
  const bool tracks_only = is_track_file(o.expected) || is_track_file(o.actual);
  std::error_code ec;
  if (o.update && !tracks_only && !fs::exists(o.expected, ec) &&
      fs::path(o.expected).filename().string().find('%') == std::string::npos) {
    const render::FrameSet actual = render::open_frame_set(o.actual);
    if (actual.kind == render::FrameSet::Kind::job) {
      // A job's output folder makes a reference of the same shape: frames, tracks, manifest.
      fs::create_directories(o.expected);
      if (!actual.files.empty()) {
        render::bless_frames(
            actual, (fs::path(o.expected) / fs::path(actual.directory).filename()).string());
      }
      for (const std::string& t : actual.tracks) {
        const fs::path to =
            fs::path(o.expected) / fs::path(t).parent_path().filename() / fs::path(t).filename();
        fs::create_directories(to.parent_path());
        copy_file(t, to.string());
      }
      for (const char* f : {"clip.json", "manifest.json"}) {
        if (fs::exists(fs::path(o.actual) / f))
          copy_file((fs::path(o.actual) / f).string(), (fs::path(o.expected) / f).string());
      }
    } else {
      render::bless_frames(actual, o.expected);
    }
    if (!global.quiet)
      std::printf("diff: created the reference %s from %s\n", o.expected.c_str(), o.actual.c_str());
    return render::Verdict::pass;
  }
  render::FrameSet expected, actual;
  std::vector<render::DiffReportTrack> tracks;
  std::vector<std::pair<std::string, std::string>> track_pairs;  // actual file -> expected file
  if (tracks_only) {
    if (o.update && !fs::exists(o.expected, ec)) {
      copy_file(o.actual, o.expected);
      return render::Verdict::pass;
    }
    expected.spec = o.expected;
    actual.spec = o.actual;
    tracks.push_back(
        compare_track(fs::path(o.actual).filename().string(), o.expected, o.actual, o));
    track_pairs.emplace_back(o.actual, o.expected);
  } else {
    expected = render::open_frame_set(o.expected);
    actual = render::open_frame_set(o.actual);
    // Tracks of two job folders, paired by file name; one only on one side warns (or fails).
    std::map<std::string, std::pair<std::string, std::string>> by_name;  // expected, actual
    for (const std::string& e : expected.tracks) by_name[fs::path(e).filename()].first = e;
    for (const std::string& a : actual.tracks) by_name[fs::path(a).filename()].second = a;
    const bool both_jobs =
        expected.kind == render::FrameSet::Kind::job && actual.kind == render::FrameSet::Kind::job;
    for (const auto& [name, files] : by_name) {
      if (!files.first.empty() && !files.second.empty()) {
        tracks.push_back(compare_track("tracks/" + name, files.first, files.second, o));
        track_pairs.emplace_back(files.second, files.first);
      } else if (both_jobs) {
        render::DiffReportTrack t;
        t.name = "tracks/" + name;
        t.verdict = o.fail_missing ? render::Verdict::fail : render::Verdict::warn;
        t.reason =
            files.first.empty() ? "not in the expected tracks" : "missing from the actual tracks";
        tracks.push_back(t);
      }
    }
  }
  render::ClipDiffOptions co;
  co.thresholds = o.thresholds;
  co.fail_missing = o.fail_missing;
  co.threads = o.threads;
  const render::ClipDiff clip =
      tracks_only ? render::ClipDiff{} : render::diff_clips(expected, actual, co);

  render::DiffReportOptions ro;
  ro.out_dir = o.report_dir;
  ro.junit_path = o.junit;
  ro.thresholds = o.thresholds;
  ro.image_frames = o.image_frames;
  ro.diff_scale = o.diff_scale;
  ro.video = o.video;
  ro.rebless_command = o.rebless;
  render::DiffReportFiles files;
  if (!o.report_dir.empty() || !o.junit.empty()) {
    files = render::write_diff_report(expected, actual, clip, tracks, ro);
  }

  render::Verdict verdict = clip.verdict;
  int tracks_failed = 0;
  for (const auto& t : tracks) {
    verdict = std::max(verdict, t.verdict);
    tracks_failed += t.verdict == render::Verdict::fail;
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: %zu frames, %d compared (%d passed, %d warned, %d failed), %d missing, %d "
                "extra; %zu tracks, %d failed",
                render::verdict_name(verdict), clip.frames.size(), clip.compared, clip.passed,
                clip.warned, clip.failed, clip.missing, clip.extra, tracks.size(), tracks_failed);
  std::string summary = line;
  if (!global.quiet) {
    std::printf("diff: %s\n", summary.c_str());
    const std::vector<size_t> order = render::worst_first(clip);
    int shown = 0;
    for (size_t i : order) {
      const render::FrameDiff& f = clip.frames[i];
      if (f.verdict == render::Verdict::pass && !global.verbose) break;
      if (shown++ >= (global.verbose ? 1 << 30 : 10)) break;
      std::printf("  %s\n", describe(f).c_str());
    }
    for (const auto& t : tracks) {
      if (t.verdict != render::Verdict::pass || global.verbose) {
        std::printf("  %s: %s%s%s\n", t.name.c_str(), render::verdict_name(t.verdict),
                    t.reason.empty() ? "" : ": ", t.reason.c_str());
      }
    }
    if (!files.html.empty()) std::printf("  report: %s\n", files.html.c_str());
    if (!files.junit.empty()) std::printf("  junit: %s\n", files.junit.c_str());
  }
  const bool changed = verdict != render::Verdict::pass;
  if (o.update && changed) {
    if (!tracks_only && clip.frames.size() > 0) {
      const std::string reference =
          expected.kind == render::FrameSet::Kind::job ? expected.directory : o.expected;
      render::bless_frames(actual, reference);
    }
    for (const auto& [a, e] : track_pairs) copy_file(a, e);
    if (!global.quiet)
      std::printf("diff: blessed %s as the new %s\n", o.actual.c_str(), o.expected.c_str());
    return verdict;
  }
  if (verdict == render::Verdict::fail) {
    throw DifferenceFound(o.actual + " differs from " + o.expected + ": " + summary +
                          (files.html.empty() ? "" : " (see " + files.html + ")"));
  }
  return verdict;
}

}  // namespace cli
