// rigmap retarget: learn the mapping from a few posed frames and write every frame's parameters.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "adjust_flags.h"
#include "commands.h"
#include "method_flags.h"
#include "pipeline/sequence_options.h"
#include "retarget/extrapolation.h"
#include "retarget/fit_track.h"
#include "retarget/method_options.h"
#include "retarget/model_io.h"
#include "retarget/model_map.h"
#include "retarget/neutral.h"
#include "retarget/smoothing.h"
#include "retarget/tracks.h"
#include "rig/bind.h"
#include "rig/sequence_source.h"
#include "sequence/sequence_io.h"
#include "source_flags.h"

namespace cli {

using pipeline::check_track_output;
using pipeline::load_source_sequence;

namespace {

struct RetargetOptions {
  std::string source, examples, output, model_out, select, extrapolation_out, rig, data_root;
  std::string mapping, prior;  // --mapping (method mapping), --prior (auto): hand-made maps
  std::string solver = "rls", regularizer = "lle", kernel = "rbf";
  std::string neutral;  // --neutral FRAME|auto: record the source's neutral in the model
  std::string method_name =
      "auto";                    // or one of the 18; --solver/--regularizer/--kernel pick one too
  bool contract_method = false;  // set when --solver, --regularizer or --kernel is given
  double smooth = -1;            // seconds; < 0: the default (kDefaultSmoothSeconds)
  retarget::ReadOptions read;
  // The hyperparameter flags given (--alpha 0.5 ...), as typed: retarget's option parser reads
  // them (retarget/method_options.h), as it reads a job's options and Python's keywords.
  std::vector<std::pair<std::string, std::string>> method_flags;
  AdjustFlags adjust;  // --adjust, --adjustments
};

// --method NAME (one of the 18) or --solver/--regularizer/--kernel pick a contract method;
// --select loo tunes one. Otherwise: auto.
retarget::FitSpec fit_spec(RetargetOptions& o) {
  retarget::MethodOptions method;
  method.solver = retarget::parse_solver(o.solver);
  method.regularizer = retarget::parse_regularizer(o.regularizer);
  method.kernel = retarget::parse_kernel(o.kernel);
  if (o.method_name == "auto" && (o.contract_method || !o.select.empty())) {
    o.method_name = retarget::method_name(method);
  }
  retarget::MethodSettings settings = retarget::method_settings(o.method_name, "--method");
  for (const auto& [key, text] : o.method_flags) {
    retarget::set_method_option(settings, key, retarget::MethodOptionValue::text(text), "--" + key);
  }
  if (!o.select.empty()) {
    retarget::set_method_option(settings, "select", retarget::MethodOptionValue::word(o.select),
                                "--select");
  }
  if (!o.mapping.empty() && o.method_name != "mapping") {
    throw UsageError("--mapping is the map of --method mapping (for auto, --prior)");
  }
  if (o.method_name == "mapping" && o.mapping.empty()) {
    throw UsageError("--method mapping needs --mapping FILE (a text or csv map)");
  }
  if (!o.prior.empty() && o.method_name != "auto") {
    throw UsageError("--prior is used by --method auto only");
  }
  if (!o.mapping.empty()) settings.spec.mapping = retarget::read_linear_map(o.mapping);
  if (!o.prior.empty()) settings.spec.prior = retarget::read_linear_map(o.prior);
  return settings.spec;
}

void print_summary(const RetargetOptions& o, const retarget::Sequence& source,
                   const retarget::Sequence& examples, const retarget::FittedMethod& fitted,
                   double smooth, long extrapolating, int rig_bound, bool verbose) {
  const retarget::Model& model = fitted.model;
  std::printf("%s: %d frames (%d valid), %d labels, %d -> %d channels\n", o.source.c_str(),
              source.num_frames(), source.num_valid(), model.num_labels, source.num_channels(),
              examples.num_channels());
  if (fitted.selection) {
    std::printf("selected by leave-one-out over %d grid points (LOO mse %.6g):\n",
                fitted.selection->candidates, fitted.selection->loo_mse);
  }
  if (model.is_auto()) {
    std::printf("method: auto (per output, the least leave-one-out error):\n");
    for (size_t j = 0; j < fitted.choices.size(); ++j) {
      std::printf("  %-24s %s (LOO mse %.3g)\n", examples.channels[j].c_str(),
                  fitted.choices[j].candidate.c_str(), fitted.choices[j].loo_mse);
    }
    if (rig_bound >= 0) {
      std::printf(
          "outputs clamped to the rig's control ranges (%d of %d channels name a "
          "parameter of %s)\n",
          rig_bound, examples.num_channels(), o.rig.c_str());
    }
  } else if (model.hand_made_map) {
    std::printf("method: mapping (the map %s applied as it is)\n", model.map_file.c_str());
  } else {
    std::printf("method: %s\n", retarget::describe_method_options(model.options).c_str());
    if (model.options.kernel != retarget::KernelType::kLinear) {
      std::printf("landmarks: %d (feature rank %d)\n", static_cast<int>(model.landmarks.rows()),
                  model.feature_rank);
    }
  }
  if (verbose) {
    std::printf("what each output learnt:\n");
    for (const std::string& line : retarget::output_map_lines(model)) {
      std::printf("  %s\n", line.c_str());
    }
  }
  for (const std::string& line :
       retarget::adjustment_lines(model.adjustments, model.output_channels)) {
    std::printf("adjusted: %s\n", line.c_str());
  }
  if (smooth > 0) std::printf("smoothed: RTS, tau = %g s\n", smooth);
  if (model.neutral.size() > 0) {
    std::printf("neutral: %s, recorded in the model (apply --neutral calibrates onto it)\n",
                o.neutral.c_str());
  }
  if (!model.svr_converged) {
    std::printf("warning: SMO stopped before reaching --tol %g for some output\n",
                model.options.tol);
  }
  const int invalid = source.num_frames() - source.num_valid();
  if (invalid > 0) {
    std::printf("%d invalid frames written as the nearest valid frame's result\n", invalid);
  }
  std::printf("extrapolating (farther from every label than the labels' spread): %ld frames\n",
              extrapolating);
  std::printf("wrote %s%s%s\n", o.output.c_str(), o.model_out.empty() ? "" : " and ",
              o.model_out.c_str());
}

void run_retarget(RetargetOptions o, const GlobalOptions& global) {
  if (o.examples.empty() && o.method_name != "mapping") {
    throw UsageError("--examples is required (except for --method mapping)");
  }
  check_track_output(o.output, {o.source, o.examples}, "-o");
  if (!o.model_out.empty()) {
    if (std::filesystem::path(o.model_out).extension() != ".json") {
      throw UsageError("--model-out " + o.model_out + ": expected a .json file name");
    }
    if (o.model_out == o.output) throw UsageError("--model-out and -o name the same file");
  }
  retarget::FitSpec spec = fit_spec(o);
  if (!o.neutral.empty()) spec.neutral = retarget::parse_neutral(o.neutral, "--neutral");
  spec.adjustments = adjustment_spec(o.adjust);  // bound to the outputs before the fit
  if (!o.rig.empty() && spec.method != "auto" && spec.method != "mapping") {
    throw UsageError("--rig is used by --method auto and mapping only");
  }

  const retarget::Sequence source = load_source_sequence(o.source, o.read, global);
  retarget::ReadOptions any_order;
  any_order.any_frame_order = true;
  retarget::Sequence examples;
  if (!o.examples.empty()) examples = rig::load_sequence(o.examples, any_order);
  // The rig: auto clamps each output to its control's range; method mapping without examples
  // writes its parameters.
  std::vector<std::string> rig_parameters;
  int rig_bound = -1;
  if (!o.rig.empty()) {
    rig::LoadOptions load;
    load.data_root = data_root_or_default(o.data_root);
    const rig::Rig rig = rig::load_rig(o.rig, load);
    if (o.examples.empty()) rig_parameters = rig.parameter_names();
    if (spec.method == "auto" && !o.examples.empty()) {
      const rig::ChannelRanges ranges = rig::channel_ranges(rig, examples.channels);
      spec.auto_options.rig_min = ranges.min;
      spec.auto_options.rig_max = ranges.max;
      rig_bound = ranges.bound;
    }
  }
  const retarget::TakeFit fit = retarget::fit_take(
      source, o.source, o.examples.empty() ? nullptr : &examples, o.examples, rig_parameters, spec);
  for (const std::string& line : fit.warnings) {
    if (!global.quiet) std::fprintf(stderr, "warning: %s\n", line.c_str());
  }
  const retarget::FittedMethod& fitted = fit.fitted;
  const std::vector<int>& rows = fit.rows;
  if (o.examples.empty()) examples.channels = fit.outputs;
  const double smooth = o.smooth >= 0 ? o.smooth : retarget::kDefaultSmoothSeconds;
  const Eigen::MatrixXd F = retarget::apply_to_track(fitted.model, source.values, source, smooth);
  // The distance to the labels (none without examples: every frame at 0).
  const Eigen::VectorXd distance =
      rows.size() >= 2 ? retarget::extrapolation(source.values, rows, retarget::valid_flags(source))
                       : Eigen::VectorXd::Zero(source.num_frames());

  retarget::write_sequence(retarget::output_track(source, F, examples.channels), o.output);
  if (!o.extrapolation_out.empty()) {
    retarget::write_sequence(retarget::output_track(source, distance, {"extrapolation"}),
                             o.extrapolation_out);
  }
  if (!o.model_out.empty()) {
    retarget::save_model(fitted.model, o.model_out, retarget::model_notes(fitted, smooth));
  }
  if (!global.quiet) {
    print_summary(o, source, examples, fitted, smooth, (distance.array() > 1.0).count(), rig_bound,
                  global.verbose);
  }
}

}  // namespace

void add_retarget_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto opt = std::make_shared<RetargetOptions>();
    CLI::App* cmd = app.add_subcommand(
        "retarget",
        "Learn the mapping from the source's channels to rig parameters from a few example "
        "frames and all the unlabelled frames, and write the rig parameters of every frame");
    cmd->add_option("--source", opt->source,
                    "Performance (any sequence format, or builtin:performance)")
        ->required();
    cmd->add_option("--examples", opt->examples,
                    "Examples CSV: frame,<param>,... (frame = a frame index of the source; "
                    "required except for --method mapping)");
    cmd->add_option("-o,--output", opt->output, "Output rig parameters (.csv or .anim)")
        ->required();
    std::vector<std::string> methods = retarget::method_names();
    methods.insert(methods.begin(), {"auto", "mapping"});
    cmd->add_option("--method", opt->method_name,
                    "auto (the default: per output channel, a candidate chosen by leave-one-out), "
                    "mapping (the hand-made map of --mapping applied as it is) or one of the 18 "
                    "<solver>-<regularizer>-<kernel>")
        ->check(CLI::IsMember(methods))
        ->capture_default_str();
    auto contract = [opt](const std::string&) { opt->contract_method = true; };
    cmd->add_option("--solver", opt->solver, "rls or svr (picks a contract method, not auto)")
        ->check(CLI::IsMember({"rls", "svr"}))
        ->each(contract)
        ->capture_default_str();
    cmd->add_option("--regularizer", opt->regularizer, "none, laplacian or lle")
        ->check(CLI::IsMember({"none", "laplacian", "lle"}))
        ->each(contract)
        ->capture_default_str();
    cmd->add_option("--kernel", opt->kernel, "linear, rbf or poly")
        ->check(CLI::IsMember({"linear", "rbf", "poly"}))
        ->each(contract)
        ->capture_default_str();
    add_method_flags(cmd, opt->method_flags);
    cmd->add_option("--select", opt->select,
                    "loo: choose alpha, beta, gamma (and C, epsilon for svr) by leave-one-out")
        ->check(CLI::IsMember({"loo"}));
    cmd->add_option("--mapping", opt->mapping,
                    "Method mapping: a hand-made map (text: curve blocks of 'control = weight' "
                    "lines, as Unreal's mapping pose; or csv source,control,weight; docs/maps.md)");
    cmd->add_option("--prior", opt->prior,
                    "auto: a hand-made map (as --mapping) the fit shrinks toward, for the "
                    "outputs it names");
    cmd->add_option("--model-out", opt->model_out, "Also save the fitted model (JSON)");
    cmd->add_option("--rig", opt->rig,
                    "The rig the examples pose (auto: each output is clamped to its control's "
                    "range)");
    cmd->add_option("--data-root", opt->data_root,
                    "Folder for data: paths in rig JSON (default $RIGMAP_DATA_ROOT or "
                    "../shared/data)");
    cmd->add_option(
        "--extrapolation", opt->extrapolation_out,
        "Also write, per frame, the distance to the nearest labelled frame over the "
        "labels' spread (CSV; above 1 the mapping is extrapolating: pose such a frame)");
    cmd->add_option("--neutral", opt->neutral,
                    "The source's rest pose, recorded in the model for apply --neutral: a frame "
                    "number, or auto (estimated from the least active frames)");
    add_source_flags(cmd, opt->read);
    add_adjust_flags(cmd, opt->adjust, false);
    cmd->add_option("--smooth", opt->smooth,
                    "Temporal smoothing: RTS smoother time constant in seconds (0 = off, the "
                    "default)")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([opt, &global]() { run_retarget(*opt, global); });
  }
}

}  // namespace cli
