#include "rig/builtin_performance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rig/error.h"
#include "sequence/channel_names.h"

namespace rig {

using retarget::canonical_channel_name;
using retarget::Sequence;

namespace {

// The channels of the built-in take, in ARKit's camelCase spelling.
const char* const kChannels[] = {
    "jawOpen",        "mouthSmileLeft",   "mouthSmileRight", "mouthFrownLeft",  "mouthFrownRight",
    "mouthPucker",    "mouthFunnel",      "browInnerUp",     "browOuterUpLeft", "browOuterUpRight",
    "browDownLeft",   "browDownRight",    "eyeBlinkLeft",    "eyeBlinkRight",   "eyeLookInLeft",
    "eyeLookOutLeft", "eyeLookUpLeft",    "eyeLookDownLeft", "eyeLookInRight",  "eyeLookOutRight",
    "eyeLookUpRight", "eyeLookDownRight",
};
constexpr int kNumChannels = sizeof(kChannels) / sizeof(kChannels[0]);

// A smooth bump: 0 outside [start, start + length], a raised cosine inside with a flat top of
// `hold` (fraction of the length), peak `amplitude`.
double bump(double t, double start, double length, double amplitude, double hold = 0.3) {
  const double u = (t - start) / length;
  if (u <= 0.0 || u >= 1.0) return 0.0;
  const double ramp = (1.0 - hold) / 2.0;
  double s = 1.0;
  if (u < ramp) s = 0.5 - 0.5 * std::cos(M_PI * u / ramp);
  if (u > 1.0 - ramp) s = 0.5 - 0.5 * std::cos(M_PI * (1.0 - u) / ramp);
  return amplitude * s;
}

// SplitMix64: a small, explicit, portable generator (std:: distributions differ between
// standard libraries, so they would break determinism across platforms).
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }
double smoothstep(double v) {
  v = clamp01(v);
  return v * v * (3.0 - 2.0 * v);
}

}  // namespace

Sequence builtin_performance(const BuiltinPerformanceOptions& options) {
  if (!(options.seconds > 0.0) || !(options.fps > 0.0)) {
    throw InputError("builtin performance: seconds and fps must be positive");
  }
  const int n = std::max(1, static_cast<int>(std::lround(options.seconds * options.fps)));
  // The script is written for 8 seconds; a longer take repeats it, a shorter one cuts it.
  const double period = 8.0;
  Sequence s;
  s.channels.assign(kChannels, kChannels + kNumChannels);
  s.values.resize(n, kNumChannels);
  s.fps = options.fps;
  s.format = "builtin";
  s.frames.resize(n);
  s.valid.assign(n, 1);
  SplitMix64 rng{options.seed};
  for (int i = 0; i < n; ++i) {
    s.frames[i] = i;
    const double t = std::fmod(i / options.fps, period);
    double c[kNumChannels] = {};
    // 0.0-1.6 s: the jaw opens twice, the second time wide with a funnel.
    c[0] = bump(t, 0.1, 0.7, 0.55) + bump(t, 0.8, 0.8, 0.95) + bump(t, 6.6, 1.2, 0.5);
    c[6] = bump(t, 0.9, 0.7, 0.35);
    // 1.6-3.2 s: a smile, slightly lopsided, then a frown.
    c[1] = bump(t, 1.6, 1.0, 0.9) + bump(t, 6.4, 1.4, 0.7);
    c[2] = bump(t, 1.7, 0.9, 0.75) + bump(t, 6.4, 1.4, 0.7);
    c[3] = bump(t, 2.6, 0.7, 0.7);
    c[4] = bump(t, 2.6, 0.7, 0.65);
    // 3.2-4.2 s: pucker.
    c[5] = bump(t, 3.2, 1.0, 0.85);
    // 4.0-5.4 s: brows up, then down (a scowl), while the mouth rests.
    c[7] = bump(t, 4.0, 0.8, 0.9);
    c[8] = bump(t, 4.05, 0.75, 0.7);
    c[9] = bump(t, 4.05, 0.75, 0.75);
    c[10] = bump(t, 4.8, 0.7, 0.8);
    c[11] = bump(t, 4.8, 0.7, 0.8);
    // Blinks, both eyes, and one wink of the left.
    for (double b : {0.6, 2.3, 3.9, 5.6, 7.4}) {
      c[12] += bump(t, b, 0.22, 1.0, 0.2);
      c[13] += bump(t, b + 0.01, 0.22, 1.0, 0.2);
    }
    c[12] += bump(t, 6.0, 0.4, 1.0, 0.4);
    // 5.4-6.4 s: eyes look to the actor's left, right, up, down.
    const double left = bump(t, 5.4, 0.3, 0.8), right = bump(t, 5.65, 0.3, 0.8);
    const double up = bump(t, 5.9, 0.25, 0.7), down = bump(t, 6.15, 0.25, 0.7);
    c[15] = left;   // left eye looks out (to the left)
    c[18] = left;   // right eye looks in (to the left)
    c[14] = right;  // left eye looks in (to the right)
    c[19] = right;  // right eye looks out (to the right)
    c[16] = c[20] = up;
    c[17] = c[21] = down;
    for (int j = 0; j < kNumChannels; ++j) {
      const double noise = options.noise * (2.0 * rng.uniform() - 1.0);
      s.values(i, j) = clamp01(c[j] + noise);
    }
  }
  return s;
}

