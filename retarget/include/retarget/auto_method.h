#pragma once
// Method `auto`: per output channel, the candidate with the least leave-one-out error.
//
// Candidates (each solved in closed form, its LOO residuals (y_i - f_i) / (1 - h_ii) per output
// from the same factorization, retarget/rls.h):
//   raw      rls-none-linear on the source as it is, alpha in `alphas`;
//   scaled   rls-lle-linear on the source with every channel scaled by 1 / its range over all
//            valid frames (retarget::range_scale; constant channels drop out), alpha in `alphas`,
//            beta in `betas` (the grid holds beta = 0: plain ridge on the scaled channels);
//   rbf      rls-none-rbf on the scaled source with the labelled frames as the only landmarks
//            (exact kernel ridge on the labels), gamma = g0 x `gamma_factors`, g0 = "scale" of
//            the scaled frames, alpha in `alphas`.
//   sparse   (retarget/sparse.h) per output, the elastic net path on the source as it is and
//            range-scaled, the penalty by exact leave-one-out refits over the labels (see
//            AutoOptions); an ordinary linear Model, most weights exactly 0.
// Every output takes the candidate of least mean squared LOO residual (ties to the earlier
// candidate, in the order above, grids ascending) that passes the rules of AutoOptions. Outputs
// that share a candidate share one part of the model. A linear part on scaled channels is stored
// with the scale folded into its weights (an ordinary linear Model); an rbf part keeps
// Model::input_scale.
//   prior    (options.prior, output_names given) for an output whose canonical name
//            (retarget/channel_names.h) is a source channel's, x_c: the prior f = x_c itself,
//            and raw ridge on the residual y - x_c, alpha in `alphas` (a linear Model: the
//            ridge's weights plus 1 at (c, output)): ridge that shrinks toward x_c, not 0.
//            With a hand-made map (prior_weights, e.g. `--prior map.txt`), an output the map
//            names takes the map's x w_j + b_j as its prior instead (the others keep the
//            name-matched one): the prior itself, and ridge on y - the map.
// Then, with clamp_margin >= 0, each output is clamped to [lo - m s, hi + m s], lo / hi the
// labels' min / max, s = hi - lo, m = clamp_margin: the artist never posed beyond that, and
// rig controls saturate. An output constant over the labels is that constant everywhere.
// With the rig's ranges given (rig_min / rig_max) and clamp_to_rig, each output is clamped to
// its control's range too (intersected with the margin's, or alone when clamp_margin < 0).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retarget/model.h"

