// `rigmap run` and `rigmap encode`: the stages of a job (stages.h) in order, the manifest of what
// they read and wrote, and the frames of a finished clip joined into a video.
#include "pipeline/run_job.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "pipeline/diff.h"
#include "pipeline/job_paths.h"
#include "pipeline/manifest.h"
#include "pipeline/report.h"
#include "pipeline/review_sidecar.h"
#include "pipeline/stages.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/frame_sink.h"
#include "render/image_io.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"

namespace pipeline {
namespace fs = std::filesystem;

retarget::Sequence load_source(const JobSpec& job) {
  const std::string path = resolve(job, job.source);
  retarget::Sequence source = rig::load_sequence(path, job.source_read);
  retarget::check_solver_range(source, path);
  return source;
}

void run_job(const JobSpec& job, const RunOptions& options) {
  if (options.stage != "fit" && options.stage != "render" && options.stage != "all") {
    throw UsageError("--stage '" + options.stage + "' (expected fit, render or all)");
  }
  check_job(job);
  check_job_outputs(job, options.out_dir, options.stage);  // inside the folder, and writable
  fs::create_directories(options.out_dir);
  const auto start = std::chrono::steady_clock::now();
  Manifest manifest("run");
  manifest.set("job", job.to_json());
  manifest.set("stage", options.stage);
  if (!job.path.empty()) manifest.add_input("job", job.path);
  manifest.add_input("source", resolve(job, job.source));
  manifest.add_input("character", resolve(job, job.character));
  if (!job.source_rig.empty()) manifest.add_input("source_rig", resolve(job, job.source_rig));
  if (!job.source_video.empty()) manifest.add_input("source_video", resolve(job, job.source_video));
  if (!job.audio.empty()) manifest.add_input("audio", resolve(job, job.audio));

  const retarget::Sequence src = load_source(job);
  say(
      options, "source: " + job.source + ": " + std::to_string(src.num_frames()) + " frames (" +
                   std::to_string(src.num_valid()) + " valid), " +
                   std::to_string(src.num_channels()) + " channels, " +
                   [&] {
                     char rate[32];
                     std::snprintf(rate, sizeof rate, "%.3g", src.fps);
                     return std::string(rate);
                   }() +
                   " fps");
  for (const std::string& note : src.notes) {
    if (note.rfind("scale: ", 0) == 0) say(options, "source: " + note);
  }
  if (options.stage != "render") fit_stage(job, options, src, manifest);
  if (options.stage != "fit") render_stage(job, options, src, manifest);

  std::string name = "manifest";
  if (options.stage != "all") name += "-" + options.stage;
  if (options.selection.shards > 1) name += "-shard" + std::to_string(options.selection.shard);
  const std::string manifest_path = (fs::path(options.out_dir) / (name + ".json")).string();
  manifest.set("seconds", seconds_since(start));
  manifest.write(manifest_path);
  say(options, "wrote " + options.out_dir + " (" + manifest_path + ") in " +
                   format_duration(seconds_since(start)));
}

void encode_clip(const std::string& dir, const std::string& out_path,
                 const EncodeOptions& options) {
  const ClipInfo clip = read_clip_info((fs::path(dir) / "clip.json").string());
  check_encode_paths(dir, clip.frames_dir, clip.pattern, out_path);
  render::VideoOptions video;
  video.path = out_path;
  video.fps = render::fps_to_rational(clip.fps);
  video.codec = options.codec;
  video.crf = options.crf;
  video.preset = options.preset;
  video.audio = clip.audio;  // the sound and timecode the fit stage placed (clip.json)
  video.audio_start = clip.audio_start;
  video.timecode = clip.timecode;
  Progress progress(options.global, "encode", static_cast<int64_t>(clip.frames.size()));
  render::encode_image_sequence((fs::path(dir) / clip.frames_dir).string(), clip.pattern,
                                clip.frames, video,
                                [&progress](int64_t done, int64_t) { progress.update(done); });
  progress.finish();
  // The clip is finished: its review sidecar beside the run's other outputs (a farm run's last
  // step is this one).
  if (clip.frames.empty()) return;
  ReviewMedia media;
  media.dir = dir;
  media.movie = out_path;
  media.codec = options.codec;
  render::read_image_size(
      (fs::path(dir) / clip.frames_dir / render::format_frame_name(clip.pattern, clip.frames[0]))
          .string(),
      media.width, media.height);
  write_review_sidecar(clip, media);
}

JobSpec run_job_file(const std::string& path, RunOptions options, const std::string& inputs_under) {
  JobSpec job = read_job(path);
  job.inputs_under = inputs_under;
  if (options.out_dir.empty()) options.out_dir = job.base_dir.empty() ? "." : job.base_dir;
  run_job(job, options);
  if (options.stage != "fit" && options.selection.shards == 1)
    run_job_check(job, options.out_dir, options.global);
  return job;
}

}  // namespace pipeline
