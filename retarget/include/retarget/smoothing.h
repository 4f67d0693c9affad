#pragma once
// Temporal smoothing of a retargeted track (`--smooth SECONDS`): a Rauch-Tung-Striebel smoother
// on a local-level (random-walk) model per output channel,
//   state    x_t = x_{t-1} + w_t,   var(w_t) = r (dt / tau)^2,
//   measure  y_t = x_t + v_t,       var(v_t) = r,
// dt the time between the frames in seconds (frame-number gaps count; fps from the sequence), tau
// = options.seconds. Only the ratio of the variances matters, so the one parameter is a time:
// motion slower than tau passes, jitter faster than it is averaged out. A Kalman pass forward,
// the RTS pass backward: zero phase lag, and the result at each frame uses the whole take.
// Frames marked invalid get no measurement (the smoother bridges them). tau <= 0: unchanged.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace retarget {

// The default of retarget / apply / jobs: 0 = off (see docs/benchmarks.md, the fidelity benchmark).
constexpr double kDefaultSmoothSeconds = 0.0;

struct SmoothOptions {
  double seconds = 0.0;  // tau; 0 = off
};

// F: N x n rows in time order; fps > 0; frames: N frame numbers (empty = consecutive);
// valid: N flags (empty = all valid). Deterministic (no threads).
Eigen::MatrixXd smooth_track(const Eigen::MatrixXd& F, double fps, const SmoothOptions& options,
                             const std::vector<int64_t>& frames = {},
                             const std::vector<uint8_t>& valid = {});

// A time constant for smooth_track() from the track's own noise, by the moments of the
// local-level model above: with d_t = y_t - y_{t-1} over consecutive valid frames, pooled over
// the channels, var(d) = var(w) + 2 var(v) and cov(d_t, d_{t-1}) = -var(v), so
// var(v) = max(0, -cov) and tau = dt sqrt(var(v) / var(w)), dt = 1 / fps. 0 when the track shows
// no frame-to-frame noise (or has fewer than 3 consecutive valid frames); max_seconds when the
// increments are all noise.
double noise_time_constant(const Eigen::MatrixXd& F, double fps,
                           const std::vector<int64_t>& frames = {},
                           const std::vector<uint8_t>& valid = {}, double max_seconds = 1.0);

}  // namespace retarget
