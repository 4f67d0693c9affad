// The user's loop in one call (retarget/fit_track.h).
#include "retarget/fit_track.h"

#include <limits>
#include <utility>

#include "retarget/labelled_frames.h"
#include "retarget/select.h"
#include "retarget/smoothing.h"
#include "retarget/tracks.h"
#include "sequence/error.h"

namespace retarget {

FittedMethod fit_method(const Sequence& source, const std::vector<int>& rows,
                        const Eigen::MatrixXd& labels,
                        const std::vector<std::string>& output_channels, const FitSpec& spec,
                        const std::string& source_name) {
  // The adjustments name outputs and the neutral a frame: refused before the fit.
  std::vector<OutputAdjustment> adjustments = bind_adjustments(spec.adjustments, output_channels);
  const Eigen::RowVectorXd neutral =
      spec.neutral.enabled() ? take_neutral(source.values, source, spec.neutral, source_name)
                             : Eigen::RowVectorXd();
  const std::vector<uint8_t> valid = valid_flags(source);
  FittedMethod fitted;
  if (spec.method == "mapping") {
    if (spec.mapping.outputs.empty()) {
      throw InputError("--mapping", 0, 0, "method mapping needs a map, expected --mapping FILE");
    }
    fitted.model = mapping_model(spec.mapping, source, output_channels);
    fitted.model.num_labels = static_cast<int>(rows.size());
  } else if (spec.method == "auto") {
    AutoOptions options = spec.auto_options;
    // The name-matched prior: output channels named like the source's.
    if (options.output_names.empty()) options.output_names = output_channels;
    if (!spec.prior.outputs.empty()) {
      set_map_prior(options, spec.prior, source.channels, output_channels);
    }
    fitted.model =
        fit_auto(source.values, rows, labels, valid, options, &fitted.choices, source.channels);
  } else {
    const MethodOptions options = parse_method(spec.method, spec.options);
    check_method_options(options);
    if (spec.select_loo) {
      Selection selection = select_loo(source.values, rows, labels, options, valid);
      fitted.model = std::move(selection.model);
      fitted.selection =
          SelectionRecord{selection.loo_mse, selection.candidates, selection.options};
    } else {
      fitted.model = fit(source.values, rows, labels, options, valid);
    }
  }
  fitted.model.input_channels = source.channels;
  fitted.model.output_channels = output_channels;
  fitted.model.neutral = neutral;
  fitted.model.adjustments = std::move(adjustments);
  return fitted;
}

TakeFit fit_take(const Sequence& source, const std::string& source_name, const Sequence* examples,
                 const std::string& examples_name, std::vector<std::string> outputs,
                 const FitSpec& spec) {
  check_solver_range(source, source_name);
  if (examples) check_solver_range(*examples, examples_name);
  if (source.num_channels() < 1 || source.num_frames() < 1) {
    throw InputError(source_name, 0, 0, "found no frames or no channels");
  }
  TakeFit out;
  Eigen::MatrixXd labels;
  if (examples) {
    out.rows = labelled_rows(source, *examples, examples_name, source_name);
    out.outputs = examples->channels;
    labels = examples->values;
  } else {
    if (outputs.empty()) {
      for (const MapOutput& o : spec.mapping.outputs) outputs.push_back(o.control);
    }
    out.outputs = std::move(outputs);
    labels.resize(0, static_cast<long>(out.outputs.size()));
  }
  out.fitted = fit_method(source, out.rows, labels, out.outputs, spec, source_name);
  for (const LinearMap* map : {&spec.mapping, &spec.prior}) {
    for (std::string& line : unbound_map_warnings(*map, source.channels, out.outputs))
      out.warnings.push_back(std::move(line));
  }
  return out;
}

void set_map_prior(AutoOptions& options, const LinearMap& map,
                   const std::vector<std::string>& input_channels,
                   const std::vector<std::string>& output_channels) {
  const BoundMap b = bind_linear_map(map, input_channels, output_channels);
  options.prior_weights = b.weights;
  options.prior_offset = b.offset;
  options.prior_outputs.assign(output_channels.size(), 0);
  for (const MapOutput& o : map.outputs) {
    for (size_t j = 0; j < output_channels.size(); ++j) {
      if (output_channels[j] == o.control) options.prior_outputs[j] = 1;
    }
  }
  options.prior_label = map.file.empty() ? "the map" : "the map " + map.file;
}

Model mapping_model(const LinearMap& map, const Sequence& source,
                    const std::vector<std::string>& output_channels) {
  const BoundMap b = bind_linear_map(map, source.channels, output_channels);
  Model m;
  m.options.solver = Solver::kRls;
  m.options.regularizer = Regularizer::kNone;
  m.options.kernel = KernelType::kLinear;
  m.hand_made_map = true;
  m.map_file = map.file;
  m.weights = b.weights;
  m.bias = b.offset;
  if (b.lower.array().isFinite().any() || b.upper.array().isFinite().any()) {
    // The map's clamp; an unclamped side as the largest double (a model file holds no infinity).
    const double big = std::numeric_limits<double>::max();
    m.output_lower = b.lower.cwiseMax(-big);
    m.output_upper = b.upper.cwiseMin(big);
  }
  // The input statistics over the valid frames, as fit() keeps them.
  const std::vector<uint8_t> valid = valid_flags(source);
  const long D = source.values.cols();
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(D), sq = Eigen::RowVectorXd::Zero(D);
  int frames = 0;
  for (long i = 0; i < source.values.rows(); ++i) {
    if (!valid.empty() && !valid[static_cast<size_t>(i)]) continue;
    sum += source.values.row(i);
    ++frames;
  }
  m.input_mean = frames > 0 ? Eigen::RowVectorXd(sum / frames) : sum;
  for (long i = 0; i < source.values.rows(); ++i) {
    if (!valid.empty() && !valid[static_cast<size_t>(i)]) continue;
    sq += (source.values.row(i) - m.input_mean).array().square().matrix();
  }
  m.input_std = frames > 0 ? Eigen::RowVectorXd((sq / frames).array().sqrt().matrix()) : sq;
  m.fit_frames = frames;
  m.input_channels = source.channels;
  m.output_channels = output_channels;
  return m;
}

ModelFileNotes model_notes(const FittedMethod& fitted, double smooth_seconds,
                           const std::string& caption) {
  ModelFileNotes notes;
  notes.caption = caption;
  notes.selection = fitted.selection;
  for (const AutoChoice& choice : fitted.choices) notes.auto_choices.push_back(choice.candidate);
  notes.smooth_seconds = smooth_seconds;
  return notes;
}

Eigen::MatrixXd apply_to_track(const Model& model, const Eigen::MatrixXd& inputs,
                               const Sequence& performance, double smooth_seconds) {
  const std::vector<uint8_t> valid = valid_flags(performance);
  Eigen::MatrixXd F = model.apply(inputs);
  fill_invalid_rows(F, valid);
  if (smooth_seconds > 0) {
    F = smooth_track(F, performance.fps, {smooth_seconds}, performance.frames);
  }
  if (!F.allFinite()) throw StageError("the fitted mapping produced non-finite values");
  return F;
}

}  // namespace retarget
