#include "retarget/sparse.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "sequence/error.h"

namespace retarget {
namespace {

// Coordinate descent on 1/2 w^T G w - c^T w + l1 |w|_1 + l2/2 |w|^2 from w, with q = c - G w
// kept up to date. Stops when a full sweep changes no fitted value by more than `stop`.
void coordinate_descent(const Eigen::MatrixXd& G, double l1, double l2, bool nonnegative,
                        double stop, int max_sweeps, Eigen::VectorXd& w, Eigen::VectorXd& q) {
  const long D = G.rows();
  auto update = [&](long k) {
    const double gkk = G(k, k);
    const double denom = gkk + l2;
    double next = 0.0;
    if (denom > 0) {
      const double z = q(k) + gkk * w(k);
      if (z > l1) {
        next = (z - l1) / denom;
      } else if (z < -l1 && !nonnegative) {
        next = (z + l1) / denom;
      }
    }
    const double d = next - w(k);
    if (d == 0.0) return 0.0;
    q.noalias() -= G.col(k) * d;
    w(k) = next;
    return std::abs(d) * std::sqrt(gkk);
  };
  // max_sweeps counts every sweep, full or over the active set.
  for (int sweeps = 0; sweeps < max_sweeps;) {
    double moved = 0;
    for (long k = 0; k < D; ++k) moved = std::max(moved, update(k));
    ++sweeps;
    if (moved <= stop) return;
    while (sweeps < max_sweeps) {
      double active_moved = 0;
      for (long k = 0; k < D; ++k) {
        if (w(k) != 0.0) active_moved = std::max(active_moved, update(k));
      }
      ++sweeps;
      if (active_moved <= stop) break;
    }
  }
}

// The columns of each group, groups in the order of their first column; a column of group < 0
// alone.
std::vector<std::vector<long>> group_members(const std::vector<int>& groups) {
  std::vector<std::vector<long>> out;
  std::map<int, size_t> at;
  for (size_t k = 0; k < groups.size(); ++k) {
    const long col = static_cast<long>(k);
    if (groups[k] < 0) {
      out.push_back({col});
      continue;
    }
    auto it = at.find(groups[k]);
    if (it == at.end()) {
      at.emplace(groups[k], out.size());
      out.push_back({col});
    } else {
      out[it->second].push_back(col);
    }
  }
  return out;
}

// Block coordinate descent for the sparse group lasso on
//   1/2 w^T G w - c^T w + l1 |w|_1 + lg sum_g sqrt(p_g) |w_g|_2,
// one proximal step per group of size 1 / L_g (L_g the largest eigenvalue of G_gg), q = c - G w
// kept up to date; the stop rule and the sweep count as coordinate_descent's.
void group_descent(const Eigen::MatrixXd& G, const std::vector<std::vector<long>>& members,
                   const std::vector<double>& L, double l1, double lg, bool nonnegative,
                   double stop, int max_sweeps, Eigen::VectorXd& w, Eigen::VectorXd& q) {
  Eigen::VectorXd next;
  auto update = [&](size_t g) {
    const std::vector<long>& idx = members[g];
    const long p = static_cast<long>(idx.size());
    next.setZero(p);
    if (L[g] > 0) {
      double norm2 = 0;
      for (long a = 0; a < p; ++a) {
        const long k = idx[static_cast<size_t>(a)];
        const double z = w(k) + q(k) / L[g];
        const double t = l1 / L[g];
        double u = 0;
        if (z > t) {
          u = z - t;
        } else if (z < -t && !nonnegative) {
          u = z + t;
        }
        next(a) = u;
        norm2 += u * u;
      }
      const double norm = std::sqrt(norm2);
      const double t = lg * std::sqrt(static_cast<double>(p)) / L[g];
      if (norm <= t) {
        next.setZero();
      } else {
        next *= 1.0 - t / norm;
      }
    }
    double moved = 0;
    for (long a = 0; a < p; ++a) {
      const long k = idx[static_cast<size_t>(a)];
      const double d = next(a) - w(k);
      if (d == 0.0) continue;
      q.noalias() -= G.col(k) * d;
      w(k) = next(a);
      moved = std::max(moved, std::abs(d) * std::sqrt(G(k, k)));
    }
    return moved;
  };
  auto active = [&](size_t g) {
    for (long k : members[g]) {
      if (w(k) != 0.0) return true;
    }
    return false;
  };
  for (int sweeps = 0; sweeps < max_sweeps;) {
    double moved = 0;
    for (size_t g = 0; g < members.size(); ++g) moved = std::max(moved, update(g));
    ++sweeps;
    if (moved <= stop) return;
    while (sweeps < max_sweeps) {
      double active_moved = 0;
      for (size_t g = 0; g < members.size(); ++g) {
        if (active(g)) active_moved = std::max(active_moved, update(g));
      }
      ++sweeps;
      if (active_moved <= stop) break;
    }
  }
}

// The largest eigenvalue of each group's block of G.
std::vector<double> block_lipschitz(const Eigen::MatrixXd& G,
                                    const std::vector<std::vector<long>>& members) {
  std::vector<double> L(members.size(), 0.0);
  for (size_t g = 0; g < members.size(); ++g) {
    const std::vector<long>& idx = members[g];
    const long p = static_cast<long>(idx.size());
    if (p == 1) {
      L[g] = G(idx[0], idx[0]);
      continue;
    }
    Eigen::MatrixXd B(p, p);
    for (long a = 0; a < p; ++a)
      for (long b = 0; b < p; ++b)
        B(a, b) = G(idx[static_cast<size_t>(a)], idx[static_cast<size_t>(b)]);
    L[g] = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B, Eigen::EigenvaluesOnly)
               .eigenvalues()
               .maxCoeff();
  }
  return L;
}

// The least lambda at which group g stays at 0: |S_{lambda r}(c_g)| <= lambda (1 - r) sqrt(p).
double group_lambda_max(const Eigen::VectorXd& c, const std::vector<long>& idx, double r,
                        bool nonnegative) {
  double top = 0, norm2 = 0;
  for (long k : idx) {
    const double v = nonnegative ? std::max(0.0, c(k)) : std::abs(c(k));
    top = std::max(top, v);
    norm2 += v * v;
  }
  const double root_p = std::sqrt(static_cast<double>(idx.size()));
  if (top == 0) return 0;
  if (r >= 1) return top;
  if (r <= 0) return std::sqrt(norm2) / root_p;
  auto excess = [&](double lambda) {
    double s2 = 0;
    for (long k : idx) {
      const double v = nonnegative ? std::max(0.0, c(k)) : std::abs(c(k));
      const double u = std::max(0.0, v - lambda * r);
      s2 += u * u;
    }
    return std::sqrt(s2) - lambda * (1 - r) * root_p;
  };
  double lo = 0, hi = top / r;  // excess(hi) <= 0
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? lo : hi) = mid;
  }
  return hi;
}

