#include "retarget/model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "base/parallel.h"
#include "big_matrix.h"
#include "fit_detail.h"
#include "retarget/knn.h"
#include "retarget/rls.h"
#include "retarget/svr.h"
#include "sequence/error.h"

namespace retarget {
namespace detail {
namespace {

// Z^T M Z for the problem's graph matrix M, Z: N x p. Rows are processed in fixed blocks whose
// partial products are summed in block order, so the result does not depend on the threads. The
// per-slot buffers are allocated once, not per block.
Eigen::MatrixXd graph_gram(const Problem& P, const Eigen::Ref<const Eigen::MatrixXd>& Z) {
  const long N = Z.rows();
  const long p = Z.cols();
  constexpr long kBlock = 2048;
  const long blocks = (N + kBlock - 1) / kBlock;
  const long group = std::min<long>(rigmap::worker_threads(), blocks);
  Eigen::MatrixXd total = Eigen::MatrixXd::Zero(p, p);
  std::vector<BigMatrix> partial(static_cast<size_t>(group));
  std::vector<BigMatrix> scratch(static_cast<size_t>(group));
  for (long g0 = 0; g0 < blocks; g0 += group) {
    const long g1 = std::min(blocks, g0 + group);
    rigmap::parallel_for_chunks(g1 - g0, 1, [&](long c0, long c1) {
      for (long c = c0; c < c1; ++c) {
        const long r0 = (g0 + c) * kBlock;
        const long n = std::min(N, r0 + kBlock) - r0;
        BigMatrix& out_buffer = partial[static_cast<size_t>(c)];
        BigMatrix& B_buffer = scratch[static_cast<size_t>(c)];
        out_buffer.resize(p, p);
        B_buffer.resize(n, p);
        auto& out = out_buffer.m();
        auto& B = B_buffer.m();
        out.setZero();
        if (P.regularizer == Regularizer::kLaplacian) {
          B.noalias() = P.laplacian.middleRows(r0, n) * Z;
          out.triangularView<Eigen::Lower>() += Z.middleRows(r0, n).transpose() * B;
        } else {
          B.noalias() = P.i_minus_w.middleRows(r0, n) * Z;
          out.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
        }
      }
    });
    for (long c = 0; c < g1 - g0; ++c) total += partial[static_cast<size_t>(c)].m();
  }
  total.triangularView<Eigen::StrictlyUpper>() = total.transpose();
  return total;
}

// T^T A T for a symmetric A (m x m) and the feature transform T (m x r), by column blocks of the
// result on worker threads (each block computed the same way whatever their number). With the
// triangular Cholesky transform the zero rows of each block of T are skipped and T^T is applied
// as a triangular product: 2 m^3 flops instead of 4 m^3.
Eigen::MatrixXd congruence(const Eigen::MatrixXd& A, const FeatureMap& map) {
  const Eigen::MatrixXd& T = map.transform;
  const long m = T.rows();
  const long r = T.cols();
  Eigen::MatrixXd R(r, r);
  constexpr long kBlock = 64;
  rigmap::parallel_for_chunks(r, kBlock, [&](long c0, long c1) {
    const long n = c1 - c0;
    if (map.triangular) {
      Eigen::MatrixXd Y(m, n);
      Y.noalias() = A.leftCols(c1) * T.block(0, c0, c1, n);
      R.middleCols(c0, n).noalias() = T.transpose().triangularView<Eigen::Lower>() * Y;
    } else {
      const Eigen::MatrixXd Y = A * T.middleCols(c0, n);
      R.middleCols(c0, n).noalias() = T.transpose() * Y;
    }
  });
  for (long j = 0; j < r; ++j) {
    for (long i = j + 1; i < r; ++i) R(i, j) = R(j, i) = 0.5 * (R(i, j) + R(j, i));
  }
  return R;
}

}  // namespace

KernelParams kernel_params(const MethodOptions& o, double scale) {
  KernelParams k;
  k.type = o.kernel;
  k.gamma = o.gamma > 0 ? o.gamma : scale;
  k.coef0 = o.coef0;
  k.degree = o.degree;
  return k;
}

Problem prepare(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
                const Eigen::MatrixXd& Y_L, const MethodOptions& options,
                const std::vector<uint8_t>& valid) {
  check_method_options(options);
  const long N_all = X_all.rows();
  if (!valid.empty() && static_cast<long>(valid.size()) != N_all) {
    throw InputError("valid flags: found " + std::to_string(valid.size()) + ", expected " +
                     std::to_string(N_all));
  }
  if (labelled.size() < 2) {
    throw InputError("examples: found " + std::to_string(labelled.size()) +
                     " labelled frame(s), expected at least 2");
  }
  if (Y_L.rows() != static_cast<long>(labelled.size()) || Y_L.cols() < 1) {
    throw InputError("examples: found " + std::to_string(Y_L.rows()) + " x " +
                     std::to_string(Y_L.cols()) + " targets, expected " +
                     std::to_string(labelled.size()) + " rows and at least one parameter");
  }
  if (!Y_L.allFinite()) throw InputError("examples: a target value is NaN or infinite");
  Problem P;
  std::vector<int> row_in_valid(static_cast<size_t>(N_all), -1);
  long n_valid = 0;
  for (long i = 0; i < N_all; ++i) {
    if (valid.empty() || valid[static_cast<size_t>(i)])
      row_in_valid[static_cast<size_t>(i)] = static_cast<int>(n_valid++);
  }
  P.X.resize(n_valid, X_all.cols());
  for (long i = 0; i < N_all; ++i) {
    if (row_in_valid[static_cast<size_t>(i)] >= 0)
      P.X.row(row_in_valid[static_cast<size_t>(i)]) = X_all.row(i);
  }
  if (!P.X.allFinite()) throw InputError("source: a valid frame holds NaN or infinite values");
  std::set<int> seen;
  for (int row : labelled) {
    if (row < 0 || row >= N_all) {
      throw InputError("examples: labelled row " + std::to_string(row) +
                       " is outside the source's " + std::to_string(N_all) + " frames");
    }
    if (row_in_valid[static_cast<size_t>(row)] < 0) {
      throw InputError("examples: labelled row " + std::to_string(row) +
                       " is an invalid (tracking lost) frame of the source");
    }
    if (!seen.insert(row).second) {
      throw InputError("examples: labelled row " + std::to_string(row) + " appears twice");
    }
    P.labelled.push_back(row_in_valid[static_cast<size_t>(row)]);
  }
  P.Y = Y_L;
  P.regularizer = options.regularizer;
  P.scale_gamma = scale_gamma(P.X);
  if (options.regularizer != Regularizer::kNone) {
    const Neighbours nb = nearest_neighbours(P.X, options.neighbors);
    if (options.regularizer == Regularizer::kLaplacian) {
      P.laplacian = graph_laplacian_rows(nb);
    } else {
      P.i_minus_w = identity_minus(lle_weights(P.X, nb, options.lle_reg));
    }
  }
  if (options.kernel != KernelType::kLinear) {
    P.landmarks = nystroem_landmarks(P.X, P.labelled, options.landmarks);
  }
  return P;
}

Features featurize(const Problem& P, const KernelParams& kernel) {
  Features f;
  const long l = static_cast<long>(P.labelled.size());
  Eigen::MatrixXd XL(l, P.X.cols());
  for (long i = 0; i < l; ++i) XL.row(i) = P.X.row(P.labelled[static_cast<size_t>(i)]);
  if (kernel.type == KernelType::kLinear) {
    f.map = linear_feature_map(static_cast<int>(P.X.cols()));
    f.map.kernel = kernel;
    f.Phi_L = XL;
    if (P.regularizer != Regularizer::kNone) f.G = graph_gram(P, P.X);
    return f;
  }
  f.map = nystroem_feature_map(P.X, P.landmarks, kernel);
  f.Phi_L = f.map.features(XL);
  if (P.regularizer != Regularizer::kNone) {
    BigMatrix K(P.X.rows(), f.map.landmarks.rows());  // N x m
    kernel_matrix(P.X, f.map.landmarks, f.map.kernel, K.m());
    f.G = congruence(graph_gram(P, K.m()), f.map);  // r x r
  }
  return f;
}

void deformed_kernel(const Features& f, double r, Eigen::MatrixXd& Q, Eigen::MatrixXd& Kt) {
  if (f.G.size() == 0 || r == 0.0) {
    Q = f.Phi_L.transpose();
  } else {
    Eigen::MatrixXd A = r * f.G;
    A.diagonal().array() += 1.0;
    Q = A.llt().solve(f.Phi_L.transpose());
  }
  Kt.noalias() = f.Phi_L * Q;
  Kt = 0.5 * (Kt + Kt.transpose()).eval();
}

Model fit_prepared(const Problem& P, const Features& f, const MethodOptions& options) {
  Model model;
  model.options = options;
  model.fit_frames = static_cast<int>(P.X.rows());
  model.num_labels = static_cast<int>(P.labelled.size());
  model.feature_rank = f.map.dim();
  model.input_mean = P.X.colwise().mean();
  model.input_std =
      ((P.X.rowwise() - model.input_mean).array().square().colwise().mean()).sqrt().matrix();
  const double beta_eff =
      options.regularizer == Regularizer::kNone ? 0.0 : options.beta * P.beta_factor();
  Eigen::MatrixXd w;  // r x n
  Eigen::RowVectorXd b;
  if (options.solver == Solver::kRls) {
    const RlsSolution s = solve_rls(f.Phi_L, P.Y, f.G, options.alpha, beta_eff);
    w = s.w;
    b = s.b;
  } else {
    Eigen::MatrixXd Q, Kt;
    deformed_kernel(f, beta_eff / options.alpha, Q, Kt);
    SvrOptions so;
    so.C = options.C;
    so.epsilon = options.epsilon;
    so.tol = options.tol;
    w.resize(Q.rows(), P.Y.cols());
    b.resize(P.Y.cols());
    for (long j = 0; j < P.Y.cols(); ++j) {
      const SvrSolution s = fit_svr(Kt, P.Y.col(j), so);
      model.svr_converged = model.svr_converged && s.converged;
      w.col(j) = Q * s.coef;
      b(j) = s.bias;
    }
  }
  model.bias = b;
  if (f.map.is_linear()) {
    model.weights = w;
  } else {
    model.landmarks = f.map.landmarks;
    model.weights = f.map.transform * w;
  }
  return model;
}

}  // namespace detail

Eigen::MatrixXd Model::apply(const Eigen::MatrixXd& X) const {
  if (X.cols() != input_dim()) {
    throw InputError("source: found " + std::to_string(X.cols()) + " channels, the model expects " +
                     std::to_string(input_dim()));
  }
  if (input_scale.size() > 0 || is_auto() || output_lower.size() > 0 || !adjustments.empty()) {
    return apply_extended(X);
  }
  Eigen::MatrixXd F(X.rows(), output_dim());
  KernelParams k = detail::kernel_params(options, options.gamma);
  // Row blocks so that an N x m kernel matrix is never held at once.
  rigmap::parallel_for_chunks(X.rows(), 1024, [&](long r0, long r1) {
    const long n = r1 - r0;
    if (options.kernel == KernelType::kLinear) {
      F.middleRows(r0, n).noalias() = X.middleRows(r0, n) * weights;
    } else {
      detail::BigMatrix K_buffer(n, landmarks.rows());
      auto& K = K_buffer.m();
      // Evaluated inline (a nested kernel_matrix would run on this thread anyway).
      K.noalias() = X.middleRows(r0, n) * landmarks.transpose();
      if (k.type == KernelType::kRbf) {
        const Eigen::VectorXd a2 = X.middleRows(r0, n).rowwise().squaredNorm();
        const Eigen::RowVectorXd b2 = landmarks.rowwise().squaredNorm().transpose();
        for (long j = 0; j < K.cols(); ++j) {
          for (long i = 0; i < n; ++i) {
            K(i, j) = std::exp(-k.gamma * std::max(0.0, a2(i) + b2(j) - 2.0 * K(i, j)));
          }
        }
      } else {
        K = (k.gamma * K.array() + k.coef0).pow(k.degree).matrix();
      }
      F.middleRows(r0, n).noalias() = K * weights;
    }
    F.middleRows(r0, n).rowwise() += bias;
  });
  return F;
}

std::vector<std::string> Model::output_names() const {
  if (output_channels.size() == static_cast<size_t>(output_dim())) return output_channels;
  std::vector<std::string> names;
  for (int j = 0; j < output_dim(); ++j) {
    const size_t k = static_cast<size_t>(j);
    names.push_back(k < output_channels.size() ? output_channels[k] : "p" + std::to_string(j));
  }
  return names;
}

std::string Model::method() const {
  if (hand_made_map) return "mapping";
  return is_auto() ? "auto" : method_name(options);
}

Eigen::MatrixXd Model::apply_extended(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd F(X.rows(), output_dim());
  if (is_auto()) {
    for (size_t p = 0; p < parts.size(); ++p) {
      const Eigen::MatrixXd Fp = parts[p].apply(X);
      for (size_t j = 0; j < part_outputs[p].size(); ++j) {
        F.col(part_outputs[p][j]) = Fp.col(static_cast<long>(j));
      }
    }
  } else {
    Model plain = *this;
    plain.input_scale.resize(0);
    plain.output_lower.resize(0);
    plain.output_upper.resize(0);
    plain.adjustments.clear();
    if (input_scale.size() > 0) {
      F = plain.apply((X.array().rowwise() * input_scale.array()).matrix());
    } else {
      F = plain.apply(X);
    }
  }
  if (output_lower.size() > 0) {
    for (long j = 0; j < F.cols(); ++j) {
      F.col(j) = F.col(j).cwiseMax(output_lower(j)).cwiseMin(output_upper(j));
    }
  }
  apply_adjustments(adjustments, F);
  return F;
}

Model fit(const Eigen::MatrixXd& X_all, const std::vector<int>& labelled,
          const Eigen::MatrixXd& Y_L, const MethodOptions& options,
          const std::vector<uint8_t>& valid) {
  const detail::Problem P = detail::prepare(X_all, labelled, Y_L, options, valid);
  MethodOptions resolved = options;
  resolved.gamma = options.gamma > 0 ? options.gamma : P.scale_gamma;
  const detail::Features f = detail::featurize(P, detail::kernel_params(resolved, P.scale_gamma));
  return detail::fit_prepared(P, f, resolved);
}

void fill_invalid_rows(Eigen::MatrixXd& F, const std::vector<uint8_t>& valid) {
  const long N = F.rows();
  if (valid.empty()) return;
  std::vector<long> prev(static_cast<size_t>(N), -1), next(static_cast<size_t>(N), -1);
  long last = -1;
  for (long i = 0; i < N; ++i) {
    if (valid[static_cast<size_t>(i)]) last = i;
    prev[static_cast<size_t>(i)] = last;
  }
  last = -1;
  for (long i = N - 1; i >= 0; --i) {
    if (valid[static_cast<size_t>(i)]) last = i;
    next[static_cast<size_t>(i)] = last;
  }
  for (long i = 0; i < N; ++i) {
    if (valid[static_cast<size_t>(i)]) continue;
    const long p = prev[static_cast<size_t>(i)], q = next[static_cast<size_t>(i)];
    long src = -1;
    if (p >= 0 && (q < 0 || i - p <= q - i))
      src = p;
    else if (q >= 0)
      src = q;
    if (src >= 0) F.row(i) = F.row(src);
  }
}

}  // namespace retarget
