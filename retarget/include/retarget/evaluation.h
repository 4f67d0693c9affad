#pragma once
// The parameter protocol of `rigmap eval`, on matrices: how well does each method recover a
// ground-truth track from l labelled frames?
//
//   X (N x D): the source (e.g. ARKit coefficients), T (N x n): the true rig parameters of every
//   frame. For each label count l, selection, seed and method: the labels are T at l frames
//   chosen by the selection; the method is fitted on them (retarget::fit, or select_loo for a
//   `-loo` variant) and applied to X; the prediction F (N x n) is scored against T:
//     rmse, max_error  on the unlabelled valid frames (retarget::compare_rows);
//     roughness        of F over all valid consecutive frames (retarget::roughness);
//     crosstalk        see crosstalk() below;
//     fit_seconds      wall time of the fit (the only column that is not deterministic).
//
// Selections:
//   "suggested"  retarget::suggest_frames(X, l) with setup.suggest: `rigmap suggest`'s default
//                strategy (medoids) unless another is set; it does not depend on the seed, so
//                it runs once per label count with seed 0. Prefixes are nested (the l = 6
//                labels contain the l = 4 ones).
//   "random"     a uniformly random permutation of the valid rows by Fisher-Yates driven by
//                SplitMix64(seed) (random_label_rows); the first l rows. Also nested per seed.
// Methods: "<solver>-<regularizer>-<kernel>" (retarget/method.h), the same with "-loo"
// (hyperparameters by retarget::select_loo), "auto" (retarget::fit_auto with setup.auto_options
// and setup.input_names: what `rigmap retarget` runs by default), and "label-mean" (every frame
// gets the mean of the labels: the floor any method must beat).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "retarget/auto_method.h"
#include "retarget/method.h"
#include "retarget/suggest_strategies.h"

namespace retarget {

// SplitMix64 (Steele, Lea, Flood 2014): the explicit generator of every random choice here, so
// results do not depend on the standard library's distributions.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next();
  // Uniform in [0, n) by rejection (no modulo bias). n >= 1.
  uint64_t below(uint64_t n);

 private:
  uint64_t state_;
};

// The valid rows of an N-row track (valid empty = all) in a random order (Fisher-Yates with
// SplitMix64(seed)); the first l are the "random" selection of l labels.
std::vector<int> random_label_rows(int N, const std::vector<uint8_t>& valid, uint64_t seed);

// Cross-talk: does the mapping drag the brows when only the mouth moves (the report's figure 6)?
// A frame pair (t, t + lag), both valid (and, when frame numbers are given, exactly lag frames
// apart), qualifies when the source's mouth moves and its brows do not:
//   max over mouth_columns c of |X(t+lag, c) - X(t, c)| >= mouth_min   and
//   max over brow_columns c  of |X(t+lag, c) - X(t, c)| <= brow_max.
// crosstalk(F) = mean over qualifying pairs of the mean over brow_outputs j of
//   |F(t+lag, j) - F(t, j)|   (F's units: how far the brow parameters move, per pair).
// A mapping whose brow outputs depend only on the brow inputs scores exactly 0.
struct CrosstalkOptions {
  std::vector<int> mouth_columns;  // columns of X: the source's mouth (and jaw) channels
  std::vector<int> brow_columns;   // columns of X: the source's brow channels
  std::vector<int> brow_outputs;   // columns of F / T: the character's brow parameters
  int lag = 5;                     // frames between the two frames of a pair (>= 1)
  double mouth_min = 0.1;          // source units (ARKit coefficients: 0..1)
  double brow_max = 0.05;
};

// The qualifying pairs (t, t + lag) as row indices. frames: N frame numbers (empty = rows are
// consecutive frames); valid: N flags (empty = all valid).
std::vector<std::pair<int, int>> crosstalk_pairs(const Eigen::MatrixXd& X,
                                                 const CrosstalkOptions& options,
                                                 const std::vector<uint8_t>& valid = {},
                                                 const std::vector<int64_t>& frames = {});
// F: N x n. Returns 0 when there are no pairs or no brow outputs.
double crosstalk(const Eigen::MatrixXd& F, const std::vector<std::pair<int, int>>& pairs,
                 const std::vector<int>& brow_outputs);

