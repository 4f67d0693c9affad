#pragma once
// Regularized least squares in feature form (retarget/README.md, "Solver 1"): with
// f(x) = phi(x)^T w + b, minimize
//   sum_{i in L} |f(x_i) - y_i|^2 + alpha |w|_F^2 + beta_eff tr(F^T M F),  F = Phi w + 1 b,
// beta_eff = beta l / N. Because M 1 = 0 the graph term only touches w: with G = Phi^T M Phi the
// normal equations are the one (r+1) x (r+1) symmetric positive definite system
//   ([Phi_L 1]^T [Phi_L 1] + diag(alpha, ..., alpha, 0) + beta_eff [G 0; 0 0]) [w; b]
//       = [Phi_L 1]^T Y_L,
// factorized once (Cholesky) for all n outputs; the bias is never penalized.

#include <Eigen/Core>

namespace retarget {

struct RlsSolution {
  Eigen::MatrixXd w;             // r x n
  Eigen::RowVectorXd b;          // 1 x n
  Eigen::MatrixXd loo_residual;  // l x n: (y_i - f(x_i)) / (1 - h_ii) (only when asked for)
};

// Phi_L: l x r features of the labelled frames; Y_L: l x n targets; G: r x r (Phi^T M Phi), or
// empty (0 x 0) for no graph term; alpha > 0; beta_eff >= 0. loo: also compute the closed-form
// leave-one-out residuals over the labels (the left-out frame stays in the graph and the
// landmarks: transductive).
RlsSolution solve_rls(const Eigen::MatrixXd& Phi_L, const Eigen::MatrixXd& Y_L,
                      const Eigen::MatrixXd& G, double alpha, double beta_eff, bool loo = false);

}  // namespace retarget