namespace retarget {

struct AutoOptions {
  bool raw = true;
  bool scaled = true;
  bool rbf = true;
  std::vector<double> alphas = {1e-4, 1e-3, 1e-2, 1e-1, 1, 10};
  std::vector<double> betas = {0, 0.1, 1};  // scaled candidates; {0} = no graph is built
  std::vector<double> gamma_factors = {0.25, 1, 4};
  int neighbors = 10;
  // < 0 (the default): no clamp to the labels' range (the benchmark: it hurt at every l).
  double clamp_margin = -1;
  // An output leaves the baseline (the first candidate: raw rls-none-linear at the contract's
  // alpha = 1e-3) only for a candidate whose LOO error is below (1 - switch_margin) x the
  // baseline's: with 6-15 labels the LOO minimum over many candidates is itself noisy.
  double switch_margin = 0.5;
  // false: one candidate for every output (least LOO summed over the outputs).
  bool per_output = true;
  // Sparse candidates (retarget/sparse.h), tried at every label count: per output, the elastic
  // net path (sparse_penalties penalties from where every weight is 0 down to sparse_min_ratio of
  // that) at each l1 ratio of sparse_l1_ratios (1 = the lasso), on the source as it is
  // (sparse_raw) and range-scaled (sparse_scaled); the penalty per output by exact leave-one-out
  // over the labels with the sparse_se standard-error rule (0, the default: the least LOO error).
  // Then it must beat the baseline by sparse_switch_margin and sparse_switch_se.
  bool sparse_raw = true;
  bool sparse_scaled = true;
  std::vector<double> sparse_l1_ratios = {1.0, 0.5};
  int sparse_penalties = 20;
  double sparse_min_ratio = 1e-2;
  double sparse_se = 0.0;
  // The sparse path centred at the name-matched prior (the fit of y - x_c, then + x_c): outputs
  // with a prior only.
  bool sparse_prior = false;
  // Non-negative sparse weights for an output that only opens (its rig range, else its labels,
  // >= 0). On by default: lower error on the benchmark's tuning half at every l (l = 8: 0.0414
  // against 0.0416 on the generated rigs, 0.0569 against 0.0612 on the clean-truth cases).
  bool sparse_nonnegative = true;
  // Sparse group penalties by face region (sequence/channel_names.h face_region of the input
  // names; a channel of no region is a group of its own): per l1 ratio r here (0 = the group
  // lasso), the sparse group lasso path (retarget/sparse.h) on the source as it is and range-
  // scaled (as sparse_raw / sparse_scaled say), chosen and ruled as the other sparse candidates.
  // Empty (the default) or no input names: none.
  std::vector<double> sparse_group_l1_ratios;
  // The rules for leaving the baseline, for the sparse candidates (the others use switch_margin
  // and switch_se). The defaults (least-LOO penalty, 3 standard errors to leave ridge): on the
  // benchmark's tuning half the variant of least mean RMSE at l = 8 among those no worse than
  // ridge on the same frames by more than 5% in any case at any l (docs/benchmarks.md).
  double sparse_switch_margin = 0.5;
  double sparse_switch_se = 3.0;
  // A sparse candidate must pass those rules against the baseline itself even when the output has
  // already left it (for the prior, say), besides having the least LOO error so far.
  bool sparse_against_baseline = false;
  // >= 0: a sparse candidate is taken for an output only if its prediction on the valid frames
  // (clamped to the rig's range when that clamp applies) stays within this many times the
  // baseline's LOO RMSE of the baseline's prediction (RMS of the difference): where the two
  // disagree far more than the labels can tell them apart, one of them extrapolates, and ridge is
  // the safer. < 0: off.
  double sparse_max_disagreement = -1;
  // Stop rule and cap of the coordinate descent (retarget/sparse.h).
  double sparse_tol = 1e-6;
  int sparse_max_sweeps = 200;
  // The name-matched prior candidates (see above); output_names: one per output (the
  // examples' channels; empty = no output has a prior), matched against input_names.
  bool prior = true;
  std::vector<std::string> output_names;
  // A hand-made prior (retarget/linear_map.h bind_linear_map): weights D x n and offsets 1 x n,
  // for the outputs whose prior_outputs flag is set (empty: none). Used whatever `prior` says.
  Eigen::MatrixXd prior_weights;
  Eigen::RowVectorXd prior_offset;
  std::vector<uint8_t> prior_outputs;
  std::string prior_label = "the map";  // how the choices name it ("the map map.txt")
  // The rig, when known (retarget --rig, a job's character): each output's control range, one
  // value per output each (empty = unknown), and whether apply() clamps to it.
  std::vector<double> rig_min, rig_max;
  bool clamp_to_rig = true;
  // One-standard-error rule: an output leaves the baseline only when the mean of the paired
  // differences of squared LOO residuals (baseline's - candidate's) exceeds switch_se of their
  // standard errors (0 = off), on top of switch_margin.
  double switch_se = 1.0;
  // With fewer labels than this, only the baseline and the prior candidates are tried (the
  // clamps still apply); 0 = always the whole set. The default, 13: below it the search lost to
  // the baseline on the benchmark's tuning half.
  int min_labels_for_search = 13;
};

// What auto chose for one output.
struct AutoChoice {
  std::string candidate;  // e.g. "scaled rls-lle-linear alpha=0.01 beta=0.1"
  double loo_mse = 0.0;
};

// Same arguments and errors as fit() (retarget/model.h). The Model returned has parts
// (Model::is_auto()); choices (if given) receives one entry per output.
Model fit_auto(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
               const Eigen::MatrixXd& Y_L, const std::vector<uint8_t>& valid = {},
               const AutoOptions& options = {}, std::vector<AutoChoice>* choices = nullptr,
               const std::vector<std::string>& input_names = {});

}  // namespace retarget
