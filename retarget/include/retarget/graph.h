#pragma once
// The two graph regularizers of retarget/README.md ("Neighbourhood graph"), as sparse N x N
// matrices built from the exact k nearest neighbours (retarget/knn.h). Nothing here is dense in N x
// N.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "retarget/knn.h"

namespace retarget {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major
using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// Heat weights, symmetrized: W_ij = exp(-|x_i-x_j|^2 / (2 t^2)) when j in kNN(i) or i in kNN(j),
// t = the mean of the N*k unsquared neighbour distances (t = 1 if that mean is 0). Because the
// squared distance is symmetric bit for bit, max(W, W^T) is the union of both edge sets.
// Returns N x N, symmetric, zero diagonal; `t` (optional) receives the heat width used.
SparseMatrix heat_weights(const Neighbours& nb, double* t = nullptr);

// The unnormalized graph Laplacian L = D - W of heat_weights (D_ii = sum_j W_ij). N x N.
SparseMatrix graph_laplacian(const Neighbours& nb);
// The same matrix in row-major storage (what the solvers multiply with).
SparseRowMatrix graph_laplacian_rows(const Neighbours& nb);

// LLE reconstruction weights: for each row i, C = rows x_j - x_i (j in kNN(i)), G = C C^T
// (k x k), solve (G + reg * trace(G) * I) w = 1 (w = 1/k if trace(G) = 0), normalize sum(w) = 1.
// X: N x D; returns W, N x N, row i holding w on kNN(i) (rows sum to 1).
SparseRowMatrix lle_weights(const Eigen::MatrixXd& X, const Neighbours& nb, double reg = 1e-3);

// I - W for the LLE weights: H = (I - W)^T (I - W) is never formed.
SparseRowMatrix identity_minus(const SparseRowMatrix& W);

}  // namespace retarget
