#include "retarget/suggest_strategies.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "retarget/farthest_point.h"
#include "sequence/error.h"

namespace retarget {
namespace {

bool usable(const std::vector<uint8_t>& valid, long r) {
  return valid.empty() || valid[static_cast<size_t>(r)] != 0;
}

// Index of the largest score among eligible rows, ties to the lower row; -1 when none.
long argmax(const Eigen::VectorXd& score, const std::vector<uint8_t>& eligible) {
  long best = -1;
  for (long i = 0; i < score.size(); ++i) {
    if (!eligible[static_cast<size_t>(i)]) continue;
    if (best < 0 || score(i) > score(best)) best = i;
  }
  return best;
}

std::vector<int> medoids(const Eigen::MatrixXd& X, int k, const std::vector<uint8_t>& eligible,
                         const std::vector<uint8_t>& valid, const std::vector<int>& existing) {
  const long N = X.rows();
  std::vector<long> rows;  // valid rows
  for (long i = 0; i < N; ++i) {
    if (usable(valid, i)) rows.push_back(i);
  }
  constexpr long kMax = 2000;
  const long stride = (static_cast<long>(rows.size()) + kMax - 1) / kMax;
  std::vector<long> ref;  // the frames summed over, and the candidates (eligible among them)
  for (size_t i = 0; i < rows.size(); i += static_cast<size_t>(stride)) ref.push_back(rows[i]);
  const long R = static_cast<long>(ref.size());
  Eigen::MatrixXd Z(R, X.cols());
  for (long i = 0; i < R; ++i) Z.row(i) = X.row(ref[static_cast<size_t>(i)]);
  const Eigen::VectorXd sq = Z.rowwise().squaredNorm();
  Eigen::MatrixXd Dm = Z * Z.transpose();  // R x R distances
  for (long j = 0; j < R; ++j) {
    for (long i = 0; i < R; ++i) Dm(i, j) = std::sqrt(std::max(0.0, sq(i) + sq(j) - 2 * Dm(i, j)));
  }
  // Current distance of each reference frame to its nearest chosen frame.
  Eigen::VectorXd cur = Eigen::VectorXd::Constant(R, Dm.maxCoeff());
  for (int e : existing) {
    for (long i = 0; i < R; ++i) {
      cur(i) = std::min(cur(i), (Z.row(i) - X.row(e)).norm());
    }
  }
  std::vector<uint8_t> cand(static_cast<size_t>(R));
  for (long i = 0; i < R; ++i)
    cand[static_cast<size_t>(i)] = eligible[static_cast<size_t>(ref[static_cast<size_t>(i)])];
  std::vector<int> out;
  Eigen::VectorXd gain(R);
  while (static_cast<int>(out.size()) < k) {
    for (long c = 0; c < R; ++c) gain(c) = (cur - Dm.col(c)).cwiseMax(0.0).sum();
    long best = argmax(gain, cand);
    if (best < 0) break;
    cand[static_cast<size_t>(best)] = 0;
    out.push_back(static_cast<int>(ref[static_cast<size_t>(best)]));
    cur = cur.cwiseMin(Dm.col(best));
  }
  // Fewer candidates than k on the stride (tiny takes never get here): farthest-point fills in.
  if (static_cast<int>(out.size()) < k) {
    std::vector<int> sel = existing;
    sel.insert(sel.end(), out.begin(), out.end());
    std::vector<uint8_t> ok(eligible);
    for (int e : existing) ok[static_cast<size_t>(e)] = 1;
    const std::vector<int> more =
        farthest_point_sampling(X, sel, static_cast<int>(existing.size()) + k, ok);
    out.assign(more.begin() + static_cast<std::ptrdiff_t>(existing.size()), more.end());
  }
  return out;
}

std::vector<int> ted(const Eigen::MatrixXd& X, int k, std::vector<uint8_t> eligible,
                     const std::vector<uint8_t>& valid, const std::vector<int>& existing,
                     double mu_rel) {
  const long N = X.rows();
  const long D = X.cols();
  const Eigen::RowVectorXd s = range_scale(X, valid);
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(D);
  long n = 0;
  for (long i = 0; i < N; ++i) {
    if (usable(valid, i)) {
      mean += X.row(i);
      ++n;
    }
  }
  mean /= static_cast<double>(std::max<long>(1, n));
  Eigen::MatrixXd Z = (X.rowwise() - mean).array().rowwise() * s.array();
  for (long i = 0; i < N; ++i) {
    if (!usable(valid, i)) Z.row(i).setZero();
  }
  const Eigen::MatrixXd C = Z.transpose() * Z;  // invalid rows are 0: only valid frames count
  const double mu = std::max(1e-12, mu_rel * C.trace() / static_cast<double>(std::max<long>(1, n)));
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(D, D);
  auto deflate = [&](long r) {
    const Eigen::VectorXd u = A * Z.row(r).transpose();
    const double d = Z.row(r).dot(u) + mu;
    A -= u * u.transpose() / d;
    A = 0.5 * (A + A.transpose()).eval();
  };
  for (int e : existing) deflate(e);
  std::vector<int> out;
  Eigen::VectorXd score(N);
  while (static_cast<int>(out.size()) < k) {
    const Eigen::MatrixXd B = A * C * A;
    const Eigen::MatrixXd ZA = Z * A, ZB = Z * B;
    for (long i = 0; i < N; ++i) {
      score(i) = ZB.row(i).dot(Z.row(i)) / (ZA.row(i).dot(Z.row(i)) + mu);
    }
    const long best = argmax(score, eligible);
    if (best < 0) break;
    eligible[static_cast<size_t>(best)] = 0;
    out.push_back(static_cast<int>(best));
    deflate(best);
  }
  return out;
}

std::vector<int> coverage(const Eigen::MatrixXd& X, int k, std::vector<uint8_t> eligible,
                          const std::vector<uint8_t>& valid, const std::vector<int>& existing) {
  const long N = X.rows();
  const long D = X.cols();
  const Eigen::RowVectorXd s = range_scale(X, valid);
  Eigen::MatrixXd Z = X.array().rowwise() * s.array();
  // Per-channel distance to the nearest chosen value, initially to the channel's median.
  Eigen::MatrixXd near(N, D);
  if (existing.empty()) {
    for (long c = 0; c < D; ++c) {
      std::vector<double> v;
      for (long i = 0; i < N; ++i) {
        if (usable(valid, i)) v.push_back(Z(i, c));
      }
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      const double med = v.empty() ? 0.0 : v[v.size() / 2];
      near.col(c) = (Z.col(c).array() - med).abs().matrix();
    }
  } else {
    near.setConstant(std::numeric_limits<double>::infinity());
    for (int e : existing) near = near.cwiseMin((Z.rowwise() - Z.row(e)).cwiseAbs());
  }
  std::vector<int> out;
  while (static_cast<int>(out.size()) < k) {
    const Eigen::VectorXd score = near.rowwise().sum();
    const long best = argmax(score, eligible);
    if (best < 0) break;
    eligible[static_cast<size_t>(best)] = 0;
    // The medians only choose the first frame; from then on, distances to chosen frames only.
    if (out.empty() && existing.empty()) {
      near = (Z.rowwise() - Z.row(best)).cwiseAbs();
    } else {
      near = near.cwiseMin((Z.rowwise() - Z.row(best)).cwiseAbs());
    }
    out.push_back(static_cast<int>(best));
  }
  return out;
}

}  // namespace

std::string strategy_name(SuggestStrategy s) {
  switch (s) {
    case SuggestStrategy::kFarthest:
      return "farthest";
    case SuggestStrategy::kMedoids:
      return "medoids";
    case SuggestStrategy::kTed:
      return "ted";
    case SuggestStrategy::kCoverage:
      return "coverage";
  }
  return "?";
}

std::vector<std::string> strategy_names() { return {"farthest", "medoids", "ted", "coverage"}; }

SuggestStrategy parse_strategy(const std::string& name) {
  for (SuggestStrategy s : {SuggestStrategy::kFarthest, SuggestStrategy::kMedoids,
                            SuggestStrategy::kTed, SuggestStrategy::kCoverage}) {
    if (strategy_name(s) == name) return s;
  }
  throw InputError("--strategy", 0, 0,
                   "found '" + name + "', expected farthest, medoids, ted or coverage");
}

Eigen::RowVectorXd range_scale(const Eigen::MatrixXd& X, const std::vector<uint8_t>& valid) {
  const long D = X.cols();
  Eigen::RowVectorXd lo = Eigen::RowVectorXd::Constant(D, std::numeric_limits<double>::infinity());
  Eigen::RowVectorXd hi = -lo;
  for (long i = 0; i < X.rows(); ++i) {
    if (!usable(valid, i)) continue;
    lo = lo.cwiseMin(X.row(i));
    hi = hi.cwiseMax(X.row(i));
  }
  Eigen::RowVectorXd s(D);
  for (long c = 0; c < D; ++c) {
    const double r = hi(c) - lo(c);
    s(c) = (std::isfinite(r) && r > 0) ? 1.0 / r : 0.0;
  }
  return s;
}

std::vector<int> suggest_with_strategy(const Eigen::MatrixXd& X, int k,
                                       const std::vector<uint8_t>& valid,
                                       const std::vector<int>& existing,
                                       const SuggestOptions& options) {
  const long N = X.rows();
  std::vector<uint8_t> eligible(static_cast<size_t>(N));
  for (long i = 0; i < N; ++i) eligible[static_cast<size_t>(i)] = usable(valid, i) ? 1 : 0;
  for (int e : existing) eligible[static_cast<size_t>(e)] = 0;
  switch (options.strategy) {
    case SuggestStrategy::kMedoids:
      return medoids(X, k, eligible, valid, existing);
    case SuggestStrategy::kTed:
      return ted(X, k, eligible, valid, existing, options.ted_mu);
    case SuggestStrategy::kCoverage:
      return coverage(X, k, eligible, valid, existing);
    case SuggestStrategy::kFarthest:
      break;
  }
  const std::vector<int> all =
      farthest_point_sampling(X, existing, static_cast<int>(existing.size()) + k, valid);
  return std::vector<int>(all.begin() + static_cast<std::ptrdiff_t>(existing.size()), all.end());
}

}  // namespace retarget
