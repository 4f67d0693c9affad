#pragma once
// What `rigmap diff` leaves in its report folder, for people and for CI:
//   report.html   one self-contained page (no network): a summary, a plot of the error over the
//                 clip, the heat scale, and one row per frame, failures first, worst first, with
//                 expected / actual (a toggle, and hovering, swaps them) / diff / heat map and the
//                 figures; the command that re-blesses; the parameter tracks.
//   report.json   every frame's figures and verdict, plus reg-suit's item lists
//                 (failedItems, passedItems, newItems, deletedItems, ...).
//   JUnit XML     (when asked) one test case per frame and per track channel.
//   expected/ actual/ diff/ heat/   PNGs of the frames shown with images (the worst of those
//                 that did not pass);
//                 diff is |a - b| x scale, heat the largest channel error on the heat scale.
//   failing.mp4   the failing frames side by side (expected | actual | diff), when any fails.
//   error_plot.png, heat_scale.png

#include <string>
#include <vector>

#include "render/clip_diff.h"

namespace render {

// One parameter track's comparison, as the report shows it (the comparison is retarget's).
struct DiffReportTrack {
  std::string name;  // e.g. "tracks/svr-lle-rbf.csv"
  Verdict verdict = Verdict::pass;
  std::string reason;    // why it is not a pass
  double tolerance = 0;  // per-channel absolute tolerance
  struct Channel {
    std::string name;
    double max_abs = 0;                // largest |expected - actual|
    int64_t max_frame = -1;            // its frame
    int64_t first_failing_frame = -1;  // first frame over the tolerance, -1 when none
  };
  std::vector<Channel> channels;
};

struct DiffReportOptions {
  std::string out_dir;          // created when missing; "" = only the JUnit file
  std::string junit_path;       // "" = no JUnit file
  DiffThresholds thresholds;    // shown in the report
  int image_frames = 24;        // frames shown with images, the worst first (0 = every frame)
  double diff_scale = 16;       // the diff images' |a - b| x scale
  bool video = true;            // failing.mp4
  double video_fps = 10;        // its rate
  std::string rebless_command;  // shown as the hint to accept the new frames
  std::string title = "rigmap diff";
};

struct DiffReportFiles {
  std::string html, json, junit, video;  // "" when not written
  int frames_with_images = 0;
  int64_t worst_frame = -1;  // the first row (-1 when there are no frames)
};

// The order of the rows: fail, warn, pass; within a verdict, compared frames by RMS error, then
// max error, then share over the threshold (largest first), then the frames of other sizes and
// the missing / extra ones, then by frame number. Returns indices into diff.frames.
std::vector<size_t> worst_first(const ClipDiff& diff);

// Writes the report (every file under a temporary name, renamed when complete). Frames shown
// with images are read again from `expected` and `actual`. Throws rig::InputError when a frame
// cannot be read and std::runtime_error when a file cannot be written.
DiffReportFiles write_diff_report(const FrameSet& expected, const FrameSet& actual,
                                  const ClipDiff& diff, const std::vector<DiffReportTrack>& tracks,
                                  const DiffReportOptions& options);

}  // namespace render
