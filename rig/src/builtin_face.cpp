#include "builtin_face.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "rig/error.h"

namespace rig::builtin_detail {

double smoothstep(double e0, double e1, double x) {
  double t = (x - e0) / (e1 - e0);
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double gauss(double d2, double sigma) { return std::exp(-d2 / (2.0 * sigma * sigma)); }

namespace {

// n samples in [lo, hi] (hi excluded when `periodic`) spaced inversely to density(x).
std::vector<double> warp_samples(int n, double lo, double hi, bool periodic,
                                 const std::function<double(double)>& density) {
  const int steps = 8192;
  std::vector<double> cum(steps + 1, 0.0);
  for (int i = 0; i < steps; ++i) {
    const double x = lo + (hi - lo) * (i + 0.5) / steps;
    cum[i + 1] = cum[i] + density(x);
  }
  std::vector<double> out(static_cast<size_t>(n));
  const int denom = periodic ? n : n - 1;
  for (int k = 0; k < n; ++k) {
    const double target = cum[steps] * k / std::max(denom, 1);
    const auto it = std::lower_bound(cum.begin(), cum.end(), target);
    int i = static_cast<int>(it - cum.begin());
    i = std::clamp(i, 1, steps);
    const double f = (target - cum[i - 1]) / std::max(cum[i] - cum[i - 1], 1e-300);
    out[static_cast<size_t>(k)] = lo + (hi - lo) * (i - 1 + f) / steps;
  }
  out.front() = lo;
  if (!periodic) out.back() = hi;
  return out;
}

enum Mat : uint16_t { kSkin, kLips, kBrow, kSclera, kIris, kPupil, kTeeth, kMouth, kMatCount };

}  // namespace

double Face::mouth_profile(double x) const {
  const double u = std::abs(x) / params.mouth_w;
  if (u >= 1.0) return 0.0;
  const double c = std::cos(0.5 * M_PI * u);
  return std::sqrt(c);  // stays open to near the corners
}

Eigen::Vector3d Face::eye_rotation_delta(int v, int eye, const Eigen::Vector3d& axis,
                                         double degrees) const {
  const Part want = eye == 0 ? Part::kEyeLeft : Part::kEyeRight;
  if (info[v].part != want) return Eigen::Vector3d::Zero();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  const Eigen::Vector3d& c = eye_center[eye];
  return R * (positions[v] - c) + c - positions[v];
}

Eigen::Vector3d Face::jaw_rotation_delta(int v, double degrees) const {
  const double w = jaw_weight[v];
  if (w == 0.0) return Eigen::Vector3d::Zero();
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return w * (R * (positions[v] - jaw_pivot) + jaw_pivot - positions[v]);
}

namespace {

constexpr double kLidOpenSlope = 0.3;  // how fast the lid rises off the eyeball outside the opening
constexpr double kLidClosed = 0.2;     // closed lid thickness over the eyeball
constexpr double kBlendIn = 1.15, kBlendOut = 1.85;

// Where the skin of the socket of `eye` sits (z) at (x, y) for a lid offset function; returns
// false outside the eyeball's footprint.
struct Socket {
  Eigen::Vector3d c;
  double r, w, h;
  // *blend: 0 where the socket shape applies .. 1 where the skin is the head's own surface; it
  // reaches 1 before the edge of the eyeball's footprint so the skin stays continuous.
  bool ell_at(double x, double y, double* ell, double* sphere_z, double* blend) const {
    const double dx = x - c.x(), dy = y - c.y();
    const double d2 = dx * dx + dy * dy;
    if (d2 >= r * r * 0.98) return false;
    *sphere_z = c.z() + std::sqrt(r * r - d2);
    // Almond: a little narrower towards the outer corner and flatter below.
    const double hy = dy > 0 ? h : h * 0.9;
    *ell = (dx / w) * (dx / w) + (dy / hy) * (dy / hy);
    *blend =
        std::max(smoothstep(kBlendIn, kBlendOut, *ell), smoothstep(0.55 * r * r, 0.9 * r * r, d2));
    return true;
  }
};

}  // namespace

Eigen::Vector3d Face::blink_delta(int v, int eye) const {
  if (info[v].part != Part::kHead) return Eigen::Vector3d::Zero();
  const FaceParams& p = params;
  Socket s{eye_center[eye], p.eye_radius, p.eye_open_w, p.eye_open_h};
  const Eigen::Vector3d& q = positions[v];
  // Only the skin in front of the eye: the back of the head shares the socket's (x, y).
  if (q.z() < s.c.z()) return Eigen::Vector3d::Zero();
  double ell, sz, b;
  if (!s.ell_at(q.x(), q.y(), &ell, &sz, &b)) return Eigen::Vector3d::Zero();
  if (b >= 1.0) return Eigen::Vector3d::Zero();
  // Closed: the lid lies on the eyeball everywhere inside the opening.
  const double closed = sz + kLidClosed + kLidOpenSlope * std::max(0.0, ell - 1.0);
  const double target = (1.0 - b) * closed + b * q.z();
  const double dz = std::max(0.0, target - q.z());
  // The upper lid comes down more than the lower one comes up.
  const double dy = q.y() - s.c.y();
  const double sweep =
      -0.25 * p.eye_open_h * (1.0 - b) * (dy > 0 ? 1.0 : -0.3) * std::max(0.0, 1.0 - ell);
  return Eigen::Vector3d(0.0, sweep, dz);
}

Face build_face(const FaceParams& p) {
  Face face;
  face.params = p;
  const double theta0 = 0.05;
  const double theta_m = std::acos(std::clamp(p.mouth_y / p.ry, -1.0, 1.0));
  const double theta_brow = std::acos(std::clamp((p.brow_y + 1.2) / p.ry, -1.0, 1.0));
  const double theta_chin = std::acos(std::clamp(p.chin_y / p.ry, -1.0, 1.0));
  const double theta_max = 2.85;
  auto row_density = [&](double th) {
    return 1.0 + p.face_density * smoothstep(theta_brow - 0.25, theta_brow, th) *
                     (1.0 - smoothstep(theta_m + 0.05, theta_m + 0.35, th));
  };
  std::vector<double> top = warp_samples(p.rows_top, theta0, theta_m, false, row_density);
  std::vector<double> bottom =
      warp_samples(p.rows_bottom + 1, theta_m, theta_max, false, row_density);
  const double eps = 1e-4;         // collapsed band spacing (radians)
  std::vector<double> rows = top;  // last = theta_m: the upper lip row
  const int upper_row = static_cast<int>(rows.size()) - 1;
  for (int k = 1; k <= p.band_rows; ++k) rows.push_back(theta_m + eps * k);
  const int lower_row = static_cast<int>(rows.size()) - 1;
  const double shift = eps * p.band_rows;
  for (size_t k = 1; k < bottom.size(); ++k)
    rows.push_back(bottom[k] + shift * (1.0 - (bottom[k] - theta_m) / (theta_max - theta_m)));
  const int nrows = static_cast<int>(rows.size());
  std::vector<double> cols = warp_samples(p.columns, -M_PI, M_PI, true, [&](double a) {
    return 1.0 + p.face_density * gauss(a * a, 0.55);
  });
  // Make the columns exactly symmetric about the front (a = 0).
  const int nc = p.columns;
  for (int i = 1; i < nc / 2; ++i) {
    const double m =
        0.5 * (cols[static_cast<size_t>(nc / 2 + i)] - cols[static_cast<size_t>(nc / 2 - i)]);
    cols[static_cast<size_t>(nc / 2 + i)] = m;
    cols[static_cast<size_t>(nc / 2 - i)] = -m;
  }
  cols[static_cast<size_t>(nc / 2)] = 0.0;
  cols[0] = -M_PI;

  auto base_point = [&](double a, double th) {
    const double st = std::sin(th), ct = std::cos(th);
    const double y = p.ry * ct;
    double sx = 1.0 - p.jaw_narrow * smoothstep(p.eye_y, p.chin_y, y);
    const double neck = smoothstep(theta_chin - 0.1, theta_max, th);
    sx *= 1.0 - 0.42 * neck;
    double sz = 1.0 - 0.40 * neck;
    return Eigen::Vector3d(p.rx * st * std::sin(a) * sx, y, p.rz * st * std::cos(a) * sz);
  };
  // Displacement of the face features (z forward, weighted to the front).
  auto features = [&](const Eigen::Vector3d& b, double a) {
    const double x = b.x(), y = b.y();
    const double front = smoothstep(0.15, 0.75, std::cos(a));
    double dz = 0.0;
    // Nose: bridge, tip, alae.
    const double bridge_c = 0.5 * (p.eye_y + p.nose_y), bridge_h = 0.5 * (p.eye_y - p.nose_y);
    dz += 0.55 * p.nose_len * gauss(x * x, 0.55 * p.nose_w) *
          gauss((y - bridge_c) * (y - bridge_c), 0.65 * bridge_h);
    dz += p.nose_len * gauss(x * x + (y - p.nose_y) * (y - p.nose_y) * 1.4, 0.8 * p.nose_w);
    for (double sgn : {-1.0, 1.0}) {
      const double ax = x - sgn * 1.15 * p.nose_w, ay = y - (p.nose_y - 0.25);
      dz += 0.35 * p.nose_len * gauss(ax * ax + ay * ay, 0.55 * p.nose_w);
    }
    // Brow ridge.
    dz += p.brow_ridge * gauss((y - p.brow_y) * (y - p.brow_y), 0.6) *
          (1.0 - smoothstep(4.0, 5.6, std::abs(x)));
    // Cheekbones.
    for (double sgn : {-1.0, 1.0}) {
      const double cx = x - sgn * (p.eye_x + 0.8), cy = y - (p.eye_y - 2.2);
      dz += p.cheek * gauss(cx * cx + cy * cy, 1.5);
    }
    // Lips.
    const double lip_x = 1.0 - smoothstep(0.7 * p.mouth_w, 1.25 * p.mouth_w, std::abs(x));
    dz += lip_x * p.lip_full * gauss((y - p.mouth_y - 0.32) * (y - p.mouth_y - 0.32), 0.32);
    dz += lip_x * 1.1 * p.lip_full * gauss((y - p.mouth_y + 0.42) * (y - p.mouth_y + 0.42), 0.36);
    // Chin.
    dz += p.chin * gauss(x * x * 0.6 + (y - p.chin_y) * (y - p.chin_y), 1.2);
    Eigen::Vector3d d(0.0, 0.0, front * dz);
    // Ears: radial ridges at the sides.
    const double side = std::abs(std::abs(a) - 0.5 * M_PI);
    const double ey = y - 0.5 * (p.eye_y + p.nose_y);
    const double ear = p.ears * gauss(side * side, 0.10) * gauss(ey * ey, 1.6);
    d += ear * Eigen::Vector3d(std::sin(a), 0.0, 0.2 * std::cos(a));
    return d;
  };

  face.materials.resize(kMatCount);
  face.materials[kSkin] = Material{"skin", p.skin, 0.15f, 16.0f};
  face.materials[kLips] = Material{"lips", p.lips, 0.25f, 24.0f};
  face.materials[kBrow] = Material{"brow", p.brow, 0.05f, 8.0f};
  face.materials[kSclera] = Material{"sclera", {0.93f, 0.92f, 0.89f}, 0.6f, 64.0f};
  face.materials[kIris] = Material{"iris", p.iris, 0.6f, 64.0f};
  face.materials[kPupil] = Material{"pupil", {0.02f, 0.02f, 0.025f}, 0.8f, 96.0f};
  face.materials[kTeeth] = Material{"teeth", {0.93f, 0.90f, 0.82f}, 0.4f, 48.0f};
  face.materials[kMouth] = Material{"mouth", {0.22f, 0.04f, 0.05f}, 0.05f, 8.0f};

  // Eye centres: the eyeball's front sits just behind the unsocketed skin.
  for (int e = 0; e < 2; ++e) {
    const double ex = e == 0 ? p.eye_x : -p.eye_x;
    // Find the azimuth / polar angle whose base point is at (ex, eye_y) on the front.
    const double th = std::acos(std::clamp(p.eye_y / p.ry, -1.0, 1.0));
    double a = std::asin(std::clamp(ex / (p.rx * std::sin(th)), -1.0, 1.0));
    for (int it = 0; it < 20; ++it) {  // the jaw narrowing changes x slightly
      const Eigen::Vector3d b = base_point(a, th);
      a += (ex - b.x()) / (p.rx * std::sin(th) * std::cos(a) + 1e-9);
    }
    const Eigen::Vector3d b = base_point(a, th);
    const double skin_z = b.z() + features(b, a).z();
    face.eye_center[e] = Eigen::Vector3d(ex, p.eye_y, skin_z - p.eye_radius + 0.05);
  }
  Socket sockets[2] = {{face.eye_center[0], p.eye_radius, p.eye_open_w, p.eye_open_h},
                       {face.eye_center[1], p.eye_radius, p.eye_open_w, p.eye_open_h}};

  // Head vertices.
  auto vid = [&](int r, int c) { return r * nc + ((c % nc) + nc) % nc; };
  for (int r = 0; r < nrows; ++r) {
    for (int c = 0; c < nc; ++c) {
      const double a = cols[static_cast<size_t>(c)], th = rows[static_cast<size_t>(r)];
      const Eigen::Vector3d b = base_point(a, th);
      Eigen::Vector3d q = b + features(b, a);
      for (const Socket& s : sockets) {
        double ell, sz, bl;
        if (std::cos(a) > 0.2 && s.ell_at(q.x(), q.y(), &ell, &sz, &bl)) {
          const double socket = sz + kLidOpenSlope * (ell - 1.0);
          q.z() = (1.0 - bl) * socket + bl * std::max(q.z(), socket);
        }
      }
      VertexInfo vi;
      vi.part = Part::kHead;
      vi.base = b;
      vi.azimuth = a;
      if (r <= upper_row) {
        vi.upper = 1.0;
      } else if (r >= lower_row) {
        vi.upper = 0.0;
      } else {
        vi.band = true;
        vi.band_t = double(r - upper_row) / double(lower_row - upper_row);
        vi.upper = 1.0 - vi.band_t;
      }
      face.positions.push_back(q);
      face.info.push_back(vi);
    }
  }
  const int crown = static_cast<int>(face.positions.size());
  face.positions.push_back(Eigen::Vector3d(0.0, p.ry, 0.0));
  face.info.push_back(
      VertexInfo{Part::kHead, Eigen::Vector3d(0.0, p.ry, 0.0), 0.0, 1.0, false, 0.0});
  const int bottom_v = static_cast<int>(face.positions.size());
  {
    Eigen::Vector3d b = base_point(0.0, theta_max);
    b.z() = 0.0;
    b.y() -= 0.3;
    face.positions.push_back(b);
    face.info.push_back(VertexInfo{Part::kHead, b, 0.0, 0.0, false, 0.0});
  }
  // Which material a head face gets, from its base centroid.
  auto head_material = [&](const Eigen::Vector3d& bc, double a, bool band_face) -> uint16_t {
    if (std::cos(a) < 0.3) return kSkin;
    const double x = bc.x(), y = bc.y();
    if (band_face && std::abs(x) < p.mouth_w) return kMouth;
    for (double sgn : {-1.0, 1.0}) {
      const double u = (x - sgn * p.eye_x) / 1.75;
      if (std::abs(u) < 1.0) {
        const double arch = p.brow_y + 0.35 * (1.0 - u * u) - 0.15 * sgn * (x > 0 ? u : -u);
        if (std::abs(y - arch) < 0.2 + 0.12 * (1.0 - std::abs(u))) return kBrow;
      }
    }
    const double ux = x / (1.08 * p.mouth_w);
    const double uy = (y - p.mouth_y) / (y > p.mouth_y ? 0.62 : 0.85);
    if (ux * ux + uy * uy < 1.0) return kLips;
    return kSkin;
  };
  auto add_tri = [&](int i0, int i1, int i2, uint16_t m) {
    face.triangles.push_back({i0, i1, i2});
    face.face_material.push_back(m);
  };
  for (int r = 0; r + 1 < nrows; ++r) {
    const bool band_face = r >= upper_row && r < lower_row;
    for (int c = 0; c < nc; ++c) {
      const int v00 = vid(r, c), v01 = vid(r, c + 1), v10 = vid(r + 1, c), v11 = vid(r + 1, c + 1);
      const Eigen::Vector3d bc = 0.25 * (face.info[v00].base + face.info[v01].base +
                                         face.info[v10].base + face.info[v11].base);
      double a0 = cols[static_cast<size_t>(c)];
      double a1 = c + 1 < nc ? cols[static_cast<size_t>(c + 1)] : M_PI;
      const uint16_t m = head_material(bc, 0.5 * (a0 + a1), band_face);
      // Outward orientation: columns go -pi..pi (towards +x at the front), rows go down.
      add_tri(v00, v10, v11, m);
      add_tri(v00, v11, v01, m);
    }
  }
  for (int c = 0; c < nc; ++c) add_tri(crown, vid(0, c), vid(0, c + 1), kSkin);
  for (int c = 0; c < nc; ++c) add_tri(bottom_v, vid(nrows - 1, c + 1), vid(nrows - 1, c), kSkin);

  // Eyeballs: UV spheres with the pole forward; iris and pupil caps.
  const int eye_rings = 16, eye_segs = 28;
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector3d& c = face.eye_center[e];
    const int first = static_cast<int>(face.positions.size());
    const Part part = e == 0 ? Part::kEyeLeft : Part::kEyeRight;
    face.positions.push_back(c + Eigen::Vector3d(0, 0, p.eye_radius));
    face.info.push_back(VertexInfo{part, c, 0.0, 1.0, false, 0.0});
    for (int i = 1; i <= eye_rings; ++i) {
      // Rings from the front pole, finer near the iris.
      const double t = double(i) / eye_rings;
      const double phi = M_PI * (0.75 * t * t + 0.25 * t);
      for (int j = 0; j < eye_segs; ++j) {
        const double ang = 2.0 * M_PI * j / eye_segs;
        Eigen::Vector3d d(std::sin(phi) * std::cos(ang), std::sin(phi) * std::sin(ang),
                          std::cos(phi));
        face.positions.push_back(c + p.eye_radius * d);
        face.info.push_back(VertexInfo{part, c, 0.0, 1.0, false, 0.0});
      }
    }
    auto ring = [&](int i, int j) { return first + 1 + (i - 1) * eye_segs + (j % eye_segs); };
    auto mat_for = [&](int i) -> uint16_t {
      const double t = (i - 0.5) / eye_rings;
      const double phi = M_PI * (0.75 * t * t + 0.25 * t);
      return phi < 0.17 ? kPupil : (phi < 0.42 ? kIris : kSclera);
    };
    for (int j = 0; j < eye_segs; ++j) add_tri(first, ring(1, j), ring(1, j + 1), mat_for(1));
    for (int i = 1; i < eye_rings; ++i) {
      const uint16_t m = mat_for(i + 1);
      for (int j = 0; j < eye_segs; ++j) {
        add_tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), m);
        add_tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1), m);
      }
    }
  }

  // Teeth: two curved strips behind the lips, following the face's arch.
  face.jaw_pivot = Eigen::Vector3d(0.0, p.mouth_y + 3.2, -0.2 * p.rz);
  auto lip_front_z = [&](double x) {
    const double th = theta_m;
    double a = std::asin(std::clamp(x / (p.rx * std::sin(th)), -1.0, 1.0));
    const Eigen::Vector3d b = base_point(a, th);
    return b.z() + features(b, a).z();
  };
  const int tcols = 24;
  for (int upper = 1; upper >= 0; --upper) {
    const Part part = upper ? Part::kTeethUpper : Part::kTeethLower;
    const double y0 = upper ? p.mouth_y + 0.1 : p.mouth_y - 0.55;
    const double y1 = upper ? p.mouth_y - 0.42 : p.mouth_y - 0.12;
    const double back = upper ? 0.55 : 0.75;
    const int first = static_cast<int>(face.positions.size());
    for (int r = 0; r < 3; ++r) {
      const double y = y0 + (y1 - y0) * r / 2.0;
      for (int c = 0; c <= tcols; ++c) {
        const double u = -1.0 + 2.0 * c / tcols;
        const double x = 0.82 * p.mouth_w * u;
        const double z = lip_front_z(x) - back - 0.9 * u * u;
        face.positions.push_back(Eigen::Vector3d(x, y, z));
        face.info.push_back(
            VertexInfo{part, Eigen::Vector3d(x, y, z), 0.0, upper ? 1.0 : 0.0, false, 0.0});
      }
    }
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < tcols; ++c) {
        const int v00 = first + r * (tcols + 1) + c, v01 = v00 + 1;
        const int v10 = v00 + (tcols + 1), v11 = v10 + 1;
        if (upper) {
          add_tri(v00, v10, v11, kTeeth);
          add_tri(v00, v11, v01, kTeeth);
        } else {
          add_tri(v00, v11, v10, kTeeth);
          add_tri(v00, v01, v11, kTeeth);
        }
      }
  }

  // Jaw weights: the lower face below the mouth line (a step at the mouth, a smooth blend beyond
  // its corners), fading towards the back of the head and down the neck; the lower teeth.
  face.jaw_weight.assign(face.positions.size(), 0.0);
  for (size_t v = 0; v < face.positions.size(); ++v) {
    const VertexInfo& vi = face.info[v];
    if (vi.part == Part::kTeethLower) {
      face.jaw_weight[v] = 1.0;
      continue;
    }
    if (vi.part != Part::kHead) continue;
    const double x = vi.base.x(), y = vi.base.y();
    const double prof = face.mouth_profile(x);
    const double step = 1.0 - vi.upper;
    const double smooth = smoothstep(p.mouth_y + 1.6, p.mouth_y - 1.2, y);
    double w = prof * step + (1.0 - prof) * smooth;
    if (static_cast<int>(v) == crown) w = 0.0;
    w *= smoothstep(-0.45, 0.25, std::cos(vi.azimuth));
    w *= 1.0 - smoothstep(p.chin_y - 0.8, p.chin_y - 4.0, y);
    face.jaw_weight[v] = w;
  }
  return face;
}

