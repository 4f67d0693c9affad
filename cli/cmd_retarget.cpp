// rigmap subcommands: retarget, apply, suggest.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "retarget/auto_method.h"
#include "retarget/error.h"
#include "retarget/extrapolation.h"
#include "retarget/labelled_frames.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/select.h"
#include "retarget/sequence_io.h"
#include "retarget/smoothing.h"
#include "retarget/suggest.h"
#include "retarget/suggest_strategies.h"
#include "retarget/tracks.h"
#include "rig/builtin_performance.h"
#include "rig/sequence_source.h"

namespace cli {

namespace {

struct RetargetOptions {
  std::string source, examples, output, model_out, select, extrapolation_out;
  std::string solver = "rls", regularizer = "lle", kernel = "rbf", gamma = "scale";
  std::string method_name =
      "auto";                    // or one of the 18; --solver/--regularizer/--kernel pick one too
  bool contract_method = false;  // set when --solver, --regularizer or --kernel is given
  double smooth = -1;            // seconds; < 0: the default (kDefaultSmoothSeconds)
  double fps = 0;
  retarget::MethodOptions method;
};

struct ApplyOptions {
  std::string model, source, output;
  double smooth = -1;  // < 0: what the model was fitted with
  double fps = 0;
};

struct SuggestOptions {
  std::string pose_with, pose_out;
  std::string source, examples, strategy = "medoids";
  int k = 12;
  double fps = 0;
};

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// Checked before any work so that a wrong name fails fast and nothing is written.
void check_output(const std::string& path, const std::vector<std::string>& inputs,
                  const char* option) {
  const std::string e = extension(path);
  if (e != ".csv" && e != ".anim") {
    throw UsageError(std::string(option) + " " + path + ": found extension '" + e +
                     "', expected .csv or .anim");
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (fs::exists(path, ec) && fs::equivalent(in, path, ec)) {
      throw UsageError(path + ": the output is an input file; inputs are never overwritten");
    }
  }
}

void run_retarget(RetargetOptions o, const GlobalOptions& global) {
  check_output(o.output, {o.source, o.examples}, "-o");
  if (!o.model_out.empty()) {
    if (extension(o.model_out) != ".json") {
      throw UsageError("--model-out " + o.model_out + ": expected a .json file name");
    }
    if (o.model_out == o.output) throw UsageError("--model-out and -o name the same file");
  }
  retarget::MethodOptions& method = o.method;
  method.solver = retarget::parse_solver(o.solver);
  method.regularizer = retarget::parse_regularizer(o.regularizer);
  method.kernel = retarget::parse_kernel(o.kernel);
  // --method NAME (one of the 18) or --solver/--regularizer/--kernel pick a contract method;
  // --select loo tunes one. Otherwise: auto.
  if (o.method_name != "auto") {
    method = retarget::parse_method(o.method_name, method);
  } else if (o.contract_method || !o.select.empty()) {
    o.method_name = retarget::method_name(method);
  }
  const bool use_auto = o.method_name == "auto";
  method.gamma = retarget::parse_gamma(o.gamma);
  retarget::check_method_options(method);

  retarget::ReadOptions read_options;
  read_options.fps = o.fps;
  const retarget::Sequence source = rig::load_sequence(o.source, read_options);
  retarget::ReadOptions any_order;
  any_order.any_frame_order = true;
  const retarget::Sequence examples = rig::load_sequence(o.examples, any_order);
  retarget::check_solver_range(source, o.source);
  retarget::check_solver_range(examples, o.examples);
  if (source.num_channels() < 1 || source.num_frames() < 1) {
    throw retarget::InputError(o.source, 0, 0, "found no frames or no channels");
  }
  const std::vector<int> rows = retarget::labelled_rows(source, examples, o.examples, o.source);
  const std::vector<uint8_t> valid = retarget::valid_flags(source);

  retarget::Model model;
  double loo = -1;
  int candidates = 0;
  std::vector<retarget::AutoChoice> choices;
  if (use_auto) {
    model = retarget::fit_auto(source.values, rows, examples.values, valid, {}, &choices);
  } else if (o.select == "loo") {
    retarget::Selection sel =
        retarget::select_loo(source.values, rows, examples.values, method, valid);
    model = std::move(sel.model);
    loo = sel.loo_mse;
    candidates = sel.candidates;
  } else {
    model = retarget::fit(source.values, rows, examples.values, method, valid);
  }
  model.input_channels = source.channels;
  model.output_channels = examples.channels;

  Eigen::MatrixXd F = model.apply(source.values);
  retarget::fill_invalid_rows(F, valid);
  const double smooth = o.smooth >= 0 ? o.smooth : retarget::kDefaultSmoothSeconds;
  F = retarget::smooth_track(F, source.fps, {smooth}, source.frames);
  if (!F.allFinite()) throw StageError("the fitted mapping produced non-finite values");
  const Eigen::VectorXd distance = retarget::extrapolation(source.values, rows, valid);
  const long extrapolating = (distance.array() > 1.0).count();

  retarget::write_sequence(retarget::output_track(source, F, examples.channels), o.output);
  if (!o.extrapolation_out.empty()) {
    retarget::write_sequence(retarget::output_track(source, distance, {"extrapolation"}),
                             o.extrapolation_out);
  }
  if (!o.model_out.empty()) {
    retarget::ModelFileNotes notes;
    notes.smooth_seconds = smooth;
    if (o.select == "loo") notes.selection = retarget::SelectionRecord{loo, candidates, {}};
    retarget::save_model(model, o.model_out, notes);
  }
  if (!global.quiet) {
    const int invalid = source.num_frames() - source.num_valid();
    std::printf("%s: %d frames (%d valid), %d labels, %d -> %d channels\n", o.source.c_str(),
                source.num_frames(), source.num_valid(), model.num_labels, source.num_channels(),
                examples.num_channels());
    if (o.select == "loo") {
      std::printf("selected by leave-one-out over %d grid points (LOO mse %.6g):\n", candidates,
                  loo);
    }
    if (use_auto) {
      std::printf("method: auto (per output, the least leave-one-out error):\n");
      for (size_t j = 0; j < choices.size(); ++j) {
        std::printf("  %-24s %s (LOO mse %.3g)\n", examples.channels[j].c_str(),
                    choices[j].candidate.c_str(), choices[j].loo_mse);
      }
      if (model.output_lower.size() > 0) {
        std::printf("outputs clamped to the labels' range +- 25%% of it\n");
      }
    } else {
      std::printf("method: %s\n", retarget::describe_method_options(model.options).c_str());
    }
    if (smooth > 0) std::printf("smoothed: RTS, tau = %g s\n", smooth);
    if (!use_auto && model.options.kernel != retarget::KernelType::kLinear) {
      std::printf("landmarks: %d (feature rank %d)\n", static_cast<int>(model.landmarks.rows()),
                  model.feature_rank);
    }
    if (!model.svr_converged) {
      std::printf("warning: SMO stopped before reaching --tol %g for some output\n",
                  model.options.tol);
    }
    if (invalid > 0) {
      std::printf("%d invalid frames written as the nearest valid frame's result\n", invalid);
    }
    std::printf("extrapolating (farther from every label than the labels' spread): %ld frames\n",
                extrapolating);
    std::printf("wrote %s%s%s\n", o.output.c_str(), o.model_out.empty() ? "" : " and ",
                o.model_out.c_str());
  }
}

void run_apply(const ApplyOptions& o, const GlobalOptions& global) {
  check_output(o.output, {o.source, o.model}, "-o");
  const retarget::Model model = retarget::load_model(o.model);
  retarget::ReadOptions read_options;
  read_options.fps = o.fps;
  const retarget::Sequence source = rig::load_sequence(o.source, read_options);
  retarget::check_solver_range(source, o.source);
  const Eigen::MatrixXd X = retarget::model_inputs(model, source, o.source);
  std::vector<std::string> channels = model.output_channels;
  if (channels.empty()) {
    for (int j = 0; j < model.output_dim(); ++j) channels.push_back("p" + std::to_string(j));
  }
  const std::vector<uint8_t> valid = retarget::valid_flags(source);
  Eigen::MatrixXd F = model.apply(X);
  retarget::fill_invalid_rows(F, valid);
  const double smooth = o.smooth >= 0 ? o.smooth : retarget::model_smooth_seconds(o.model);
  F = retarget::smooth_track(F, source.fps, {smooth}, source.frames);
  if (!F.allFinite()) throw StageError("the model produced non-finite values");
  retarget::write_sequence(retarget::output_track(source, F, channels), o.output);
  if (!global.quiet) {
    std::printf("%s: %s on %d frames -> %s (%d channels)\n", o.model.c_str(),
                model.method().c_str(), source.num_frames(), o.output.c_str(),
                static_cast<int>(channels.size()));
  }
}

void run_suggest(const SuggestOptions& o, const GlobalOptions& global) {
  (void)global;
  retarget::ReadOptions read_options;
  read_options.fps = o.fps;
  const retarget::Sequence source = rig::load_sequence(o.source, read_options);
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

void add_retarget_commands(CLI::App& app, const GlobalOptions& global) {
  {
    auto opt = std::make_shared<RetargetOptions>();
    CLI::App* cmd = app.add_subcommand(
        "retarget",
        "Learn the mapping from the source's channels to rig parameters from a few example "
        "frames and all the unlabelled frames, and write the rig parameters of every frame");
    cmd->add_option("--source", opt->source, "Performance (generic CSV, Live Link Face CSV, .anim)")
        ->required();
    cmd->add_option("--examples", opt->examples,
                    "Examples CSV: frame,<param>,... (frame = a frame index of the source)")
        ->required();
    cmd->add_option("-o,--output", opt->output, "Output rig parameters (.csv or .anim)")
        ->required();
    std::vector<std::string> methods = retarget::method_names();
    methods.insert(methods.begin(), "auto");
    cmd->add_option("--method", opt->method_name,
                    "auto (per output channel, the candidate of least leave-one-out error) or "
                    "one of the 18 <solver>-<regularizer>-<kernel>")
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
    retarget::MethodOptions& method = opt->method;
    cmd->add_option("--neighbors", method.neighbors, "k of the neighbour graph")
        ->capture_default_str();
    cmd->add_option("--alpha", method.alpha, "Weight of |w|^2 (> 0)")->capture_default_str();
    cmd->add_option("--beta", method.beta, "Weight of the graph term (times labels / frames)")
        ->capture_default_str();
    cmd->add_option("--gamma", opt->gamma, "rbf/poly gamma, or \"scale\" = 1 / (D var(X))")
        ->capture_default_str();
    cmd->add_option("--degree", method.degree, "poly degree")->capture_default_str();
    cmd->add_option("--coef0", method.coef0, "poly coef0")->capture_default_str();
    cmd->add_option("--C", method.C, "svr box constraint")->capture_default_str();
    cmd->add_option("--epsilon", method.epsilon, "svr tube width")->capture_default_str();
    cmd->add_option("--tol", method.tol, "svr stopping tolerance on the KKT gap")
        ->capture_default_str();
    cmd->add_option("--landmarks", method.landmarks, "Nystroem landmarks for rbf/poly")
        ->capture_default_str();
    cmd->add_option("--select", opt->select,
                    "loo: choose alpha, beta, gamma (and C, epsilon for svr) by leave-one-out")
        ->check(CLI::IsMember({"loo"}));
    cmd->add_option("--model-out", opt->model_out, "Also save the fitted model (JSON)");
    cmd->add_option(
        "--extrapolation", opt->extrapolation_out,
        "Also write, per frame, the distance to the nearest labelled frame over the "
        "labels' spread (CSV; above 1 the mapping is extrapolating: pose such a frame)");
    cmd->add_option("--fps", opt->fps, "Frame rate of the source (generic CSV: default 30)");
    cmd->add_option("--smooth", opt->smooth,
                    "Temporal smoothing: RTS smoother time constant in seconds (0 = off, the "
                    "default)")
        ->check(CLI::NonNegativeNumber);
    cmd->callback([opt, &global]() { run_retarget(*opt, global); });
  }
  {
    auto opt = std::make_shared<ApplyOptions>();
    CLI::App* cmd = app.add_subcommand(
        "apply", "Apply a saved model (from retarget --model-out) to a performance, no refit");
    cmd->add_option("--model", opt->model, "Model JSON")->required();
    cmd->add_option("--source", opt->source, "Performance")->required();
    cmd->add_option("-o,--output", opt->output, "Output rig parameters (.csv or .anim)")
        ->required();
    cmd->add_option("--fps", opt->fps, "Frame rate of the source (generic CSV: default 30)");
    cmd->add_option("--smooth", opt->smooth,
                    "Temporal smoothing in seconds (default: the model's, as retarget used)")
        ->check(CLI::NonNegativeNumber);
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
    cmd->add_option("--fps", opt->fps, "Frame rate of the source (generic CSV: default 30)");
    cmd->add_option("--pose-to", opt->pose_out,
                    "Also write the suggested frames as an examples CSV, posed by --pose-with");
    opt->pose_with = "builtin:artist";
    cmd->add_option("--pose-with", opt->pose_with,
                    "Who poses them: builtin:artist (the built-in character's controls from ARKit "
                    "coefficients, the mapping `rigmap demo` uses)")
        ->capture_default_str();
    cmd->callback([opt, &global]() { run_suggest(*opt, global); });
  }
}

}  // namespace cli
