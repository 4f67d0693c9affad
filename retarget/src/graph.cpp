#include "retarget/graph.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "base/parallel.h"

namespace retarget {

namespace {

// Compressed rows of a square sparse matrix, built in place (no triplet list, no sort of the
// whole matrix).
struct Rows {
  std::vector<int> outer;  // N + 1
  std::vector<int> inner;
  std::vector<double> value;
};

// The symmetrized kNN graph: row i holds the union of kNN(i) and {j : i in kNN(j)}, columns
// ascending, each with its heat weight (a pair found from both ends has the same squared
// distance bit for bit, hence the same weight: keeping one is max(W, W^T)). With `diagonal`, row
// i also holds column i with value 0 (a slot for the Laplacian's degree).
Rows symmetric_heat_rows(const Neighbours& nb, double denom, bool diagonal) {
  const long N = nb.index.rows();
  const int k = nb.k();
  std::vector<int> count(static_cast<size_t>(N), k + (diagonal ? 1 : 0));
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) ++count[static_cast<size_t>(nb.index(i, c))];
  }
  std::vector<long> start(static_cast<size_t>(N) + 1, 0);
  for (long i = 0; i < N; ++i) start[i + 1] = start[i] + count[static_cast<size_t>(i)];
  std::vector<std::pair<int, double>> entries(static_cast<size_t>(start[N]));
  std::vector<long> fill(start.begin(), start.end() - 1);
  for (long i = 0; i < N; ++i) {
    if (diagonal) entries[static_cast<size_t>(fill[i]++)] = {static_cast<int>(i), 0.0};
    for (int c = 0; c < k; ++c) {
      const int j = nb.index(i, c);
      const double w = std::exp(-nb.distance2(i, c) / denom);
      entries[static_cast<size_t>(fill[i]++)] = {j, w};
      entries[static_cast<size_t>(fill[j]++)] = {static_cast<int>(i), w};
    }
  }
  Rows rows;
  rows.outer.assign(static_cast<size_t>(N) + 1, 0);
  rows.inner.reserve(entries.size());
  rows.value.reserve(entries.size());
  for (long i = 0; i < N; ++i) {
    auto b = entries.begin() + start[i], e = entries.begin() + start[i + 1];
    std::sort(b, e, [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto it = b; it != e; ++it) {
      if (!rows.inner.empty() && static_cast<long>(rows.inner.size()) > rows.outer[i] &&
          rows.inner.back() == it->first) {
        rows.value.back() = std::max(rows.value.back(), it->second);
        continue;
      }
      rows.inner.push_back(it->first);
      rows.value.push_back(it->second);
    }
    rows.outer[i + 1] = static_cast<int>(rows.inner.size());
  }
  return rows;
}

template <typename Sparse>
Sparse to_sparse(long N, const Rows& rows) {
  // For a symmetric matrix the rows are also the columns, so this is right for either storage.
  const Eigen::Map<
      const Eigen::SparseMatrix<double, Sparse::IsRowMajor ? Eigen::RowMajor : Eigen::ColMajor>>
      map(N, N, static_cast<long>(rows.inner.size()), rows.outer.data(), rows.inner.data(),
          rows.value.data());
  return Sparse(map);
}

double heat_width(const Neighbours& nb) {
  const long N = nb.index.rows();
  const int k = nb.k();
  double sum = 0.0;
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) sum += std::sqrt(nb.distance2(i, c));
  }
  double t = (N * k > 0) ? sum / static_cast<double>(N * k) : 0.0;
  if (!(t > 0.0)) t = 1.0;
  return t;
}

Rows laplacian_rows(const Neighbours& nb) {
  const double t = heat_width(nb);
  Rows rows = symmetric_heat_rows(nb, 2.0 * t * t, true);
  const long N = nb.index.rows();
  for (long i = 0; i < N; ++i) {
    // Degree summed over the row in column order (as W * 1 would), then L = D - W.
    double degree = 0.0;
    int diag = -1;
    for (int p = rows.outer[i]; p < rows.outer[i + 1]; ++p) {
      if (rows.inner[p] == i) {
        diag = p;
        continue;
      }
      degree += rows.value[p];
      rows.value[p] = -rows.value[p];
    }
    rows.value[diag] = degree;
  }
  return rows;
}

}  // namespace

