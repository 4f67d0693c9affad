// Maya's tangent maths: AnimCurve::prepare() turns each key's tangent types and angles into the
// Hermite tangents of its segments; AnimCurve::evaluate() samples the curve, pre- and
// post-infinity included.
#include <algorithm>
#include <cmath>

#include "sequence/anim.h"

namespace retarget {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxSlope = 1e7;           // a vertical fixed tangent
constexpr double kClampedTolerance = 0.05;  // Maya's clamped tangents: "close in value"

}  // namespace

void AnimCurve::prepare() {
  const int n = static_cast<int>(keys.size());
  in_x.assign(n, 1.0);
  in_y.assign(n, 0.0);
  out_x.assign(n, 1.0);
  out_y.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const AnimKey& k = keys[i];
    const bool has_prev = i > 0, has_next = i + 1 < n;
    const double t = k.time, v = k.value;
    const double tp = has_prev ? keys[i - 1].time : t, vp = has_prev ? keys[i - 1].value : v;
    const double tn = has_next ? keys[i + 1].time : t, vn = has_next ? keys[i + 1].value : v;
    const double dt_in = has_prev ? t - tp : (has_next ? tn - t : 1.0);
    const double dt_out = has_next ? tn - t : (has_prev ? t - tp : 1.0);
    const double slope_prev = has_prev ? (v - vp) / (t - tp) : 0.0;
    const double slope_next = has_next ? (vn - v) / (tn - t) : 0.0;
    double spline = 0;
    if (has_prev && has_next) {
      spline = (vn - vp) / (tn - tp);
    } else if (has_next) {
      spline = slope_next;
    } else if (has_prev) {
      spline = slope_prev;
    }
    const bool end_key = !has_prev || !has_next;
    const bool extreme = !end_key && (vp - v) * (vn - v) >= 0;

    // side: -1 for the in tangent, +1 for the out tangent. Returns the slope; `fixed_vector` is
    // set for weighted fixed tangents (x, y given directly).
    auto slope_of = [&](AnimTangent type, int side, double angle) -> double {
      switch (type) {
        case AnimTangent::kLinear:
          if (side < 0) return has_prev ? slope_prev : slope_next;
          return has_next ? slope_next : slope_prev;
        case AnimTangent::kFlat:
        case AnimTangent::kStep:
        case AnimTangent::kStepNext:
          return 0.0;
        case AnimTangent::kFixed: {
          const double s = std::tan(angle * kPi / 180.0);
          return std::clamp(s, -kMaxSlope, kMaxSlope);
        }
        case AnimTangent::kSpline:
          return spline;
        case AnimTangent::kClamped:
          if ((has_prev && std::abs(vp - v) <= kClampedTolerance) ||
              (has_next && std::abs(vn - v) <= kClampedTolerance))
            return 0.0;
          return spline;
        case AnimTangent::kPlateau: {
          if (end_key || extreme) return 0.0;
          // The spline tangent's control point one third of the way to a neighbour must not go
          // past that neighbour's value; when the other side is gentler, its slope sets the limit.
          if (side < 0) {
            double py = vp - v;
            const double ny = vn - v;
            const double cpy = -spline * (t - tp) / 3.0;
            if (std::abs(ny) / (tn - t) < std::abs(py) / (t - tp)) py = -ny * (t - tp) / (tn - t);
            if ((py >= 0 && cpy > py) || (py <= 0 && cpy < py)) return 0.0;
          } else {
            const double py = vp - v;
            double ny = vn - v;
            const double cpy = spline * (tn - t) / 3.0;
            if (std::abs(py) / (t - tp) < std::abs(ny) / (tn - t)) ny = -py * (tn - t) / (t - tp);
            if ((ny >= 0 && cpy > ny) || (ny <= 0 && cpy < ny)) return 0.0;
          }
          return spline;
        }
        case AnimTangent::kAuto: {
          if (end_key) return 0.0;
          const double in_limit = 3.0 * slope_prev, out_limit = 3.0 * slope_next;
          if (vp <= v && v < vn) {
            return std::min(std::clamp(spline, 0.0, in_limit), std::clamp(spline, 0.0, out_limit));
          }
          if (vp > v && v > vn) {
            return std::max(std::clamp(spline, in_limit, 0.0), std::clamp(spline, out_limit, 0.0));
          }
          return 0.0;
        }
      }
      return 0.0;
    };

    if (weighted && k.in == AnimTangent::kFixed) {
      const double a = k.in_angle * kPi / 180.0;
      in_x[i] = std::max(k.in_weight * std::cos(a), 1e-9);
      in_y[i] = k.in_weight * std::sin(a);
    } else {
      in_x[i] = dt_in;
      in_y[i] = slope_of(k.in, -1, k.in_angle) * dt_in;
    }
    if (weighted && k.out == AnimTangent::kFixed) {
      const double a = k.out_angle * kPi / 180.0;
      out_x[i] = std::max(k.out_weight * std::cos(a), 1e-9);
      out_y[i] = k.out_weight * std::sin(a);
    } else {
      out_x[i] = dt_out;
      out_y[i] = slope_of(k.out, +1, k.out_angle) * dt_out;
    }
  }
}