void check_options(const ElasticNetOptions& o) {
  const bool grouped = !o.groups.empty();
  if (!(o.l1_ratio > 0 || (grouped && o.l1_ratio == 0)) || !(o.l1_ratio <= 1)) {
    throw InputError(grouped ? "sparse group lasso: l1_ratio must be in [0, 1]"
                             : "elastic net: l1_ratio must be in (0, 1]");
  }
  if (!(o.tol >= 0) || o.max_sweeps < 1) {
    throw InputError("elastic net: tol must be >= 0 and max_sweeps >= 1");
  }
}

double spread(const Eigen::VectorXd& y) {
  if (y.size() == 0) return 0.0;
  const double m = y.mean();
  return std::sqrt((y.array() - m).square().mean());
}

}  // namespace

std::vector<double> elastic_net_penalties(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                          const ElasticNetOptions& options, int count,
                                          double min_ratio) {
  check_options(options);
  if (count < 1 || !(min_ratio > 0 && min_ratio <= 1)) {
    throw InputError("elastic net: count must be >= 1 and min_ratio in (0, 1]");
  }
  const long l = X.rows();
  if (l < 1 || y.size() != l) throw InputError("elastic net: X and y differ in rows");
  const Eigen::RowVectorXd mean = X.colwise().mean();
  const Eigen::VectorXd c =
      (X.rowwise() - mean).transpose() * (y.array() - y.mean()).matrix() / static_cast<double>(l);
  double lambda_max = 0;
  if (options.groups.empty()) {
    double top = 0;
    for (long k = 0; k < c.size(); ++k) {
      top = std::max(top, options.nonnegative ? c(k) : std::abs(c(k)));
    }
    lambda_max = top / options.l1_ratio;
  } else {
    if (static_cast<long>(options.groups.size()) != X.cols()) {
      throw InputError("sparse group lasso: one group per column is needed");
    }
    for (const std::vector<long>& idx : group_members(options.groups)) {
      lambda_max =
          std::max(lambda_max, group_lambda_max(c, idx, options.l1_ratio, options.nonnegative));
    }
  }
  // A hair above the exact value, so that rounding in l1_ratio x lambda cannot let a coefficient
  // in.
  lambda_max *= 1.0 + 1e-12;
  if (!(lambda_max > 0)) lambda_max = 1.0;  // nothing to fit: w = 0 at every penalty
  std::vector<double> out(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double t = count == 1 ? 0.0 : static_cast<double>(k) / (count - 1);
    out[static_cast<size_t>(k)] = lambda_max * std::pow(min_ratio, t);
  }
  return out;
}

