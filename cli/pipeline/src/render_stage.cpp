// The render stage of `rigmap run`: the comparison clip (the source panel, then one panel per
// method, the models applied here so that shards only apply what the fit stage saved) through
// the clip renderer into frames, a video and a contact sheet. A rerun keeps complete frames.
#include <algorithm>
#include <filesystem>
#include <memory>

#include "pipeline/comparison.h"
#include "pipeline/render_options.h"
#include "pipeline/report.h"
#include "pipeline/review_sidecar.h"
#include "pipeline/stages.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/contact_sheet.h"
#include "render/timeline.h"
#include "retarget/fit_track.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/tracks.h"
#include "rig/sequence_source.h"

namespace pipeline {
namespace fs = std::filesystem;

namespace {

// The track a method's saved model makes of the source, as the fit stage made the track it wrote
// (retarget::apply_to_track with the model's own smoothing), so that the panels show that track.
retarget::Sequence method_track(const std::string& model_path, const retarget::Sequence& src) {
  const retarget::Model model = retarget::load_model(model_path);
  if (model.input_dim() != src.num_channels()) {
    throw UsageError(model_path + ": fitted on " + std::to_string(model.input_dim()) +
                     " source channels, the source has " + std::to_string(src.num_channels()));
  }
  const Eigen::MatrixXd values =
      retarget::apply_to_track(model, src.values, src, retarget::model_smooth_seconds(model_path));
  return retarget::output_track(src, values, model.output_channels);
}

bool is_whole_clip(const FrameSelection& selection) {
  const FrameSelection whole;
  return selection.first == whole.first && selection.last == whole.last && selection.every == 1 &&
         selection.shards == 1;
}

}  // namespace

void render_stage(const JobSpec& job, const RunOptions& options, const retarget::Sequence& src,
                  Manifest& manifest) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path base(options.out_dir);
  const ClipInfo clip_info = read_clip_info((base / "clip.json").string());
  std::vector<int64_t> expected;
  for (int r : job_rows(job, src.frames, clip_info.extrapolation, job_selection(job)))
    expected.push_back(src.frames[r]);
  if (clip_info.frames != expected) {
    throw UsageError((base / "clip.json").string() +
                     ": its frames are not this job's (the fit stage ran on another source or "
                     "range; rerun it)");
  }
  if (expected.empty() && job.frames == kExtrapolatingFrames) {
    say(options, "render: no frame extrapolates (every flag is at most 1): nothing to render");
    return;
  }
  // The comparison (pipeline/comparison.h): the source, the methods' tracks, the truth, the
  // guess marks of the fit stage's flag, each method's curves over the whole clip (the same strip
  // for every shard).
  const rig::LoadOptions load = rig_options(job);
  const auto character =
      std::make_shared<const rig::Rig>(rig::load_rig(resolve(job, job.character), load));
  ComparisonSpec spec;
  if (!job.source_video.empty()) {
    spec.source = ComparisonSpec::Source::video;
    spec.source_media = resolve(job, job.source_video);
  } else if (!job.source_rig.empty()) {
    spec.source = ComparisonSpec::Source::performance;
    spec.source_performance = {
        "", std::make_shared<const rig::Rig>(rig::load_rig(resolve(job, job.source_rig), load)),
        src, "source " + job.source};
  }
  const auto slugs = method_slugs(job);
  for (size_t i = 0; i < job.methods.size(); ++i) {
    spec.panels.push_back(
        {job.methods[i].caption, character,
         method_track((base / job.models_dir / (slugs[i] + ".json")).string(), src),
         "method " + slugs[i]});
  }
  if (!job.truth.empty()) {
    spec.truth =
        PosedTrack{"truth", character, rig::load_sequence(resolve(job, job.truth)), "render.truth"};
  }
  spec.error_max_mm = job.error_max_mm;
  if (clip_info.extrapolation.size() == src.frames.size()) {
    spec.extrapolation = clip_info.extrapolation;
    spec.labelled = clip_info.labelled;
  }
  spec.plot = job.plot;
  spec.plot_each_panel = true;
  spec.strip_over_timeline = true;
  spec.look.width = job.width;
  spec.look.height = job.height;
  spec.look.view = render::parse_view_preset(job.view);
  spec.look.style = render::parse_look_style(job.look);
  spec.look.balanced_columns = true;
  spec.review = job.review;
  spec.subject = review_subject(job);
  spec.names.error_max = "render.error_max_mm";
  spec.names.plot = "render.plot";
  if (options.global.verbose)
    spec.on_bound = [&options](const std::string& line) { say(options, line); };
  Comparison comparison = build_comparison(spec);
  const render::GlContext gl(render::parse_gl_backend(job.gl));
  render::ClipRenderer clip(gl, std::move(comparison.panels), std::move(comparison.timeline),
                            comparison.options);

