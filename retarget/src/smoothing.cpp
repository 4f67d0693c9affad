#include "retarget/smoothing.h"

#include <algorithm>
#include <cmath>

namespace retarget {

Eigen::MatrixXd smooth_track(const Eigen::MatrixXd& F, double fps, const SmoothOptions& options,
                             const std::vector<int64_t>& frames,
                             const std::vector<uint8_t>& valid) {
  const long N = F.rows();
  if (!(options.seconds > 0) || !(fps > 0) || N < 2) return F;
  // Process variance per step, in units of the measurement variance (r = 1).
  std::vector<double> q(static_cast<size_t>(N), 0.0);
  for (long t = 1; t < N; ++t) {
    const double gap = frames.empty() ? 1.0
                                      : static_cast<double>(frames[static_cast<size_t>(t)] -
                                                            frames[static_cast<size_t>(t - 1)]);
    const double dt = gap / fps;
    q[static_cast<size_t>(t)] = (dt / options.seconds) * (dt / options.seconds);
  }
  auto has = [&](long t) { return valid.empty() || valid[static_cast<size_t>(t)] != 0; };
  Eigen::MatrixXd out(F.rows(), F.cols());
  std::vector<double> xf(static_cast<size_t>(N)), pf(static_cast<size_t>(N)),
      pp(static_cast<size_t>(N));
  for (long c = 0; c < F.cols(); ++c) {
    // Forward Kalman filter; the first valid frame initializes the state.
    double x = 0, p = 1e300;
    for (long t = 0; t < N; ++t) {
      double px = x, ppv = p + q[static_cast<size_t>(t)];
      if (t == 0) ppv = 1e300;
      pp[static_cast<size_t>(t)] = ppv;
      if (has(t)) {
        const double k = ppv >= 1e300 ? 1.0 : ppv / (ppv + 1.0);
        px = px + k * (F(t, c) - px);
        ppv = ppv >= 1e300 ? 1.0 : (1.0 - k) * ppv;
      }
      x = px;
      p = ppv;
      xf[static_cast<size_t>(t)] = x;
      pf[static_cast<size_t>(t)] = p;
    }
    // Backward RTS pass.
    double xs = xf[static_cast<size_t>(N - 1)];
    out(N - 1, c) = xs;
    for (long t = N - 2; t >= 0; --t) {
      const double pnext = pp[static_cast<size_t>(t + 1)];
      const double g = pnext >= 1e300 ? 0.0 : pf[static_cast<size_t>(t)] / pnext;
      xs = xf[static_cast<size_t>(t)] + g * (xs - xf[static_cast<size_t>(t)]);
      out(t, c) = xs;
    }
  }
  return out;
}

double noise_time_constant(const Eigen::MatrixXd& F, double fps, const std::vector<int64_t>& frames,
                           const std::vector<uint8_t>& valid, double max_seconds) {
  const long N = F.rows();
  if (!(fps > 0) || N < 3) return 0.0;
  auto ok = [&](long t) {
    if (!valid.empty() && valid[static_cast<size_t>(t)] == 0) return false;
    return frames.empty() || t == 0 ||
           frames[static_cast<size_t>(t)] - frames[static_cast<size_t>(t - 1)] == 1;
  };
  // d_t exists when t and t-1 are valid and consecutive; pairs (d_t, d_{t-1}) need t-2 too.
  double v = 0, c = 0;
  long nv = 0, nc = 0;
  for (long t = 1; t < N; ++t) {
    if (!ok(t) || (!valid.empty() && valid[static_cast<size_t>(t - 1)] == 0)) continue;
    const Eigen::RowVectorXd d = F.row(t) - F.row(t - 1);
    v += d.squaredNorm();
    ++nv;
    if (t >= 2 && ok(t - 1) && (valid.empty() || valid[static_cast<size_t>(t - 2)] != 0)) {
      c += d.dot(F.row(t - 1) - F.row(t - 2));
      ++nc;
    }
  }
  if (nv == 0 || nc == 0) return 0.0;
  const double var_d = v / static_cast<double>(nv);
  const double noise = std::max(0.0, -c / static_cast<double>(nc));
  if (!(noise > 0)) return 0.0;
  const double walk = var_d - 2.0 * noise;
  const double dt = 1.0 / fps;
  if (!(walk > 0)) return max_seconds;
  return std::min(max_seconds, dt * std::sqrt(noise / walk));
}

}  // namespace retarget
