#pragma once
// A performance or a parameter track: N frames x C named channels.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace retarget {

struct Sequence {
  std::vector<std::string> channels;  // C channel names, in file order
  Eigen::MatrixXd values;             // N x C; rows of invalid frames hold 0
  double fps = 30.0;                  // frames per second (inferred or given)
  std::vector<int64_t> frames;        // N 0-based frame indices, strictly increasing
  std::vector<double> timecodes;      // empty, or N times in seconds (Live Link Face timecodes)
  std::vector<uint8_t> valid;         // N; 0 where tracking was lost
  std::string format;                 // "csv", "livelinkface", "anim": what it was read from
  std::vector<std::string> notes;     // what the reader inferred or left out (fps, skipped curves)

  int num_frames() const { return static_cast<int>(values.rows()); }
  int num_channels() const { return static_cast<int>(values.cols()); }
  int num_valid() const;  // valid empty counts every frame as valid
  // Index of a channel by exact name, or -1.
  int channel_index(const std::string& name) const;
  // Row of a frame index, or -1.
  int row_of_frame(int64_t frame) const;
  // valid[row] != 0, or true when valid is empty.
  bool is_valid(int row) const { return valid.empty() || valid[row] != 0; }
};

// Largest magnitude the solvers accept in a sequence they fit or apply to. Squared distances
// and Gram sums over up to 4096 channels stay finite below it (4096 x (1e150)^2 < 1.8e308); a
// take's coefficients and a rig's parameters are many orders of magnitude smaller.
constexpr double kMaxSolverMagnitude = 1e150;

// Throws InputError(file, ...) naming the channel and frame of the first value of a valid frame
// that is not finite or whose magnitude exceeds `limit`: such input would overflow inside a fit
// and surface as NaN, so it is refused as what it is, bad input.
// Reorders the rows (values, frames, timecodes, valid) by increasing frame number (stable).
void sort_by_frame(Sequence& s);

void check_solver_range(const Sequence& s, const std::string& file,
                        double limit = kMaxSolverMagnitude);

}  // namespace retarget
