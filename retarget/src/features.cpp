#include "retarget/features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "retarget/farthest_point.h"

namespace retarget {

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
                                const KernelParams& kernel, double cutoff) {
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
  const Eigen::MatrixXd Kss = kernel_matrix(map.landmarks, map.landmarks, kernel);
  const Eigen::MatrixXd sym = 0.5 * (Kss + Kss.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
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
