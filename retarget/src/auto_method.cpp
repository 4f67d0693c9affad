#include "retarget/auto_method.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "fit_detail.h"
#include "retarget/rls.h"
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

}  // namespace

Model fit_auto(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
               const Eigen::MatrixXd& Y_L, const std::vector<uint8_t>& valid,
               const AutoOptions& options, std::vector<AutoChoice>* choices,
               const std::vector<std::string>& input_names) {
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
  if (!options.output_names.empty() && static_cast<long>(options.output_names.size()) != n) {
    throw InputError("auto: " + std::to_string(options.output_names.size()) + " output names for " +
                     std::to_string(n) + " outputs");
  }
  const bool search = static_cast<int>(labelled.size()) >= options.min_labels_for_search;
  const Eigen::RowVectorXd scale = valid.empty() || static_cast<long>(valid.size()) == X_all.rows()
                                       ? range_scale(X_all, valid)
                                       : Eigen::RowVectorXd::Ones(X_all.cols());
  const Eigen::MatrixXd X_scaled = (X_all.array().rowwise() * scale.array()).matrix();

  // Best per output so far, and the fitted part each candidate would give.
  std::vector<double> best(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  std::vector<int> choice(static_cast<size_t>(n), -1);
  std::vector<Model> candidates;
  std::vector<std::string> labels;
  std::vector<bool> is_scaled;

  int baseline = -1;             // set below when the raw candidates run
  Eigen::MatrixXd baseline_loo;  // l x n: the baseline's LOO residuals (the 1-SE rule)
  // Whether output j may leave the baseline for a candidate of LOO mse e and LOO residuals r.
  auto beats = [&](long j, double e, const Eigen::VectorXd& r) {
    const size_t u = static_cast<size_t>(j);
    if (choice[u] < 0) return true;
    if (choice[u] != baseline) return e < best[u];
    if (!(e < (1.0 - options.switch_margin) * best[u])) return false;
    if (options.switch_se <= 0 || baseline_loo.rows() != r.size() || r.size() < 2) return true;
    const Eigen::ArrayXd d = baseline_loo.col(j).array().square() - r.array().square();
    const double k = static_cast<double>(d.size());
    const double mean = d.mean();
    const double sd = std::sqrt((d - mean).square().sum() / (k - 1.0));
    return mean > options.switch_se * sd / std::sqrt(k);
  };
  // prior_col (prior candidates): per output the source column of its prior, or -1 (the output
  // is not eligible); the fitted weights get 1 at (prior_col[j], j).
  auto consider = [&](const detail::Problem& P, const detail::Features& f, MethodOptions o,
                      const std::string& label, bool scaled,
                      const std::vector<int>* prior_col = nullptr) {
    const double beta_eff = o.regularizer == Regularizer::kNone ? 0.0 : o.beta * P.beta_factor();
    const RlsSolution s = solve_rls(f.Phi_L, P.Y, f.G, o.alpha, beta_eff, true);
    const int id = static_cast<int>(candidates.size());
    if (id == 0) baseline_loo = s.loo_residual;
    bool used = false;
    std::vector<double> mse(static_cast<size_t>(n));
    double total = 0;
    for (long j = 0; j < n; ++j) {
      mse[static_cast<size_t>(j)] =
          s.loo_residual.col(j).squaredNorm() / static_cast<double>(P.Y.rows());
      total += mse[static_cast<size_t>(j)];
    }
    if (!options.per_output && !prior_col) std::fill(mse.begin(), mse.end(), total);
    for (long j = 0; j < n; ++j) {
      if (prior_col && (*prior_col)[static_cast<size_t>(j)] < 0) continue;
      const double e = mse[static_cast<size_t>(j)];
      if (std::isfinite(e) && beats(j, e, s.loo_residual.col(j))) {
        best[static_cast<size_t>(j)] = e;
        choice[static_cast<size_t>(j)] = id;
        used = true;
      }
    }
    // Only candidates that win an output (so far) are fitted; the rest stay empty.
    Model m = used || id == 0 ? detail::fit_prepared(P, f, o) : Model{};
    if (used && prior_col) {
      for (long j = 0; j < n; ++j) {
        const int c = (*prior_col)[static_cast<size_t>(j)];
        if (c >= 0) m.weights(c, j) += 1.0;
      }
    }
    candidates.push_back(std::move(m));
    labels.push_back(label);
    is_scaled.push_back(scaled);
  };

  MethodOptions lin;
  lin.solver = Solver::kRls;
  lin.regularizer = Regularizer::kNone;
  lin.kernel = KernelType::kLinear;
  lin.neighbors = options.neighbors;
  if (options.raw) {
    const detail::Problem P = detail::prepare(X_all, labelled, Y_L, lin, valid);
    const detail::Features f = detail::featurize(P, detail::kernel_params(lin, P.scale_gamma));
    baseline = 0;
    consider(P, f, lin, "raw rls-none-linear alpha=" + fmt(lin.alpha), false);
    for (double a : search ? options.alphas : std::vector<double>{}) {
      MethodOptions o = lin;
      o.alpha = a;
      consider(P, f, o, "raw rls-none-linear alpha=" + fmt(a), false);
    }
  }
  // The name-matched prior: outputs named like a source channel.
  std::vector<int> prior_col(static_cast<size_t>(n), -1);
  bool any_prior = false;
  if (options.prior && !options.output_names.empty() &&
      static_cast<long>(input_names.size()) == X_all.cols()) {
    // Bound as a track binds to a rig (retarget::bind_channels: canonical names).
    prior_col = bind_channels(input_names, options.output_names).source_of_target;
    for (int c : prior_col) any_prior = any_prior || c >= 0;
  }
  if (any_prior) {
    // R = Y - the prior at the labels; the LOO residuals of a fit to R are those of y.
    detail::Problem P = detail::prepare(X_all, labelled, Y_L, lin, valid);
    const long l = P.Y.rows();
    Eigen::MatrixXd R = P.Y;
    for (long j = 0; j < n; ++j) {
      const int c = prior_col[static_cast<size_t>(j)];
      if (c < 0) continue;
      for (long i = 0; i < l; ++i) R(i, j) -= P.X(P.labelled[static_cast<size_t>(i)], c);
    }
    // The prior itself: no parameters, its residuals are its LOO residuals.
    {
      Model m;
      m.options = lin;
      m.fit_frames = static_cast<int>(P.X.rows());
      m.num_labels = static_cast<int>(l);
      m.weights = Eigen::MatrixXd::Zero(P.X.cols(), n);
      m.bias = Eigen::RowVectorXd::Zero(n);
      const int id = static_cast<int>(candidates.size());
      bool used = false;
      for (long j = 0; j < n; ++j) {
        const int c = prior_col[static_cast<size_t>(j)];
        if (c < 0) continue;
        m.weights(c, j) = 1.0;
        const double e = R.col(j).squaredNorm() / static_cast<double>(l);
        if (std::isfinite(e) && beats(j, e, R.col(j))) {
          best[static_cast<size_t>(j)] = e;
          choice[static_cast<size_t>(j)] = id;
          used = true;
        }
      }
      candidates.push_back(used || id == 0 ? std::move(m) : Model{});
      labels.push_back("prior: the source channel of the same name");
      is_scaled.push_back(false);
    }
    P.Y = R;
    const detail::Features f = detail::featurize(P, detail::kernel_params(lin, P.scale_gamma));
    for (double a : options.alphas) {
      MethodOptions o = lin;
      o.alpha = a;
      consider(P, f, o, "prior + raw rls-none-linear on the residual alpha=" + fmt(a), false,
               &prior_col);
    }
  }
  if (options.scaled && search) {
    bool graph = false;
    for (double b : options.betas) graph = graph || b > 0;
    MethodOptions g = lin;
    g.regularizer = graph ? Regularizer::kLle : Regularizer::kNone;
    const detail::Problem P = detail::prepare(X_scaled, labelled, Y_L, g, valid);
    const detail::Features f = detail::featurize(P, detail::kernel_params(g, P.scale_gamma));
    for (double a : options.alphas) {
      for (double b : options.betas) {
        MethodOptions o = g;
        o.alpha = a;
        o.beta = b;
        if (b == 0) o.regularizer = Regularizer::kNone;
        consider(P, f, o,
                 b == 0 ? "scaled rls-none-linear alpha=" + fmt(a)
                        : "scaled rls-lle-linear alpha=" + fmt(a) + " beta=" + fmt(b),
                 true);
      }
    }
  }
  if (options.rbf && search) {
    MethodOptions r = lin;
    r.kernel = KernelType::kRbf;
    r.landmarks = 1;  // m = l: exact kernel ridge on the labels
    const detail::Problem P = detail::prepare(X_scaled, labelled, Y_L, r, valid);
    for (double gf : options.gamma_factors) {
      MethodOptions o = r;
      o.gamma = P.scale_gamma * gf;
      const detail::Features f = detail::featurize(P, detail::kernel_params(o, P.scale_gamma));
      for (double a : options.alphas) {
        o.alpha = a;
        consider(P, f, o, "scaled rls-none-rbf gamma=" + fmt(o.gamma) + " alpha=" + fmt(a), true);
      }
    }
  }

  if (options.sparse_max > 0 && search) {
    // Per output: forward selection of up to sparse_max source channels, least squares with a
    // bias (a tiny ridge for safety), each step the channel of least LOO error.
    const detail::Problem P = detail::prepare(X_all, labelled, Y_L, lin, valid);
    const long l = static_cast<long>(P.labelled.size());
    Eigen::MatrixXd XL(l, P.X.cols());
    for (long i = 0; i < l; ++i) XL.row(i) = P.X.row(P.labelled[static_cast<size_t>(i)]);
    const Eigen::RowVectorXd mean_L = XL.colwise().mean();
    const Eigen::MatrixXd XLc = XL.rowwise() - mean_L;
    auto loo_of = [&](const std::vector<int>& S, long j, Eigen::VectorXd* coef,
                      Eigen::VectorXd* residual) {
      const long s1 = static_cast<long>(S.size()) + 1;
      Eigen::MatrixXd Z(l, s1);
      Z.col(0).setOnes();
      for (size_t q = 0; q < S.size(); ++q) Z.col(static_cast<long>(q) + 1) = XLc.col(S[q]);
      Eigen::MatrixXd A = Z.transpose() * Z;
      A.diagonal().tail(s1 - 1).array() += 1e-9 * (A.trace() + 1.0);
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
      const Eigen::VectorXd c = ldlt.solve(Z.transpose() * P.Y.col(j));
      const Eigen::MatrixXd H = Z * ldlt.solve(Z.transpose());
      double sum = 0;
      if (residual) residual->resize(l);
      for (long i = 0; i < l; ++i) {
        const double e = (P.Y(i, j) - Z.row(i).dot(c)) / (1.0 - H(i, i));
        sum += e * e;
        if (residual) (*residual)(i) = e;
      }
      if (coef) *coef = c;
      return sum / static_cast<double>(l);
    };
    for (long j = 0; j < n; ++j) {
      std::vector<int> S;
      for (int step = 0; step < options.sparse_max && l >= static_cast<long>(S.size()) + 4;
           ++step) {
        double best_here = std::numeric_limits<double>::infinity();
        int pick = -1;
        for (int c = 0; c < static_cast<int>(P.X.cols()); ++c) {
          if (std::find(S.begin(), S.end(), c) != S.end()) continue;
          if (XLc.col(c).squaredNorm() <= 1e-12) continue;
          std::vector<int> T = S;
          T.push_back(c);
          const double e = loo_of(T, j, nullptr, nullptr);
          if (std::isfinite(e) && e < best_here) {
            best_here = e;
            pick = c;
          }
        }
        if (pick < 0) break;
        S.push_back(pick);
        Eigen::VectorXd c, residual;
        loo_of(S, j, &c, &residual);
        if (beats(j, best_here, residual)) {
          Model m;
          m.options = lin;
          m.fit_frames = static_cast<int>(P.X.rows());
          m.num_labels = static_cast<int>(l);
          m.feature_rank = static_cast<int>(S.size());
          m.weights = Eigen::MatrixXd::Zero(P.X.cols(), n);
          m.bias = Eigen::RowVectorXd::Zero(n);
          double b = c(0);
          for (size_t q = 0; q < S.size(); ++q) {
            m.weights(S[q], j) = c(static_cast<long>(q) + 1);
            b -= c(static_cast<long>(q) + 1) * mean_L(S[q]);
          }
          m.bias(j) = b;
          std::string label = "sparse least squares on";
          for (int q : S) {
            label += " " + (q < static_cast<int>(input_names.size())
                                ? input_names[static_cast<size_t>(q)]
                                : "#" + std::to_string(q));
          }
          best[static_cast<size_t>(j)] = best_here;
          choice[static_cast<size_t>(j)] = static_cast<int>(candidates.size());
          candidates.push_back(std::move(m));
          labels.push_back(label);
          is_scaled.push_back(false);
        }
      }
    }
  }

  // The composite: one part per winning candidate, in candidate order.
  Model model;
  model.options = lin;
  model.num_labels = static_cast<int>(labelled.size());
  model.bias = Eigen::RowVectorXd::Zero(n);
  for (long j = 0; j < n; ++j) {
    if (choice[static_cast<size_t>(j)] < 0) choice[static_cast<size_t>(j)] = 0;  // no finite LOO
  }
  std::map<int, size_t> part_of;
  for (long j = 0; j < n; ++j) part_of.emplace(choice[static_cast<size_t>(j)], 0);
  for (auto& [id, p] : part_of) {
    p = model.parts.size();
    std::vector<int> outs;
    for (long j = 0; j < n; ++j) {
      if (choice[static_cast<size_t>(j)] == id) outs.push_back(static_cast<int>(j));
    }
    Model part = candidates[static_cast<size_t>(id)];
    Eigen::MatrixXd w(part.weights.rows(), static_cast<long>(outs.size()));
    Eigen::RowVectorXd b(static_cast<long>(outs.size()));
    for (size_t q = 0; q < outs.size(); ++q) {
      w.col(static_cast<long>(q)) = part.weights.col(outs[q]);
      b(static_cast<long>(q)) = part.bias(outs[q]);
    }
    if (is_scaled[static_cast<size_t>(id)]) {
      if (part.options.kernel == KernelType::kLinear) {
        w = scale.transpose().asDiagonal() * w;  // x.(s w) = (x s).w
      } else {
        part.input_scale = scale;
      }
    }
    part.weights = w;
    part.bias = b;
    model.fit_frames = part.fit_frames;
    model.feature_rank = std::max(model.feature_rank, part.feature_rank);
    model.parts.push_back(std::move(part));
    model.part_outputs.push_back(outs);
    model.part_labels.push_back(labels[static_cast<size_t>(id)]);
  }
  // Input statistics over the valid frames (as fit() keeps them).
  {
    const detail::Problem P = detail::prepare(X_all, labelled, Y_L, lin, valid);
    model.input_mean = P.X.colwise().mean();
    model.input_std =
        ((P.X.rowwise() - model.input_mean).array().square().colwise().mean()).sqrt().matrix();
    for (Model& part : model.parts) {
      part.input_mean = model.input_mean;
      part.input_std = model.input_std;
    }
  }
  if (options.clamp_margin >= 0) {
    const Eigen::RowVectorXd lo = Y_L.colwise().minCoeff(), hi = Y_L.colwise().maxCoeff();
    const Eigen::RowVectorXd span = hi - lo;
    model.output_lower = lo - options.clamp_margin * span;
    model.output_upper = hi + options.clamp_margin * span;
  }
  if (has_rig && options.clamp_to_rig) {
    if (model.output_lower.size() == 0) {
      model.output_lower = Eigen::RowVectorXd::Constant(n, -std::numeric_limits<double>::max());
      model.output_upper = Eigen::RowVectorXd::Constant(n, std::numeric_limits<double>::max());
    }
    for (long j = 0; j < n; ++j) {
      const double lo = options.rig_min[static_cast<size_t>(j)];
      const double hi = options.rig_max[static_cast<size_t>(j)];
      if (!(lo <= hi)) {
        throw InputError("auto: output " + std::to_string(j) + " has the rig range [" + fmt(lo) +
                         ", " + fmt(hi) + "]");
      }
      double a = std::max(model.output_lower(j), lo), b = std::min(model.output_upper(j), hi);
      if (a > b) {  // the labels lie outside the rig's range: the rig's range alone
        a = lo;
        b = hi;
      }
      model.output_lower(j) = a;
      model.output_upper(j) = b;
    }
  }
  if (choices) {
    choices->clear();
    for (long j = 0; j < n; ++j) {
      choices->push_back({labels[static_cast<size_t>(choice[static_cast<size_t>(j)])],
                          best[static_cast<size_t>(j)]});
    }
  }
  return model;
}

}  // namespace retarget
