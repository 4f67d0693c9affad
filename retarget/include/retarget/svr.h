#pragma once
// epsilon-support vector regression on a precomputed kernel matrix (one output).
// Dual solved by SMO with second-order working-set selection (Fan, Chen & Lin 2005, as libsvm).
//
// The dual, in libsvm's form with 2l variables a = [alpha; alpha*], signs s = [+1 (l); -1 (l)]:
//
//   min_a  1/2 a^T Q a + p^T a   s.t.  s^T a = 0,  0 <= a_t <= C,
//   Q_tu = s_t s_u K(i(t), i(u)),  p = [epsilon - y; epsilon + y],  i(t) = t mod l.
//
// Each iteration picks i = argmax_{t in I_up} -s_t G_t (G = Q a + p the gradient) and then j in
// I_low minimizing -b_ij^2 / a_ij, with b_ij = -s_i G_i + s_j G_j > 0 and a_ij = K_ii + K_jj -
// 2 K_ij (replaced by tau = 1e-12 when <= 0: non-PD curvature); ties go to the later index, as
// libsvm's loops do. The pair is moved to the minimum of the objective along the feasible segment.
// It stops when the maximal violating pair's gap m(a) - M(a) < tol. No shrinking (l is small);
// the result agrees with libsvm / scikit-learn to the tolerance, not bit for bit.
//
// Bias (libsvm's rule): b = mean of -s_t G_t over the free variables (0 < a_t < C); when none is
// free, the midpoint of the interval that the bounded variables allow.
//
// Deterministic: no randomness, a fixed order of operations.

#include <Eigen/Core>

namespace retarget {

struct SvrOptions {
  double C = 1.0;         // box constraint, > 0
  double epsilon = 0.01;  // width of the insensitive tube, >= 0
  double tol = 1e-6;      // stopping tolerance on the KKT gap (maximal violating pair), > 0
  long max_iterations = 10000000;
};

struct SvrSolution {
  Eigen::VectorXd coef;  // l: beta_i = alpha_i - alpha*_i, in [-C, C]
  double bias = 0.0;     // libsvm's rule (= -rho of libsvm, intercept_ of scikit-learn)
  long iterations = 0;
  bool converged = false;  // false when max_iterations was reached before the gap fell below tol
  double gap = 0.0;        // the maximal violating pair's gap at the end
};

// K: l x l symmetric positive semi-definite kernel matrix over the labelled frames; y: l targets.
// f(x) = sum_i coef_i k(x_i, x) + bias.
// Throws retarget::InputError for C <= 0, epsilon < 0, tol <= 0 (naming the option) and for
// non-finite entries of K or y; std::invalid_argument when the shapes disagree or l == 0.
SvrSolution fit_svr(const Eigen::MatrixXd& K, const Eigen::VectorXd& y, const SvrOptions& options);

}  // namespace retarget
