#include "retarget/select.h"

#include <limits>

#include "fit_detail.h"
#include "retarget/rls.h"
#include "retarget/svr.h"

namespace retarget {
namespace {

// Mean squared leave-one-out residual of svr on the deformed kernel Kt (l x l), every output.
double svr_loo(const Eigen::MatrixXd& Kt, const Eigen::MatrixXd& Y, const SvrOptions& so) {
  const long l = Kt.rows();
  double sum = 0.0;
  for (long out = 0; out < l; ++out) {
    std::vector<long> keep;
    for (long i = 0; i < l; ++i) {
      if (i != out) keep.push_back(i);
    }
    const long n = static_cast<long>(keep.size());
    Eigen::MatrixXd K(n, n);
    Eigen::VectorXd k_out(n);
    for (long a = 0; a < n; ++a) {
      k_out(a) = Kt(keep[a], out);
      for (long c = 0; c < n; ++c) K(a, c) = Kt(keep[a], keep[c]);
    }
    for (long j = 0; j < Y.cols(); ++j) {
      Eigen::VectorXd y(n);
      for (long a = 0; a < n; ++a) y(a) = Y(keep[a], j);
      const SvrSolution s = fit_svr(K, y, so);
      const double e = Y(out, j) - (s.coef.dot(k_out) + s.bias);
      sum += e * e;
    }
  }
  return sum / static_cast<double>(l * Y.cols());
}

}  // namespace

Selection select_loo(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
                     const Eigen::MatrixXd& Y_L, const MethodOptions& options,
                     const std::vector<uint8_t>& valid) {
  const detail::Problem P = detail::prepare(X_all, labelled, Y_L, options, valid);
  const double g0 = options.gamma > 0 ? options.gamma : P.scale_gamma;
  std::vector<double> gammas = {g0};
  if (options.kernel != KernelType::kLinear) {
    gammas = {g0 / 64, g0 / 16, g0 / 4, g0, g0 * 4};
  }
  std::vector<double> alphas = {options.alpha};
  if (options.solver == Solver::kRls) alphas = {1e-5, 1e-4, 1e-3, 1e-2, 1e-1};
  std::vector<double> betas = {options.beta};
  if (options.regularizer != Regularizer::kNone) betas = {0.01, 0.1, 1, 10};
  std::vector<double> Cs = {options.C}, epsilons = {options.epsilon};
  if (options.solver == Solver::kSvr) {
    Cs = {0.1, 1, 10};
    epsilons = {0.001, 0.01, 0.1};
  }

  Selection best;
  best.loo_mse = std::numeric_limits<double>::infinity();
  detail::Features best_features;
  bool have = false;
  for (double gamma : gammas) {
    MethodOptions o = options;
    o.gamma = gamma;
    detail::Features f = detail::featurize(P, detail::kernel_params(o, P.scale_gamma));
    bool improved = false;
    for (double alpha : alphas) {
      for (double beta : betas) {
        o.alpha = alpha;
        o.beta = beta;
        const double beta_eff =
            options.regularizer == Regularizer::kNone ? 0.0 : beta * P.beta_factor();
        if (options.solver == Solver::kRls) {
          const RlsSolution s = solve_rls(f.Phi_L, P.Y, f.G, alpha, beta_eff, true);
          const double mse =
              s.loo_residual.squaredNorm() / static_cast<double>(s.loo_residual.size());
          ++best.candidates;
          if (mse < best.loo_mse || !have) {
            best.loo_mse = mse;
            best.options = o;
            have = improved = true;
          }
          continue;
        }
        Eigen::MatrixXd Q, Kt;
        detail::deformed_kernel(f, beta_eff / alpha, Q, Kt);
        for (double C : Cs) {
          for (double eps : epsilons) {
            SvrOptions so;
            so.C = C;
            so.epsilon = eps;
            so.tol = options.tol;
            const double mse = svr_loo(Kt, P.Y, so);
            ++best.candidates;
            if (mse < best.loo_mse || !have) {
              o.C = C;
              o.epsilon = eps;
              best.loo_mse = mse;
              best.options = o;
              have = improved = true;
            }
          }
        }
      }
    }
    if (improved) best_features = std::move(f);
  }
  best.model = detail::fit_prepared(P, best_features, best.options);
  return best;
}

}  // namespace retarget
