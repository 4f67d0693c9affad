#include "retarget/graph.h"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "retarget/parallel.h"

namespace retarget {

SparseMatrix heat_weights(const Neighbours& nb, double* t_out) {
  const long N = nb.index.rows();
  const int k = nb.k();
  double sum = 0.0;
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) sum += std::sqrt(nb.distance2(i, c));
  }
  double t = (N * k > 0) ? sum / static_cast<double>(N * k) : 0.0;
  if (!(t > 0.0)) t = 1.0;
  if (t_out) *t_out = t;
  const double denom = 2.0 * t * t;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(2 * N * k));
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) {
      const int j = nb.index(i, c);
      const double w = std::exp(-nb.distance2(i, c) / denom);
      triplets.emplace_back(static_cast<int>(i), j, w);
      triplets.emplace_back(j, static_cast<int>(i), w);
    }
  }
  SparseMatrix W(N, N);
  // A pair found from both ends carries the same weight twice: keep one (that is max(W, W^T)).
  W.setFromTriplets(triplets.begin(), triplets.end(),
                    [](double a, double b) { return std::max(a, b); });
  return W;
}

SparseMatrix graph_laplacian(const Neighbours& nb) {
  const SparseMatrix W = heat_weights(nb);
  const long N = W.rows();
  const Eigen::VectorXd degree = W * Eigen::VectorXd::Ones(N);
  // Built from triplets: inserting diagonal entries into a compressed matrix one by one would
  // cost O(nnz) each.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(W.nonZeros() + N));
  for (long c = 0; c < W.outerSize(); ++c) {
    for (SparseMatrix::InnerIterator it(W, c); it; ++it) {
      triplets.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), -it.value());
    }
  }
  for (long i = 0; i < N; ++i) triplets.emplace_back(static_cast<int>(i), static_cast<int>(i), degree(i));
  SparseMatrix L(N, N);
  L.setFromTriplets(triplets.begin(), triplets.end());
  return L;
}

SparseRowMatrix lle_weights(const Eigen::MatrixXd& X, const Neighbours& nb, double reg) {
  const long N = X.rows();
  const int k = nb.k();
  Eigen::MatrixXd weights(k, N);
  parallel_for_chunks(N, 512, [&](long i0, long i1) {
    Eigen::MatrixXd C(k, X.cols());
    for (long i = i0; i < i1; ++i) {
      for (int c = 0; c < k; ++c) C.row(c) = X.row(nb.index(i, c)) - X.row(i);
      Eigen::MatrixXd G = C * C.transpose();
      const double trace = G.trace();
      Eigen::VectorXd w;
      if (trace > 0.0) {
        G.diagonal().array() += reg * trace;
        w = G.partialPivLu().solve(Eigen::VectorXd::Ones(k));
      } else {
        w = Eigen::VectorXd::Constant(k, 1.0 / k);
      }
      weights.col(i) = w / w.sum();
    }
  });
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(N * k));
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) triplets.emplace_back(static_cast<int>(i), nb.index(i, c), weights(c, i));
  }
  SparseRowMatrix W(N, N);
  W.setFromTriplets(triplets.begin(), triplets.end());
  return W;
}

SparseRowMatrix identity_minus(const SparseRowMatrix& W) {
  SparseRowMatrix I(W.rows(), W.cols());
  I.setIdentity();
  SparseRowMatrix R = I - W;
  R.makeCompressed();
  return R;
}

}  // namespace retarget
