#pragma once
// A job file: the whole pipeline (source -> examples -> fitted methods -> rig -> render -> sinks)
// in one JSON description, what `rigmap run` executes and `rigmap demo` writes. Paths resolve
// relative to the job file's folder. See docs/jobs.md for the format.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/review_options.h"
#include "pipeline/sequence_options.h"
#include "render/look.h"
#include "retarget/method_options.h"
#include "retarget/neutral.h"
#include "sequence/sequence_io.h"

namespace pipeline {

// render.frames for "only the frames whose extrapolation flag is over 1".
constexpr const char* kExtrapolatingFrames = "extrapolating";

struct JobMethod {
  std::string name;        // "<solver>-<regularizer>-<kernel>", e.g. "svr-lle-rbf"
  std::string caption;     // panel caption; default: the name
  nlohmann::json options;  // hyperparameters (alpha, beta, gamma, C, epsilon, neighbors, ...)
  nlohmann::json adjust = nullptr;  // after the model: output -> {gain, offset, min, max, curve}
  std::string mapping{};            // method "mapping": the hand-made map's file (docs/maps.md)
  std::string prior{};              // method "auto": a hand-made map the fit shrinks toward
};

struct JobSpec {
  std::string path;       // the job file itself ("" for a job made in memory)
  std::string base_dir;   // where relative paths resolve
  std::string data_root;  // resolves "data:" paths in rig JSONs

  std::string source;        // a sequence file, or "builtin:performance"
  std::string source_rig;    // rig that shows the source panel ("" = no source panel)
  std::string source_video;  // a video file for the source panel instead of the rig ("" = none)
  // source.fps, source.scale ("auto" or a factor), source.min_confidence, source.face: how the
  // source sequence is read, as --fps, --scale, --min-confidence and --face do on the command line.
  retarget::ReadOptions source_read = default_source_read();
  // source.neutral: "auto" or a frame number; each method's model records the source's neutral,
  // for `rigmap apply --neutral` on other takes (retarget/neutral.h).
  retarget::NeutralSpec neutral;
  // source.audio: the performance's sound in the video ("" = source.video's own, if it has
  // one); source.audio_offset: seconds from the take's first frame to the audio's start (without
  // it, by timecode: render/audio.h).
  std::string audio;
  bool has_audio_offset = false;
  double audio_offset = 0.0;

  std::string character;     // rig spec of the retargeted character
  std::string examples;      // an examples CSV, or "" when suggest_examples > 0
  int suggest_examples = 0;  // pick this many frames with `suggest` ...
  std::string artist;        // ... and pose them with this (only "builtin:artist")

  std::vector<JobMethod> methods;

  // Outputs, relative to the output folder.
  std::string video = "comparison.mp4";  // "" = none
  std::string frames_dir = "frames";     // "" = no PNG frames
  std::string sheet = "sheet.png";       // "" = none
  std::string tracks_dir = "tracks";
  std::string models_dir = "models";
  std::string gltf_dir;  // "" = none; else a glTF clip of the character per method (<method>.glb)

  // Rendering.
  int width = 320, height = 320;  // one panel
  std::string view = "front";
  std::string look = render::look_style_name(render::kDefaultLookStyle);  // studio or flat
  std::vector<std::string> plot;  // parameter curves in the strip
  std::string codec = "h264";     // h264, or prores (outputs.video must end in .mov)
  int crf = 20;
  std::string preset = "veryfast";
  int sheet_frames = 8;
  int png_compression = 1;
  std::string gl = "osmesa";
  std::string frames;  // "A-B": the clip is these source frames only ("" = all); or
                       // "extrapolating": the frames whose extrapolation flag is over 1
  std::string truth;   // the character's true track: a truth panel and error views ("" = none)
  double error_max_mm = 0.0;  // the error views' scale (0: from the clip)

  // Review clips: render.slate (a first frame naming the clip) and render.burnins (text in the
  // frame's corners), both off by default, and the fields they show (job_review.cpp). The shot
  // "" is the job file's name.
  ReviewOptions review;
  // outputs.figure: a grid of chosen frames x the clip's panels, for a paper (render/figure.h).
  struct Figure {
    std::string png, svg, pdf;    // output files ("" = none of that kind)
    std::vector<int64_t> frames;  // source frame numbers; empty: `count` spread over the clip
    int count = 4;
    std::string title;
    bool enabled() const { return !png.empty() || !svg.empty() || !pdf.empty(); }
  } figure;

  nlohmann::json check;  // "check": compare the frames with a reference after rendering (diff.h)
  // Not part of the file: `rigmap run --inputs-under DIR`; every input must resolve under it.
  std::string inputs_under;

  nlohmann::json to_json() const;  // the job as a file would hold it (paths as given)
};

// Reads and checks a job file. Every problem (a missing file, an unknown method, a bad size) is
// collected and reported at once in one UsageError, before any work starts.
JobSpec read_job(const std::string& path);
// Checks a job made in memory the same way; throws UsageError listing every problem.
void check_job(const JobSpec& job);
// Appends each problem of `job` (missing files, unknown methods and options, bad sizes, its check
// block, --inputs-under) to `problems` (job_problems.cpp).
void collect_job_problems(const JobSpec& job, std::vector<std::string>& problems);
// render.slate and render.burnins of `render`, outputs.figure of `outputs` (either may be null),
// into `job`; each problem appended (job_review.cpp).
void read_review_keys(const nlohmann::json& render, const nlohmann::json& outputs, JobSpec& job,
                      std::vector<std::string>& problems);
void review_keys_to_json(const JobSpec& job, nlohmann::json& j);
// What the job's slate and burn-ins name: the shot (the job file's name), its source and
// character, its methods' captions.
ReviewSubject review_subject(const JobSpec& job);
// "builtin:..." names a built-in (a face, the take, the artist), not a path.
inline bool is_builtin_spec(const std::string& spec) { return spec.rfind("builtin:", 0) == 0; }
// The fit and smoothing of job.methods[i] through retarget's one option parser; each problem
// (an unknown method or option, a wrong type, a value out of range) appended, named by its path
// ("methods[0].options.alpha"); its "adjust" read into settings.spec.adjustments the same way
// ("methods[0].adjust.mouth_open.gain").
retarget::MethodSettings method_settings(const JobMethod& method, size_t index,
                                         std::vector<std::string>& problems);
// Appends "<where><key>: unknown key" for each key of `object` not in `known` (`where` is the
// object's path with its trailing dot: "", "render.", "methods[2].").
void check_known_keys(const nlohmann::json& object, const std::string& where,
                      const std::vector<const char*>& known, std::vector<std::string>& problems);
// Throws UsageError listing `problems` as the job's (the format read_job and check_job use).
[[noreturn]] void throw_job_problems(const JobSpec& job, const std::vector<std::string>& problems);
// Resolves a path of the job against its folder (absolute and "builtin:" specs stay as they are).
std::string resolve(const JobSpec& job, const std::string& path);

}  // namespace pipeline
