// rigmap subcommands: render, compare (sheet: cmd_sheet.cpp). Each parses its options, binds its
// tracks to their rigs (rig::bind_track) and hands the panels to the clip renderer (render/clip.h).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "pipeline/frame_selection.h"
#include "progress.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/clip_source.h"
#include "render/review.h"
#include "render/timeline.h"
#include "render_flags.h"
#include "retarget/extrapolation.h"
#include "retarget/labelled_frames.h"
#include "rig/sequence_source.h"

namespace fs = std::filesystem;

namespace cli {

using pipeline::add_clip_audio;
using pipeline::apply_review_flags;
using pipeline::clip_options;
using pipeline::clip_output_options;
using pipeline::DrivenRig;
using pipeline::FrameSelection;
using pipeline::gl_backend;
using pipeline::load_driven;
using pipeline::method_panels;
using pipeline::PanelSpec;
using pipeline::parse_frame_range;
using pipeline::parse_panel;
using pipeline::rig_panel;
using pipeline::select_rows;

namespace {

std::vector<int> selected_rows(const retarget::Sequence& track, const std::string& frames,
                               int every) {
  FrameSelection selection;
  if (!frames.empty()) parse_frame_range(frames, selection);
  if (every < 1) throw UsageError("--every must be >= 1");
  selection.every = every;
  std::vector<int> rows = select_rows(track.frames, selection);
  if (rows.empty()) throw UsageError("--frames " + frames + ": selects no frame of the track");
  return rows;
}

// The clip's files (-o, --video) with its sound and timecode, checked before any rendering.
render::ClipOutputOptions output_files(const OutputOptions& output,
                                       const render::ClipTimeline& timeline,
                                       const std::vector<int>& rows, int every,
                                       const std::string& source_video = "") {
  render::ClipOutputOptions files = clip_output_options(output, timeline.fps, every);
  add_clip_audio(files, output, timeline, rows, source_video);
  return files;
}

// Renders `rows` of `clip` into `files` (headed by the slate with --slate), with a progress line.
void run_clip(render::ClipRenderer& clip, const std::vector<int>& rows,
              const render::ClipOutputOptions& files, bool with_slate, const char* what,
              const GlobalOptions& global) {
  render::ClipOutputOptions with_lead_in = files;
  with_lead_in.lead_in_frames = with_slate ? 1 : 0;
  const render::ClipOutputs outputs =
      render::make_clip_outputs(with_lead_in, clip.width(), clip.height());
  render::ClipRun run;
  run.rows = rows;
  outputs.attach(run);
  const render::Image slate = with_slate ? clip.slate() : render::Image();
  if (with_slate) run.lead_in = &slate;
  Progress progress(what, static_cast<int64_t>(rows.size()), global.quiet);
  run.progress = [&progress](int64_t done, int64_t) { progress.update(done); };
  clip.run(run);
  progress.finish();
}

// ---- render ----

struct RenderCommand {
  std::string rig, params, frames;
  int every = 1;
  ViewOptions view;
  OutputOptions output;
};

void run_render(const RenderCommand& command, const GlobalOptions& global) {
  render::ClipOptions options = clip_options(command.view);
  options.compose = false;
  const DrivenRig driven = load_driven(command.rig, command.params, command.view, global);
  const std::vector<int> rows = selected_rows(driven.track, command.frames, command.every);
  const render::ClipOutputOptions files =
      output_files(command.output, render::timeline_of(driven.track), rows, command.every);
  const render::GlContext gl(gl_backend(command.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = driven.rig.get();
  panels[0].parameters = driven.bound.parameters;
  apply_review_flags(command.output, command.params, {}, options);
  render::ClipRenderer clip(gl, std::move(panels), render::timeline_of(driven.track), options);
  run_clip(clip, rows, files, command.output.slate, "render", global);
}

// ---- compare ----

struct CompareCommand {
  std::string source, source_rig = "builtin:ict-actor", frames, truth, truth_rig, examples;
  double error_max = 0.0;
  std::vector<std::string> panels, plot;
  int every = 1;
  ViewOptions view;
  OutputOptions output;
};

// --examples: the extrapolation flag of each clip frame over the source track and its labelled
// frames (as a job's fit stage computes it), marked as a job's render stage marks it.
void mark_compare_guessing(const CompareCommand& command, const DrivenRig* source,
                           const retarget::Sequence& clip_track, const std::vector<int>& rows,
                           render::ClipOptions& options) {
  if (!source) throw UsageError("--examples needs --source to be a track (the flag is over it)");
  const retarget::Sequence& src = source->track;
  retarget::ReadOptions any_order;
  any_order.any_frame_order = true;
  const retarget::Sequence labels = rig::load_sequence(command.examples, any_order);
  const std::vector<int> labelled =
      retarget::labelled_rows(src, labels, command.examples, command.source);
  const Eigen::VectorXd flag = retarget::extrapolation(src.values, labelled, src.valid);
  std::vector<double> per_row;
  for (int64_t frame : clip_track.frames) {
    const auto at = std::find(src.frames.begin(), src.frames.end(), frame);
    if (at == src.frames.end()) {
      throw UsageError("--examples: the source " + command.source + " has no frame " +
                       std::to_string(frame) + " (the panels' tracks have)");
    }
    per_row.push_back(flag(at - src.frames.begin()));
  }
  std::vector<int64_t> labelled_frames;
  for (int r : labelled) labelled_frames.push_back(src.frames[static_cast<size_t>(r)]);
  render::mark_guessing(render::timeline_of(clip_track), std::move(per_row), labelled_frames, rows,
                        options);
}

void run_compare(const CompareCommand& command, const GlobalOptions& global) {
  render::ClipOptions options = clip_options(command.view);
  if (command.panels.empty()) {
    throw UsageError("compare: give at least one --panel caption=RIG:PARAMS");
  }
  std::vector<PanelSpec> specs;
  for (const auto& text : command.panels) specs.push_back(parse_panel(text));
  std::vector<DrivenRig> methods;
  for (const auto& spec : specs) {
    methods.push_back(load_driven(spec.rig, spec.params, command.view, global));
  }
  // The clip's frames are the first panel's track's.
  const retarget::Sequence& clip_track = methods.front().track;
  for (size_t i = 1; i < methods.size(); ++i) {
    if (methods[i].track.frames != clip_track.frames) {
      throw UsageError("--panel " + specs[i].caption + ": " + specs[i].params +
                       " has other frames than " + specs[0].params);
    }
  }
  const std::vector<int> rows = selected_rows(clip_track, command.frames, command.every);
  // A source video's own sound plays unless --audio gives another.
  const bool video_source =
      !command.source.empty() && render::source_kind(command.source) == render::SourceKind::video;
  const render::ClipOutputOptions files =
      output_files(command.output, render::timeline_of(clip_track), rows, command.every,
                   video_source ? command.source : "");

  // The source: a video, a folder / pattern of images, or a performance shown on a rig.
  std::vector<render::ClipPanel> panels;
  std::unique_ptr<DrivenRig> source_rig;
  if (!command.source.empty()) {
    render::ClipPanel source;
    source.caption = "source";
    const render::SourceKind kind = render::source_kind(command.source);
    if (kind == render::SourceKind::video) {
      source.video = command.source;
      source.caption = "source video";
    } else if (kind == render::SourceKind::images) {
      source.image_pattern = render::image_source_pattern(command.source);
    } else {
      source_rig = std::make_unique<DrivenRig>(
          load_driven(command.source_rig, command.source, command.view, global));
      source = rig_panel("source: " + source_rig->rig->name, *source_rig);
    }
    panels.push_back(std::move(source));
  }
  std::vector<render::ClipPanel> shown;
  for (size_t i = 0; i < specs.size(); ++i) {
    shown.push_back(rig_panel(specs[i].caption, methods[i]));
    shown.back().guesses = !command.examples.empty();
  }
  std::unique_ptr<DrivenRig> truth;
  render::ClipPanel truth_panel;
  if (!command.truth.empty()) {
    truth = std::make_unique<DrivenRig>(
        load_driven(command.truth_rig.empty() ? specs[0].rig : command.truth_rig, command.truth,
                    command.view, global));
    truth_panel = rig_panel("truth", *truth);
  }
  panels = method_panels(std::move(panels), std::move(shown), truth ? &truth_panel : nullptr,
                         command.error_max, "--error-max", options);

  render::add_track_curves(clip_track, command.plot, rows, "", "--plot", specs[0].params,
                           options.curves);
  options.curves_over_run = true;
  if (!command.examples.empty())
    mark_compare_guessing(command, source_rig.get(), clip_track, rows, options);
  std::vector<std::string> captions;
  for (const auto& spec : specs) captions.push_back(spec.caption);
  apply_review_flags(command.output, command.source, captions, options);
  const render::GlContext gl(gl_backend(command.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  render::ClipRenderer clip(gl, std::move(panels), render::timeline_of(clip_track), options);
  run_clip(clip, rows, files, command.output.slate, "compare", global);
}

}  // namespace

void add_render_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto command = std::make_shared<RenderCommand>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Render a rig driven by a parameter track: frame_%05d.png and an optional MP4");
    cmd->add_option("--rig", command->rig,
                    "Rig: a .rig.json, a folder of OBJs, a .glb/.gltf, "
                    "builtin:ict-character|ict-actor|actor|character")
        ->required();
    cmd->add_option("--params", command->params, "Parameter track (any sequence format)")
        ->required();
    cmd->add_option("--frames", command->frames, "Frame range A-B (frame numbers)");
    cmd->add_option("--every", command->every, "Every Nth frame")->capture_default_str();
    add_view_flags(cmd, command->view);
    add_output_flags(cmd, command->output);
    cmd->callback([command, &global] { run_render(*command, global); });
  }
  {
    auto command = std::make_shared<CompareCommand>();
    CLI::App* cmd = app.add_subcommand(
        "compare", "Render a comparison clip: the source beside one panel per method");
    cmd->add_option(
        "--source", command->source,
        "Source: a performance (shown on --source-rig), a frame folder or pattern, or a "
        "video (.mov, .mp4)");
    cmd->add_option("--source-rig", command->source_rig, "Rig that shows a source performance")
        ->capture_default_str();
    cmd->add_option("--panel", command->panels, "caption=RIG:PARAMS (repeat for each method)")
        ->required();
    cmd->add_option("--truth", command->truth,
                    "The true track: a truth panel and each method's error view (mm)");
    cmd->add_option("--examples", command->examples,
                    "The labelled frames (CSV, frame column): mark where the methods extrapolate "
                    "(flag over 1, measured over --source)");
    cmd->add_option("--truth-rig", command->truth_rig,
                    "Rig the truth poses (default: the first panel's; same vertices)");
    cmd->add_option("--error-max", command->error_max, "Top of the error scale in mm (0: auto)");
    cmd->add_option("--plot", command->plot, "Channels of the first panel's track to plot")
        ->delimiter(',');
    cmd->add_option("--frames", command->frames, "Frame range A-B");
    cmd->add_option("--every", command->every, "Every Nth frame")->capture_default_str();
    add_view_flags(cmd, command->view);
    add_output_flags(cmd, command->output);
    cmd->callback([command, &global] { run_compare(*command, global); });
  }
  add_sheet_command(app, global);
}

}  // namespace cli
