#pragma once
// The error views of `rigmap eval`: one figure (views.png and views.svg) of the frames where the
// best methods are farthest from the truth, with the truth, each method's face and its error view
// (per-vertex distance to the truth in mm, one scale) in a row per frame
// (retarget/evaluation_views.h chooses the run, methods and frames; render/figure.h draws it).

#include <string>
#include <vector>

#include "pipeline/eval_inputs.h"
#include "pipeline/global.h"
#include "retarget/evaluation.h"

namespace pipeline {

// Refuses (UsageError) a bad --gl, and --view-methods naming a method that `methods` (what runs)
// lacks, before the evaluation starts.
void check_eval_views(const EvalOptions& o, const std::vector<std::string>& methods);

struct EvalViews {
  bool written = false;            // DIR/views.png and DIR/views.svg
  std::vector<std::string> lines;  // report.md's "Error views" (why there are none, if none)
};
// Writes the views when the inputs have a rig to pose (in.rig) and o.views > 0.
EvalViews write_eval_views(const EvalOptions& o, const EvaluationInputs& in,
                           const retarget::EvaluationSetup& setup,
                           const std::vector<retarget::EvaluationSummary>& summary, bool mesh,
                           const GlobalOptions& global);

}  // namespace pipeline