SparseMatrix heat_weights(const Neighbours& nb, double* t_out) {
  const double t = heat_width(nb);
  if (t_out) *t_out = t;
  return to_sparse<SparseMatrix>(nb.index.rows(), symmetric_heat_rows(nb, 2.0 * t * t, false));
}

SparseMatrix graph_laplacian(const Neighbours& nb) {
  return to_sparse<SparseMatrix>(nb.index.rows(), laplacian_rows(nb));
}

SparseRowMatrix graph_laplacian_rows(const Neighbours& nb) {
  return to_sparse<SparseRowMatrix>(nb.index.rows(), laplacian_rows(nb));
}

SparseRowMatrix lle_weights(const Eigen::MatrixXd& X, const Neighbours& nb, double reg) {
  const long N = X.rows();
  const int k = nb.k();
  Eigen::MatrixXd weights(k, N);
  rigmap::parallel_for_chunks(N, 512, [&](long i0, long i1) {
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
  // Row i: the k neighbours (distinct indices, none equal to i) in ascending column order.
  Rows rows;
  rows.outer.resize(static_cast<size_t>(N) + 1);
  rows.inner.resize(static_cast<size_t>(N * k));
  rows.value.resize(static_cast<size_t>(N * k));
  std::vector<std::pair<int, double>> row(static_cast<size_t>(k));
  for (long i = 0; i < N; ++i) {
    for (int c = 0; c < k; ++c) row[static_cast<size_t>(c)] = {nb.index(i, c), weights(c, i)};
    std::sort(row.begin(), row.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    rows.outer[i] = static_cast<int>(i * k);
    for (int c = 0; c < k; ++c) {
      rows.inner[static_cast<size_t>(i * k + c)] = row[static_cast<size_t>(c)].first;
      rows.value[static_cast<size_t>(i * k + c)] = row[static_cast<size_t>(c)].second;
    }
  }
  rows.outer[N] = static_cast<int>(N * k);
  const Eigen::Map<const SparseRowMatrix> map(N, N, N * k, rows.outer.data(), rows.inner.data(),
                                              rows.value.data());
  return SparseRowMatrix(map);
}

SparseRowMatrix identity_minus(const SparseRowMatrix& W) {
  // Row by row: -W's entries with 1 added on the diagonal (inserted in column order).
  const long N = W.rows();
  Rows rows;
  rows.outer.assign(static_cast<size_t>(N) + 1, 0);
  rows.inner.reserve(static_cast<size_t>(W.nonZeros() + N));
  rows.value.reserve(static_cast<size_t>(W.nonZeros() + N));
  for (long i = 0; i < N; ++i) {
    bool diagonal_done = false;
    auto put_diagonal = [&](double w) {
      rows.inner.push_back(static_cast<int>(i));
      rows.value.push_back(1.0 - w);
      diagonal_done = true;
    };
    for (SparseRowMatrix::InnerIterator it(W, i); it; ++it) {
      if (!diagonal_done && it.col() >= i) {
        if (it.col() == i) {
          put_diagonal(it.value());
          continue;
        }
        put_diagonal(0.0);
      }
      rows.inner.push_back(static_cast<int>(it.col()));
      rows.value.push_back(-it.value());
    }
    if (!diagonal_done) put_diagonal(0.0);
    rows.outer[i + 1] = static_cast<int>(rows.inner.size());
  }
  const Eigen::Map<const SparseRowMatrix> map(N, N, static_cast<long>(rows.inner.size()),
                                              rows.outer.data(), rows.inner.data(),
                                              rows.value.data());
  return SparseRowMatrix(map);
}

}  // namespace retarget
