#include "retarget/kernels.h"

#include <cmath>

#include "base/parallel.h"
#include "sequence/error.h"

namespace retarget {

std::string kernel_name(KernelType type) {
  switch (type) {
    case KernelType::kLinear:
      return "linear";
    case KernelType::kRbf:
      return "rbf";
    case KernelType::kPoly:
      return "poly";
  }
  return "?";
}

KernelType parse_kernel(const std::string& name) {
  if (name == "linear") return KernelType::kLinear;
  if (name == "rbf") return KernelType::kRbf;
  if (name == "poly") return KernelType::kPoly;
  throw InputError("--kernel", 0, 0, "unknown kernel '" + name + "', expected linear, rbf or poly");
}

double scale_gamma(const Eigen::MatrixXd& X) {
  if (X.size() == 0) return 1.0;
  const double mean = X.mean();
  const double var = (X.array() - mean).square().sum() / static_cast<double>(X.size());
  if (!(var > 0.0)) return 1.0;
  return 1.0 / (static_cast<double>(X.cols()) * var);
}

Eigen::MatrixXd kernel_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const KernelParams& kernel) {
  Eigen::MatrixXd K(A.rows(), B.rows());
  kernel_matrix(A, B, kernel, K);
  return K;
}

void kernel_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const KernelParams& kernel,
                   Eigen::Ref<Eigen::MatrixXd> K) {
  const Eigen::RowVectorXd b2 = B.rowwise().squaredNorm().transpose();
  rigmap::parallel_for_chunks(A.rows(), 1024, [&](long r0, long r1) {
    const long n = r1 - r0;
    auto block = K.middleRows(r0, n);
    block.noalias() = A.middleRows(r0, n) * B.transpose();
    switch (kernel.type) {
      case KernelType::kLinear:
        break;
      case KernelType::kRbf: {
        const Eigen::VectorXd a2 = A.middleRows(r0, n).rowwise().squaredNorm();
        for (long j = 0; j < block.cols(); ++j) {
          for (long i = 0; i < n; ++i) {
            const double d2 = std::max(0.0, a2(i) + b2(j) - 2.0 * block(i, j));
            block(i, j) = std::exp(-kernel.gamma * d2);
          }
        }
        break;
      }
      case KernelType::kPoly:
        block = (kernel.gamma * block.array() + kernel.coef0).pow(kernel.degree).matrix();
        break;
    }
  });
}

}  // namespace retarget
