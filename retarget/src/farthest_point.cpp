#include "retarget/farthest_point.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace retarget {
namespace {

// dist[r] = sum_d (X(r,d) - p_d)^2 for every row, summed over d in order (column-major friendly:
// one pass down each column of X).
void squared_distances_to(const Eigen::MatrixXd& X, const Eigen::RowVectorXd& p,
                          Eigen::VectorXd& dist) {
  dist.setZero(X.rows());
  for (Eigen::Index d = 0; d < X.cols(); ++d) {
    dist.array() += (X.col(d).array() - p[d]).square();
  }
}

}  // namespace

std::vector<int> farthest_point_sampling(const Eigen::MatrixXd& X, std::vector<int> selected,
                                         int count, const std::vector<uint8_t>& valid) {
  const Eigen::Index N = X.rows();
  if (!valid.empty() && static_cast<Eigen::Index>(valid.size()) != N) {
    throw std::invalid_argument("farthest_point_sampling: valid has " +
                                std::to_string(valid.size()) + " entries for " + std::to_string(N) +
                                " rows");
  }
  for (int s : selected) {
    if (s < 0 || s >= N) {
      throw std::invalid_argument("farthest_point_sampling: selected row " + std::to_string(s) +
                                  " is outside [0, " + std::to_string(N) + ")");
    }
  }
  if (static_cast<Eigen::Index>(selected.size()) >= count) return selected;

  // taken[r]: r is selected or invalid and can never be added; a duplicate of a selected row
  // (distance 0) stays a candidate. min_dist[r]: minimum squared distance from row r to the
  // selected rows (meaningful for rows not taken only: invalid rows may hold NaN).
  std::vector<uint8_t> taken(static_cast<size_t>(N), 0);
  Eigen::Index eligible = 0;
  for (Eigen::Index r = 0; r < N; ++r) {
    if (!valid.empty() && !valid[r]) {
      taken[r] = 1;
    } else {
      ++eligible;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd min_dist = Eigen::VectorXd::Constant(N, inf);
  Eigen::VectorXd dist;
  auto take = [&](Eigen::Index s) {
    squared_distances_to(X, X.row(s), dist);
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!taken[r] && dist[r] < min_dist[r]) min_dist[r] = dist[r];
    }
    if (!taken[s]) {
      taken[s] = 1;
      --eligible;
    }
  };
  for (int s : selected) take(s);

  if (selected.empty()) {
    if (eligible == 0) return selected;
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(X.cols());
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!taken[r]) mean += X.row(r);
    }
    mean /= static_cast<double>(eligible);
    squared_distances_to(X, mean, dist);
    Eigen::Index first = -1;
    for (Eigen::Index r = 0; r < N; ++r) {
      // The first eligible row, then strictly farther ones: ties to the lower index.
      if (!taken[r] && (first < 0 || dist[r] > dist[first])) first = r;
    }
    selected.push_back(static_cast<int>(first));
    take(first);
  }

  while (static_cast<Eigen::Index>(selected.size()) < count && eligible > 0) {
    Eigen::Index best = -1;
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!taken[r] && (best < 0 || min_dist[r] > min_dist[best])) best = r;
    }
    selected.push_back(static_cast<int>(best));
    take(best);
  }
  return selected;
}

}  // namespace retarget
