// The built-in "actor": a human head with ARKit-named blendshapes and no controls.
#include <cmath>
#include <cstdlib>

#include "builtin_face.h"
#include "rig/builtin.h"
#include "rig/error.h"
#include "rig/rig_io.h"

namespace rig {

using builtin_detail::add_shape;
using builtin_detail::Face;
using builtin_detail::gauss;
using builtin_detail::Part;
using builtin_detail::smoothstep;
using V3 = Eigen::Vector3d;

namespace builtin_detail {

// Shapes shared by both faces (the character drives them through its controls). `side` is +1 for
// the face's left (+x), -1 for its right. Names are chosen by the caller.
V3 smile_delta(const Face& f, int v, double side) {
  const auto& vi = f.info[v];
  if (vi.part != Part::kHead) return V3::Zero();
  const auto& p = f.params;
  const double x = vi.base.x(), y = vi.base.y();
  if (x * side < -0.3 * p.mouth_w || std::cos(vi.azimuth) < 0.0) return V3::Zero();
  const double cx = x - side * p.mouth_w, cy = y - p.mouth_y;
  const double g = gauss(cx * cx + cy * cy * 1.3, 1.25);
  const double cheek = gauss((x - side * (p.mouth_w + 1.2)) * (x - side * (p.mouth_w + 1.2)) +
                                 (y - p.mouth_y - 2.0) * (y - p.mouth_y - 2.0),
                             1.3);
  return V3(side * 0.55 * g, 0.75 * g + 0.3 * cheek, -0.35 * g + 0.35 * cheek);
}

V3 frown_delta(const Face& f, int v, double side) {
  const auto& vi = f.info[v];
  if (vi.part != Part::kHead) return V3::Zero();
  const auto& p = f.params;
  const double x = vi.base.x(), y = vi.base.y();
  if (x * side < -0.3 * p.mouth_w || std::cos(vi.azimuth) < 0.0) return V3::Zero();
  const double cx = x - side * p.mouth_w, cy = y - p.mouth_y + 0.2;
  const double g = gauss(cx * cx + cy * cy, 1.1);
  return V3(side * 0.1 * g, -0.6 * g, -0.1 * g);
}

V3 brow_delta(const Face& f, int v, double side, double inner, double outer, double down) {
  const auto& vi = f.info[v];
  if (vi.part != Part::kHead || std::cos(vi.azimuth) < 0.2) return V3::Zero();
  const auto& p = f.params;
  const double x = vi.base.x(), y = vi.base.y();
  if (x * side < 0.0) return V3::Zero();
  const double ax = std::abs(x);
  const double u = (ax - p.eye_x) / 1.9;  // -1 inner .. +1 outer
  const double gy = gauss((y - p.brow_y) * (y - p.brow_y), 0.9) *
                    (1.0 - smoothstep(-0.2, 1.4, p.eye_y + 0.4 - y) * (y < p.brow_y ? 1.0 : 0.0));
  const double inner_w = gauss((u + 0.8) * (u + 0.8), 0.55);
  const double outer_w = gauss((u - 0.8) * (u - 0.8), 0.55);
  const double all_w = gauss(u * u, 0.9);
  double dy = 0.6 * (inner * inner_w + outer * outer_w) - 0.45 * down * all_w;
  double dx = -side * 0.25 * down * all_w * (1.0 - 0.5 * (u + 1.0));
  double dz = 0.12 * down * all_w;
  return gy * V3(dx, dy, dz);
}

V3 cavity_delta(const Face& f, int v) {
  // The mouth band sinks into the head (pairs with a jaw opening).
  const auto& vi = f.info[v];
  // The band's rows go round the head; only its front is the mouth.
  if (!vi.band || std::cos(vi.azimuth) < 0.0) return V3::Zero();
  const double prof = f.mouth_profile(vi.base.x());
  return V3(0.0, 0.0, -2.2 * prof * std::sin(M_PI * vi.band_t));
}

V3 pucker_delta(const Face& f, int v, double funnel) {
  const auto& vi = f.info[v];
  if (vi.part == Part::kEyeLeft || vi.part == Part::kEyeRight) return V3::Zero();
  const auto& p = f.params;
  const double x = vi.base.x(), y = vi.base.y();
  if (vi.part == Part::kHead && std::cos(vi.azimuth) < 0.0) return V3::Zero();
  const double g =
      gauss(x * x / (p.mouth_w * p.mouth_w) * 1.4 + (y - p.mouth_y) * (y - p.mouth_y) / 1.2, 0.6);
  V3 d(-0.45 * x * g, 0.0, 0.7 * g);
  if (funnel > 0.0 && vi.part == Part::kHead) {
    const double prof = f.mouth_profile(x * 1.2);
    d.y() += funnel * 0.35 * prof * (vi.upper - (1.0 - vi.upper));
    d.z() += funnel * 0.2 * g;
  }
  return d;
}

}  // namespace builtin_detail

Rig builtin_actor() {
  using namespace builtin_detail;
  FaceParams p;
  p.name = "actor";
  const Face f = build_face(p);
  Rig rig;
  rig.name = "actor";
  rig.source = "builtin:actor";
  rig.neutral_mesh = face_mesh(f);
  const double jd = p.jaw_degrees;
  const V3 ux = V3::UnitX(), uy = V3::UnitY();
  // The skin of the face: the head's front half (the shapes' footprints are in x and y, which the
  // back of the head shares).
  auto head = [&](int v) -> bool {
    return f.info[v].part == Part::kHead && std::cos(f.info[v].azimuth) >= 0.0;
  };

  add_shape(rig, f, "jawOpen",
            [&](int v) -> V3 { return f.jaw_rotation_delta(v, jd) + cavity_delta(f, v); });
  add_shape(rig, f, "jawForward", [&](int v) -> V3 { return f.jaw_weight[v] * V3(0, 0, 0.55); });
  add_shape(rig, f, "jawLeft", [&](int v) -> V3 { return f.jaw_weight[v] * V3(0.7, 0, 0); });
  add_shape(rig, f, "jawRight", [&](int v) -> V3 { return f.jaw_weight[v] * V3(-0.7, 0, 0); });
  add_shape(rig, f, "mouthClose", [&](int v) -> V3 {
    if (!head(v)) return V3::Zero();
    const double y = f.info[v].base.y();
    const double g = gauss((y - p.mouth_y) * (y - p.mouth_y), 0.8);
    return V3(-(1.0 - f.info[v].upper) * g * f.jaw_rotation_delta(v, jd) * 0.9);
  });
  add_shape(rig, f, "mouthFunnel", [&](int v) -> V3 { return pucker_delta(f, v, 1.0); });
  add_shape(rig, f, "mouthPucker", [&](int v) -> V3 { return pucker_delta(f, v, 0.0); });
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    const std::string lr = s == 0 ? "Left" : "Right";
    add_shape(rig, f, "mouth" + lr, [&](int v) -> V3 {
      if (!head(v) && f.info[v].part != Part::kTeethLower) return V3::Zero();
      const double x = f.info[v].base.x(), y = f.info[v].base.y();
      const double g =
          gauss(x * x / (p.mouth_w * p.mouth_w) + (y - p.mouth_y) * (y - p.mouth_y) / 1.5, 0.7);
      return V3(side * 0.7 * g, 0, 0);
    });
    add_shape(rig, f, "mouthSmile" + lr, [&](int v) -> V3 { return smile_delta(f, v, side); });
    add_shape(rig, f, "mouthFrown" + lr, [&](int v) -> V3 { return frown_delta(f, v, side); });
    add_shape(rig, f, "mouthStretch" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const double x = f.info[v].base.x(), y = f.info[v].base.y();
      if (x * side < 0) return V3::Zero();
      const double cx = x - side * p.mouth_w, cy = y - p.mouth_y;
      const double g = gauss(cx * cx + cy * cy, 1.2);
      return V3(side * 0.5 * g, -0.2 * g, -0.15 * g);
    });
    add_shape(rig, f, "mouthUpperUp" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const double x = f.info[v].base.x(), y = f.info[v].base.y();
      const double cx = x - side * 0.45 * p.mouth_w;
      const double g = gauss(cx * cx, 0.6 * p.mouth_w) *
                       gauss((y - p.mouth_y - 0.3) * (y - p.mouth_y - 0.3), 0.7);
      return V3(0, 0.45 * g * f.info[v].upper * f.mouth_profile(x), 0.05 * g);
    });
    add_shape(rig, f, "mouthLowerDown" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const double x = f.info[v].base.x(), y = f.info[v].base.y();
      const double cx = x - side * 0.45 * p.mouth_w;
      const double g = gauss(cx * cx, 0.6 * p.mouth_w) *
                       gauss((y - p.mouth_y + 0.4) * (y - p.mouth_y + 0.4), 0.8);
      return V3(0, -0.45 * g * (1.0 - f.info[v].upper) * f.mouth_profile(x), 0.05 * g);
    });
    add_shape(rig, f, "browDown" + lr,
              [&](int v) -> V3 { return brow_delta(f, v, side, 0, 0, 1); });
    add_shape(rig, f, "browOuterUp" + lr,
              [&](int v) -> V3 { return brow_delta(f, v, side, 0, 1, 0); });
    add_shape(rig, f, "cheekSquint" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const double cx = f.info[v].base.x() - side * (p.eye_x + 0.3);
      const double cy = f.info[v].base.y() - (p.eye_y - 1.6);
      const double g = gauss(cx * cx + cy * cy, 0.9);
      return V3(0, 0.3 * g, 0.12 * g);
    });
    add_shape(rig, f, "noseSneer" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const double cx = f.info[v].base.x() - side * 1.1 * p.nose_w;
      const double cy = f.info[v].base.y() - (p.nose_y + 0.1);
      const double g = gauss(cx * cx + cy * cy, 0.6);
      return V3(side * 0.05 * g, 0.3 * g, 0.05 * g);
    });
    const int eye = s;
    add_shape(rig, f, "eyeBlink" + lr, [&](int v) -> V3 { return f.blink_delta(v, eye); });
    add_shape(rig, f, "eyeSquint" + lr, [&](int v) -> V3 {
      V3 d = f.blink_delta(v, eye);
      if (f.positions[v].y() > f.eye_center[eye].y() + 0.1)
        d *= 0.15;
      else
        d *= 0.45;
      return d;
    });
    add_shape(rig, f, "eyeWide" + lr, [&](int v) -> V3 {
      if (!head(v)) return V3::Zero();
      const V3& c = f.eye_center[eye];
      const double dx = f.positions[v].x() - c.x(), dy = f.positions[v].y() - c.y();
      if (dy < 0) return V3::Zero();
      const double g = gauss(dx * dx + dy * dy * 2.0, 0.8);
      return V3(0, 0.25 * g, -0.05 * g);
    });
    // Look directions: "in" turns towards the nose (-x for the left eye), up is +y.
    const double in_sign = -side;
    add_shape(rig, f, "eyeLookIn" + lr,
              [&](int v) -> V3 { return f.eye_rotation_delta(v, eye, uy, 24.0 * in_sign); });
    add_shape(rig, f, "eyeLookOut" + lr,
              [&](int v) -> V3 { return f.eye_rotation_delta(v, eye, uy, -24.0 * in_sign); });
    add_shape(rig, f, "eyeLookUp" + lr,
              [&](int v) -> V3 { return f.eye_rotation_delta(v, eye, ux, -18.0); });
    add_shape(rig, f, "eyeLookDown" + lr,
              [&](int v) -> V3 { return f.eye_rotation_delta(v, eye, ux, 18.0); });
  }
  add_shape(rig, f, "browInnerUp", [&](int v) -> V3 {
    return brow_delta(f, v, 1.0, 1, 0, 0) + brow_delta(f, v, -1.0, 1, 0, 0);
  });
  add_shape(rig, f, "cheekPuff", [&](int v) -> V3 {
    if (!head(v)) return V3::Zero();
    const double x = f.info[v].base.x(), y = f.info[v].base.y();
    const double ax = std::abs(x) - (p.mouth_w + 1.3), ay = y - (p.mouth_y + 0.6);
    const double g = gauss(ax * ax + ay * ay, 1.3);
    return V3((x > 0 ? 1.0 : -1.0) * 0.55 * g, 0, 0.2 * g);
  });
  rig.index();
  return rig;
}

std::string rig_data_dir() {
  if (const char* env = std::getenv("RIGMAP_RIG_DATA_DIR"); env && *env) return env;
  return RIGMAP_RIG_DATA;
}

Rig builtin_ict_actor() {
  Rig rig = read_rig_json(rig_data_dir() + "/ict-actor/ict-actor.rig.json");
  rig.source = "builtin:ict-actor";
  return rig;
}

Rig builtin_ict_character() {
  Rig rig = read_rig_json(rig_data_dir() + "/ict-character/ict-character.rig.json");
  rig.source = "builtin:ict-character";
  return rig;
}

Rig builtin_rig(const std::string& name) {
  if (name == "actor") return builtin_actor();
  if (name == "character") return builtin_character();
  if (name == "ict-actor") return builtin_ict_actor();
  if (name == "ict-character") return builtin_ict_character();
  throw InputError("builtin:" + name, "",
                   "unknown built-in face (expected builtin:ict-character, builtin:ict-actor, "
                   "builtin:actor or builtin:character)");
}

}  // namespace rig