ElasticNetProblem::ElasticNetProblem(const Eigen::MatrixXd& X) : X_(X) {
  if (X.rows() < 3) throw InputError("elastic net: at least 3 rows are needed for leave-one-out");
  if (!X.allFinite()) throw InputError("elastic net: X is not finite");
  all_ = make_fold(-1);
  folds_.reserve(static_cast<size_t>(X.rows()));
  for (int i = 0; i < static_cast<int>(X.rows()); ++i) folds_.push_back(make_fold(i));
}

ElasticNetProblem::Fold ElasticNetProblem::make_fold(int left_out) const {
  Fold f;
  const long l = X_.rows();
  for (int i = 0; i < static_cast<int>(l); ++i) {
    if (i != left_out) f.row_of.push_back(i);
  }
  const long rows = static_cast<long>(f.row_of.size());
  Eigen::MatrixXd Xf(rows, X_.cols());
  for (long i = 0; i < rows; ++i) Xf.row(i) = X_.row(f.row_of[static_cast<size_t>(i)]);
  f.mean = Xf.colwise().mean();
  f.Xc = Xf.rowwise() - f.mean;
  f.G = f.Xc.transpose() * f.Xc / static_cast<double>(rows);
  return f;
}

ElasticNetPath ElasticNetProblem::fold_path(const Fold& fold, const Eigen::VectorXd& y,
                                            const std::vector<double>& lambdas,
                                            const ElasticNetOptions& options) const {
  const long rows = static_cast<long>(fold.row_of.size());
  Eigen::VectorXd yf(rows);
  for (long i = 0; i < rows; ++i) yf(i) = y(fold.row_of[static_cast<size_t>(i)]);
  const double ybar = yf.mean();
  const Eigen::VectorXd c =
      fold.Xc.transpose() * (yf.array() - ybar).matrix() / static_cast<double>(rows);
  const double stop = options.tol * spread(yf);
  const long D = X_.cols();
  ElasticNetPath p;
  p.lambdas = lambdas;
  p.w.resize(D, static_cast<long>(lambdas.size()));
  p.b.resize(static_cast<long>(lambdas.size()));
  Eigen::VectorXd w = Eigen::VectorXd::Zero(D), q = c;
  const bool grouped = !options.groups.empty();
  if (grouped && static_cast<long>(options.groups.size()) != D) {
    throw InputError("sparse group lasso: one group per column is needed");
  }
  const std::vector<std::vector<long>> members =
      grouped ? group_members(options.groups) : std::vector<std::vector<long>>{};
  const std::vector<double> L = grouped ? block_lipschitz(fold.G, members) : std::vector<double>{};
  for (size_t k = 0; k < lambdas.size(); ++k) {
    const double lambda = lambdas[k];
    if (grouped) {
      group_descent(fold.G, members, L, lambda * options.l1_ratio,
                    lambda * (1.0 - options.l1_ratio), options.nonnegative, stop,
                    options.max_sweeps, w, q);
    } else {
      coordinate_descent(fold.G, lambda * options.l1_ratio, lambda * (1.0 - options.l1_ratio),
                         options.nonnegative, stop, options.max_sweeps, w, q);
    }
    p.w.col(static_cast<long>(k)) = w;
    p.b(static_cast<long>(k)) = ybar - fold.mean.dot(w);
  }
  return p;
}

