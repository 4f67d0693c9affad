#pragma once
// Fitting one of the 18 methods (retarget/method.h) and applying the fitted mapping.
//
//   Model model = retarget::fit(X, labelled, Y_L, options);   // X: N x D, Y_L: l x n
//   Eigen::MatrixXd F = model.apply(X);                       // N x n
//
// A Model is a value: hyperparameters (gamma resolved), landmarks, expansion weights, bias,
// channel names and input statistics. apply() needs nothing else and no refit; it evaluates
// f(x) = k_S(x)^T a + b (kernels; a = K_SS^{-1/2} w) or x^T w + b (linear), row by row, so frames
// seen at fit time get exactly what the fit computed for them.
//
// Invalid frames (valid[i] == 0, e.g. tracking lost) are left out of everything the fit uses:
// the neighbour graph, the landmarks, N in beta l/N and gamma "scale". A labelled frame must be
// valid. fill_invalid_rows() then writes each invalid frame as the nearest valid frame's result.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retarget/adjustments.h"
#include "retarget/method.h"

namespace retarget {

struct Model {
  MethodOptions options;                     // as fitted; gamma resolved (never 0 = "scale")
  std::vector<std::string> input_channels;   // D source channel names (may be empty)
  std::vector<std::string> output_channels;  // n rig parameter names (may be empty)
  Eigen::MatrixXd landmarks;                 // m x D (kernel methods; empty for linear)
  Eigen::MatrixXd weights;                   // m x n (kernel: a) or D x n (linear: w)
  Eigen::RowVectorXd bias;                   // 1 x n
  Eigen::RowVectorXd input_mean;             // 1 x D over the fitted (valid) frames
  Eigen::RowVectorXd input_std;              // 1 x D, population standard deviation
  int fit_frames = 0;                        // N: valid frames the fit used
  int num_labels = 0;                        // l
  int feature_rank = 0;                      // r: features kept after the eigenvalue cut-off
  bool svr_converged = true;                 // every SMO run reached --tol
  // Optional pieces (empty = absent), used by method `auto` (retarget/auto_method.h):
  Eigen::RowVectorXd input_scale;   // 1 x D: apply() multiplies X's columns by it first
  Eigen::RowVectorXd output_lower;  // 1 x n: apply() clamps each output to [lower, upper]
  Eigen::RowVectorXd output_upper;
  // The fit take's neutral, 1 x D (retarget/neutral.h: `apply --neutral` calibrates onto it).
  Eigen::RowVectorXd neutral;
  // Adjustments after the model and its clamp (retarget/adjustments.h): empty, or one per output.
  std::vector<OutputAdjustment> adjustments;
  // A composite model: part p computes the outputs part_outputs[p] (its own outputs in that
  // order); part_labels[p] says what it is. bias then holds n zeros (for output_dim()).
  std::vector<Model> parts;
  std::vector<std::vector<int>> part_outputs;
  std::vector<std::string> part_labels;
  // Method "mapping": a hand-made map (retarget/linear_map.h) applied as it is, a linear model
  // (weights D x n, bias = the map's offsets, output_lower/upper = its clamp); map_file: where
  // the map was read from.
  bool hand_made_map = false;
  std::string map_file;

  bool is_auto() const { return !parts.empty(); }
  // "auto" for a composite model, "mapping" for a hand-made map, else method_name(options).
  std::string method() const;

  int input_dim() const { return static_cast<int>(input_mean.size()); }
  int output_dim() const { return static_cast<int>(bias.size()); }
  // The outputs' names: output_channels, or "p0", "p1", ... where the model has none (the names
  // of the columns `rigmap apply` writes, of adjustments' keys, of an exported map's controls).
  std::vector<std::string> output_names() const;
  // X: N x D -> N x n.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& X) const;

 private:
  Eigen::MatrixXd apply_extended(const Eigen::MatrixXd& X) const;
};

// X_all: N_all x D, every frame; labelled: l distinct row indices of X_all (l >= 2, all valid);
// Y_L: l x n targets (row i for labelled[i]); valid: N_all flags (empty = all valid).
// Throws InputError on unusable input (NaN, fewer than 2 labels, duplicates, bad options).
Model fit(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
          const Eigen::MatrixXd& Y_L, const MethodOptions& options,
          const std::vector<uint8_t>& valid = {});

// Rows of F (N x n) whose valid flag is 0 are overwritten with the nearest valid row's values
// (nearest by row distance, ties to the earlier row). Nothing changes when no row is valid.
void fill_invalid_rows(Eigen::MatrixXd& F, const std::vector<uint8_t>& valid);

}  // namespace retarget
