#pragma once
// epsilon-support vector regression on a precomputed kernel matrix (one output).
// Dual solved by SMO with second-order working-set selection (Fan, Chen & Lin 2005, as libsvm).

#include <Eigen/Core>

namespace retarget {

struct SvrOptions {
  double C = 1.0;           // box constraint
  double epsilon = 0.01;    // width of the insensitive tube
  double tol = 1e-6;        // stopping tolerance on the KKT gap
  long max_iterations = 10000000;
};

struct SvrSolution {
  Eigen::VectorXd coef;     // l: beta_i = alpha_i - alpha*_i, in [-C, C]
  double bias = 0.0;        // libsvm's rule
  long iterations = 0;
  bool converged = false;
};

// K: l x l symmetric positive semi-definite kernel matrix over the labelled frames; y: l targets.
// f(x) = sum_i coef_i k(x_i, x) + bias.
SvrSolution fit_svr(const Eigen::MatrixXd& K, const Eigen::VectorXd& y, const SvrOptions& options);

}  // namespace retarget
