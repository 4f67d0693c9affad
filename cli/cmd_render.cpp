// rigmap subcommands: render, compare (sheet: cmd_sheet.cpp). Each parses its options, binds its
// tracks to their rigs (rig::bind_track; compare through pipeline/comparison.h) and hands the
// panels to the clip renderer (render/clip.h).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "pipeline/comparison.h"
#include "pipeline/frame_selection.h"
#include "pipeline/sequence_options.h"
#include "progress.h"
#include "render/clip.h"
#include "render/clip_outputs.h"
#include "render/clip_source.h"
#include "render/timeline.h"
#include "render_flags.h"
#include "rig/sequence_source.h"
#include "source_flags.h"

namespace fs = std::filesystem;

namespace cli {

using pipeline::clip_files;
using pipeline::clip_options;
using pipeline::Comparison;
using pipeline::ComparisonSpec;
using pipeline::DrivenRig;
using pipeline::gl_backend;
using pipeline::load_driven;
using pipeline::PanelSpec;
using pipeline::parse_frame_range;
using pipeline::parse_panel;
using pipeline::PosedTrack;
using pipeline::select_rows;

namespace {

// --frames A-B and --every N.
pipeline::FrameSelection frame_selection(const std::string& frames, int every) {
  pipeline::FrameSelection selection;
  if (!frames.empty()) parse_frame_range(frames, selection);
  if (every < 1) throw UsageError("--every must be >= 1");
  selection.every = every;
  return selection;
}

// Renders `rows` of `clip` into `files` (headed by the slate with --slate), with a progress line.
void run_clip(render::ClipRenderer& clip, const std::vector<int>& rows,
              const render::ClipOutputOptions& files, bool with_slate, const char* what,
              const GlobalOptions& global) {
  Progress progress(what, static_cast<int64_t>(rows.size()), global.quiet);
  const render::ClipStats stats = pipeline::write_clip(
      clip, rows, files, with_slate, [&progress](int64_t done, int64_t) { progress.update(done); });
  progress.finish();
  for (const std::string& line : pipeline::occlusion_lines(stats, global.verbose))
    say(global, line);
}

// What a command's slate and burn-ins name: its output folder (without --shot), its source.
pipeline::ReviewSubject command_subject(const OutputOptions& output, const std::string& source) {
  pipeline::ReviewSubject subject;
  subject.shot = pipeline::output_shot(output);
  subject.source = source;
  return subject;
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
  const std::vector<int> rows =
      select_rows(driven.track.frames, frame_selection(command.frames, command.every));
  if (rows.empty()) {
    throw UsageError("--frames " + command.frames + ": selects no frame of the track");
  }
  const render::ClipOutputOptions files =
      clip_files(command.output, render::timeline_of(driven.track), rows, command.every);
  const render::GlContext gl(gl_backend(command.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  std::vector<render::ClipPanel> panels(1);
  panels[0].rig = driven.rig.get();
  panels[0].parameters = driven.bound.parameters;
  pipeline::apply_review(command.output.review, command_subject(command.output, command.params),
                         options);
  render::ClipRenderer clip(gl, std::move(panels), render::timeline_of(driven.track), options);
  run_clip(clip, rows, files, command.output.review.slate, "render", global);
}

// ---- compare ----

struct CompareCommand {
  std::string source, source_rig = "builtin:ict-actor", frames, truth, truth_rig, examples;
  double error_max = 0.0;
  std::vector<std::string> panels, plot;
  int every = 1;
  retarget::ReadOptions read;  // add_source_flags: how --source is read, as retarget reads it
  ViewOptions view;
  OutputOptions output;
};

// The flags into the comparison's spec (pipeline/comparison.h): each rig and track loaded as
// `rigmap render` loads them.
ComparisonSpec compare_spec(const CompareCommand& command, const GlobalOptions& global) {
  if (command.panels.empty()) {
    throw UsageError("compare: give at least one --panel caption=RIG:PARAMS");
  }
  rig::LoadOptions load;
  load.data_root = pipeline::data_root_or_default(command.view.data_root);
  const auto load_rig = [&load](const std::string& spec) {
    return std::make_shared<const rig::Rig>(rig::load_rig(spec, load));
  };
  ComparisonSpec spec;
  std::string first_rig;
  for (const auto& text : command.panels) {
    const PanelSpec panel = parse_panel(text);
    if (first_rig.empty()) first_rig = panel.rig;
    spec.panels.push_back(
        {panel.caption, load_rig(panel.rig), rig::load_sequence(panel.params), panel.params});
  }
  if (!command.source.empty()) {
    const render::SourceKind kind = render::source_kind(command.source);
    if (kind == render::SourceKind::video) {
      spec.source = ComparisonSpec::Source::video;
      spec.source_media = command.source;
    } else if (kind == render::SourceKind::images) {
      spec.source = ComparisonSpec::Source::images;
      spec.source_media = render::image_source_pattern(command.source);
    } else {
      spec.source = ComparisonSpec::Source::performance;
      spec.source_performance = {
          "", load_rig(command.source_rig),
          pipeline::load_source_sequence(command.source, command.read, global), command.source};
    }
  }
  if (!command.truth.empty()) {
    spec.truth =
        PosedTrack{"truth", load_rig(command.truth_rig.empty() ? first_rig : command.truth_rig),
                   rig::load_sequence(command.truth), command.truth};
  }
  spec.error_max_mm = command.error_max;
  if (!command.examples.empty()) {
    retarget::ReadOptions any_order;
    any_order.any_frame_order = true;
    spec.examples = rig::load_sequence(command.examples, any_order);
    spec.examples_name = command.examples;
  }
  spec.plot = command.plot;
  spec.selection = frame_selection(command.frames, command.every);
  if (!command.frames.empty()) spec.names.frames = "--frames " + command.frames;
  spec.look = pipeline::look_options(command.view);
  spec.review = command.output.review;
  spec.subject = command_subject(command.output, command.source);
  if (global.verbose) {
    spec.on_bound = [&global](const std::string& line) { say(global, "rigmap: " + line); };
  }
  return spec;
}

void run_compare(const CompareCommand& command, const GlobalOptions& global) {
  Comparison comparison = pipeline::build_comparison(compare_spec(command, global));
  // A source video's own sound plays unless --audio gives another.
  const render::ClipOutputOptions files = clip_files(
      command.output, comparison.timeline, comparison.rows, command.every, comparison.source_video);
  const render::GlContext gl(gl_backend(command.view.gl));
  if (global.verbose) std::fprintf(stderr, "rigmap: GL %s\n", gl.renderer_string().c_str());
  const std::vector<int> rows = comparison.rows;
  render::ClipRenderer clip(gl, std::move(comparison.panels), std::move(comparison.timeline),
                            comparison.options);
  run_clip(clip, rows, files, command.output.review.slate, "compare", global);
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
    add_source_flags(cmd, command->read);
    add_view_flags(cmd, command->view);
    add_output_flags(cmd, command->output);
    cmd->callback([command, &global] { run_compare(*command, global); });
  }
  add_sheet_command(app, global);
}

}  // namespace cli
