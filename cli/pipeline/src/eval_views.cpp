// The error views of `rigmap eval` (eval_views.h).
#include "pipeline/eval_views.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "pipeline/render_options.h"
#include "pipeline/report.h"
#include "render/clip.h"
#include "render/figure.h"
#include "render/gl_context.h"
#include "render/plot.h"
#include "render/review.h"
#include "render/timeline.h"
#include "retarget/evaluation_report.h"
#include "retarget/evaluation_views.h"
#include "retarget/extrapolation.h"
#include "rig/bind.h"

namespace pipeline {

namespace {

// F (N x the truth's columns, named `outputs`) as the rig's parameters.
Eigen::MatrixXd rig_parameters(const Eigen::MatrixXd& F, const std::vector<std::string>& outputs,
                               const retarget::Sequence& source, const rig::Rig& rig,
                               const std::string& what) {
  retarget::Sequence track;
  track.channels = outputs;
  track.frames = source.frames;
  track.fps = source.fps;
  track.values = F;
  return rig::bind_track(track, rig, what).parameters;
}

}  // namespace

void check_eval_views(const EvalOptions& o, const std::vector<std::string>& methods) {
  gl_backend(o.gl);
  for (const std::string& m : o.view_methods)
    if (std::find(methods.begin(), methods.end(), m) == methods.end())
      throw UsageError("--view-methods: '" + m +
                       "' is not among the methods evaluated (--methods)");
}

EvalViews write_eval_views(const EvalOptions& o, const EvaluationInputs& in,
                           const retarget::EvaluationSetup& setup,
                           const std::vector<retarget::EvaluationSummary>& summary, bool mesh,
                           const GlobalOptions& global) {
  if (o.views <= 0) return {};
  if (!in.rig)
    return {false,
            {"None: the truth's rig is unknown (give --truth-rig RIG to see the methods on it)."}};
  const size_t measure = mesh ? retarget::kVertexMeanMm : retarget::kRmse;
  const retarget::EvaluationView view =
      retarget::choose_view(summary, setup, measure, o.view_methods, 3);
  if (view.methods.empty()) return {false, {"None: no method other than label-mean succeeded."}};
  const Eigen::MatrixXd& X = in.source.values;
  std::vector<retarget::EvaluationRun> runs;
  for (const std::string& method : view.methods)
    runs.push_back(retarget::evaluation_run(X, in.truth, setup, method, view.selection, view.labels,
                                            view.seed));
  const std::vector<int>& labelled = runs.front().labelled;
  const std::vector<int> shown =
      retarget::farthest_rows(runs.front().predicted, in.truth, runs.front().unlabelled, o.views);

  const rig::Rig& rig = *in.rig;
  render::ClipPanel truth;
  truth.caption = "truth";
  truth.rig = &rig;
  truth.parameters = rig_parameters(in.truth, in.outputs, in.source, rig, "the truth");
  std::vector<render::ClipPanel> methods;
  for (size_t m = 0; m < runs.size(); ++m) {
    render::ClipPanel panel;
    panel.caption = view.methods[m];
    panel.rig = &rig;
    panel.parameters = rig_parameters(runs[m].predicted, in.outputs, in.source, rig, panel.caption);
    panel.guesses = true;
    methods.push_back(std::move(panel));
  }
  render::ClipOptions options;
  options.panel_width = options.panel_height = o.view_size;
  options.error.unit_mm = o.unit_mm;
  const render::ClipTimeline timeline = render::timeline_of(in.source);
  // The extrapolation flag needs two labels that differ; without it no row is marked.
  Eigen::VectorXd flag = Eigen::VectorXd::Zero(X.rows());
  try {
    flag = retarget::extrapolation(X, labelled, setup.valid);
  } catch (const rigmap::InputError&) {
  }
  std::vector<int64_t> labelled_frames;
  for (int r : labelled) labelled_frames.push_back(timeline.frames[static_cast<size_t>(r)]);
  render::mark_guessing(timeline, std::vector<double>(flag.data(), flag.data() + flag.size()),
                        labelled_frames, shown, options);
  std::vector<render::ClipPanel> panels =
      render::truth_error_panels({}, std::move(truth), std::move(methods), options);

  const render::GlContext gl(gl_backend(o.gl));
  render::ClipRenderer clip(gl, std::move(panels), timeline, options);
  render::FigureGrid grid = render::clip_figure(clip, shown);
  // With --every k the source is renumbered (retarget::every_kth_frame): name the take's row too.
  const auto take_row = [&](size_t k) {
    return std::to_string(timeline.frames[static_cast<size_t>(shown[k])] * o.every);
  };
  for (size_t k = 0; k < shown.size(); ++k) {
    if (o.every > 1) grid.row_captions[k] += " (take row " + take_row(k) + ")";
    const double e = flag(shown[k]);
    if (e > 1.0) grid.row_captions[k] += ", extrapolating: " + render::format_tick(e, 0.1);
  }
  const std::string selection =
      view.selection == "suggested" ? "suggested" : "random, seed " + std::to_string(view.seed);
  render::FigureOptions figure;
  figure.title = std::to_string(view.labels) + " labels (" + selection + "): the frames where " +
                 view.methods.front() + " is farthest from the truth";
  const std::filesystem::path dir(o.out_dir);
  render::write_figure(grid, figure, (dir / "views.png").string(), (dir / "views.svg").string(),
                       (dir / "views.pdf").string());
  if (global.verbose)
    say(global, "rigmap: eval: error views of " + std::to_string(shown.size()) + " frames");

  std::string frames, take_rows;
  for (size_t k = 0; k < shown.size(); ++k) {
    frames += (k ? ", " : "") + std::to_string(timeline.frames[static_cast<size_t>(shown[k])]);
    take_rows += (k ? ", " : "") + take_row(k);
  }
  if (o.every > 1)
    frames +=
        " (of every " + std::to_string(o.every) + "th frame: the take's rows " + take_rows + ")";
  std::string names;
  for (size_t m = 0; m < view.methods.size(); ++m) names += (m ? ", " : "") + view.methods[m];
  return {
      true,
      {"The truth, " + names + " and each one's error view (per-vertex distance to the truth's " +
           "mesh in mm, one colour scale for every view) at " + std::to_string(view.labels) +
           " labels (" + selection + "), on the frames where " + view.methods.front() +
           " is farthest from the truth in " + (mesh ? "controls" : "parameters") +
           " (RMS): " + frames +
           ". A row marked \"extrapolating\" (with its flag) is farther from every label than the "
           "labels " +
           "are from each other.",
       "", "![views.png](views.png) (vector: [views.svg](views.svg))"}};
}

}  // namespace pipeline
