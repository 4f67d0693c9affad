#include "retarget/features.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "base/parallel.h"
#include "retarget/farthest_point.h"

namespace retarget {
namespace {

// Averages K with its transpose in place (the kernel's rounding is not exactly symmetric).
void symmetrize(Eigen::MatrixXd& K) {
  for (long j = 0; j < K.cols(); ++j) {
    for (long i = j + 1; i < K.rows(); ++i) K(i, j) = K(j, i) = 0.5 * (K(i, j) + K(j, i));
  }
}

// The whitening of K (m x m, symmetric) by its Cholesky factor K = L L^T when no eigenvalue of K
// would be cut: transform = L^{-T} (upper triangular), so phi(x) = L^{-1} k_S(x). L^{-1} and the
// contract's K^{-1/2} are both whitenings of K (L^{-1} K L^{-T} = I), so L^{-1} = Q K^{-1/2} for an
// orthogonal Q: the features differ by a rotation, which changes no inner product, norm or fitted
// F. "No eigenvalue cut" is certified, not guessed: lambda_min >= 1 / trace(K^{-1}) =
// 1 / |L^{-1}|_F^2 and lambda_max <= the largest absolute row sum of K; when
// 1 / |L^{-1}|_F^2 > cutoff * (that row sum), every eigenvalue is above cutoff * lambda_max.
// K is factorized in place (its lower triangle then holds L). Returns false when K is not
// positive definite or the bound does not certify; the caller then uses the eigendecomposition.
// Cost: m^3 / 3 for the factor and m^3 / 3 for the inverse, by column blocks (block c of L^{-1}
// is zero above its diagonal block, so it solves only the trailing system; blocks run on worker
// threads, the same arithmetic whatever their number).
bool cholesky_whitening(Eigen::MatrixXd& K, double cutoff, Eigen::MatrixXd& transform) {
  const long m = K.rows();
  if (m == 0) return false;
  const double max_row_sum = K.cwiseAbs().rowwise().sum().maxCoeff();
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(K);
  if (llt.info() != Eigen::Success) return false;
  if (!K.diagonal().allFinite() || !(K.diagonal().minCoeff() > 0.0)) return false;
  constexpr long kBlock = 64;
  transform.setZero(m, m);
  rigmap::parallel_for_chunks(m, kBlock, [&](long c0, long c1) {
    const long n = m - c0;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, c1 - c0);
    for (long c = c0; c < c1; ++c) rhs(c - c0, c - c0) = 1.0;
    K.bottomRightCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(rhs);
    transform.block(c0, c0, c1 - c0, n) = rhs.transpose();
  });
  const double trace_inverse = transform.squaredNorm();
  return std::isfinite(trace_inverse) && 1.0 / trace_inverse > cutoff * max_row_sum;
}

}  // namespace

Eigen::MatrixXd FeatureMap::landmark_kernel(const Eigen::MatrixXd& X) const {
  if (is_linear()) return X;
  return kernel_matrix(X, landmarks, kernel);
}

Eigen::MatrixXd FeatureMap::features(const Eigen::MatrixXd& X) const {
  if (is_linear()) return X;
  return landmark_kernel(X) * transform;
}

std::vector<int> nystroem_landmarks(const Eigen::MatrixXd& X, const std::vector<int>& labelled,
                                    int landmarks) {
  const int N = static_cast<int>(X.rows());
  const int m = std::min(N, std::max(landmarks, static_cast<int>(labelled.size())));
  std::vector<int> chosen = farthest_point_sampling(X, labelled, m);
  // The sampler returns the whole selection in order; be tolerant of one that returns only the
  // additions.
  if (!std::equal(labelled.begin(), labelled.end(), chosen.begin(),
                  chosen.begin() + std::min(chosen.size(), labelled.size()))) {
    std::vector<int> all = labelled;
    for (int c : chosen) {
      if (std::find(all.begin(), all.end(), c) == all.end()) all.push_back(c);
    }
    chosen = all;
  }
  if (static_cast<int>(chosen.size()) > m) chosen.resize(m);
  return chosen;
}

FeatureMap linear_feature_map(int input_dim) {
  FeatureMap map;
  map.kernel.type = KernelType::kLinear;
  map.input_dim = input_dim;
  return map;
}

FeatureMap nystroem_feature_map(const Eigen::MatrixXd& X, const std::vector<int>& landmark_rows,
                                const KernelParams& kernel, double cutoff, NystroemBasis basis) {
  if (kernel.type == KernelType::kLinear) {
    FeatureMap map = linear_feature_map(static_cast<int>(X.cols()));
    map.kernel = kernel;
    return map;
  }
  FeatureMap map;
  map.kernel = kernel;
  map.input_dim = static_cast<int>(X.cols());
  map.landmarks.resize(static_cast<long>(landmark_rows.size()), X.cols());
  for (size_t s = 0; s < landmark_rows.size(); ++s) map.landmarks.row(s) = X.row(landmark_rows[s]);
  Eigen::MatrixXd K = kernel_matrix(map.landmarks, map.landmarks, kernel);
  symmetrize(K);
  if (basis == NystroemBasis::kAuto) {
    if (cholesky_whitening(K, cutoff, map.transform)) {
      map.triangular = true;
      return map;
    }
    map.transform.resize(0, 0);
    K = kernel_matrix(map.landmarks, map.landmarks, kernel);  // factorized in place: again
    symmetrize(K);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  // Eigen returns ascending eigenvalues; keep the large ones, largest first.
  const Eigen::VectorXd& lam = eig.eigenvalues();
  const long m = lam.size();
  const double top = m > 0 ? lam(m - 1) : 0.0;
  long r = 0;
  while (r < m && lam(m - 1 - r) > cutoff * top && top > 0.0) ++r;
  map.transform.resize(m, r);
  map.eigenvalues.resize(r);
  for (long c = 0; c < r; ++c) {
    const double l = lam(m - 1 - c);
    map.eigenvalues(c) = l;
    map.transform.col(c) = eig.eigenvectors().col(m - 1 - c) / std::sqrt(l);
  }
  return map;
}

}  // namespace retarget
