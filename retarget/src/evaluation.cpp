// The parameter protocol of `rigmap eval` (see retarget/evaluation.h).
#include "retarget/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "retarget/metrics.h"
#include "retarget/model.h"
#include "retarget/select.h"
#include "retarget/suggest.h"
#include "sequence/error.h"

namespace retarget {

uint64_t SplitMix64::next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t SplitMix64::below(uint64_t n) {
  // Reject the top partial block of 2^64 so that every residue is equally likely.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  for (;;) {
    const uint64_t r = next();
    if (r < limit) return r % n;
  }
}

std::vector<int> random_label_rows(int N, const std::vector<uint8_t>& valid, uint64_t seed) {
  std::vector<int> rows;
  for (int i = 0; i < N; ++i)
    if (valid.empty() || valid[static_cast<size_t>(i)]) rows.push_back(i);
  SplitMix64 rng(seed);
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    const size_t j = i + static_cast<size_t>(rng.below(rows.size() - i));
    std::swap(rows[i], rows[j]);
  }
  return rows;
}

std::vector<std::pair<int, int>> crosstalk_pairs(const Eigen::MatrixXd& X,
                                                 const CrosstalkOptions& o,
                                                 const std::vector<uint8_t>& valid,
                                                 const std::vector<int64_t>& frames) {
  std::vector<std::pair<int, int>> pairs;
  if (o.lag < 1 || o.mouth_columns.empty()) return pairs;
  const int N = static_cast<int>(X.rows());
  auto ok = [&](int r) { return valid.empty() || valid[static_cast<size_t>(r)] != 0; };
  for (int a = 0; a + o.lag < N; ++a) {
    const int b = a + o.lag;
    if (!ok(a) || !ok(b)) continue;
    if (!frames.empty() && frames[static_cast<size_t>(b)] - frames[static_cast<size_t>(a)] != o.lag)
      continue;
    double mouth = 0.0, brow = 0.0;
    for (int c : o.mouth_columns) mouth = std::max(mouth, std::abs(X(b, c) - X(a, c)));
    for (int c : o.brow_columns) brow = std::max(brow, std::abs(X(b, c) - X(a, c)));
    if (mouth >= o.mouth_min && brow <= o.brow_max) pairs.push_back({a, b});
  }
  return pairs;
}

double crosstalk(const Eigen::MatrixXd& F, const std::vector<std::pair<int, int>>& pairs,
                 const std::vector<int>& brow_outputs) {
  if (pairs.empty() || brow_outputs.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [a, b] : pairs) {
    double s = 0.0;
    for (int j : brow_outputs) s += std::abs(F(b, j) - F(a, j));
    sum += s / static_cast<double>(brow_outputs.size());
  }
  return sum / static_cast<double>(pairs.size());
}

std::vector<std::string> default_evaluation_methods() {
  std::vector<std::string> out = {"auto"};
  for (const std::string& m : method_names()) out.push_back(m);
  for (const std::string& m : method_names()) out.push_back(m + "-loo");
  out.push_back("label-mean");
  return out;
}