Sequence builtin_artist_pose(const Sequence& performance, const std::vector<int>& rows_in) {
  // Channels are found by canonical name, so a Live Link Face take (EyeBlinkLeft) works too.
  std::vector<std::string> canonical(performance.channels.size());
  for (size_t j = 0; j < canonical.size(); ++j) {
    canonical[j] = canonical_channel_name(performance.channels[j]);
  }
  auto col = [&](const char* name) {
    const auto it = std::find(canonical.begin(), canonical.end(), canonical_channel_name(name));
    const int j = it == canonical.end() ? -1 : static_cast<int>(it - canonical.begin());
    if (j < 0) {
      throw InputError("builtin artist: the performance has no channel '" + std::string(name) +
                       "' (expected the channels of the built-in performance)");
    }
    return j;
  };
  const int jaw = col("jawOpen"), sl = col("mouthSmileLeft"), sr = col("mouthSmileRight");
  const int fl = col("mouthFrownLeft"), fr = col("mouthFrownRight"), fun = col("mouthFunnel");
  const int puck = col("mouthPucker");
  const int biu = col("browInnerUp"), bol = col("browOuterUpLeft"), bor = col("browOuterUpRight");
  const int bdl = col("browDownLeft"), bdr = col("browDownRight");
  const int ebl = col("eyeBlinkLeft"), ebr = col("eyeBlinkRight");
  const int lil = col("eyeLookInLeft"), lol = col("eyeLookOutLeft"), lul = col("eyeLookUpLeft");
  const int ldl = col("eyeLookDownLeft"), lir = col("eyeLookInRight");
  const int lor = col("eyeLookOutRight"), lur = col("eyeLookUpRight");
  const int ldr = col("eyeLookDownRight");

  std::vector<int> rows = rows_in;
  if (rows.empty()) {
    rows.resize(performance.num_frames());
    for (int i = 0; i < performance.num_frames(); ++i) rows[i] = i;
  }
  // A sequence's frames increase: the poses come out in frame order, whatever order was asked.
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  Sequence out;
  out.channels = {"mouth_open", "smile",  "brows",  "blink_L",
                  "blink_R",    "eyes_x", "eyes_y", "pucker"};
  out.values.resize(static_cast<Eigen::Index>(rows.size()), 8);
  out.fps = performance.fps;
  out.format = "builtin";
  out.valid.assign(rows.size(), 1);
  for (size_t k = 0; k < rows.size(); ++k) {
    const int i = rows[k];
    if (i < 0 || i >= performance.num_frames()) {
      throw InputError("builtin artist: row " + std::to_string(i) + " is outside the performance");
    }
    out.frames.push_back(performance.frames.empty() ? i : performance.frames[i]);
    auto x = [&](int j) { return performance.values(i, j); };
    // The artist's character opens its mouth more readily than the actor's jaw (an ease-out),
    // and a funnel pulls it open a little too.
    const double mouth_open = clamp01(1.0 - std::pow(1.0 - clamp01(x(jaw) + 0.25 * x(fun)), 2.0));
    const double smile = smoothstep((x(sl) + x(sr)) / 2.0) - 0.8 * (x(fl) + x(fr)) / 2.0;
    const double brows = std::max(x(biu), (x(bol) + x(bor)) / 2.0) - (x(bdl) + x(bdr)) / 2.0;
    const double eyes_x = ((x(lil) - x(lol)) + (x(lor) - x(lir))) / 2.0;  // + = actor's right
    const double eyes_y = (x(lul) + x(lur) - x(ldl) - x(ldr)) / 2.0;
    out.values(static_cast<Eigen::Index>(k), 0) = mouth_open;
    out.values(static_cast<Eigen::Index>(k), 1) = std::clamp(smile, -1.0, 1.0);
    out.values(static_cast<Eigen::Index>(k), 2) = std::clamp(brows, -1.0, 1.0);
    out.values(static_cast<Eigen::Index>(k), 3) = smoothstep(x(ebl) * 1.15);
    out.values(static_cast<Eigen::Index>(k), 4) = smoothstep(x(ebr) * 1.15);
    out.values(static_cast<Eigen::Index>(k), 5) = std::clamp(eyes_x, -1.0, 1.0);
    out.values(static_cast<Eigen::Index>(k), 6) = std::clamp(eyes_y, -1.0, 1.0);
    out.values(static_cast<Eigen::Index>(k), 7) = smoothstep(x(puck) * 1.1);
  }
  return out;
}

}  // namespace rig
