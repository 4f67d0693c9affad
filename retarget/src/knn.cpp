// How the exact neighbours of retarget/knn.h are found quickly.
//
// A k-d tree built on the (up to 16) principal axes of X (median splits on the widest axis; a
// box's distance there is a lower bound on the true distance, and a box is skipped only when it
// exceeds the current k-th distance by a margin of 1e-9 x the data's squared extent, far above any
// rounding) and partial-distance early exit; the distances themselves are always the exact sums
// on X. Each query first offers the k frames on either side of it in time (a take is a time
// series, so these are usually close and give a tight bound at once); every row is offered
// exactly once, so the order changes nothing but the work. Queries run on worker threads and are
// independent of each other.
#include "retarget/knn.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "base/parallel.h"

namespace retarget {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The k best (distance2, index) seen so far, as a max-heap on (distance2, index).
class Best {
 public:
  explicit Best(int k) : k_(k) { heap_.reserve(k + 1); }
  bool full() const { return static_cast<int>(heap_.size()) == k_; }
  // Squared distance a candidate must not exceed to be considered.
  double bound() const { return full() ? heap_.front().first : kInf; }
  void offer(double d2, int index) {
    const std::pair<double, int> c{d2, index};
    if (!full()) {
      heap_.push_back(c);
      std::push_heap(heap_.begin(), heap_.end());
    } else if (c < heap_.front()) {
      std::pop_heap(heap_.begin(), heap_.end());
      heap_.back() = c;
      std::push_heap(heap_.begin(), heap_.end());
    }
  }
  std::vector<std::pair<double, int>> sorted() {
    std::sort_heap(heap_.begin(), heap_.end());
    return heap_;
  }
  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  int k_;
  std::vector<std::pair<double, int>> heap_;
};

// Sum of squared differences in coordinate order, stopping once it exceeds `limit` (partial sums
// never decrease, so a stopped sum is > limit and cannot win or tie).
inline double distance2(const double* a, const double* b, int D, double limit) {
  double s = 0.0;
  for (int d = 0; d < D; ++d) {
    const double t = a[d] - b[d];
    s += t * t;
    if (s > limit) return s;
  }
  return s;
}

struct Node {
  int begin, end;             // range in the permutation
  int left = -1, right = -1;  // children, -1 for a leaf
};

// The tree is built on principal-component coordinates P (N x p, p <= D; an orthonormal
// projection, so box distances there are lower bounds on the true distances) and measures exact
// distances on the original rows X (N x D). Floating-point error in the projection is covered by
// `margin` (far larger than any rounding, far smaller than any distance that matters): a box is
// skipped only when its bound exceeds the current k-th distance by more than the margin.
class KdTree {
 public:
  KdTree(const RowMajor& P, const RowMajor& X, int leaf_size, double margin)
      : P_(P),
        X_(X),
        D_(static_cast<int>(P.cols())),
        DX_(static_cast<int>(X.cols())),
        margin_(margin) {
    perm_.resize(P.rows());
    std::iota(perm_.begin(), perm_.end(), 0);
    nodes_.reserve(4 * P.rows() / leaf_size + 4);
    if (P.rows() > 0) build(0, static_cast<int>(P.rows()), leaf_size);
  }

  // The k nearest of row q among the rows outside [skip_lo, skip_hi] (which must contain q; the
  // caller has offered the others in that range already).
  void query(int q, int skip_lo, int skip_hi, Best& best) const {
    if (!nodes_.empty()) {
      search(0, Query{P_.row(q).data(), X_.row(q).data(), skip_lo, skip_hi}, best);
    }
  }

 private:
  int build(int begin, int end, int leaf_size) {
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{begin, end});
    lo_.resize(static_cast<size_t>(nodes_.size()) * D_);
    hi_.resize(static_cast<size_t>(nodes_.size()) * D_);
    double* lo = &lo_[static_cast<size_t>(id) * D_];
    double* hi = &hi_[static_cast<size_t>(id) * D_];
    std::fill(lo, lo + D_, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + D_, -std::numeric_limits<double>::infinity());
    for (int i = begin; i < end; ++i) {
      const double* p = P_.row(perm_[i]).data();
      for (int d = 0; d < D_; ++d) {
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
    }
    int dim = 0;
    double spread = -1.0;
    for (int d = 0; d < D_; ++d) {
      if (hi[d] - lo[d] > spread) {
        spread = hi[d] - lo[d];
        dim = d;
      }
    }
    if (end - begin <= leaf_size || !(spread > 0.0)) return id;
    const int mid = begin + (end - begin) / 2;
    std::nth_element(perm_.begin() + begin, perm_.begin() + mid, perm_.begin() + end,
                     [&](int a, int b) {
                       const double va = P_(a, dim), vb = P_(b, dim);
                       return va < vb || (va == vb && a < b);
                     });
    const int left = build(begin, mid, leaf_size);
    const int right = build(mid, end, leaf_size);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  // Lower bound on the squared distance from q to any point in the node's box, summed in
  // coordinate order like distance2 so that it never exceeds a true distance in floating point.
  double box_bound(int id, const double* q, double limit) const {
    const double* lo = &lo_[static_cast<size_t>(id) * D_];
    const double* hi = &hi_[static_cast<size_t>(id) * D_];
    double s = 0.0;
    for (int d = 0; d < D_; ++d) {
      double t = 0.0;
      if (q[d] < lo[d]) {
        t = lo[d] - q[d];
      } else if (q[d] > hi[d]) {
        t = q[d] - hi[d];
      }
      s += t * t;
      if (s > limit) return s;
    }
    return s;
  }

  struct Query {
    const double* y;  // projected coordinates
    const double* x;  // the row itself
    int skip_lo, skip_hi;
  };

  void search(int id, const Query& q, Best& best) const {
    const Node& node = nodes_[id];
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        const int j = perm_[i];
        if (j >= q.skip_lo && j <= q.skip_hi) continue;
        const double limit = best.bound();
        const double d2 = distance2(q.x, X_.row(j).data(), DX_, limit);
        if (d2 <= limit) best.offer(d2, j);
      }
      return;
    }
    const double bl = box_bound(node.left, q.y, best.bound() + margin_);
    const double br = box_bound(node.right, q.y, best.bound() + margin_);
    const int first = bl <= br ? node.left : node.right;
    const int second = bl <= br ? node.right : node.left;
    // Visit unless the box is certainly farther than the k-th distance (a tie may still win on
    // index).
    if (std::min(bl, br) - margin_ <= best.bound()) search(first, q, best);
    if (std::max(bl, br) - margin_ <= best.bound()) search(second, q, best);
  }

