// rigmap subcommands: apply (a saved model to a performance) and suggest (the frames to pose).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "adjust_flags.h"
#include "commands.h"
#include "pipeline/sequence_options.h"
#include "retarget/fit_track.h"
#include "retarget/labelled_frames.h"
#include "retarget/model_io.h"
#include "retarget/neutral.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "retarget/tracks.h"
#include "rig/builtin_performance.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"
#include "source_flags.h"

namespace cli {

using pipeline::check_track_output;
using pipeline::load_source_sequence;

namespace {

struct ApplyOptions {
  std::string model, source, output;
  double smooth = -1;  // < 0: what the model was fitted with
  retarget::ReadOptions read;
  std::string neutral;  // --neutral FRAME|auto: calibrate onto the model's neutral
  AdjustFlags adjust;   // laid over the model's adjustments
};

struct SuggestOptions {
  std::string pose_with, pose_out;
  std::string source, examples, strategy = "medoids";
  int k = 12;
  retarget::ReadOptions read;
};

void run_apply(const ApplyOptions& o, const GlobalOptions& global) {
  check_track_output(o.output, {o.source, o.model}, "-o");
  retarget::NeutralSpec neutral;
  if (!o.neutral.empty()) neutral = retarget::parse_neutral(o.neutral, "--neutral");
  const retarget::AdjustmentSpec adjust = adjustment_spec(o.adjust);
  retarget::Model model = retarget::load_model(o.model);
  const std::vector<std::string> channels = model.output_names();
  if (o.adjust.clear || !adjust.empty()) {
    model.adjustments = retarget::bind_adjustments(
        adjust, channels,
        o.adjust.clear ? std::vector<retarget::OutputAdjustment>{} : model.adjustments);
  }
  const retarget::Sequence source = load_source_sequence(o.source, o.read, global);
  retarget::check_solver_range(source, o.source);
  const Eigen::MatrixXd X = retarget::calibrated_inputs(
      model, retarget::model_inputs(model, source, o.source), source, neutral, o.source);
  const double smooth = o.smooth >= 0 ? o.smooth : retarget::model_smooth_seconds(o.model);
  const Eigen::MatrixXd F = retarget::apply_to_track(model, X, source, smooth);
  retarget::write_sequence(retarget::output_track(source, F, channels), o.output);
  if (!global.quiet) {
    std::printf("%s: %s on %d frames -> %s (%d channels)\n", o.model.c_str(),
                model.method().c_str(), source.num_frames(), o.output.c_str(),
                static_cast<int>(channels.size()));
    if (neutral.enabled()) {
      std::printf("neutral: the take's (%s) calibrated onto the model's\n", o.neutral.c_str());
    }
    for (const std::string& line : retarget::adjustment_lines(model.adjustments, channels)) {
      std::printf("adjusted: %s\n", line.c_str());
    }
  }
}

void run_suggest(const SuggestOptions& o, const GlobalOptions& global) {
  const retarget::Sequence source = load_source_sequence(o.source, o.read, global);
  retarget::check_solver_range(source, o.source);
  std::vector<int> existing;
  if (!o.examples.empty()) {
    retarget::ReadOptions any_order;
    any_order.any_frame_order = true;
    const retarget::Sequence ex = rig::load_sequence(o.examples, any_order);
    existing = retarget::labelled_rows(source, ex, o.examples, o.source, 0);
  }
  retarget::SuggestOptions so;
  so.strategy = retarget::parse_strategy(o.strategy);
  const std::vector<int> rows =
      retarget::suggest_frames(source.values, o.k, retarget::valid_flags(source), existing, so);
  for (int r : rows) {
    std::printf("%lld\n", static_cast<long long>(source.frames[static_cast<size_t>(r)]));
  }
  if (!o.pose_out.empty()) {
    // The built-in artist poses the suggested frames: an examples file for demos and tests.
    if (o.pose_with != "builtin:artist") {
      throw UsageError("--pose-with '" + o.pose_with + "': rigmap's only artist is builtin:artist");
    }
    retarget::write_sequence(rig::builtin_artist_pose(source, rows), o.pose_out);
  }
}

}  // namespace

void add_apply_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto opt = std::make_shared<ApplyOptions>();
    CLI::App* cmd = app.add_subcommand(
        "apply", "Apply a saved model (from retarget --model-out) to a performance, no refit");
    cmd->add_option("--model", opt->model, "Model JSON")->required();
    cmd->add_option("--source", opt->source, "Performance")->required();
    cmd->add_option("-o,--output", opt->output, "Output rig parameters (.csv or .anim)")
        ->required();
    add_source_flags(cmd, opt->read);
    add_adjust_flags(cmd, opt->adjust, true);
    cmd->add_option("--smooth", opt->smooth,
                    "Temporal smoothing in seconds (default: the model's, as retarget used)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--neutral", opt->neutral,
                    "The take's rest pose (a frame number, or auto): its inputs are moved so "
                    "that it lands on the neutral the model recorded (retarget --neutral)");
    cmd->callback([opt, &global]() { run_apply(*opt, global); });
  }
  {
    auto opt = std::make_shared<SuggestOptions>();
    CLI::App* cmd = app.add_subcommand(
        "suggest", "Print the k frames to pose next, most useful first, one frame index a line");
    cmd->add_option("--source", opt->source, "Performance")->required();
    cmd->add_option("-k", opt->k, "How many frames")->capture_default_str();
    cmd->add_option("--examples", opt->examples, "Frames already posed: extend this set");
    cmd->add_option("--strategy", opt->strategy,
                    "medoids (facility location, the default), farthest (farthest-point), ted "
                    "(transductive experimental design) or coverage (each channel's range)")
        ->check(CLI::IsMember(retarget::strategy_names()))
        ->capture_default_str();
    add_source_flags(cmd, opt->read);
    cmd->add_option("--pose-to", opt->pose_out,
                    "Also write the suggested frames as an examples CSV, posed by --pose-with");
    opt->pose_with = "builtin:artist";
    cmd->add_option("--pose-with", opt->pose_with,
                    "Who poses them: builtin:artist (the built-in characters' controls from ARKit "
                    "coefficients, the mapping `rigmap demo` uses)")
        ->capture_default_str();
    cmd->callback([opt, &global]() { run_suggest(*opt, global); });
  }
}

}  // namespace cli
