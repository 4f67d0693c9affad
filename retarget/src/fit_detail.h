#pragma once
// Internals shared by fit() and select_loo(): the prepared problem (valid rows, graph,
// landmarks) and its features for one kernel.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "retarget/features.h"
#include "retarget/graph.h"
#include "retarget/method.h"
#include "retarget/model.h"

namespace retarget::detail {

struct Problem {
  Eigen::MatrixXd X;          // N x D: the valid frames
  std::vector<int> labelled;  // l rows of X
  Eigen::MatrixXd Y;          // l x n
  Regularizer regularizer = Regularizer::kNone;
  SparseRowMatrix laplacian;   // N x N (laplacian)
  SparseRowMatrix i_minus_w;   // N x N (lle)
  std::vector<int> landmarks;  // rows of X (kernel methods)
  double scale_gamma = 1.0;
  double beta_factor() const { return static_cast<double>(labelled.size()) / X.rows(); }
};

// Checks the input and builds the graph and landmarks that `options` needs.
Problem prepare(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
                const Eigen::MatrixXd& Y_L, const MethodOptions& options,
                const std::vector<uint8_t>& valid);

struct Features {
  FeatureMap map;
  Eigen::MatrixXd Phi_L;  // l x r
  Eigen::MatrixXd G;      // r x r: Phi^T M Phi (empty without a regularizer)
};

Features featurize(const Problem& problem, const KernelParams& kernel);

KernelParams kernel_params(const MethodOptions& options, double scale_gamma);

// The deformed kernel pieces for svr: Q = (I + r G)^{-1} Phi_L^T (r x l; Phi_L^T when G is
// empty or r = 0) and Kt = Phi_L Q (l x l).
void deformed_kernel(const Features& f, double r, Eigen::MatrixXd& Q, Eigen::MatrixXd& Kt);

// Fits with everything prepared; options.gamma must be resolved.
Model fit_prepared(const Problem& problem, const Features& features, const MethodOptions& options);

}  // namespace retarget::detail
