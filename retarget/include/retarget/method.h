#pragma once
// The 18 retargeting methods {rls, svr} x {none, laplacian, lle} x {linear, rbf, poly}, named
// `<solver>-<regularizer>-<kernel>` (e.g. `rls-lle-rbf`, the default), and every hyperparameter
// with the defaults of retarget/README.md.

#include <string>
#include <vector>

#include "retarget/kernels.h"

namespace retarget {

enum class Solver { kRls, kSvr };
enum class Regularizer { kNone, kLaplacian, kLle };

struct MethodOptions {
  Solver solver = Solver::kRls;
  Regularizer regularizer = Regularizer::kLle;
  KernelType kernel = KernelType::kRbf;
  int neighbors = 10;     // k of the neighbour graph (laplacian, lle)
  double alpha = 1e-3;    // weight of |w|^2 (RKHS norm); > 0
  double beta = 0.1;      // weight of the graph term, times l/N (ignored for regularizer none)
  double gamma = 0.0;     // rbf / poly; 0 = "scale": 1 / (D var(X)) over the fitted frames
  int degree = 3;         // poly
  double coef0 = 1.0;     // poly
  double C = 1.0;         // svr box constraint
  double epsilon = 0.01;  // svr tube width
  double tol = 1e-6;      // svr KKT-gap stopping tolerance
  int landmarks = 1000;   // Nystroem landmarks (rbf, poly): m = min(N, max(landmarks, l))
  double lle_reg = 1e-3;  // LLE Tikhonov regularization, times trace(G)
};

std::string solver_name(Solver solver);                  // "rls", "svr"
std::string regularizer_name(Regularizer reg);           // "none", "laplacian", "lle"
Solver parse_solver(const std::string& name);            // throws InputError naming --solver
Regularizer parse_regularizer(const std::string& name);  // throws InputError naming --regularizer

// "<solver>-<regularizer>-<kernel>".
std::string method_name(const MethodOptions& options);
// Sets solver, regularizer and kernel of `base` from a method name; throws InputError otherwise.
MethodOptions parse_method(const std::string& name, MethodOptions base = {});
// All 18 names, solver-major, then regularizer, then kernel.
std::vector<std::string> method_names();

// Throws InputError (naming the option) unless every value is usable: alpha > 0, beta >= 0,
// gamma >= 0, neighbors >= 1, degree >= 1, C > 0, epsilon >= 0, tol > 0, landmarks >= 1,
// lle_reg >= 0, all finite.
void check_method_options(const MethodOptions& options);

// "rls-lle-rbf gamma=0.25 alpha=1e-05 beta=1 neighbors=10": the method and the values that apply
// to it (kernel, regularizer and solver parameters), as `rigmap retarget` prints them.
std::string describe_method_options(const MethodOptions& options);

// --gamma: "scale" -> 0 (resolved at fit time to 1 / (D var(X))), else a finite number > 0.
// Throws InputError naming --gamma otherwise.
double parse_gamma(const std::string& text);

}  // namespace retarget
