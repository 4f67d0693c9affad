#pragma once
// Saving and loading a fitted retarget::Model as JSON: what `rigmap retarget --model-out` and a
// job's fit stage write, and what `rigmap apply` reads. The file:
//   { "format": "rigmap-model", "version": 1 (2 when any version-2 key below is present, 3 with
//     "adjustments"),
//     "method": "rls-lle-rbf",
//     "options": { "solver", "regularizer", "kernel", "neighbors", "alpha", "beta", "gamma",
//                  "degree", "coef0", "C", "epsilon", "tol", "landmarks", "lle_reg" },
//     "input_channels": [...D names], "output_channels": [...n names],
//     "input_mean": [D], "input_std": [D],
//     "landmarks": [[D] x m]  (kernel methods; [] for linear),
//     "weights": [[n] x m or D], "bias": [n],
//     "fit_frames", "num_labels", "feature_rank", "svr_converged",
//     version 2: "input_scale": [D], "output_lower"/"output_upper": [n],
//                "parts": [{"label", "outputs": [indices], "model": {...}}] (method "auto"),
//                "neutral": [D] (the fit take's neutral, retarget/neutral.h),
//     version 3: "adjustments": {output name: {"gain", "offset", "min", "max", "curve"}}
//                (retarget/adjustments.h; the outputs whose adjustment is not the identity),
//     "caption": "..."        (optional: a job method's caption),
//     "selection": {...}      (optional: what --select loo chose),
//     "auto_choices": [...]   (optional: what method auto chose per output),
//     "smooth_seconds": s     (optional: the smoothing retarget applied) }
// Keys are written in alphabetical order; numbers with the shortest text that reads back to the
// same double, so save -> load -> save gives the same bytes.
//
// A new field of the model goes into model_io.cpp's two functions model_to_json() and
// model_from_json_impl(); a new note beside the model into ModelFileNotes.

#include <optional>
#include <string>
#include <vector>

#include "retarget/method.h"
#include "retarget/model.h"

namespace retarget {

// What --select loo chose, recorded in the file (not needed to apply the model).
struct SelectionRecord {
  double loo_mse = 0.0;
  int candidates = 0;
  // Also list the chosen alpha, beta, gamma, C and epsilon (a job's fit stage does).
  std::optional<MethodOptions> chosen;
};

// Notes written beside the model; load_model() ignores them.
struct ModelFileNotes {
  std::string caption;  // written when not empty
  std::optional<SelectionRecord> selection;
  // Method auto's candidate chosen for each output, in output order (written when not empty).
  std::vector<std::string> auto_choices;
  // The temporal smoothing (seconds) the track was made with; written when > 0.
  double smooth_seconds = 0.0;
};

// The file's text (JSON, ending in a newline).
std::string model_to_json_text(const Model& model, const ModelFileNotes& notes = {});
// Throws InputError naming `file` and the JSON key (or the line and column of a syntax error)
// on a missing or malformed key.
Model model_from_json_text(const std::string& text, const std::string& file);

// Written atomically (rigmap/atomic_file.h).
void save_model(const Model& model, const std::string& path, const ModelFileNotes& notes = {});
// Throws InputError naming the file on a file that cannot be read or is not a model file.
Model load_model(const std::string& path);
// The "smooth_seconds" note of a model file (what `rigmap apply` smooths with by default); 0 when
// absent or unreadable (load_model() reports a bad file).
double model_smooth_seconds(const std::string& path);

}  // namespace retarget
