#include "retarget/rls.h"

#include <Eigen/Cholesky>
#include <cassert>

namespace retarget {

RlsSolution solve_rls(const Eigen::MatrixXd& Phi_L, const Eigen::MatrixXd& Y_L,
                      const Eigen::MatrixXd& G, double alpha, double beta_eff, bool loo) {
  const long l = Phi_L.rows();
  const long r = Phi_L.cols();
  assert(Y_L.rows() == l);
  Eigen::MatrixXd Z(l, r + 1);
  Z.leftCols(r) = Phi_L;
  Z.col(r).setOnes();
  auto system = [&](Eigen::MatrixXd& A) {
    A.setZero(r + 1, r + 1);
    A.selfadjointView<Eigen::Lower>().rankUpdate(Z.transpose());
    A.diagonal().head(r).array() += alpha;
    if (G.size() > 0 && beta_eff != 0.0) {
      assert(G.rows() == r && G.cols() == r);
      A.topLeftCorner(r, r).triangularView<Eigen::Lower>() += beta_eff * G;
    }
  };
  const Eigen::MatrixXd rhs = Z.transpose() * Y_L;
  Eigen::MatrixXd sol;
  Eigen::MatrixXd hat_rhs;
  Eigen::MatrixXd A;
  system(A);
  // Factorized in place (the matrix is (r+1)^2: no copy); only the lower triangle is read.
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(A);
  if (llt.info() == Eigen::Success) {
    sol = llt.solve(rhs);
    if (loo) hat_rhs = llt.solve(Z.transpose());
  } else {
    system(A);
    A.triangularView<Eigen::StrictlyUpper>() = A.transpose();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    sol = ldlt.solve(rhs);
    if (loo) hat_rhs = ldlt.solve(Z.transpose());
  }
  RlsSolution out;
  out.w = sol.topRows(r);
  out.b = sol.row(r);
  if (loo) {
    const Eigen::MatrixXd fitted = Z * sol;
    const Eigen::VectorXd h = (Z.array() * hat_rhs.transpose().array()).rowwise().sum();
    out.loo_residual = (Y_L - fitted).array().colwise() / (1.0 - h.array());
  }
  return out;
}

}  // namespace retarget
