#pragma once
// `--select loo`: hyperparameters by leave-one-out error over the labelled frames.
//
// The grid (small and logarithmic; the given values of everything else are kept):
//   alpha  in {1e-5, 1e-4, 1e-3, 1e-2, 1e-1}                         (rls)
//   beta   in {0.01, 0.1, 1, 10}                                      (regularizer laplacian, lle)
//   gamma  in g0 x {1/64, 1/16, 1/4, 1, 4}, g0 = --gamma or "scale"    (rbf, poly)
//   C      in {0.1, 1, 10}, epsilon in {0.001, 0.01, 0.1}              (svr)
// For svr, alpha and beta act only through r = beta (l/N) / alpha in the deformed kernel, so alpha
// stays as given and the beta grid spans r; with regularizer none alpha plays no role in svr.
// The criterion is the mean over labels and outputs of the squared LOO residual: the closed form
// (y_i - f_i) / (1 - h_ii) for rls, refits without each label for svr. The left-out frame stays in
// the graph and in the landmarks (transductive, as the contract says). Ties keep the earlier grid
// point (grid order: gamma, then alpha, beta, C, epsilon, each ascending).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "retarget/method.h"
#include "retarget/model.h"

namespace retarget {

struct Selection {
  MethodOptions options;  // the chosen values (gamma resolved)
  double loo_mse = 0.0;   // their leave-one-out mean squared error
  int candidates = 0;     // grid points tried
  Model model;            // fitted with `options` on all the labels
};

// Same arguments and errors as fit() (retarget/model.h).
Selection select_loo(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
                     const Eigen::MatrixXd& Y_L, const MethodOptions& options,
                     const std::vector<uint8_t>& valid = {});

}  // namespace retarget
