#pragma once
// What the error views of `rigmap eval` show (retarget/evaluation.h): one run of the evaluation,
// a few methods and the frames where they are farthest from the truth. The figure itself (the
// truth, each method's face and its error view per frame) is drawn by render/figure.h.
//
//   EvaluationView view = choose_view(summarize(rows), setup, measure, {}, 3);
//   EvaluationRun run = evaluation_run(X, T, setup, view.methods[0], view.selection, view.labels,
//                                      view.seed);
//   std::vector<int> shown = farthest_rows(run.predicted, T, unlabelled, 4);

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retarget/evaluation.h"

namespace retarget {

struct EvaluationView {
  int labels = 0;
  std::string selection;  // "suggested", else "random" with the setup's first seed
  uint64_t seed = 0;
  std::vector<std::string> methods;
};

// The run the views show: the label count of setup.label_counts nearest 12 (what an artist
// poses; ties to the smaller), the "suggested" selection when evaluated (else "random" with
// setup.first_seed). Methods: `methods` when given (each must have been evaluated; InputError
// naming "--view-methods" otherwise), else the `best` methods with the lowest mean of summary
// measure `measure` (EvaluationMeasure) at that label count and selection, label-mean and
// methods whose every run failed left out, ties in the order evaluated.
EvaluationView choose_view(const std::vector<EvaluationSummary>& summaries,
                           const EvaluationSetup& setup, size_t measure,
                           const std::vector<std::string>& methods, int best);

// `count` of the `candidates` rows (say the unlabelled valid ones) where F is farthest from T
// (root mean square over the columns), chosen greedily from the farthest down, each at least
// candidates.size() / (2 * count) rows from those already chosen (so that one bad stretch does not
// take every view); returned in row order. Fewer when there are fewer candidates.
std::vector<int> farthest_rows(const Eigen::MatrixXd& F, const Eigen::MatrixXd& T,
                               const std::vector<int>& candidates, int count);

}  // namespace retarget
