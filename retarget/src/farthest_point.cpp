#include "retarget/farthest_point.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace retarget {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Sum of squared differences in coordinate order (the same arithmetic for every pair).
inline double distance2(const double* a, const double* b, Eigen::Index D) {
  double s = 0.0;
  for (Eigen::Index d = 0; d < D; ++d) {
    const double t = a[d] - b[d];
    s += t * t;
  }
  return s;
}

// The rows whose nearest selected row (their "centre") is the same, with the largest of their
// minimum squared distances (`radius2`) and the lowest-index row that has it (`far`).
struct Group {
  Eigen::Index centre = -1;  // -1: the rows not yet near any centre (radius infinite)
  std::vector<Eigen::Index> rows;
  double radius2 = 0.0;
  Eigen::Index far = -1;
};

}  // namespace

// Gonzalez's farthest-point sampling, exactly, with triangle-inequality pruning: when a row s is
// selected, a row r can only come closer to the selection if |r - s| < |r - c(r)| for its centre
// c(r), which is impossible when |c - s| >= 2 |r - c|. So a whole group is skipped when
// |c - s|^2 > 4 (1 + 1e-8) radius2 (the factor covers rounding by a margin of ~1e6 ulps; exact
// duplicates of the centre, radius 0, are at |c - s| from s and cannot come strictly closer
// either). Every row that could change is measured with the same sum as an unpruned pass, so the
// minimum distances, and therefore the selection with its tie rule, are those of the plain
// algorithm, bit for bit (tests/retarget_suggest_test.cpp checks this against a plain one).
std::vector<int> farthest_point_sampling(const Eigen::MatrixXd& X, std::vector<int> selected,
                                         int count, const std::vector<uint8_t>& valid) {
  const Eigen::Index N = X.rows();
  const Eigen::Index D = X.cols();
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
  const RowMajor XR = X;
  std::vector<double> min_dist(static_cast<size_t>(N), inf);
  std::vector<Eigen::Index> owner(static_cast<size_t>(N), 0);  // index into groups
  std::vector<Group> groups(1);
  for (Eigen::Index r = 0; r < N; ++r) {
    if (!taken[r]) groups[0].rows.push_back(r);
  }
  groups[0].radius2 = inf;
  std::vector<Eigen::Index> moved;

  // Recomputes a group's radius and farthest row, dropping rows that left it or were taken.
  auto refresh = [&](Eigen::Index g) {
    Group& group = groups[static_cast<size_t>(g)];
    size_t kept = 0;
    group.far = -1;
    double radius2 = group.centre < 0 ? inf : 0.0;
    for (Eigen::Index r : group.rows) {
      if (taken[r] || owner[r] != g) continue;
      group.rows[kept++] = r;
      if (group.far < 0 || min_dist[r] > min_dist[group.far]) group.far = r;
      if (group.centre >= 0) radius2 = std::max(radius2, min_dist[r]);
    }
    group.rows.resize(kept);
    group.radius2 = radius2;
  };

  auto take = [&](Eigen::Index s) {
    const double* p = XR.row(s).data();
    if (!taken[s]) {
      taken[s] = 1;
      --eligible;
    }
    moved.clear();
    const Eigen::Index old_groups = static_cast<Eigen::Index>(groups.size());
    for (Eigen::Index g = 0; g < old_groups; ++g) {
      Group& group = groups[static_cast<size_t>(g)];
      if (group.centre >= 0) {
        const double dcs2 = distance2(XR.row(group.centre).data(), p, D);
        if (dcs2 > 4.0 * (1.0 + 1e-8) * group.radius2 || group.radius2 == 0.0) {
          if (owner[s] == g && group.far == s) refresh(g);  // s left it
          continue;
        }
      }
      bool changed = false;
      for (Eigen::Index r : group.rows) {
        if (taken[r] || owner[r] != g) continue;
        const double d = distance2(XR.row(r).data(), p, D);
        if (d < min_dist[r]) {
          min_dist[r] = d;
          moved.push_back(r);
          changed = true;
        }
      }
      if (changed || owner[s] == g) {
        for (Eigen::Index r : moved) owner[r] = old_groups;  // leave before refreshing
        refresh(g);
      }
    }
    Group fresh;
    fresh.centre = s;
    fresh.rows = moved;
    std::sort(fresh.rows.begin(), fresh.rows.end());
    groups.push_back(std::move(fresh));
    for (Eigen::Index r : moved) owner[r] = old_groups;
    refresh(old_groups);
  };

  // The farthest eligible row: the largest minimum distance, ties to the lower index.
  auto farthest = [&]() {
    Eigen::Index best = -1;
    for (const Group& group : groups) {
      const Eigen::Index b = group.far;
      if (b < 0) continue;
      if (best < 0 || min_dist[b] > min_dist[best] || (min_dist[b] == min_dist[best] && b < best)) {
        best = b;
      }
    }
    return best;
  };
  for (int s : selected) take(s);

  if (selected.empty()) {
    if (eligible == 0) return selected;
    Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(D);
    for (Eigen::Index r = 0; r < N; ++r) {
      if (!taken[r]) mean += X.row(r);
    }
    mean /= static_cast<double>(eligible);
    Eigen::Index first = -1;
    double first_d = 0.0;
    for (Eigen::Index r = 0; r < N; ++r) {
      if (taken[r]) continue;
      // The first eligible row, then strictly farther ones: ties to the lower index.
      const double d = distance2(XR.row(r).data(), mean.data(), D);
      if (first < 0 || d > first_d) {
        first = r;
        first_d = d;
      }
    }
    selected.push_back(static_cast<int>(first));
    take(first);
  }

  while (static_cast<Eigen::Index>(selected.size()) < count && eligible > 0) {
    const Eigen::Index best = farthest();
    if (best < 0) break;
    selected.push_back(static_cast<int>(best));
    take(best);
  }
  return selected;
}

}  // namespace retarget