void add_shape(Rig& rig, const Face& face, const std::string& name,
               const std::function<Eigen::Vector3d(int)>& delta) {
  Blendshape b;
  b.name = name;
  for (size_t v = 0; v < face.positions.size(); ++v) {
    const Eigen::Vector3d d = delta(static_cast<int>(v));
    if (d.cwiseAbs().maxCoeff() > 1e-7) {
      b.vertices.push_back(static_cast<uint32_t>(v));
      b.deltas.push_back(d.cast<float>());
    }
  }
  rig.shapes.push_back(std::move(b));
}

Mesh face_mesh(const Face& face) {
  Mesh m;
  TriMesh& tm = m.trimesh;
  tm.request_vertex_normals();
  tm.request_face_normals();
  std::vector<TriMesh::VertexHandle> vh;
  vh.reserve(face.positions.size());
  for (const Eigen::Vector3d& q : face.positions)
    vh.push_back(tm.add_vertex(TriMesh::Point(float(q.x()), float(q.y()), float(q.z()))));
  std::vector<uint16_t> kept;
  for (size_t f = 0; f < face.triangles.size(); ++f) {
    const auto& t = face.triangles[f];
    const auto fh = tm.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    if (!fh.is_valid())
      throw InputError("builtin:" + face.params.name, "face " + std::to_string(f),
                       "the generated mesh is not manifold");
    kept.push_back(face.face_material[f]);
  }
  m.face_material = std::move(kept);
  m.materials = face.materials;
  tm.update_normals();
  return m;
}

}  // namespace rig::builtin_detail
