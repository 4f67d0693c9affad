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

}  // namespace retarget
