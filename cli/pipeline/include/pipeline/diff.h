#pragma once
// `rigmap diff` and a job's "check": compare rendered frames (and parameter tracks) with a
// reference, write the report, bless the new frames on request, and say how it went in the
// exit code: 0 pass or warn, 4 differs beyond the thresholds (DifferenceFound), 2 bad input.

#include <string>
#include <vector>

#include "pipeline/global.h"
#include "pipeline/job.h"
#include "render/image_diff.h"

namespace pipeline {

struct DiffOptions {
  std::string expected, actual;  // folders, patterns, videos, images, job folders, or tracks
  std::string report_dir;        // "" = no report folder
  std::string junit;             // "" = no JUnit file
  render::DiffThresholds thresholds;
  bool fail_missing = false;  // missing / extra frames (and tracks) fail instead of warning
  bool update = false;        // bless ACTUAL as the new EXPECTED when they differ
  double tolerance = 1e-6;    // parameter tracks: per-channel absolute tolerance
  int image_frames = 24;      // frames that did not pass shown with images (0 = all)
  double diff_scale = 16;     // diff images: |a - b| x scale
  bool video = true;          // failing.mp4
  int threads = 0;            // 0 = all cores
  std::string rebless;        // the command shown in the report to accept the change
};

// Runs the comparison and prints its summary (unless quiet). Returns the overall verdict;
// throws DifferenceFound (exit 4) after writing everything when it is a fail and not updated.
render::Verdict run_diff(const DiffOptions& options, const GlobalOptions& global);

// The job's "check" block: {"expected": PATH, "fail", "failpercent", "hardfail",
// "allowfailures", "warn", "warnpercent", "hardwarn", "fail_missing", "tolerance", "images",
// "report", "junit"}. Adds every problem to `problems` (read_job reports them with the rest).
void collect_check_problems(const JobSpec& job, std::vector<std::string>& problems);

// After `rigmap run` rendered the whole clip into `out_dir`: compares it with the check's
// reference (a no-op when the job has no check). Throws DifferenceFound on a fail.
void run_job_check(const JobSpec& job, const std::string& out_dir, const GlobalOptions& global);

}  // namespace pipeline