  // Which frames this run renders (the job's range, narrowed by --frames, --every, --shard); a
  // video and a contact sheet only from a run over the whole clip.
  const bool whole_clip = is_whole_clip(options.selection);
  FrameSelection selection = options.selection;
  const FrameSelection clip_range = job_selection(job);
  selection.first = std::max(selection.first, clip_range.first);
  selection.last = std::min(selection.last, clip_range.last);
  render::ClipRun run;
  run.rows = job_rows(job, src.frames, clip_info.extrapolation, selection);
  // The figure from a run over the whole clip, before the clip (a bad frame stops it early).
  if (whole_clip) write_job_figure(job, clip, run.rows, options.out_dir, manifest);
  // The slate heads the video.
  const render::Image slate = job.review.slate ? clip.slate() : render::Image();
  if (job.review.slate) run.lead_in = &slate;
  const std::string frames_dir = (base / clip_info.frames_dir).string();
  fs::create_directories(frames_dir);
  render::ClipOutputOptions output;
  if (!job.frames_dir.empty() || !whole_clip) output.frames_directory = frames_dir;
  output.frame_pattern = clip_info.pattern;
  output.write.png_compression = job.png_compression;
  const std::string video_path = job.video.empty() ? "" : (base / job.video).string();
  if (whole_clip) output.video = video_path;
  output.video_fps = src.fps;
  output.codec = job.codec;
  output.crf = job.crf;
  output.preset = job.preset;
  output.audio = clip_info.audio;
  output.audio_start = clip_info.audio_start;
  output.timecode = clip_info.timecode;
  output.lead_in_frames = job.review.slate ? 1 : 0;
  const render::ClipOutputs outputs =
      render::make_clip_outputs(output, clip.width(), clip.height());
  outputs.attach(run);
  if (!options.force) {
    run.keep_directory = frames_dir;
    run.keep_pattern = clip_info.pattern;
  }
  // Contact sheet: frames evenly spread over the clip.
  std::unique_ptr<render::ContactSheetSink> sheet;
  if (!job.sheet.empty() && whole_clip && !run.rows.empty()) {
    std::vector<int64_t> sheet_frames;
    for (int row : render::spread_rows(run.rows, job.sheet_frames)) {
      sheet_frames.push_back(src.frames[row]);
    }
    render::ContactSheetOptions layout;
    layout.columns = std::min<int>(4, static_cast<int>(sheet_frames.size()));
    layout.title = "rigmap: " + job.source;
    sheet = std::make_unique<render::ContactSheetSink>((base / job.sheet).string(),
                                                       std::move(sheet_frames), layout);
    if (layout.columns > 0) run.sheet = sheet.get();
  }
  Progress progress(options.global, "render", static_cast<int64_t>(run.rows.size()));
  run.progress = [&progress, &options](int64_t done, int64_t total) {
    progress.update(done);
    if (options.progress) options.progress("render", done, total);
  };
  const render::ClipStats stats = clip.run(run);
  if (outputs.video) manifest.add_output(video_path, options.out_dir);
  progress.finish();
  if (sheet && sheet->tiles() > 0)
    manifest.add_output((base / job.sheet).string(), options.out_dir);
  // The review sidecar, once the clip is finished (a shard's run leaves it to `rigmap encode`).
  if (whole_clip && !run.rows.empty()) {
    ReviewMedia media;
    media.dir = options.out_dir;
    if (outputs.video) media.movie = video_path;
    media.codec = job.codec;
    media.width = clip.width();
    media.height = clip.height();
    media.slate = job.review.slate;
    ClipInfo finished = clip_info;
    finished.review = clip_review_of(job);  // the job's fields now, should they have changed
    manifest.add_output(write_review_sidecar(finished, media), options.out_dir);
  }
  manifest.set("renderer", gl.renderer_string());
  manifest.set("render", {{"seconds", seconds_since(start)},
                          {"frames_rendered", stats.rendered},
                          {"frames_skipped", stats.kept},
                          {"frames_dir", clip_info.frames_dir},
                          {"evaluate_seconds", stats.evaluate_seconds},
                          {"draw_seconds", stats.draw_seconds},
                          {"compose_seconds", stats.compose_seconds},
                          {"occlusion_seconds", stats.occlusion_seconds}});
  for (const std::string& line : occlusion_lines(stats, options.global.verbose)) say(options, line);
  if (options.global.verbose) say(options, "renderer: " + gl.renderer_string());
  if (stats.kept > 0) {
    say(options, "render: " + std::to_string(stats.kept) +
                     " frames were already complete and were kept (--force redoes them)");
  }
  if (!video_path.empty() && !whole_clip) {
    say(options, "render: a partial run writes no video; join the shards with: rigmap encode " +
                     options.out_dir + " -o " + video_path);
  }
}

}  // namespace pipeline