namespace {

struct ParsedMethod {
  bool label_mean = false;
  bool is_auto = false;
  bool mapping = false;
  bool loo = false;
  MethodOptions options;
};

ParsedMethod parse_eval_method(const std::string& name, const MethodOptions& base) {
  ParsedMethod m;
  if (name == "label-mean") {
    m.label_mean = true;
    return m;
  }
  if (name == "auto") {
    m.is_auto = true;
    return m;
  }
  if (name == "mapping") {
    m.mapping = true;
    return m;
  }
  std::string core = name;
  const std::string suffix = "-loo";
  if (core.size() > suffix.size() &&
      core.compare(core.size() - suffix.size(), suffix.size(), suffix) == 0) {
    m.loo = true;
    core.resize(core.size() - suffix.size());
  }
  try {
    m.options = parse_method(core, base);
  } catch (const InputError& e) {
    throw InputError("--methods", 0, 0,
                     "found '" + name + "', expected <solver>-<regularizer>-<kernel> (e.g. " +
                         "rls-lle-rbf), the same with -loo, auto, mapping or label-mean (" +
                         e.what() + ")");
  }
  return m;
}

int count_valid(int N, const std::vector<uint8_t>& valid) {
  if (valid.empty()) return N;
  return static_cast<int>(
      std::count_if(valid.begin(), valid.end(), [](uint8_t v) { return v != 0; }));
}

// The method's prediction for every row of X from the labels Y_L at rows `labelled`; the wall
// time of the fit into fit_seconds.
Eigen::MatrixXd predict(const ParsedMethod& method, const Eigen::MatrixXd& X,
                        const std::vector<int>& labelled, const Eigen::MatrixXd& Y_L,
                        const EvaluationSetup& setup, double* fit_seconds,
                        std::vector<std::string>* auto_choices = nullptr) {
  const std::vector<uint8_t>& valid = setup.valid;
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (method.label_mean) {
    Eigen::MatrixXd F = Y_L.colwise().mean().replicate(X.rows(), 1);
    *fit_seconds = elapsed();
    return F;
  }
  if (method.mapping) {  // the map as it is: the labels are not used
    Eigen::MatrixXd F = setup.mapping.apply(X);
    *fit_seconds = elapsed();
    return F;
  }
  if (method.is_auto) {
    std::vector<AutoChoice> choices;
    const Model model =
        fit_auto(X, labelled, Y_L, valid, setup.auto_options, &choices, setup.input_names);
    *fit_seconds = elapsed();
    if (auto_choices) {
      auto_choices->clear();
      for (const AutoChoice& c : choices) auto_choices->push_back(c.candidate);
    }
    return model.apply(X);
  }
  if (method.loo) {
    const Selection s = select_loo(X, labelled, Y_L, method.options, valid);
    *fit_seconds = elapsed();
    return s.model.apply(X);
  }
  const Model model = fit(X, labelled, Y_L, method.options, valid);
  *fit_seconds = elapsed();
  return model.apply(X);
}

// The valid rows of an N-row track that are not among `labelled`, in order.
std::vector<int> unlabelled_rows(int N, const std::vector<int>& labelled,
                                 const std::vector<uint8_t>& valid) {
  std::vector<uint8_t> is_label(static_cast<size_t>(N), 0);
  for (int r : labelled) is_label[static_cast<size_t>(r)] = 1;
  std::vector<int> rows;
  for (int r = 0; r < N; ++r)
    if (!is_label[static_cast<size_t>(r)] && (valid.empty() || valid[static_cast<size_t>(r)]))
      rows.push_back(r);
  return rows;
}

// The first l rows of the selection's label order.
std::vector<int> selection_rows(const Eigen::MatrixXd& X, const EvaluationSetup& setup,
                                const std::string& selection, int l, uint64_t seed) {
  std::vector<int> order = selection == "suggested"
                               ? suggest_frames(X, l, setup.valid, {}, setup.suggest)
                               : random_label_rows(static_cast<int>(X.rows()), setup.valid, seed);
  order.resize(static_cast<size_t>(l));
  return order;
}

}  // namespace

void check_evaluation_setup(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                            const EvaluationSetup& s) {
  if (X.rows() != T.rows())
    throw InputError("--truth", 0, 0,
                     "the truth has " + std::to_string(T.rows()) +
                         " frames, expected the source's " + std::to_string(X.rows()));
  if (!s.valid.empty() && s.valid.size() != static_cast<size_t>(X.rows()))
    throw InputError("valid", 0, 0, "expected one flag per frame");
  const int nv = count_valid(static_cast<int>(X.rows()), s.valid);
  if (s.label_counts.empty())
    throw InputError("--labels", 0, 0, "expected at least one label count");
  for (int l : s.label_counts)
    if (l < 2 || l >= nv)
      throw InputError("--labels", 0, 0,
                       "found " + std::to_string(l) + ", expected 2 <= l < " + std::to_string(nv) +
                           " (the valid frames; some must stay unlabelled)");
  if (s.selections.empty())
    throw InputError("--selection", 0, 0, "expected suggested and/or random");
  for (const std::string& sel : s.selections)
    if (sel != "suggested" && sel != "random")
      throw InputError("--selection", 0, 0, "found '" + sel + "', expected suggested or random");
  if (s.seeds < 1) throw InputError("--seeds", 0, 0, "expected at least 1 seed");
  for (const std::string& m : s.methods) {
    if (parse_eval_method(m, s.base).mapping && s.mapping.weights.size() == 0) {
      throw InputError("--methods", 0, 0, "method mapping needs its map, expected --mapping FILE");
    }
    if (parse_eval_method(m, s.base).mapping &&
        (s.mapping.input_dim() != X.cols() || s.mapping.output_dim() != T.cols())) {
      throw InputError("--mapping", 0, 0, "the map is bound to another source or rig");
    }
  }
  check_method_options(s.base);
  auto in_range = [](const std::vector<int>& cols, Eigen::Index n, const char* what) {
    for (int c : cols)
      if (c < 0 || c >= n)
        throw InputError(what, 0, 0, "column " + std::to_string(c) + " out of range");
  };
  in_range(s.crosstalk.mouth_columns, X.cols(), "crosstalk mouth columns");
  in_range(s.crosstalk.brow_columns, X.cols(), "crosstalk brow columns");
  in_range(s.crosstalk.brow_outputs, T.cols(), "crosstalk brow outputs");
}