  const RowMajor& P_;
  const RowMajor& X_;
  int D_, DX_;
  double margin_;
  std::vector<int> perm_;
  std::vector<Node> nodes_;
  std::vector<double> lo_, hi_;
};

Neighbours allocate(long N, int k) {
  Neighbours nb;
  nb.index.resize(N, k);
  nb.distance2.resize(N, k);
  return nb;
}

void store(Neighbours& nb, long i, Best& best) {
  const auto s = best.sorted();
  for (size_t c = 0; c < s.size(); ++c) {
    nb.distance2(i, c) = s[c].first;
    nb.index(i, c) = s[c].second;
  }
}

}  // namespace

Neighbours nearest_neighbours(const Eigen::MatrixXd& X, int k) {
  const long N = X.rows();
  k = static_cast<int>(std::max<long>(0, std::min<long>(k, N - 1)));
  Neighbours nb = allocate(N, k);
  if (k == 0) return nb;
  const RowMajor XR = X;
  // Principal axes of X: the tree splits where the performance varies.
  // (The axes only shape the tree: any orthonormal V gives exact answers, so the covariance is
  // taken as X^T X - N mean^T mean without a centred copy of X.)
  const Eigen::RowVectorXd mean = X.colwise().mean();
  const Eigen::MatrixXd cov = X.transpose() * X - static_cast<double>(N) * mean.transpose() * mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  const long p = std::min<long>(X.cols(), 16);
  const Eigen::MatrixXd V = eig.eigenvectors().rightCols(p).rowwise().reverse();
  RowMajor P = X * V;
  P.rowwise() -= mean * V;
  // Every squared distance is at most the sum of squared coordinate ranges.
  const double extent = (X.colwise().maxCoeff() - X.colwise().minCoeff()).squaredNorm();
  const double margin = 1e-9 * extent + 1e-300;
  const KdTree tree(P, XR, 16, margin);
  // A take is a time series: the frames next to i are usually among its nearest. Offering them
  // first gives the search a tight bound from the start, so far more of the tree is pruned. The
  // answer does not change: every row is offered exactly once, and the k best of a set do not
  // depend on the order it is offered in.
  const int window = k;
  rigmap::parallel_for_chunks(N, 256, [&](long i0, long i1) {
    for (long i = i0; i < i1; ++i) {
      Best best(k);
      const int lo = static_cast<int>(std::max<long>(0, i - window));
      const int hi = static_cast<int>(std::min<long>(N - 1, i + window));
      const double* x = XR.row(i).data();
      for (int j = lo; j <= hi; ++j) {
        if (j == i) continue;
        const double limit = best.bound();
        const double d2 = distance2(x, XR.row(j).data(), static_cast<int>(XR.cols()), limit);
        if (d2 <= limit) best.offer(d2, j);
      }
      tree.query(static_cast<int>(i), lo, hi, best);
      store(nb, i, best);
    }
  });
  return nb;
}

Neighbours nearest_neighbours_brute_force(const Eigen::MatrixXd& X, int k) {
  const long N = X.rows();
  k = static_cast<int>(std::max<long>(0, std::min<long>(k, N - 1)));
  Neighbours nb = allocate(N, k);
  if (k == 0) return nb;
  const RowMajor P = X;
  const int D = static_cast<int>(X.cols());
  for (long i = 0; i < N; ++i) {
    Best best(k);
    for (long j = 0; j < N; ++j) {
      if (j == i) continue;
      best.offer(distance2(P.row(i).data(), P.row(j).data(), D, Best::kInf), static_cast<int>(j));
    }
    store(nb, i, best);
  }
  return nb;
}

}  // namespace retarget