struct EvaluationSetup {
  std::vector<int> label_counts = {4, 6, 8, 10, 12, 15, 20, 30};
  std::vector<std::string> selections = {"suggested", "random"};
  int seeds = 10;  // random selection: seeds first_seed .. first_seed + seeds - 1
  uint64_t first_seed = 1;
  std::vector<std::string> methods;  // empty = all 18, their -loo variants and label-mean
  MethodOptions base;                // every hyperparameter other than solver, regularizer, kernel
  SuggestOptions suggest;            // the "suggested" selection's strategy
  AutoOptions auto_options;          // method "auto" (output_names: the prior; rig_min/max)
  // Method "mapping": the hand-made map as a model (fit_track.h mapping_model), the same at every
  // label count; empty weights: none (naming the method is refused).
  Model mapping;
  std::vector<std::string> input_names;  // the source's channels (auto's name-matched prior)
  CrosstalkOptions crosstalk;
  std::vector<uint8_t> valid;   // N (empty = all valid)
  std::vector<int64_t> frames;  // N frame numbers (empty = consecutive)
  // Extra per-run measures (the mesh protocol's vertex errors): called with F (N x n, invalid
  // rows filled) and the unlabelled valid rows; returns one value per extra_columns entry.
  std::vector<std::string> extra_columns;
  std::function<std::vector<double>(const Eigen::MatrixXd& F, const std::vector<int>& unlabelled)>
      extra;
  // Called after each run: runs done, runs in all, and what was run ("rls-lle-rbf random l=8 s=3").
  std::function<void(int done, int total, const std::string& what)> progress;
};

struct EvaluationRow {
  std::string method;
  std::string selection;
  int labels = 0;
  uint64_t seed = 0;
  double rmse = 0.0;
  double max_error = 0.0;
  double roughness = 0.0;
  double crosstalk = 0.0;
  double fit_seconds = 0.0;
  std::vector<double> extra;              // setup.extra_columns values
  std::vector<std::string> auto_choices;  // method "auto": its candidate per output
  bool ok = true;  // false: the fit failed (error says why; the measures are 0)
  std::string error;
};

// All method names that an empty EvaluationSetup::methods means: "auto", the 18, the 18 with
// "-loo", then "label-mean".
std::vector<std::string> default_evaluation_methods();

// Throws InputError (file "--methods", "--labels", "--selection") for an unknown method or
// selection, a label count < 2 or larger than the valid frames, seeds < 1, or a shape mismatch.
void check_evaluation_setup(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                            const EvaluationSetup& setup);

// X: N x D, T: N x n (rows of invalid frames are ignored). Rows in the order label count, then
// selection, then seed, then method. Deterministic given the setup (except fit_seconds).
std::vector<EvaluationRow> evaluate_methods(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                                            const EvaluationSetup& setup);

// One run of evaluate_methods reproduced: the label rows it took (the first `labels` of the
// selection's order; seed ignored for "suggested"), the rows it was scored on (the valid rows
// that are not labels, in order) and the method's prediction F (N x n, invalid rows filled), the
// matrix its row was scored on. Throws InputError as check_evaluation_setup
// does, and for an unknown selection or a label count out of range.
struct EvaluationRun {
  std::vector<int> labelled;
  std::vector<int> unlabelled;
  Eigen::MatrixXd predicted;
};
EvaluationRun evaluation_run(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                             const EvaluationSetup& setup, const std::string& method,
                             const std::string& selection, int labels, uint64_t seed);

// The truth's own roughness and cross-talk (method "truth", labels 0): the reference a perfect
// method would score. Extra columns are not computed (0).
EvaluationRow truth_row(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T,
                        const EvaluationSetup& setup);

// Mean and spread over the seeds of one (method, selection, labels).
struct EvaluationSummary {
  std::string method;
  std::string selection;
  int labels = 0;
  int runs = 0;  // successful runs
  int failed = 0;
  // mean and population standard deviation of rmse, max_error, roughness, crosstalk,
  // fit_seconds, then each extra column.
  std::vector<double> mean;
  std::vector<double> stddev;
};

// Groups rows by (method, selection, labels), in order of first appearance.
std::vector<EvaluationSummary> summarize(const std::vector<EvaluationRow>& rows);

}  // namespace retarget
