#include "retarget/svr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sequence/error.h"

namespace retarget {
namespace {

// Curvature used along a direction where the kernel is not positive definite (Fan, Chen & Lin).
constexpr double kTau = 1e-12;

void check_option(const char* name, double value, bool ok, const char* expected) {
  if (!std::isfinite(value) || !ok) {
    throw InputError(name, 0, 0,
                     "found " + std::to_string(value) + ", expected a finite value " + expected);
  }
}

}  // namespace

SvrSolution fit_svr(const Eigen::MatrixXd& K, const Eigen::VectorXd& y, const SvrOptions& options) {
  const Eigen::Index l = y.size();
  if (l == 0) throw std::invalid_argument("fit_svr: no training samples");
  if (K.rows() != l || K.cols() != l) {
    throw std::invalid_argument("fit_svr: K is " + std::to_string(K.rows()) + " x " +
                                std::to_string(K.cols()) + ", expected " + std::to_string(l) +
                                " x " + std::to_string(l));
  }
  check_option("--C", options.C, options.C > 0, "> 0");
  check_option("--epsilon", options.epsilon, options.epsilon >= 0, ">= 0");
  check_option("--tol", options.tol, options.tol > 0, "> 0");
  if (!K.allFinite()) throw InputError("svr kernel matrix", 0, 0, "found a non-finite entry");
  if (!y.allFinite()) throw InputError("svr targets", 0, 0, "found a non-finite target");

  const double C = options.C;
  const double eps = options.epsilon;
  const Eigen::Index n = 2 * l;
  // Variable t < l is alpha_t (sign +1), t >= l is alpha*_{t-l} (sign -1); both start at 0, where
  // the gradient is p.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd G(n);
  G.head(l) = eps - y.array();
  G.tail(l) = eps + y.array();
  const Eigen::VectorXd diag = K.diagonal();
  auto sign = [l](Eigen::Index t) { return t < l ? 1.0 : -1.0; };
  auto sample = [l](Eigen::Index t) { return t < l ? t : t - l; };

  SvrSolution sol;
  Eigen::VectorXd u(l);
  const double inf = std::numeric_limits<double>::infinity();
  while (true) {
    // i: the variable in I_up with the largest -s_t G_t.
    double gmax = -inf;
    Eigen::Index i = -1;
    for (Eigen::Index t = 0; t < l; ++t) {
      if (a[t] < C && -G[t] >= gmax) {
        gmax = -G[t];
        i = t;
      }
    }
    for (Eigen::Index t = l; t < n; ++t) {
      if (a[t] > 0 && G[t] >= gmax) {
        gmax = G[t];
        i = t;
      }
    }
    // j: among I_low, the largest decrease of the objective by the second-order model; gmax2 is
    // -M(a) = max over I_low of s_t G_t, for the stopping test.
    double gmax2 = -inf;
    Eigen::Index j = -1;
    double best = inf;
    const Eigen::Index ki = i >= 0 ? sample(i) : 0;
    for (Eigen::Index t = 0; t < n; ++t) {
      double sg;
      if (t < l) {
        if (!(a[t] > 0)) continue;
        sg = G[t];
      } else {
        if (!(a[t] < C)) continue;
        sg = -G[t];
      }
      if (sg > gmax2) gmax2 = sg;
      const double grad_diff = gmax + sg;  // b_it
      if (i < 0 || !(grad_diff > 0)) continue;
      const Eigen::Index kt = sample(t);
      double quad = diag[ki] + diag[kt] - 2.0 * K(kt, ki);
      if (quad <= 0) quad = kTau;
      const double obj = -grad_diff * grad_diff / quad;
      if (obj <= best) {
        best = obj;
        j = t;
      }
    }
    sol.gap = std::max(0.0, gmax + gmax2);  // 0 also when a side is empty (-inf)
    if (i < 0 || j < 0 || sol.gap < options.tol) {
      sol.converged = true;
      break;
    }
    if (sol.iterations >= options.max_iterations) break;
    ++sol.iterations;

    // Move along d = (+s_i at i, -s_j at j) by the step that minimizes the objective, clipped to
    // the box.
    const Eigen::Index kj = sample(j);
    const double si = sign(i);
    const double sj = sign(j);
    const double b = -si * G[i] + sj * G[j];
    double quad = diag[ki] + diag[kj] - 2.0 * K(kj, ki);
    if (quad <= 0) quad = kTau;
    double step = b / quad;
    const double limit_i = si > 0 ? C - a[i] : a[i];
    const double limit_j = sj > 0 ? a[j] : C - a[j];
    const double old_i = a[i];
    const double old_j = a[j];
    if (step >= limit_i && limit_i <= limit_j) {
      step = limit_i;
      a[i] = si > 0 ? C : 0.0;
      a[j] = step >= limit_j ? (sj > 0 ? 0.0 : C) : old_j - sj * step;
    } else if (step >= limit_j) {
      step = limit_j;
      a[j] = sj > 0 ? 0.0 : C;
      a[i] = old_i + si * step;
    } else {
      a[i] = old_i + si * step;
      a[j] = old_j - sj * step;
    }
    // Guard against rounding outside the box.
    a[i] = std::min(C, std::max(0.0, a[i]));
    a[j] = std::min(C, std::max(0.0, a[j]));

    // G_t += Q_ti da_i + Q_tj da_j, with Q_tu = s_t s_u K: u = K(:,ki) s_i da_i + K(:,kj) s_j da_j.
    const double ci = si * (a[i] - old_i);
    const double cj = sj * (a[j] - old_j);
    u.noalias() = K.col(ki) * ci + K.col(kj) * cj;
    G.head(l) += u;
    G.tail(l) -= u;
  }

  // libsvm's bias: -rho, rho = mean of s_t G_t over the free variables, else the midpoint of
  // [lb, ub] from the bounded ones.
  double ub = inf;
  double lb = -inf;
  double sum_free = 0.0;
  long free = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double st = sign(t);
    const double sg = st * G[t];
    const bool at_upper = a[t] >= C;
    const bool at_lower = a[t] <= 0;
    if (at_upper) {
      if (st < 0) {
        ub = std::min(ub, sg);
      } else {
        lb = std::max(lb, sg);
      }
    } else if (at_lower) {
      if (st > 0) {
        ub = std::min(ub, sg);
      } else {
        lb = std::max(lb, sg);
      }
    } else {
      ++free;
      sum_free += sg;
    }
  }
  double rho;
  if (free > 0) {
    rho = sum_free / static_cast<double>(free);
  } else if (std::isfinite(ub) && std::isfinite(lb)) {
    rho = 0.5 * (ub + lb);
  } else {
    rho = std::isfinite(ub) ? ub : lb;  // one side unbounded: the finite end
  }
  sol.bias = -rho;
  sol.coef = a.head(l) - a.tail(l);
  return sol;
}

}  // namespace retarget
