#pragma once
// Error and smoothness measures of a retargeted track (N frames x n rig parameters).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace retarget {

// Errors of F against F_ref (both N x n) over a set of rows, every column counted.
struct ErrorStats {
  double rmse = 0.0;     // sqrt(mean over the rows and columns of (F - F_ref)^2)
  double max_abs = 0.0;  // max |F - F_ref|
  int worst_row = -1;    // where max_abs is reached (first in row-major order); -1 when no rows
  int worst_column = -1;
  long count = 0;  // number of values compared (rows x n)
};

// rows: row indices into F (any order; a repeated row counts twice); empty = no rows, all zero.
// Throws std::invalid_argument when the shapes differ or a row is out of range, and
// retarget::InputError ("metrics") when a compared value is not finite.
ErrorStats compare_rows(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref,
                        const std::vector<int>& rows);

// Shorthands: over the given rows, or over every row when `rows` is omitted.
double rmse(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref, const std::vector<int>& rows);
double rmse(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref);
double max_abs_error(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref,
                     const std::vector<int>& rows);
double max_abs_error(const Eigen::MatrixXd& F, const Eigen::MatrixXd& F_ref);

// Roughness of F (N x n): mean over columns c and over the frames t whose neighbours t-1, t, t+1
// are all valid and consecutive of |F(t+1,c) - 2 F(t,c) + F(t-1,c)| (a discrete second
// difference per frame, in F's units; 0 for a track that is linear in time).
// valid: N flags (empty = all valid). frame_numbers: N increasing frame indices (e.g.
// Sequence::frames); when given, a triple counts only if its frame numbers are consecutive
// (a gap in the take breaks it); empty = rows are consecutive frames.
// Returns 0 when no triple qualifies (fewer than 3 consecutive valid frames).
// Throws std::invalid_argument on a size mismatch and retarget::InputError ("metrics") when a
// value used is not finite.
double roughness(const Eigen::MatrixXd& F, const std::vector<uint8_t>& valid = {},
                 const std::vector<int64_t>& frame_numbers = {});

}  // namespace retarget
