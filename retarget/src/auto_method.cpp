// Method auto (retarget/auto_method.h) in four steps: the candidates (each with its leave-one-out
// residuals over the labels and a way to fit it), their scores, the choice per output, and the
// composite model of the winners.
#include "retarget/auto_method.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "base/parallel.h"
#include "fit_detail.h"
#include "retarget/rls.h"
#include "retarget/sparse.h"
#include "retarget/suggest_strategies.h"
#include "sequence/channel_names.h"
#include "sequence/error.h"

namespace retarget {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// One candidate: its LOO residuals per output and how to fit it.
struct Candidate {
  std::string label;                       // the part's label
  std::vector<std::string> output_labels;  // per output (empty: label for every output)
  Eigen::MatrixXd loo;                     // l x n LOO residuals
  std::vector<uint8_t> eligible;           // per output (empty: every output)
  bool with_prior = false;                 // a fit of y - the prior: + the prior (Setup)
  bool scaled = false;                     // fitted on the range-scaled source
  bool pooled = false;                     // per_output off: scored by the sum over outputs
  bool sparse = false;                     // the sparse rules for leaving the baseline
  std::function<Model()> fit;              // all n outputs; called only for winners
  // Sparse candidates: output j on the valid frames (for sparse_max_disagreement).
  std::function<Eigen::VectorXd(long)> predict;

