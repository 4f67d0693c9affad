#pragma once
// The stages of `rigmap run` (fit_stage.cpp, render_stage.cpp) and what they share: the
// methods' file names, clip.json (what the fit stage leaves for the render stage and for
// `rigmap encode`) and the job's frame range.

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/frame_selection.h"
#include "pipeline/job.h"
#include "pipeline/manifest.h"
#include "pipeline/run_job.h"
#include "render/clip.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace pipeline {

constexpr const char* kFramePattern = "frame_%05d.png";

double seconds_since(std::chrono::steady_clock::time_point start);
// A line on stderr unless --quiet.
void say(const RunOptions& options, const std::string& line);

// File-system-safe names for the methods' outputs: the method name, made unique by a suffix.
std::vector<std::string> method_slugs(const JobSpec& job);
// How the job's rigs load (its data root, as every other command).
rig::LoadOptions rig_options(const JobSpec& job);

// What a review sidecar (review.json, pipeline/review_sidecar.h) says of the job that made a
// clip: the fit stage keeps it in clip.json, so that `rigmap encode` (a farm run's last step)
// writes the sidecar without the job.
struct ClipReview {
  std::string shot, version;  // review_fields' of the job: shot defaults to the job file's name
  std::string source, character;
  std::vector<std::pair<std::string, std::string>> methods;  // (name, caption) of each
};
ClipReview clip_review_of(const JobSpec& job);

struct ClipInfo {
  double fps = 30.0;
  std::vector<int64_t> frames;
  std::string frames_dir;
  std::string pattern = kFramePattern;
  // Where the mapping guesses: the extrapolation flag of every source frame (retarget::
  // extrapolation over the job's examples) and the labelled frames' numbers.
  std::vector<double> extrapolation;
  std::vector<int64_t> labelled;
  // The video's sound and timecode (VideoOptions): the audio file (absolute), its time at the
  // clip's first frame, and that frame's timecode. The render stage and `rigmap encode` use them.
  std::string audio;
  double audio_start = 0.0;
  std::string timecode;
  ClipReview review;
};
void write_clip_info(const ClipInfo& clip, const std::string& path);
// The clip's timecode and sound (source.audio, else source.video's audio track), placed by
// render::align_audio from the clip's first frame; none for render.frames "extrapolating" (its
// frames are not contiguous). Throws InputError naming the audio when it cannot be placed.
void set_clip_sound(const JobSpec& job, const retarget::Sequence& src, ClipInfo& clip);
// Throws UsageError when missing (run the fit stage first) or not a clip description.
ClipInfo read_clip_info(const std::string& path);

// The frames the job's clip covers (render.frames; all when empty or "extrapolating").
FrameSelection job_selection(const JobSpec& job);
// The rows of `frames` that `selection` takes; with render.frames "extrapolating", only those
// whose flag (one per row) is over 1.
std::vector<int> job_rows(const JobSpec& job, const std::vector<int64_t>& frames,
                          const std::vector<double>& flag, const FrameSelection& selection);

// outputs.figure: the grid of its frames (among `rows`, the clip's; UsageError naming a frame
// that is not) x the clip's panels, as PNG and SVG under `out_dir` (job_review.cpp).
void write_job_figure(const JobSpec& job, render::ClipRenderer& clip, const std::vector<int>& rows,
                      const std::string& out_dir, Manifest& manifest);

void fit_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
               Manifest& manifest);
void render_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
                  Manifest& manifest);

}  // namespace pipeline
