#pragma once
// Kernels of the retargeting math (retarget/README.md, "Kernels and features"):
//   linear  k(x,z) = x.z
//   rbf     k(x,z) = exp(-gamma |x-z|^2)
//   poly    k(x,z) = (gamma x.z + coef0)^degree
// Points are rows.

#include <Eigen/Core>
#include <string>

namespace retarget {

enum class KernelType { kLinear, kRbf, kPoly };

struct KernelParams {
  KernelType type = KernelType::kRbf;
  double gamma = 1.0;  // rbf, poly (resolved: never "scale" here)
  double coef0 = 1.0;  // poly
  int degree = 3;      // poly
};

// "linear", "rbf", "poly".
std::string kernel_name(KernelType type);
// Inverse of kernel_name; throws InputError naming the option on anything else.
KernelType parse_kernel(const std::string& name);

// scikit-learn's gamma = "scale": 1 / (D * var(X)), var the population variance over all N*D
// entries of X (N x D); 1 when that variance is 0 (or X is empty).
double scale_gamma(const Eigen::MatrixXd& X);

// A x B kernel matrix K(i,j) = k(A.row(i), B.row(j)); A: p x D, B: q x D; returns p x q.
// rbf uses |a|^2 + |b|^2 - 2 a.b (clamped at 0) for speed: these distances feed only the kernel,
// never the neighbour graph. Rows are split across threads; the result does not depend on how.
Eigen::MatrixXd kernel_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const KernelParams& kernel);
// The same, written into K (A.rows() x B.rows()), e.g. memory the caller chose.
void kernel_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const KernelParams& kernel,
                   Eigen::Ref<Eigen::MatrixXd> K);

}  // namespace retarget
