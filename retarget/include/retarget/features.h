#pragma once
// Feature maps phi(x) with K ~= Phi Phi^T (retarget/README.md, "Kernels and features").
//   linear: phi(x) = x (exact).
//   rbf / poly: Nystroem features on landmarks S. The contract's phi(x) = K_SS^{-1/2} k_S(x) with
//     K_SS^{-1/2} = U_r diag(lam_r^-1/2) U_r^T (eigenvalues lam_r > cutoff * max kept). We use
//     the r features diag(lam_r^-1/2) U_r^T k_S(x) instead of those m: they are the same vectors
//     expressed in the orthonormal basis U_r of their span, so every inner product, norm, and
//     hence every fitted F is the same, and the solves are (r+1) x (r+1) instead of singular
//     (m+1) x (m+1) ones when eigenvalues are cut.
//   When K_SS is certainly well enough conditioned that no eigenvalue is cut (a bound checked on
//     its Cholesky factor, features.cpp), the m features L^{-1} k_S(x) (K_SS = L L^T) are used
//     instead: another orthonormal basis of the same span, so again the same F, for a fraction of
//     the eigensolver's cost. Then `transform` is the upper-triangular L^{-T} and `eigenvalues`
//     is empty.

#include <Eigen/Core>
#include <vector>

#include "retarget/kernels.h"

namespace retarget {

struct FeatureMap {
  KernelParams kernel;
  Eigen::MatrixXd landmarks;    // m x D (empty for linear)
  Eigen::MatrixXd transform;    // m x r: U_r diag(lam_r^-1/2), or L^{-T} (empty for linear)
  Eigen::VectorXd eigenvalues;  // r kept eigenvalues of K_SS, descending (empty if triangular)
  bool triangular = false;      // transform = L^{-T} (m x m, upper triangular)
  int input_dim = 0;            // D

  bool is_linear() const { return kernel.type == KernelType::kLinear; }
  // Number of features: D for linear, r otherwise.
  int dim() const { return is_linear() ? input_dim : static_cast<int>(transform.cols()); }
  // X: N x D -> N x dim().
  Eigen::MatrixXd features(const Eigen::MatrixXd& X) const;
  // The kernel between X (N x D) and the landmarks: N x m (linear: X itself).
  Eigen::MatrixXd landmark_kernel(const Eigen::MatrixXd& X) const;
};

// The landmark rule: the labelled rows (in the given order), then farthest-point sampling in X
// (N x D) continuing from them (retarget/farthest_point.h), until
// m = min(N, max(landmarks, labelled.size())) rows.
std::vector<int> nystroem_landmarks(const Eigen::MatrixXd& X, const std::vector<int>& labelled,
                                    int landmarks);

// phi(x) = x, D features.
FeatureMap linear_feature_map(int input_dim);

// Which basis of the Nystroem span: kAuto takes the Cholesky one where it is certified to cut
// nothing (else the eigenvectors); kEigen always the eigenvectors (tests compare the two).
enum class NystroemBasis { kAuto, kEigen };

// Nystroem on the rows `landmark_rows` of X (N x D). For the linear kernel returns
// linear_feature_map. cutoff: relative eigenvalue cut-off (contract: 1e-10).
FeatureMap nystroem_feature_map(const Eigen::MatrixXd& X, const std::vector<int>& landmark_rows,
                                const KernelParams& kernel, double cutoff = 1e-10,
                                NystroemBasis basis = NystroemBasis::kAuto);

}  // namespace retarget