std::vector<EvaluationRow> evaluate_methods(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                                            const EvaluationSetup& setup) {
  check_evaluation_setup(X, T, setup);
  const int N = static_cast<int>(X.rows());
  const std::vector<std::string> methods =
      setup.methods.empty() ? default_evaluation_methods() : setup.methods;
  std::vector<ParsedMethod> parsed;
  for (const std::string& m : methods) parsed.push_back(parse_eval_method(m, setup.base));
  const auto pairs = crosstalk_pairs(X, setup.crosstalk, setup.valid, setup.frames);
  const int max_l = *std::max_element(setup.label_counts.begin(), setup.label_counts.end());

  // Label orders, computed once: suggested (seed 0), random per seed.
  std::vector<std::pair<std::string, uint64_t>> draws;
  std::vector<std::vector<int>> orders;
  for (const std::string& sel : setup.selections) {
    if (sel == "suggested") {
      draws.push_back({sel, 0});
      orders.push_back(suggest_frames(X, max_l, setup.valid, {}, setup.suggest));
    } else {
      for (int k = 0; k < setup.seeds; ++k) {
        const uint64_t seed = setup.first_seed + static_cast<uint64_t>(k);
        draws.push_back({sel, seed});
        orders.push_back(random_label_rows(N, setup.valid, seed));
      }
    }
  }
  const int total = static_cast<int>(setup.label_counts.size() * draws.size() * methods.size());
  int done = 0;
  std::vector<EvaluationRow> rows;
  for (int l : setup.label_counts) {
    for (size_t d = 0; d < draws.size(); ++d) {
      std::vector<int> labelled(orders[d].begin(), orders[d].begin() + l);
      const std::vector<int> unlabelled = unlabelled_rows(N, labelled, setup.valid);
      Eigen::MatrixXd Y_L(l, T.cols());
      for (int i = 0; i < l; ++i) Y_L.row(i) = T.row(labelled[static_cast<size_t>(i)]);
      for (size_t m = 0; m < methods.size(); ++m) {
        EvaluationRow row;
        row.method = methods[m];
        row.selection = draws[d].first;
        row.seed = draws[d].second;
        row.labels = l;
        try {
          Eigen::MatrixXd F =
              predict(parsed[m], X, labelled, Y_L, setup, &row.fit_seconds, &row.auto_choices);
          fill_invalid_rows(F, setup.valid);
          const ErrorStats e = compare_rows(F, T, unlabelled);
          row.rmse = e.rmse;
          row.max_error = e.max_abs;
          row.roughness = roughness(F, setup.valid, setup.frames);
          row.crosstalk = crosstalk(F, pairs, setup.crosstalk.brow_outputs);
          if (setup.extra) {
            row.extra = setup.extra(F, unlabelled);
          } else {
            row.extra.assign(setup.extra_columns.size(), 0.0);
          }
        } catch (const std::exception& ex) {
          EvaluationRow failed;
          failed.method = row.method;
          failed.selection = row.selection;
          failed.labels = row.labels;
          failed.seed = row.seed;
          row = failed;
          row.ok = false;
          row.error = ex.what();
          row.extra.assign(setup.extra_columns.size(), 0.0);
        }
        rows.push_back(std::move(row));
        ++done;
        if (setup.progress)
          setup.progress(
              done, total,
              methods[m] + " " + draws[d].first + " l=" + std::to_string(l) +
                  (draws[d].first == "random" ? " seed=" + std::to_string(draws[d].second) : ""));
      }
    }
  }
  return rows;
}