  bool eligible_for(long j) const {
    return eligible.empty() || eligible[static_cast<size_t>(j)] != 0;
  }
  const std::string& label_for(long j) const {
    return output_labels.empty() ? label : output_labels[static_cast<size_t>(j)];
  }
};

// What every candidate family needs.
struct Setup {
  Setup(const Eigen::MatrixXd& X, const std::vector<int>& rows, const Eigen::MatrixXd& Y,
        const std::vector<uint8_t>& v, const AutoOptions& o, const std::vector<std::string>& names)
      : X_all(X), labelled(rows), Y_L(Y), valid(v), options(o), input_names(names) {}
  const Eigen::MatrixXd& X_all;
  const std::vector<int>& labelled;
  const Eigen::MatrixXd& Y_L;
  const std::vector<uint8_t>& valid;
  const AutoOptions& options;
  const std::vector<std::string>& input_names;
  long n = 0;
  bool search = false;       // the wider search (min_labels_for_search)
  Eigen::RowVectorXd scale;  // range scale of the source's channels
  Eigen::MatrixXd X_scaled;
  std::vector<int> prior_col;  // per output: the source column of its name, or -1
  // Per output the prior f = x prior_W.col(j) + prior_b(j) where has_prior[j]: 1 at prior_col,
  // or the hand-made map's column.
  Eigen::MatrixXd prior_W;
  Eigen::RowVectorXd prior_b;
  std::vector<uint8_t> has_prior;
  std::vector<uint8_t> map_prior;  // per output: the prior is the hand-made map's
  bool any_prior = false;
  // The prior of output j at row `row` of X.
  double prior_at(const Eigen::MatrixXd& X, long row, long j) const {
    return X.row(row).dot(prior_W.col(j)) + prior_b(j);
  }
  std::vector<int> valid_rows;  // the rows of X_all that are valid
  MethodOptions lin;            // rls-none-linear at the contract's alpha
};

using ProblemPtr = std::shared_ptr<const detail::Problem>;
using FeaturesPtr = std::shared_ptr<const detail::Features>;

// ---- Candidates ----

// A closed-form rls candidate on a prepared problem; with_prior: a fit of y - the prior, for the
// outputs that have one.
Candidate rls_candidate(const Setup& s, const ProblemPtr& P, const FeaturesPtr& f, MethodOptions o,
                        const std::string& label, bool scaled, bool with_prior = false) {
  const double beta_eff = o.regularizer == Regularizer::kNone ? 0.0 : o.beta * P->beta_factor();
  Candidate c;
  c.label = label;
  c.loo = solve_rls(f->Phi_L, P->Y, f->G, o.alpha, beta_eff, true).loo_residual;
  c.scaled = scaled;
  c.pooled = !with_prior && !s.options.per_output;
  if (with_prior) {
    c.with_prior = true;
    c.eligible = s.has_prior;
  }
  c.fit = [P, f, o]() { return detail::fit_prepared(*P, *f, o); };
  return c;
}

void add_ridge_candidates(const Setup& s, std::vector<Candidate>& out) {
  if (!s.options.raw) return;
  auto P = std::make_shared<const detail::Problem>(
      detail::prepare(s.X_all, s.labelled, s.Y_L, s.lin, s.valid));
  auto f = std::make_shared<const detail::Features>(
      detail::featurize(*P, detail::kernel_params(s.lin, P->scale_gamma)));
  out.push_back(
      rls_candidate(s, P, f, s.lin, "raw rls-none-linear alpha=" + fmt(s.lin.alpha), false));
  for (double a : s.search ? s.options.alphas : std::vector<double>{}) {
    MethodOptions o = s.lin;
    o.alpha = a;
    out.push_back(rls_candidate(s, P, f, o, "raw rls-none-linear alpha=" + fmt(a), false));
  }
}

// The name-matched prior itself, and ridge on the residual y - x_c.
void add_prior_candidates(const Setup& s, std::vector<Candidate>& out) {
  if (!s.any_prior) return;
  auto Pm = std::make_shared<detail::Problem>(
      detail::prepare(s.X_all, s.labelled, s.Y_L, s.lin, s.valid));
  const long l = Pm->Y.rows();
  // R = Y - the prior at the labels; the LOO residuals of a fit to R are those of y.
  Eigen::MatrixXd R = Pm->Y;
  for (long j = 0; j < s.n; ++j) {
    if (!s.has_prior[static_cast<size_t>(j)]) continue;
    for (long i = 0; i < l; ++i) {
      R(i, j) -= s.prior_at(Pm->X, Pm->labelled[static_cast<size_t>(i)], j);
    }
  }
  const std::string by_name = "prior: the source channel of the same name";
  const std::string by_map = "prior: " + s.options.prior_label;
  {
    // The prior itself: no parameters, its residuals are its LOO residuals.
    Candidate c;
    c.label = by_name;
    for (long j = 0; j < s.n; ++j) {
      c.output_labels.push_back(s.map_prior[static_cast<size_t>(j)] ? by_map : by_name);
    }
    c.loo = R;
    c.eligible = s.has_prior;
    const int frames = static_cast<int>(Pm->X.rows());
    const MethodOptions lin = s.lin;
    const Eigen::MatrixXd W = s.prior_W;
    const Eigen::RowVectorXd b = s.prior_b;
    c.fit = [lin, frames, l, W, b]() {
      Model m;
      m.options = lin;
      m.fit_frames = frames;
      m.num_labels = static_cast<int>(l);
      m.weights = W;
      m.bias = b;
      return m;
    };
    out.push_back(std::move(c));
  }
  Pm->Y = R;
  const ProblemPtr P = Pm;
  auto f = std::make_shared<const detail::Features>(
      detail::featurize(*P, detail::kernel_params(s.lin, P->scale_gamma)));
  for (double a : s.options.alphas) {
    MethodOptions o = s.lin;
    o.alpha = a;
    Candidate c = rls_candidate(
        s, P, f, o, "prior + raw rls-none-linear on the residual alpha=" + fmt(a), false, true);
    for (long j = 0; j < s.n; ++j) {
      c.output_labels.push_back(s.map_prior[static_cast<size_t>(j)]
                                    ? "prior (" + s.options.prior_label +
                                          ") + raw rls-none-linear on the residual alpha=" + fmt(a)
                                    : c.label);
    }
    out.push_back(std::move(c));
  }
}

void add_scaled_candidates(const Setup& s, std::vector<Candidate>& out) {
  if (!s.options.scaled || !s.search) return;
  bool graph = false;
  for (double b : s.options.betas) graph = graph || b > 0;
  MethodOptions g = s.lin;
  g.regularizer = graph ? Regularizer::kLle : Regularizer::kNone;
  auto P = std::make_shared<const detail::Problem>(
      detail::prepare(s.X_scaled, s.labelled, s.Y_L, g, s.valid));
  auto f = std::make_shared<const detail::Features>(
      detail::featurize(*P, detail::kernel_params(g, P->scale_gamma)));
  for (double a : s.options.alphas) {
    for (double b : s.options.betas) {
      MethodOptions o = g;
      o.alpha = a;
      o.beta = b;
      if (b == 0) o.regularizer = Regularizer::kNone;
      out.push_back(rls_candidate(s, P, f, o,
                                  b == 0
                                      ? "scaled rls-none-linear alpha=" + fmt(a)
                                      : "scaled rls-lle-linear alpha=" + fmt(a) + " beta=" + fmt(b),
                                  true));
    }
  }
}

void add_rbf_candidates(const Setup& s, std::vector<Candidate>& out) {
  if (!s.options.rbf || !s.search) return;
  MethodOptions r = s.lin;
  r.kernel = KernelType::kRbf;
  r.landmarks = 1;  // m = l: exact kernel ridge on the labels
  auto P = std::make_shared<const detail::Problem>(
      detail::prepare(s.X_scaled, s.labelled, s.Y_L, r, s.valid));
  for (double gf : s.options.gamma_factors) {
    MethodOptions o = r;
    o.gamma = P->scale_gamma * gf;
    auto f = std::make_shared<const detail::Features>(
        detail::featurize(*P, detail::kernel_params(o, P->scale_gamma)));
    for (double a : s.options.alphas) {
      o.alpha = a;
      out.push_back(rls_candidate(
          s, P, f, o, "scaled rls-none-rbf gamma=" + fmt(o.gamma) + " alpha=" + fmt(a), true));
    }
  }
}

// One sparse family: per output the elastic net path at l1 ratio `ratio` (with `groups`: the
// sparse group lasso's) on the labelled rows of `X` (the source, or its range-scaled copy), the
// penalty by LOO refits; `centred`: the fit of y - x_c for outputs with a prior (the others are
// not eligible).
Candidate sparse_candidate(const Setup& s, const Eigen::MatrixXd& X, bool scaled, double ratio,
                           bool centred, const std::vector<int>& groups = {}) {
  const AutoOptions& opt = s.options;
  const long l = static_cast<long>(s.labelled.size()), D = X.cols(), n = s.n;
  Eigen::MatrixXd XL(l, D);
  for (long i = 0; i < l; ++i) XL.row(i) = X.row(s.labelled[static_cast<size_t>(i)]);
  const ElasticNetProblem problem(XL);
  std::string family =
      (!groups.empty()
           ? std::string(ratio == 0.0 ? "group lasso"
                                      : "sparse group lasso l1_ratio=" + fmt(ratio)) +
                 " by region"
           : std::string(ratio == 1.0 ? "lasso" : "elastic net l1_ratio=" + fmt(ratio))) +
      (scaled ? " scaled" : " raw");
  if (centred) family = "prior + " + family + " on the residual";
  Candidate c;
  c.label = family + " (penalty per output by leave-one-out)";
  c.sparse = true;
  c.scaled = scaled;
  c.loo.resize(l, n);
  c.output_labels.resize(static_cast<size_t>(n));
  c.eligible.assign(static_cast<size_t>(n), true);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(D, n);
  Eigen::RowVectorXd b = Eigen::RowVectorXd::Zero(n);
  // Each output on its own: the same bits whatever the thread count.
  rigmap::parallel_for_chunks(n, 1, [&](long j0, long j1) {
    for (long j = j0; j < j1; ++j) {
      const size_t u = static_cast<size_t>(j);
      if (centred && !s.has_prior[u]) {
        c.eligible[u] = false;
        c.loo.col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      Eigen::VectorXd y = s.Y_L.col(j);
      if (centred) {
        for (long i = 0; i < l; ++i) {
          y(i) -= s.prior_at(s.X_all, s.labelled[static_cast<size_t>(i)], j);
        }
      }
      ElasticNetOptions eo;
      eo.l1_ratio = ratio;
      eo.groups = groups;
      eo.tol = opt.sparse_tol;
      eo.max_sweeps = opt.sparse_max_sweeps;
      if (opt.sparse_nonnegative && !centred) {
        const double lo = opt.rig_min.empty() ? s.Y_L.col(j).minCoeff() : opt.rig_min[u];
        eo.nonnegative = lo >= 0;
      }
      const std::vector<double> lambdas =
          elastic_net_penalties(XL, y, eo, opt.sparse_penalties, opt.sparse_min_ratio);
      const Eigen::MatrixXd loo = problem.loo_residuals(y, lambdas, eo);
      const int k = choose_penalty(loo, lambdas, opt.sparse_se);
      const ElasticNetPath path = problem.path(y, lambdas, eo);
      c.loo.col(j) = loo.col(k);
      W.col(j) = path.w.col(k);
      b(j) = path.b(k);
      int used = 0;
      for (long d = 0; d < D; ++d) used += path.w(d, k) != 0.0;
      c.output_labels[u] = family + (eo.nonnegative ? " non-negative" : "") +
                           " lambda=" + fmt(lambdas[static_cast<size_t>(k)]) + " (" +
                           std::to_string(used) + " channel" + (used == 1 ? "" : "s") + ")";
    }
  });
  bool any = false;
  for (bool e : c.eligible) any = any || e;
  if (!any) return Candidate{};
  c.with_prior = centred;
  const MethodOptions lin = s.lin;
  const int frames = static_cast<int>(
      std::count_if(s.valid.begin(), s.valid.end(), [](uint8_t v) { return v != 0; }));
  const int fit_frames = s.valid.empty() ? static_cast<int>(X.rows()) : frames;
  c.fit = [W, b, lin, fit_frames, l]() {
    Model m;
    m.options = lin;
    m.fit_frames = fit_frames;
    m.num_labels = static_cast<int>(l);
    m.weights = W;
    m.bias = b;
    return m;
  };
  const Eigen::MatrixXd* source = &X;
  const std::vector<int>* rows = &s.valid_rows;
  c.predict = [W, b, source, rows](long j) {
    Eigen::VectorXd p(static_cast<long>(rows->size()));
    for (size_t i = 0; i < rows->size(); ++i) {
      p(static_cast<long>(i)) = source->row((*rows)[i]).dot(W.col(j)) + b(j);
    }
    return p;
  };
  return c;
}

void add_sparse_candidates(const Setup& s, std::vector<Candidate>& out) {
  const AutoOptions& o = s.options;
  if (s.labelled.size() < 3) return;  // leave-one-out needs 3 labels
  for (int scaled = 0; scaled < 2; ++scaled) {
    if (!(scaled ? o.sparse_scaled : o.sparse_raw)) continue;
    const Eigen::MatrixXd& X = scaled ? s.X_scaled : s.X_all;
    for (double ratio : o.sparse_l1_ratios) {
      Candidate c = sparse_candidate(s, X, scaled != 0, ratio, false);
      if (c.fit) out.push_back(std::move(c));
      if (o.sparse_prior && s.any_prior) {
        Candidate p = sparse_candidate(s, X, scaled != 0, ratio, true);
        if (p.fit) out.push_back(std::move(p));
      }
    }
  }
  // Groups by face region.
  if (o.sparse_group_l1_ratios.empty() ||
      static_cast<long>(s.input_names.size()) != s.X_all.cols()) {
    return;
  }
  std::vector<int> groups;
  std::map<std::string, int> region_id;
  bool any_group = false;
  for (const std::string& name : s.input_names) {
    const std::string r = face_region(name);
    if (r.empty()) {
      groups.push_back(-1);
      continue;
    }
    const int id = region_id.emplace(r, static_cast<int>(region_id.size())).first->second;
    groups.push_back(id);
    any_group = true;
  }
  if (!any_group) return;
  for (int scaled = 0; scaled < 2; ++scaled) {
    if (!(scaled ? o.sparse_scaled : o.sparse_raw)) continue;
    const Eigen::MatrixXd& X = scaled ? s.X_scaled : s.X_all;
    for (double ratio : o.sparse_group_l1_ratios) {
      Candidate c = sparse_candidate(s, X, scaled != 0, ratio, false, groups);
      if (c.fit) out.push_back(std::move(c));
    }
  }
}

// ---- Scoring ----

// Per output: the mean squared LOO residual (the sum over outputs for a pooled candidate;
// infinity where it is not eligible).
std::vector<double> score(const Candidate& c, long n) {
  std::vector<double> mse(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  double total = 0;
  for (long j = 0; j < n; ++j) {
    if (!c.eligible_for(j)) continue;
    mse[static_cast<size_t>(j)] = c.loo.col(j).squaredNorm() / static_cast<double>(c.loo.rows());
    total += mse[static_cast<size_t>(j)];
  }
  if (c.pooled) std::fill(mse.begin(), mse.end(), total);
  return mse;
}

// ---- Choice ----

struct Choice {
  std::vector<int> candidate;  // per output
  std::vector<double> loo_mse;
};

// The rig's range of output j when apply() clamps to it, else none.
void clamp_to_rig(const Setup& s, long j, Eigen::VectorXd& p) {
  const AutoOptions& o = s.options;
  if (!o.clamp_to_rig || o.rig_min.empty()) return;
  const size_t u = static_cast<size_t>(j);
  p = p.cwiseMax(o.rig_min[u]).cwiseMin(o.rig_max[u]);
}

// In candidate order, an output takes a candidate of lower LOO error than its current one; it
// leaves the baseline (candidate 0, when has_baseline) only past switch_margin and the
// standard-error rule; a sparse candidate also under sparse_against_baseline and
// sparse_max_disagreement.
Choice choose(const Setup& s, const std::vector<Candidate>& candidates, bool has_baseline) {
  const long n = s.n;
  const AutoOptions& options = s.options;
  Choice ch;
  ch.candidate.assign(static_cast<size_t>(n), -1);
  ch.loo_mse.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  const Eigen::MatrixXd* baseline_loo = candidates.empty() ? nullptr : &candidates[0].loo;
  const std::vector<double> baseline_mse =
      candidates.empty() ? std::vector<double>{} : score(candidates[0], n);
  // The rules for leaving the baseline: LOO error e (residuals r) against the baseline's.
  auto leaves_baseline = [&](long j, double e, const Eigen::VectorXd& r, bool sparse) {
    const double margin = sparse ? options.sparse_switch_margin : options.switch_margin;
    const double se = sparse ? options.sparse_switch_se : options.switch_se;
    if (!(e < (1.0 - margin) * baseline_mse[static_cast<size_t>(j)])) return false;
    if (se <= 0 || baseline_loo->rows() != r.size() || r.size() < 2) return true;
    const Eigen::ArrayXd d = baseline_loo->col(j).array().square() - r.array().square();
    const double k = static_cast<double>(d.size());
    const double mean = d.mean();
    const double sd = std::sqrt((d - mean).square().sum() / (k - 1.0));
    return mean > se * sd / std::sqrt(k);
  };
  // The baseline's prediction on the valid frames, fitted when first needed.
  Eigen::MatrixXd baseline_prediction;
  auto agrees = [&](long j, const Candidate& c) {
    if (baseline_prediction.size() == 0) {
      const Eigen::MatrixXd F = candidates[0].fit().apply(s.X_all);
      baseline_prediction.resize(static_cast<long>(s.valid_rows.size()), n);
      for (size_t i = 0; i < s.valid_rows.size(); ++i) {
        baseline_prediction.row(static_cast<long>(i)) = F.row(s.valid_rows[i]);
      }
    }
    Eigen::VectorXd p = c.predict(j), q = baseline_prediction.col(j);
    if (p.size() == 0) return true;
    clamp_to_rig(s, j, p);
    clamp_to_rig(s, j, q);
    const double d = std::sqrt((p - q).squaredNorm() / static_cast<double>(p.size()));
    return d <= options.sparse_max_disagreement * std::sqrt(baseline_mse[static_cast<size_t>(j)]);
  };
  auto beats = [&](long j, double e, const Candidate& c) {
    const size_t u = static_cast<size_t>(j);
    if (ch.candidate[u] < 0) return true;
    const Eigen::VectorXd r = c.loo.col(j);
    bool ok;
    if (!has_baseline || ch.candidate[u] != 0) {
      ok = e < ch.loo_mse[u];
      if (ok && c.sparse && has_baseline && options.sparse_against_baseline) {
        ok = leaves_baseline(j, e, r, true);
      }
    } else {
      ok = leaves_baseline(j, e, r, c.sparse);
    }
    if (ok && c.sparse && has_baseline && options.sparse_max_disagreement >= 0 && c.predict) {
      ok = agrees(j, c);
    }
    return ok;
  };
  for (size_t id = 0; id < candidates.size(); ++id) {
    const std::vector<double> mse = score(candidates[id], n);
    for (long j = 0; j < n; ++j) {
      const double e = mse[static_cast<size_t>(j)];
      if (!candidates[id].eligible_for(j) || !std::isfinite(e)) continue;
      if (beats(j, e, candidates[id])) {
        ch.candidate[static_cast<size_t>(j)] = static_cast<int>(id);
        ch.loo_mse[static_cast<size_t>(j)] = e;
      }
    }
  }
  for (int& c : ch.candidate) c = std::max(c, 0);  // no finite LOO anywhere: the baseline
  return ch;
}

// ---- The composite ----

Model assemble(const Setup& s, const std::vector<Candidate>& candidates, const Choice& ch) {
  const long n = s.n;
  Model model;
  model.options = s.lin;
  model.num_labels = static_cast<int>(s.labelled.size());
  model.bias = Eigen::RowVectorXd::Zero(n);
  std::map<int, size_t> part_of;  // one part per winning candidate, in candidate order
  for (long j = 0; j < n; ++j) part_of.emplace(ch.candidate[static_cast<size_t>(j)], 0);
  for (auto& [id, p] : part_of) {
    p = model.parts.size();
    const Candidate& c = candidates[static_cast<size_t>(id)];
    std::vector<int> outs;
    for (long j = 0; j < n; ++j) {
      if (ch.candidate[static_cast<size_t>(j)] == id) outs.push_back(static_cast<int>(j));
    }
    Model part = c.fit();
    Eigen::MatrixXd w(part.weights.rows(), static_cast<long>(outs.size()));
    Eigen::RowVectorXd b(static_cast<long>(outs.size()));
    for (size_t q = 0; q < outs.size(); ++q) {
      w.col(static_cast<long>(q)) = part.weights.col(outs[q]);
      b(static_cast<long>(q)) = part.bias(outs[q]);
    }
    if (c.scaled) {
      if (part.options.kernel == KernelType::kLinear) {
        w = s.scale.transpose().asDiagonal() * w;  // x.(s w) = (x s).w
      } else {
        part.input_scale = s.scale;
      }
    }
    // A prior candidate: + the prior, on the source as it is (after the scale is folded in).
    for (size_t q = 0; q < outs.size() && c.with_prior; ++q) {
      if (!s.has_prior[static_cast<size_t>(outs[q])]) continue;
      w.col(static_cast<long>(q)) += s.prior_W.col(outs[q]);
      b(static_cast<long>(q)) += s.prior_b(outs[q]);
    }
    part.weights = w;
    part.bias = b;
    model.fit_frames = part.fit_frames;
    model.feature_rank = std::max(model.feature_rank, part.feature_rank);
    model.parts.push_back(std::move(part));
    model.part_outputs.push_back(outs);
    model.part_labels.push_back(c.label);
  }
  // Input statistics over the valid frames (as fit() keeps them).
  const detail::Problem P = detail::prepare(s.X_all, s.labelled, s.Y_L, s.lin, s.valid);
  model.input_mean = P.X.colwise().mean();
  model.input_std =
      ((P.X.rowwise() - model.input_mean).array().square().colwise().mean()).sqrt().matrix();
  for (Model& part : model.parts) {
    part.input_mean = model.input_mean;
    part.input_std = model.input_std;
  }
  return model;
}

// The labels' margin and the rig's ranges.
void set_clamps(const Setup& s, Model& model) {
  const AutoOptions& options = s.options;
  const long n = s.n;
  if (options.clamp_margin >= 0) {
    const Eigen::RowVectorXd lo = s.Y_L.colwise().minCoeff(), hi = s.Y_L.colwise().maxCoeff();
    const Eigen::RowVectorXd span = hi - lo;
    model.output_lower = lo - options.clamp_margin * span;
    model.output_upper = hi + options.clamp_margin * span;
  }
  const bool has_rig = !options.rig_min.empty() || !options.rig_max.empty();
  if (!has_rig || !options.clamp_to_rig) return;
  if (model.output_lower.size() == 0) {
    model.output_lower = Eigen::RowVectorXd::Constant(n, -std::numeric_limits<double>::max());
    model.output_upper = Eigen::RowVectorXd::Constant(n, std::numeric_limits<double>::max());
  }
  for (long j = 0; j < n; ++j) {
    const double lo = options.rig_min[static_cast<size_t>(j)];
    const double hi = options.rig_max[static_cast<size_t>(j)];
    double a = std::max(model.output_lower(j), lo), b = std::min(model.output_upper(j), hi);
    if (a > b) {  // the labels lie outside the rig's range: the rig's range alone
      a = lo;
      b = hi;
    }
    model.output_lower(j) = a;
    model.output_upper(j) = b;
  }
}

void check(const Eigen::MatrixXd& X_all, const Eigen::MatrixXd& Y_L, const AutoOptions& options) {
  if (!options.raw && (options.alphas.empty() || !(options.scaled || options.rbf))) {
    throw InputError("auto: no candidates");
  }
  const long n = Y_L.cols();
  const bool has_rig = !options.rig_min.empty() || !options.rig_max.empty();
  if (has_rig && (static_cast<long>(options.rig_min.size()) != n ||
                  static_cast<long>(options.rig_max.size()) != n)) {
    throw InputError("auto: the rig's ranges have " + std::to_string(options.rig_min.size()) +
                     " and " + std::to_string(options.rig_max.size()) + " values for " +
                     std::to_string(n) + " outputs");
  }
  for (size_t j = 0; has_rig && j < options.rig_min.size(); ++j) {
    if (!(options.rig_min[j] <= options.rig_max[j])) {
      throw InputError("auto: output " + std::to_string(j) + " has the rig range [" +
                       fmt(options.rig_min[j]) + ", " + fmt(options.rig_max[j]) + "]");
    }
  }
  if (!options.output_names.empty() && static_cast<long>(options.output_names.size()) != n) {
    throw InputError("auto: " + std::to_string(options.output_names.size()) + " output names for " +
                     std::to_string(n) + " outputs");
  }
  if (!options.prior_outputs.empty() &&
      (static_cast<long>(options.prior_outputs.size()) != n || options.prior_offset.size() != n ||
       options.prior_weights.rows() != X_all.cols() || options.prior_weights.cols() != n)) {
    throw InputError(
        "auto: the hand-made prior has " + std::to_string(options.prior_weights.rows()) + " x " +
        std::to_string(options.prior_weights.cols()) + " weights for " +
        std::to_string(X_all.cols()) + " inputs and " + std::to_string(n) + " outputs");
  }
  for (double r : options.sparse_l1_ratios) {
    if (!(r > 0 && r <= 1)) throw InputError("auto: sparse l1 ratios must be in (0, 1]");
  }
  for (double r : options.sparse_group_l1_ratios) {
    if (!(r >= 0 && r <= 1)) throw InputError("auto: sparse group l1 ratios must be in [0, 1]");
  }
  if ((options.sparse_raw || options.sparse_scaled) && !options.sparse_l1_ratios.empty() &&
      (options.sparse_penalties < 1 ||
       !(options.sparse_min_ratio > 0 && options.sparse_min_ratio <= 1))) {
    throw InputError("auto: sparse_penalties must be >= 1 and sparse_min_ratio in (0, 1]");
  }
}

}  // namespace

Model fit_auto(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
               const Eigen::MatrixXd& Y_L, const std::vector<uint8_t>& valid,
               const AutoOptions& options, std::vector<AutoChoice>* choices,
               const std::vector<std::string>& input_names) {
  check(X_all, Y_L, options);
  Setup s(X_all, labelled, Y_L, valid, options, input_names);
  s.n = Y_L.cols();
  s.search = static_cast<int>(labelled.size()) >= options.min_labels_for_search;
  s.scale = valid.empty() || static_cast<long>(valid.size()) == X_all.rows()
                ? range_scale(X_all, valid)
                : Eigen::RowVectorXd::Ones(X_all.cols());
  s.X_scaled = (X_all.array().rowwise() * s.scale.array()).matrix();
  s.lin.solver = Solver::kRls;
  s.lin.regularizer = Regularizer::kNone;
  s.lin.kernel = KernelType::kLinear;
  s.lin.neighbors = options.neighbors;
  s.prior_col.assign(static_cast<size_t>(s.n), -1);
  for (int r = 0; r < static_cast<int>(X_all.rows()); ++r) {
    if (valid.empty() || valid[static_cast<size_t>(r)] != 0) s.valid_rows.push_back(r);
  }
  if (options.prior && !options.output_names.empty() &&
      static_cast<long>(input_names.size()) == X_all.cols()) {
    // Bound as a track binds to a rig (retarget::bind_channels: canonical names).
    s.prior_col = bind_channels(input_names, options.output_names).source_of_target;
  }
  s.prior_W = Eigen::MatrixXd::Zero(X_all.cols(), s.n);
  s.prior_b = Eigen::RowVectorXd::Zero(s.n);
  s.has_prior.assign(static_cast<size_t>(s.n), 0);
  s.map_prior.assign(static_cast<size_t>(s.n), 0);
  for (long j = 0; j < s.n; ++j) {
    const size_t u = static_cast<size_t>(j);
    if (!options.prior_outputs.empty() && options.prior_outputs[u]) {
      s.prior_W.col(j) = options.prior_weights.col(j);
      s.prior_b(j) = options.prior_offset(j);
      s.has_prior[u] = s.map_prior[u] = 1;
    } else if (s.prior_col[u] >= 0) {
      s.prior_W(s.prior_col[u], j) = 1.0;
      s.has_prior[u] = 1;
    }
    s.any_prior = s.any_prior || s.has_prior[u];
  }

  // The baseline must come first (the rules compare with candidate 0).
  std::vector<Candidate> candidates;
  add_ridge_candidates(s, candidates);
  add_prior_candidates(s, candidates);
  add_scaled_candidates(s, candidates);
  add_rbf_candidates(s, candidates);
  add_sparse_candidates(s, candidates);
  if (candidates.empty()) throw InputError("auto: no candidates");

  const Choice ch = choose(s, candidates, options.raw);
  Model model = assemble(s, candidates, ch);
  set_clamps(s, model);
  if (choices) {
    choices->clear();
    for (long j = 0; j < s.n; ++j) {
      const int id = ch.candidate[static_cast<size_t>(j)];
      choices->push_back(
          {candidates[static_cast<size_t>(id)].label_for(j), ch.loo_mse[static_cast<size_t>(j)]});
    }
  }
  return model;
}

}  // namespace retarget
