#pragma once
// The main job: fit the methods of a job on its source and examples, then render the comparison
// clip (source | one panel per method) into frames, a video and a contact sheet. Stages can run
// apart (`--stage fit` once, then `--stage render` on any number of shards), and a rerun skips
// frames that are already complete.

#include <cstdint>
#include <functional>
#include <string>

#include "pipeline/frame_selection.h"
#include "pipeline/global.h"
#include "pipeline/job.h"
#include "sequence/sequence.h"

namespace pipeline {

struct RunOptions {
  std::string out_dir;        // where every output goes (created when missing)
  std::string stage = "all";  // "fit", "render" or "all"
  FrameSelection selection;   // --frames, --every, --shard (render stage)
  bool force = false;         // redo frames that exist
  GlobalOptions global;
  // Called as work completes: ("fit", methods fitted, methods) after each method, ("render",
  // frames done, frames) as the clip renders. Besides the progress line, not instead of it.
  std::function<void(const std::string& stage, int64_t done, int64_t total)> progress;
};

// The job's source performance (a file, or builtin:performance).
retarget::Sequence load_source(const JobSpec& job);

// Runs the stages of `options.stage`, writing `manifest.json` (or manifest-<stage>[-shard].json)
// into the output folder. Prints what was written and how long each stage took unless quiet.
void run_job(const JobSpec& job, const RunOptions& options);

// `rigmap run JOB` and rigmap.run_job, so that they cannot differ: reads and checks the job file
// at `path` (read_job; --inputs-under `inputs_under`), runs it into options.out_dir (""; the job
// file's folder), then, when the run rendered the whole clip (not --stage fit, not a shard), its
// "check" (run_job_check: DifferenceFound on a fail). Returns the job as run.
JobSpec run_job_file(const std::string& path, RunOptions options,
                     const std::string& inputs_under = "");

// Joins the frames of a rendered clip (all shards) into a video (H.264 or ProRes; .mp4 or .mov)
// and writes the folder's review sidecar (review_sidecar.h). `dir` is the run's output folder (it
// holds clip.json). Throws UsageError listing the missing frames when any is missing.
struct EncodeOptions {
  std::string codec = "h264";
  int crf = 20;
  std::string preset = "veryfast";
  GlobalOptions global;
};
void encode_clip(const std::string& dir, const std::string& out_path, const EncodeOptions& options);

}  // namespace pipeline
