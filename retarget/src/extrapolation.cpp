#include "retarget/extrapolation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sequence/error.h"

namespace retarget {
namespace {

// dist[r] = sum_d (X(r,d) - X(s,d))^2, one pass down each column.
void squared_distances_to_row(const Eigen::MatrixXd& X, Eigen::Index s, Eigen::VectorXd& dist) {
  dist.setZero(X.rows());
  for (Eigen::Index d = 0; d < X.cols(); ++d) {
    dist.array() += (X.col(d).array() - X(s, d)).square();
  }
}

void check_labels(const Eigen::MatrixXd& X, const std::vector<int>& labels) {
  const Eigen::Index N = X.rows();
  std::vector<uint8_t> seen(static_cast<size_t>(N), 0);
  for (size_t i = 0; i < labels.size(); ++i) {
    const int r = labels[i];
    const std::string where = "label " + std::to_string(i + 1) + " (row " + std::to_string(r) + ")";
    if (r < 0 || r >= N) {
      throw InputError(
          "examples", 0, 0,
          where + ": outside the source's rows, expected 0 to " + std::to_string(N - 1));
    }
    if (seen[r]) throw InputError("examples", 0, 0, where + ": labelled twice");
    seen[r] = 1;
    if (!X.row(r).allFinite()) {
      throw InputError("examples", 0, 0, where + ": the source row holds a non-finite value");
    }
  }
}

}  // namespace

double label_spread(const Eigen::MatrixXd& X, const std::vector<int>& labels) {
  check_labels(X, labels);
  const size_t l = labels.size();
  std::vector<double> nearest;
  nearest.reserve(l);
  for (size_t i = 0; i < l; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < l; ++j) {
      if (j == i) continue;
      const double d2 = (X.row(labels[i]) - X.row(labels[j])).squaredNorm();
      if (d2 > 0 && d2 < best) best = d2;
    }
    if (std::isfinite(best)) nearest.push_back(std::sqrt(best));
  }
  if (nearest.size() < 2) {
    throw InputError("examples", 0, 0,
                     "found " + std::to_string(l) +
                         " labelled frames with fewer than 2 distinct poses, expected at least 2 "
                         "distinct labelled frames to measure their spread");
  }
  std::sort(nearest.begin(), nearest.end());
  const size_t m = nearest.size();
  return m % 2 == 1 ? nearest[m / 2] : 0.5 * (nearest[m / 2 - 1] + nearest[m / 2]);
}

Eigen::VectorXd extrapolation(const Eigen::MatrixXd& X, const std::vector<int>& labels,
                              const std::vector<uint8_t>& valid) {
  const Eigen::Index N = X.rows();
  if (!valid.empty() && static_cast<Eigen::Index>(valid.size()) != N) {
    throw std::invalid_argument("extrapolation: valid has " + std::to_string(valid.size()) +
                                " entries for " + std::to_string(N) + " rows");
  }
  auto is_valid = [&](Eigen::Index r) { return valid.empty() || valid[r] != 0; };
  check_labels(X, labels);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (!is_valid(labels[i])) {
      throw InputError("examples", 0, 0,
                       "label " + std::to_string(i + 1) + " (row " + std::to_string(labels[i]) +
                           "): an invalid (untracked) frame, expected a valid one");
    }
  }
  for (Eigen::Index r = 0; r < N; ++r) {
    if (is_valid(r) && !X.row(r).allFinite()) {
      throw InputError("source", 0, 0,
                       "row " + std::to_string(r) + " is valid but holds a non-finite value");
    }
  }
  const double spread = label_spread(X, labels);

  Eigen::VectorXd min_d2 = Eigen::VectorXd::Constant(N, std::numeric_limits<double>::infinity());
  Eigen::VectorXd dist;
  for (int s : labels) {
    squared_distances_to_row(X, s, dist);
    for (Eigen::Index r = 0; r < N; ++r) {
      if (is_valid(r) && dist[r] < min_d2[r]) min_d2[r] = dist[r];
    }
  }
  Eigen::VectorXd e(N);
  for (Eigen::Index r = 0; r < N; ++r) e[r] = is_valid(r) ? std::sqrt(min_d2[r]) / spread : 0.0;
  if (valid.empty()) return e;

  // Invalid rows: the nearest valid row in row order, ties to the earlier. A forward and a
  // backward sweep find the previous and the next valid row of each.
  std::vector<Eigen::Index> prev(static_cast<size_t>(N), -1);
  std::vector<Eigen::Index> next(static_cast<size_t>(N), -1);
  for (Eigen::Index r = 0, last = -1; r < N; ++r) {
    if (is_valid(r)) last = r;
    prev[r] = last;
  }
  for (Eigen::Index r = N - 1, last = -1; r >= 0; --r) {
    if (is_valid(r)) last = r;
    next[r] = last;
  }
  for (Eigen::Index r = 0; r < N; ++r) {
    if (is_valid(r)) continue;
    const Eigen::Index p = prev[r];
    const Eigen::Index q = next[r];
    const Eigen::Index src = (p >= 0 && (q < 0 || r - p <= q - r)) ? p : q;
    e[r] = e[src];  // a label is valid, so src >= 0
  }
  return e;
}

}  // namespace retarget
