// Fit time of retarget::fit_svr for l = 12, 30, 100, 300 labelled frames (rbf kernel over
// generated 52-channel poses, default and larger C), with a dense kernel ridge solve on the same
// K (Eigen LDLT, the rls baseline) in the same run for scale. Prints figures; asserts nothing.

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "retarget/svr.h"

namespace {

using Clock = std::chrono::steady_clock;

// Seconds per call of f, repeated until at least 0.2 s have passed (at least 3 calls).
template <class F>
double seconds_per_call(F&& f, int* calls_out) {
  int calls = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {
    f();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < 0.2 || calls < 3);
  *calls_out = calls;
  return elapsed / calls;
}

}  // namespace

int main() {
  const int D = 52;
  std::printf("bench_svr: epsilon-SVR (SMO, second-order WSS), rbf kernel, D = %d, tol 1e-6\n", D);
  std::printf(
      "(gamma_x: the kernel width as a multiple of the contract's default gamma; the LOO\n"
      " grid goes down to 1/64, where K is ill-conditioned and SMO needs more iterations)\n");
  std::printf("%5s %8s %8s %8s %10s %12s %12s %10s\n", "l", "gamma_x", "C", "epsilon", "iterations",
              "svr_s", "ridge_s", "svr/ridge");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (int l : {12, 30, 100, 300}) {
    Eigen::MatrixXd X(l, D);
    for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng) * u(rng);
    const double mean = X.mean();
    const double var = (X.array() - mean).square().mean();
    const double gamma0 = 1.0 / (D * var);
    Eigen::VectorXd y(l);
    for (int i = 0; i < l; ++i)
      y[i] = 0.5 + 0.5 * std::tanh(X.row(i).head(8).sum() - 2.0) + 0.05 * (u(rng) - 0.5);
    for (double gamma_x : {1.0, 1.0 / 16}) {
      const double gamma = gamma0 * gamma_x;
      Eigen::MatrixXd K(l, l);
      for (int i = 0; i < l; ++i)
        for (int j = 0; j < l; ++j)
          K(i, j) = std::exp(-gamma * (X.row(i) - X.row(j)).squaredNorm());

      int ridge_calls = 0;
      Eigen::VectorXd a;
      const double ridge_s = seconds_per_call(
          [&] { a = (K + 1e-3 * Eigen::MatrixXd::Identity(l, l)).ldlt().solve(y); }, &ridge_calls);
      for (double C : {1.0, 10.0, 100.0}) {
        retarget::SvrOptions o;
        o.C = C;
        retarget::SvrSolution s;
        int calls = 0;
        const double svr_s = seconds_per_call([&] { s = retarget::fit_svr(K, y, o); }, &calls);
        std::printf("%5d %8g %8g %8g %10ld %12.3g %12.3g %10.1f%s\n", l, gamma_x, C, o.epsilon,
                    s.iterations, svr_s, ridge_s, svr_s / ridge_s,
                    s.converged ? "" : "  (not converged)");
      }
    }
  }
  return 0;
}