ElasticNetPath ElasticNetProblem::path(const Eigen::VectorXd& y, const std::vector<double>& lambdas,
                                       const ElasticNetOptions& options) const {
  check_options(options);
  if (y.size() != X_.rows()) throw InputError("elastic net: X and y differ in rows");
  for (double lambda : lambdas) {
    if (!(lambda >= 0) || !std::isfinite(lambda)) {
      throw InputError("elastic net: penalties must be finite and >= 0");
    }
  }
  return fold_path(all_, y, lambdas, options);
}

Eigen::MatrixXd ElasticNetProblem::loo_residuals(const Eigen::VectorXd& y,
                                                 const std::vector<double>& lambdas,
                                                 const ElasticNetOptions& options) const {
  check_options(options);
  if (y.size() != X_.rows()) throw InputError("elastic net: X and y differ in rows");
  const long l = X_.rows();
  Eigen::MatrixXd r(l, static_cast<long>(lambdas.size()));
  for (long i = 0; i < l; ++i) {
    const ElasticNetPath p = fold_path(folds_[static_cast<size_t>(i)], y, lambdas, options);
    for (long k = 0; k < static_cast<long>(lambdas.size()); ++k) {
      r(i, k) = y(i) - (X_.row(i).dot(p.w.col(k)) + p.b(k));
    }
  }
  return r;
}

int choose_penalty(const Eigen::MatrixXd& loo, const std::vector<double>& lambdas, double se_rule) {
  const long K = loo.cols(), l = loo.rows();
  if (K == 0 || static_cast<long>(lambdas.size()) != K) {
    throw InputError("choose_penalty: no penalties, or residuals for another path");
  }
  const Eigen::RowVectorXd mse = loo.array().square().colwise().mean();
  int best = -1;
  for (long k = 0; k < K; ++k) {
    if (std::isfinite(mse(k)) && (best < 0 || mse(k) < mse(best))) best = static_cast<int>(k);
  }
  if (best < 0) return 0;
  if (se_rule <= 0 || l < 2) return best;
  const Eigen::ArrayXd sq = loo.col(best).array().square();
  const double m = sq.mean();
  const double sd = std::sqrt((sq - m).square().sum() / static_cast<double>(l - 1));
  const double bound = mse(best) + se_rule * sd / std::sqrt(static_cast<double>(l));
  int pick = best;
  for (long k = 0; k < K; ++k) {
    if (std::isfinite(mse(k)) && mse(k) <= bound &&
        lambdas[static_cast<size_t>(k)] > lambdas[static_cast<size_t>(pick)]) {
      pick = static_cast<int>(k);
    }
  }
  return pick;
}

}  // namespace retarget
