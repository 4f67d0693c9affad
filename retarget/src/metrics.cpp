#include "retarget/metrics.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "sequence/error.h"

namespace retarget {
namespace {

std::vector<int> all_rows(Eigen::Index n) {
  std::vector<int> rows(static_cast<size_t>(n));
  std::iota(rows.begin(), rows.end(), 0);
  return rows;
}

}  // namespace

ErrorStats compare_rows(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref,
                        const std::vector<int>& rows) {
  if (F.rows() != F_ref.rows() || F.cols() != F_ref.cols()) {
    throw InputError("metrics", 0, 0,
                     "the two tracks differ in shape: one is " + std::to_string(F.rows()) + " x " +
                         std::to_string(F.cols()) + ", the other " + std::to_string(F_ref.rows()) +
                         " x " + std::to_string(F_ref.cols()));
  }
  ErrorStats s;
  double sum = 0.0;
  for (int r : rows) {
    if (r < 0 || r >= F.rows()) {
      throw std::invalid_argument("compare_rows: row " + std::to_string(r) + " outside [0, " +
                                  std::to_string(F.rows()) + ")");
    }
    for (Eigen::Index c = 0; c < F.cols(); ++c) {
      const double d = F(r, c) - F_ref(r, c);
      if (!std::isfinite(d)) {
        throw InputError("metrics", 0, 0,
                         "row " + std::to_string(r) + ", column " + std::to_string(c) +
                             ": found a non-finite value, expected finite values to compare");
      }
      sum += d * d;
      if (s.worst_row < 0 || std::abs(d) > s.max_abs) {
        s.max_abs = std::abs(d);
        s.worst_row = r;
        s.worst_column = static_cast<int>(c);
      }
      ++s.count;
    }
  }
  if (s.count > 0) s.rmse = std::sqrt(sum / static_cast<double>(s.count));
  return s;
}

double rmse(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref, const std::vector<int>& rows) {
  return compare_rows(F, F_ref, rows).rmse;
}

double rmse(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref) {
  return compare_rows(F, F_ref, all_rows(F.rows())).rmse;
}

double max_abs_error(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref,
                     const std::vector<int>& rows) {
  return compare_rows(F, F_ref, rows).max_abs;
}

double max_abs_error(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref) {
  return compare_rows(F, F_ref, all_rows(F.rows())).max_abs;
}

double roughness(const Eigen::MatrixXd& F, const std::vector<uint8_t>& valid,
                 const std::vector<int64_t>& frame_numbers) {
  const Eigen::Index N = F.rows();
  if (!valid.empty() && static_cast<Eigen::Index>(valid.size()) != N) {
    throw std::invalid_argument("roughness: valid has " + std::to_string(valid.size()) +
                                " entries for " + std::to_string(N) + " rows");
  }
  if (!frame_numbers.empty() && static_cast<Eigen::Index>(frame_numbers.size()) != N) {
    throw std::invalid_argument("roughness: frame_numbers has " +
                                std::to_string(frame_numbers.size()) + " entries for " +
                                std::to_string(N) + " rows");
  }
  auto ok = [&](Eigen::Index t) { return valid.empty() || valid[t] != 0; };
  double sum = 0.0;
  long count = 0;
  for (Eigen::Index t = 1; t + 1 < N; ++t) {
    if (!ok(t - 1) || !ok(t) || !ok(t + 1)) continue;
    if (!frame_numbers.empty() && (frame_numbers[t] - frame_numbers[t - 1] != 1 ||
                                   frame_numbers[t + 1] - frame_numbers[t] != 1)) {
      continue;
    }
    for (Eigen::Index c = 0; c < F.cols(); ++c) {
      const double d = F(t + 1, c) - 2.0 * F(t, c) + F(t - 1, c);
      if (!std::isfinite(d)) {
        throw InputError("metrics", 0, 0,
                         "rows " + std::to_string(t - 1) + " to " + std::to_string(t + 1) +
                             ", column " + std::to_string(c) +
                             ": found a non-finite value, expected finite values");
      }
      sum += std::abs(d);
      ++count;
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace retarget
