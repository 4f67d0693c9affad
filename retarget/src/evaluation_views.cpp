// The error views' run, methods and frames (see retarget/evaluation_views.h).
#include "retarget/evaluation_views.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "sequence/error.h"

namespace retarget {

EvaluationView choose_view(const std::vector<EvaluationSummary>& summaries,
                           const EvaluationSetup& setup, size_t measure,
                           const std::vector<std::string>& methods, int best) {
  if (setup.label_counts.empty() || setup.selections.empty())
    throw InputError("--labels", 0, 0, "expected at least one label count and selection");
  EvaluationView view;
  view.labels = setup.label_counts.front();
  for (int l : setup.label_counts) {
    const int d = std::abs(l - 12), d_best = std::abs(view.labels - 12);
    if (d < d_best || (d == d_best && l < view.labels)) view.labels = l;
  }
  const bool suggested = std::find(setup.selections.begin(), setup.selections.end(), "suggested") !=
                         setup.selections.end();
  view.selection = suggested ? "suggested" : "random";
  view.seed = suggested ? 0 : setup.first_seed;

  std::vector<const EvaluationSummary*> here;
  for (const EvaluationSummary& s : summaries)
    if (s.labels == view.labels && s.selection == view.selection) here.push_back(&s);
  if (!methods.empty()) {
    for (const std::string& m : methods) {
      const bool evaluated = std::any_of(
          here.begin(), here.end(), [&](const EvaluationSummary* s) { return s->method == m; });
      if (!evaluated)
        throw InputError("--view-methods", 0, 0,
                         "found '" + m + "', expected one of the evaluated methods (--methods)");
    }
    view.methods = methods;
    return view;
  }
  std::vector<const EvaluationSummary*> ranked;
  for (const EvaluationSummary* s : here)
    if (s->method != "label-mean" && s->runs > 0 && measure < s->mean.size()) ranked.push_back(s);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [measure](const EvaluationSummary* a, const EvaluationSummary* b) {
                     return a->mean[measure] < b->mean[measure];
                   });
  for (size_t i = 0; i < ranked.size() && static_cast<int>(i) < best; ++i)
    view.methods.push_back(ranked[i]->method);
  return view;
}

std::vector<int> farthest_rows(const Eigen::MatrixXd& F, const Eigen::MatrixXd& T,
                               const std::vector<int>& candidates, int count) {
  if (F.rows() != T.rows() || F.cols() != T.cols())
    throw InputError("views", 0, 0, "the prediction and the truth differ in shape");
  if (count <= 0 || candidates.empty()) return {};
  std::vector<double> distance(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const int r = candidates[i];
    if (r < 0 || r >= F.rows()) throw InputError("views", 0, 0, "row out of range");
    distance[i] =
        T.cols() == 0
            ? 0.0
            : std::sqrt((F.row(r) - T.row(r)).squaredNorm() / static_cast<double>(T.cols()));
  }
  std::vector<size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return distance[a] > distance[b]; });
  const int gap = static_cast<int>(candidates.size() / (2 * static_cast<size_t>(count)));
  std::vector<int> chosen;
  for (size_t i : order) {
    if (static_cast<int>(chosen.size()) == count) break;
    const int r = candidates[i];
    const bool apart = std::all_of(chosen.begin(), chosen.end(),
                                   [&](int c) { return std::abs(c - r) >= std::max(gap, 1); });
    if (apart) chosen.push_back(r);
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

}  // namespace retarget