EvaluationRun evaluation_run(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                             const EvaluationSetup& setup, const std::string& method,
                             const std::string& selection, int labels, uint64_t seed) {
  check_evaluation_setup(X, T, setup);
  if (selection != "suggested" && selection != "random")
    throw InputError("--selection", 0, 0,
                     "found '" + selection + "', expected suggested or random");
  if (labels < 2 || labels >= count_valid(static_cast<int>(X.rows()), setup.valid))
    throw InputError("--labels", 0, 0, "found " + std::to_string(labels) + ", out of range");
  EvaluationRun run;
  run.labelled = selection_rows(X, setup, selection, labels, seed);
  run.unlabelled = unlabelled_rows(static_cast<int>(X.rows()), run.labelled, setup.valid);
  Eigen::MatrixXd Y_L(labels, T.cols());
  for (int i = 0; i < labels; ++i) Y_L.row(i) = T.row(run.labelled[static_cast<size_t>(i)]);
  double seconds = 0.0;
  run.predicted =
      predict(parse_eval_method(method, setup.base), X, run.labelled, Y_L, setup, &seconds);
  fill_invalid_rows(run.predicted, setup.valid);
  return run;
}

EvaluationRow truth_row(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                        const EvaluationSetup& setup) {
  EvaluationRow row;
  row.method = "truth";
  row.selection = "-";
  row.roughness = roughness(T, setup.valid, setup.frames);
  row.crosstalk = crosstalk(T, crosstalk_pairs(X, setup.crosstalk, setup.valid, setup.frames),
                            setup.crosstalk.brow_outputs);
  row.extra.assign(setup.extra_columns.size(), 0.0);
  return row;
}

std::vector<EvaluationSummary> summarize(const std::vector<EvaluationRow>& rows) {
  std::vector<EvaluationSummary> out;
  std::map<std::tuple<std::string, std::string, int>, size_t> index;
  std::vector<std::vector<const EvaluationRow*>> members;
  for (const EvaluationRow& r : rows) {
    const auto key = std::make_tuple(r.method, r.selection, r.labels);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, out.size()).first;
      EvaluationSummary s;
      s.method = r.method;
      s.selection = r.selection;
      s.labels = r.labels;
      out.push_back(s);
      members.emplace_back();
    }
    members[it->second].push_back(&r);
  }
  for (size_t g = 0; g < out.size(); ++g) {
    EvaluationSummary& s = out[g];
    std::vector<std::vector<double>> values;
    for (const EvaluationRow* r : members[g]) {
      if (!r->ok) {
        ++s.failed;
        continue;
      }
      std::vector<double> v = {r->rmse, r->max_error, r->roughness, r->crosstalk, r->fit_seconds};
      v.insert(v.end(), r->extra.begin(), r->extra.end());
      values.push_back(std::move(v));
    }
    s.runs = static_cast<int>(values.size());
    const size_t k = values.empty() ? 5 + members[g].front()->extra.size() : values.front().size();
    s.mean.assign(k, 0.0);
    s.stddev.assign(k, 0.0);
    if (values.empty()) continue;
    for (const auto& v : values)
      for (size_t i = 0; i < k; ++i) s.mean[i] += v[i];
    for (size_t i = 0; i < k; ++i) s.mean[i] /= static_cast<double>(values.size());
    for (const auto& v : values)
      for (size_t i = 0; i < k; ++i) s.stddev[i] += (v[i] - s.mean[i]) * (v[i] - s.mean[i]);
    for (size_t i = 0; i < k; ++i)
      s.stddev[i] = std::sqrt(s.stddev[i] / static_cast<double>(values.size()));
  }
  return out;
}

}  // namespace retarget
