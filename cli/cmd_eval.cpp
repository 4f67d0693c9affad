// rigmap subcommand eval: score the retargeting methods against ground truth.
//
// Parameter protocol: --source SEQ --truth TRUTH.csv (or builtin:performance + builtin:artist):
//   the truth track gives the labels and the reference for every frame.
// Mesh protocol: --source SEQ --actor RIG --character RIG (same topology): the truth is the
//   rig-space solve of the transferred actor mesh, and vertex errors are measured too
//   (rig/mesh_protocol.h).
// Both run retarget::evaluate_methods (retarget/evaluation.h) and write what
// retarget/evaluation_report.h composes: results.csv, report.md and the plots; and the error
// views of the frames where the best methods are farthest from the truth (eval_views.h).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "base/atomic_file.h"
#include "commands.h"
#include "pipeline/eval_inputs.h"
#include "pipeline/eval_views.h"
#include "progress.h"
#include "render/image_io.h"
#include "render/pdf.h"
#include "render/plot.h"
#include "render/svg.h"
#include "retarget/evaluation.h"
#include "retarget/evaluation_inputs.h"
#include "retarget/evaluation_report.h"
#include "retarget/fit_track.h"
#include "rig/bind.h"
#include "rig/mesh_protocol.h"
#include "source_flags.h"