double AnimCurve::evaluate(double time) const {
  const int n = static_cast<int>(keys.size());
  const double t_first = keys.front().time, t_last = keys.back().time;
  const double v_first = keys.front().value, v_last = keys.back().value;
  const double period = t_last - t_first;
  double offset = 0;
  if (time < t_first || time > t_last) {
    const bool before = time < t_first;
    const AnimInfinity mode = before ? pre : post;
    if (mode == AnimInfinity::kConstant || period <= 0) return before ? v_first : v_last;
    if (mode == AnimInfinity::kLinear) {
      return before ? v_first - (in_y.front() / in_x.front()) * (t_first - time)
                    : v_last + (out_y.back() / out_x.back()) * (time - t_last);
    }
    const double cycles = std::floor((time - t_first) / period);
    double local = time - t_first - cycles * period;  // in [0, period)
    if (mode == AnimInfinity::kOscillate && static_cast<int64_t>(cycles) % 2 != 0) {
      local = period - local;
    }
    if (mode == AnimInfinity::kCycleRelative) offset = cycles * (v_last - v_first);
    time = t_first + local;
  }
  // The segment [i, i+1] holding `time`.
  const auto it = std::upper_bound(keys.begin(), keys.end(), time,
                                   [](double x, const AnimKey& k) { return x < k.time; });
  const int i1 = static_cast<int>(it - keys.begin());
  if (i1 == 0) return keys[0].value + offset;
  const int i0 = i1 - 1;
  const AnimKey& k0 = keys[i0];
  if (time == k0.time || i1 == n) return k0.value + offset;
  const AnimKey& k1 = keys[i1];
  if (k0.out == AnimTangent::kStep) return k0.value + offset;
  if (k0.out == AnimTangent::kStepNext) return k1.value + offset;
  const double t0 = k0.time, t1 = k1.time, h = t1 - t0;
  const double v0 = k0.value, v1 = k1.value;
  if (!weighted) {
    const double m0 = out_y[i0] / out_x[i0], m1 = in_y[i1] / in_x[i1];
    const double s = (time - t0) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    return h00 * v0 + h10 * h * m0 + h01 * v1 + h11 * h * m1 + offset;
  }
  // Weighted: a Bezier in (time, value); x(u) is monotone once the control times stay inside the
  // segment, so u is found by bisection.
  const double x1 = std::clamp(t0 + out_x[i0] / 3.0, t0, t1);
  const double x2 = std::clamp(t1 - in_x[i1] / 3.0, t0, t1);
  const double y1 = v0 + out_y[i0] / 3.0, y2 = v1 - in_y[i1] / 3.0;
  auto bez = [](double a, double b, double c, double d, double u) {
    const double w = 1 - u;
    return w * w * w * a + 3 * w * w * u * b + 3 * w * u * u * c + u * u * u * d;
  };
  double lo = 0, hi = 1;
  for (int iter = 0; iter < 64; ++iter) {
    const double mid = 0.5 * (lo + hi);
    (bez(t0, x1, x2, t1, mid) < time ? lo : hi) = mid;
  }
  return bez(v0, y1, y2, v1, 0.5 * (lo + hi)) + offset;
}

int AnimFile::num_keys() const {
  int n = 0;
  for (const AnimCurve& c : curves) n += static_cast<int>(c.keys.size());
  return n;
}

}  // namespace retarget
