#pragma once
// The user's loop in one call, as `rigmap retarget`, a job's fit stage and library users run it:
// fit a method (auto, one of the contract's 18, or one tuned by leave-one-out) on the labelled
// frames of a performance, then apply it to every frame, fill the invalid frames with the nearest
// valid frame's result and smooth the track when asked.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "retarget/adjustments.h"
#include "retarget/auto_method.h"
#include "retarget/linear_map.h"
#include "retarget/method.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "retarget/neutral.h"
#include "sequence/sequence.h"

namespace retarget {

// Which method, and how it is chosen.
struct FitSpec {
  // "auto", "mapping" (a hand-made map applied as it is) or a name of method_names()
  // (retarget/method.h).
  std::string method = "auto";
  MethodOptions options;     // a contract method's options (auto and mapping ignore them)
  bool select_loo = false;   // tune the contract method's options by leave-one-out (select.h)
  AutoOptions auto_options;  // auto's candidates
  LinearMap mapping;         // method "mapping": the map (--mapping)
  // Method auto: a hand-made map the fit shrinks toward (--prior), for each output it names (the
  // others keep the name-matched prior); no outputs: none.
  LinearMap prior;
  NeutralSpec neutral;  // set: the model records the source's neutral (neutral.h)
  // Saved in the model, applied after it (adjustments.h); bound to the outputs before the fit.
  AdjustmentSpec adjustments;
};

// Method "mapping": `map` bound to the source's channels and the outputs, as a linear Model
// (hand_made_map set; no labels needed). Throws InputError naming the map's file when it names no
// curve of the source or no output.
Model mapping_model(const LinearMap& map, const Sequence& source,
                    const std::vector<std::string>& output_channels);

// Method auto's hand-made prior (AutoOptions::prior_weights, prior_offset, prior_outputs): `map`
// bound to the source's channels and the outputs; the outputs it names take it. Throws as
// bind_linear_map does.
void set_map_prior(AutoOptions& options, const LinearMap& map,
                   const std::vector<std::string>& input_channels,
                   const std::vector<std::string>& output_channels);

struct FittedMethod {
  Model model;                               // input/output channel names set
  std::vector<AutoChoice> choices;           // auto: one per output
  std::optional<SelectionRecord> selection;  // select_loo: what was chosen
};

// `rows` are the labelled rows of `source` (labelled_frames.h), `labels` their values (rows x
// outputs) named by `output_channels`. Throws InputError / std::invalid_argument as fit() does,
// and InputError before any fit for spec.adjustments naming an output not in `output_channels`
// or for spec.neutral naming a frame `source` lacks or lost (the message names `source_name`).
FittedMethod fit_method(const Sequence& source, const std::vector<int>& rows,
                        const Eigen::MatrixXd& labels,
                        const std::vector<std::string>& output_channels, const FitSpec& spec,
                        const std::string& source_name = "the source");

// A take's fit from its files, as `rigmap retarget` and Python's fit() run it: the take and the
// examples checked (frames and channels present, values in the solvers' range), the labelled
// rows found (labelled_frames.h), the fit (a bad neutral frame refused naming the take), and what a
// hand-made map (spec.mapping, spec.prior) leaves unbound as warning lines. `examples` null:
// method mapping without labels, whose outputs are `outputs` (a rig's parameters), or the map's
// controls when `outputs` is empty. Throws InputError naming the file at fault.
struct TakeFit {
  FittedMethod fitted;
  std::vector<int> rows;             // the labelled rows of the take
  std::vector<std::string> outputs;  // the model's outputs
  std::vector<std::string> warnings;
};
TakeFit fit_take(const Sequence& source, const std::string& source_name, const Sequence* examples,
                 const std::string& examples_name, std::vector<std::string> outputs,
                 const FitSpec& spec);

// The notes saved beside a fitted model (save_model): what auto or the selection chose, the
// smoothing applied, the caption.
ModelFileNotes model_notes(const FittedMethod& fitted, double smooth_seconds,
                           const std::string& caption = {});

// N x outputs: the model applied to `inputs` (the performance's columns in the model's order,
// tracks.h model_inputs()), invalid frames filled with the nearest valid frame's result, then
// smoothed over `smooth_seconds` (0: not smoothed; smoothing.h) at the performance's rate. Throws
// StageError when the result is not finite.
Eigen::MatrixXd apply_to_track(const Model& model, const Eigen::MatrixXd& inputs,
                               const Sequence& performance, double smooth_seconds);

}  // namespace retarget