namespace cli {

using pipeline::check_eval_views;
using pipeline::EvalOptions;
using pipeline::EvaluationInputs;
using pipeline::EvalViews;
using pipeline::mesh_protocol;
using pipeline::parameter_protocol;
using pipeline::write_eval_views;

namespace {

namespace fs = std::filesystem;

void write_text_file(const fs::path& dir, const std::string& name, const std::string& text) {
  rigmap::write_file_atomically((dir / name).string(), [&](std::ostream& f) { f << text; });
}

// Each plot as an anti-aliased PNG (plot.file) and as SVG beside it (the same name, .svg).
void write_plots(const fs::path& dir, const std::vector<retarget::EvaluationPlot>& plots) {
  for (const retarget::EvaluationPlot& plot : plots) {
    render::PlotOptions options;
    options.title = plot.title;
    options.x_label = plot.x_label;
    options.y_label = plot.y_label;
    const fs::path path = dir / plot.file;
    render::VectorScene scene;
    if (plot.bars) {
      std::vector<render::PlotBar> bars;
      for (const auto& b : plot.bar_values) bars.push_back({b.label, b.value, b.spread});
      options.height = 300;
      scene = render::bar_chart_scene(bars, options);
    } else {
      std::vector<render::PlotSeries> series;
      for (const auto& s : plot.series) series.push_back({s.name, s.x, s.y, s.spread});
      options.log_y = true;
      scene = render::line_plot_scene(series, options);
    }
    render::write_image(render::rasterize(scene, options.supersample), path.string());
    render::write_svg(scene, fs::path(path).replace_extension(".svg").string());
    render::write_pdf(scene, fs::path(path).replace_extension(".pdf").string());
  }
}

void run_eval(const EvalOptions& o, const GlobalOptions& global) {
  const bool mesh = !o.actor.empty() || !o.character.empty();
  if (mesh && (o.actor.empty() || o.character.empty()))
    throw UsageError("the mesh protocol needs both --actor and --character");
  if (mesh && !o.truth.empty())
    throw UsageError(
        "give --truth (parameter protocol) or --actor/--character (mesh protocol), not both");
  if (!mesh && o.truth.empty())
    throw UsageError("give --truth TRUTH.csv (or builtin:artist), or --actor and --character");
  if (o.every < 1 || o.vertex_every < 1)
    throw UsageError("--every and --vertex-every must be >= 1");
  const fs::path dir(o.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw StageError("-o " + o.out_dir + ": cannot create the folder");

  // --mapping adds method mapping to the default list.
  std::vector<std::string> methods = o.methods;
  if (methods.empty() && !o.mapping.empty()) {
    methods = retarget::default_evaluation_methods();
    methods.push_back("mapping");
  }
  check_eval_views(o, methods.empty() ? retarget::default_evaluation_methods() : methods);
  const EvaluationInputs in = mesh ? mesh_protocol(o, global) : parameter_protocol(o, global);
  retarget::EvaluationSetup setup;
  setup.label_counts = o.labels;
  setup.selections = o.selection;
  setup.seeds = o.seeds;
  setup.methods = methods;
  setup.suggest.strategy = retarget::parse_strategy(o.strategy);
  // auto as `retarget --rig` runs it: the outputs' names (the prior) and the rig's ranges.
  setup.input_names = in.source.channels;
  setup.auto_options.output_names = in.outputs;
  if (in.rig) {
    const rig::ChannelRanges ranges = rig::channel_ranges(*in.rig, in.outputs);
    setup.auto_options.rig_min = ranges.min;
    setup.auto_options.rig_max = ranges.max;
  }
  if (!o.mapping.empty()) {
    setup.mapping =
        retarget::mapping_model(retarget::read_linear_map(o.mapping), in.source, in.outputs);
  }
  if (!o.prior.empty()) {
    retarget::set_map_prior(setup.auto_options, retarget::read_linear_map(o.prior),
                            in.source.channels, in.outputs);
  }
  setup.valid = in.source.valid;
  setup.frames = in.source.frames;
  setup.crosstalk.mouth_columns = retarget::mouth_or_brow_channels(in.source.channels, false);
  setup.crosstalk.brow_columns = retarget::mouth_or_brow_channels(in.source.channels, true);
  setup.crosstalk.brow_outputs = in.brow_outputs;
  setup.crosstalk.lag = o.lag;
  if (mesh) {
    setup.extra_columns = {"vertex_mean_mm", "vertex_max_mm"};
    const rig::MeshProtocol& protocol = *in.mesh;
    setup.extra = [&protocol](const Eigen::MatrixXd& predicted, const std::vector<int>& rows) {
      const rig::VertexErrors errors = protocol.vertex_errors(predicted, rows);
      return std::vector<double>{errors.mean_mm, errors.max_mm};
    };
  }
  std::unique_ptr<Progress> progress;
  setup.progress = [&](int done, int total, const std::string& what) {
    if (!progress) {
      progress = std::make_unique<Progress>("eval", total, global.quiet);
      progress->set_unit("runs");
    }
    progress->update(done);
    if (global.verbose) std::fprintf(stderr, "rigmap: eval: %s\n", what.c_str());
  };
  const Eigen::MatrixXd& X = in.source.values;
  const auto rows = retarget::evaluate_methods(X, in.truth, setup);
  if (progress) progress->finish();

  retarget::EvaluationReport report;
  report.protocol = mesh ? "mesh" : "parameter";
  for (size_t i = 0; i < o.argv.size(); ++i) report.command += (i ? " " : "") + o.argv[i];
  report.setup = in.setup_lines;
  report.setup.push_back("suggested selection: `rigmap suggest --strategy " + o.strategy + "`" +
                         (o.strategy == "medoids" ? " (its default)" : ""));
  report.setup.push_back(
      std::string("auto: given the outputs' names (the name-matched prior)") +
      (in.rig ? " and the rig's control ranges (the clamp)" : "; no rig known, no clamp"));
  {
    // What auto chose per output, on the suggested labels at the count nearest 12.
    const retarget::EvaluationRow* shown = nullptr;
    for (const auto& r : rows) {
      if (r.method != "auto" || !r.ok || r.auto_choices.empty()) continue;
      if (!shown || (r.selection == "suggested" && shown->selection != "suggested") ||
          (r.selection == shown->selection &&
           std::abs(r.labels - 12) < std::abs(shown->labels - 12))) {
        shown = &r;
      }
    }
    if (shown) {
      report.setup.push_back("auto's choices (" + shown->selection +
                             " labels, l = " + std::to_string(shown->labels) + "):");
      for (size_t j = 0; j < shown->auto_choices.size(); ++j) {
        report.setup.push_back("  " + (j < in.outputs.size() ? in.outputs[j] : std::to_string(j)) +
                               ": " + shown->auto_choices[j]);
      }
    }
  }
  report.evaluation = &setup;
  report.crosstalk_pairs = static_cast<int>(
      retarget::crosstalk_pairs(X, setup.crosstalk, setup.valid, setup.frames).size());
  for (int b : in.brow_outputs) report.brow_outputs.push_back(in.outputs[static_cast<size_t>(b)]);
  report.truth = retarget::truth_row(X, in.truth, setup);
  report.notes = in.notes;
  report.methods = methods.empty() ? retarget::default_evaluation_methods() : methods;
  report.rows = rows;
  report.vertex_errors = mesh;
  const std::vector<retarget::EvaluationSummary> summary = retarget::summarize(rows);
  const std::vector<retarget::EvaluationPlot> plots =
      retarget::evaluation_plots(summary, report.methods, setup, mesh, report.truth.crosstalk);
  for (const auto& plot : plots) report.plots.push_back(plot.file);

  write_text_file(dir, "results.csv", retarget::evaluation_results_csv(rows, mesh));
  write_plots(dir, plots);
  const EvalViews views = write_eval_views(o, in, setup, summary, mesh, global);
  report.views = views.lines;
  write_text_file(dir, "report.md", retarget::evaluation_report_markdown(report));
  int failed = 0;
  for (const auto& r : rows) failed += r.ok ? 0 : 1;
  say(global, "eval: " + std::to_string(rows.size()) + " runs (" + std::to_string(failed) +
                  " failed); wrote " + (dir / "report.md").string() + ", results.csv and " +
                  std::to_string(plots.size()) + " plots" +
                  (views.written ? " and the error views" : "") + " (PNG and SVG)");
}

}  // namespace

void add_eval_commands(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Score the retargeting methods against ground truth (report.md, results.csv, plots)");
  eval->add_option("--source", options->source,
                   "Source performance (any sequence format) or builtin:performance")
      ->required();
  eval->add_option(
      "--truth", options->truth,
      "Parameter protocol: the true rig parameters of every source frame (CSV), or builtin:artist");
  eval->add_option("--actor", options->actor,
                   "Mesh protocol: the rig the source drives (e.g. the ICT-FaceKit folder)");
  eval->add_option("--character", options->character,
                   "Mesh protocol: the character rig, same topology as the actor");
  eval->add_option(
      "--data-root", options->data_root,
      "Folder for data: paths in rig JSON (default $RIGMAP_DATA_ROOT or ../shared/data)");
  eval->add_option("-o,--output", options->out_dir, "Output folder")->required();
  eval->add_option("--labels", options->labels, "Label counts (default 4,6,8,10,12,15,20,30)")
      ->delimiter(',');
  eval->add_option("--selection", options->selection, "suggested and/or random (default both)")
      ->delimiter(',');
  eval->add_option("--strategy", options->strategy,
                   "The suggested selection's strategy: medoids (suggest's default), farthest, "
                   "ted or coverage");
  eval->add_option("--seeds", options->seeds, "Random selections: seeds 1..S (default 10)");
  eval->add_option(
          "--methods", options->methods,
          "Methods <solver>-<regularizer>-<kernel>[-loo], auto, mapping or label-mean (default: "
          "all 38, and mapping with --mapping)")
      ->delimiter(',');
  eval->add_option("--mapping", options->mapping,
                   "Method mapping: a hand-made map (text or csv, docs/maps.md) scored as it is");
  eval->add_option("--prior", options->prior,
                   "Method auto: a hand-made map the fit shrinks toward (docs/maps.md)");
  eval->add_option("--every", options->every, "Use every k-th frame of the source (default 1)");
  eval->add_option("--vertex-every", options->vertex_every,
                   "Mesh protocol: vertex errors on every k-th frame (default 1)");
  eval->add_option("--unit-mm", options->unit_mm,
                   "Millimetres per mesh unit (default 10: centimetres)");
  eval->add_option("--crosstalk-lag", options->lag,
                   "Frames between the two frames of a cross-talk pair (default 5)");
  eval->add_option("--views", options->views,
                   "Error views: frames in views.png/.svg where the best methods are farthest "
                   "from the truth (default 4; 0: none)")
      ->check(CLI::Range(0, 64));
  eval->add_option("--view-methods", options->view_methods,
                   "Methods in the error views (default: the three best at the label count "
                   "nearest 12)")
      ->delimiter(',');
  eval->add_option("--view-size", options->view_size, "Error views: tile size in pixels (192)")
      ->check(CLI::Range(32, 2048));
  eval->add_option("--truth-rig", options->truth_rig,
                   "Parameter protocol: the rig the truth poses, for the error views (default "
                   "builtin:ict-character for builtin:artist)");
  eval->add_option("--gl", options->gl, "Offscreen GL of the error views: osmesa or egl");
  add_source_flags(eval, options->read);
  eval->callback([options, &global, eval]() {
    options->argv = {"rigmap", "eval"};
    for (const CLI::Option* opt : eval->get_options()) {
      if (opt->count() == 0 || opt->get_name() == "--help") continue;
      std::string joined;
      for (const auto& r : opt->results()) joined += (joined.empty() ? "" : ",") + r;
      options->argv.push_back(opt->get_name().substr(0, opt->get_name().find(',')));
      options->argv.push_back(joined);
    }
    run_eval(*options, global);
  });
}

}  // namespace cli
