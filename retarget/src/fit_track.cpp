// The user's loop in one call (retarget/fit_track.h).
#include "retarget/fit_track.h"

#include <utility>

#include "retarget/select.h"
#include "retarget/smoothing.h"
#include "retarget/tracks.h"
#include "sequence/error.h"

namespace retarget {

FittedMethod fit_method(const Sequence& source, const std::vector<int>& rows,
                        const Eigen::MatrixXd& labels,
                        const std::vector<std::string>& output_channels, const FitSpec& spec) {
  // The adjustments name outputs: refused before the fit when they name one the labels lack.
  std::vector<OutputAdjustment> adjustments = bind_adjustments(spec.adjustments, output_channels);
  const std::vector<uint8_t> valid = valid_flags(source);
  FittedMethod fitted;
  if (spec.method == "auto") {
    AutoOptions options = spec.auto_options;
    // The name-matched prior: output channels named like the source's.
    if (options.output_names.empty()) options.output_names = output_channels;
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
  if (spec.neutral.enabled()) {
    fitted.model.neutral = take_neutral(source.values, source, spec.neutral, "the source");
  }
  fitted.model.adjustments = std::move(adjustments);
  return fitted;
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
