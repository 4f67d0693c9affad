#pragma once
// Sparse linear fits: the elastic net (lasso at l1_ratio = 1) with an unpenalized bias, by
// coordinate descent on the centred Gram matrix, over a path of penalties with warm starts, and
// its exact leave-one-out residuals over the rows (one refit of the whole path per left-out row).
//
// For rows X (l x D) and targets y (l), at penalty lambda:
//   minimize over w, b   1/(2l) |y - X w - b|^2 + lambda (r |w|_1 + (1 - r)/2 |w|^2),
// r = l1_ratio in (0, 1]: scikit-learn's ElasticNet(alpha=lambda, l1_ratio=r) (and Lasso at
// r = 1) with fit_intercept. The bias is b = mean(y) - mean(X) w. nonnegative: w >= 0
// (ElasticNet(positive=True)).
//
// Coordinate descent works on G = Xc^T Xc / l and c = Xc^T yc / l (Xc, yc centred), keeping the
// gradient q = c - G w, so a sweep costs O(D) plus O(D) per coefficient that moves; after each
// full sweep it sweeps the active set until it settles (glmnet's strategy). It stops when a full
// sweep moves no coefficient by more than tol x sd(y) / sqrt(G_kk) (the change of a fitted value,
// relative to y's spread), or after max_sweeps sweeps (full or active) in all. Everything is
// sequential: the same input gives the same bits.
//
// Sparse group penalties (options.groups: a group per column, e.g. a face region): the penalty is
//   lambda (r |w|_1 + (1 - r) sum_g sqrt(p_g) |w_g|_2),
// p_g the size of group g, r = l1_ratio in [0, 1] (0: the group lasso; the sparse group lasso of
// Simon, Friedman, Hastie and Tibshirani 2013), a column of group < 0 in a group of its own. Solved
// by block coordinate descent (groupwise majorization: per group a proximal step of size
// 1 / the largest eigenvalue of G_gg, soft-thresholding then group shrinkage; with nonnegative
// the positive part first), with the same warm starts, sweeps over the active groups and stop
// rule.
//
// Leave-one-out: for each row i, the same path on the other l - 1 rows (their own centring and
// Gram, the same penalties), warm-started along the path; the residual is y_i - f_{-i}(x_i).

#include <Eigen/Core>
#include <vector>

namespace retarget {

struct ElasticNetOptions {
  double l1_ratio = 1.0;  // 1: the lasso (with groups: 0 = the group lasso)
  bool nonnegative = false;
  // Per column its group (empty: no groups, the elastic net); see above.
  std::vector<int> groups;
  double tol = 1e-10;
  int max_sweeps = 100000;
};

struct ElasticNetPath {
  std::vector<double> lambdas;  // as given (descending for warm starts to help)
  Eigen::MatrixXd w;            // D x K, column k at lambdas[k]
  Eigen::RowVectorXd b;         // 1 x K
};

// K penalties from lambda_max (the least penalty whose solution is w = 0: max_k |c_k| / r, or the
// largest positive c_k with nonnegative; with groups the least lambda at which every group's
// |S_{lambda r}(c_g)| <= lambda (1 - r) sqrt(p_g), by bisection; times 1 + 1e-12 against rounding)
// down to lambda_max x min_ratio, evenly spaced in log. lambda_max = 1 when y is constant or X has
// no spread (every w is 0 then).
std::vector<double> elastic_net_penalties(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                          const ElasticNetOptions& options, int count = 25,
                                          double min_ratio = 1e-3);

// The leave-one-out folds of the rows of X (l x D, l >= 3) and their Grams, computed once and
// shared by every target (every output of a model).
class ElasticNetProblem {
 public:
  explicit ElasticNetProblem(const Eigen::MatrixXd& X);

  long rows() const { return X_.rows(); }
  long cols() const { return X_.cols(); }
  const Eigen::MatrixXd& X() const { return X_; }

  // The path on all rows.
  ElasticNetPath path(const Eigen::VectorXd& y, const std::vector<double>& lambdas,
                      const ElasticNetOptions& options) const;
  // l x K: y_i - f_{-i}(x_i) at each penalty, f_{-i} fitted without row i.
  Eigen::MatrixXd loo_residuals(const Eigen::VectorXd& y, const std::vector<double>& lambdas,
                                const ElasticNetOptions& options) const;

 private:
  struct Fold {
    Eigen::MatrixXd Xc;       // rows x D, centred
    Eigen::RowVectorXd mean;  // 1 x D
    Eigen::MatrixXd G;        // D x D: Xc^T Xc / rows
    std::vector<int> row_of;  // fold row -> row of X
  };
  Fold make_fold(int left_out) const;  // -1: all rows
  ElasticNetPath fold_path(const Fold& fold, const Eigen::VectorXd& y,
                           const std::vector<double>& lambdas,
                           const ElasticNetOptions& options) const;

  Eigen::MatrixXd X_;
  Fold all_;
  std::vector<Fold> folds_;
};

// The penalty the leave-one-out residuals (l x K, columns in the path's order) choose: the least
// mean squared residual, or with se_rule > 0 the largest penalty whose mean is within se_rule
// standard errors of that least one (the one-standard-error rule at 1; the standard error of the
// mean of the l squared residuals). Returns a column index; ties to the earlier column.
int choose_penalty(const Eigen::MatrixXd& loo, const std::vector<double>& lambdas, double se_rule);

}  // namespace retarget
