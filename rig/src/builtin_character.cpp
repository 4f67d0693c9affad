// The built-in "character": a stylised head with a slider/handle rig (controls that are not
// ARKit-named), a jaw joint with a corrective and eye joints.
#include <cmath>

#include "builtin_face.h"
#include "rig/builtin.h"

namespace rig {

namespace builtin_detail {
Eigen::Vector3d smile_delta(const Face& f, int v, double side);
Eigen::Vector3d frown_delta(const Face& f, int v, double side);
Eigen::Vector3d brow_delta(const Face& f, int v, double side, double inner, double outer,
                           double down);
Eigen::Vector3d cavity_delta(const Face& f, int v);
Eigen::Vector3d pucker_delta(const Face& f, int v, double funnel);
}  // namespace builtin_detail

Rig builtin_character() {
  using namespace builtin_detail;
  using V3 = Eigen::Vector3d;
  FaceParams p;
  p.name = "character";
  p.columns = 128;
  p.rows_top = 64;
  p.rows_bottom = 24;
  p.band_rows = 5;
  p.rx = 8.6;
  p.ry = 10.4;
  p.rz = 9.2;
  p.jaw_narrow = 0.30;
  p.eye_x = 3.3;
  p.eye_y = 1.0;
  p.eye_radius = 1.75;
  p.eye_open_w = 1.28;
  p.eye_open_h = 0.78;
  p.brow_y = 3.0;
  p.nose_y = -1.5;
  p.nose_len = 1.3;
  p.nose_w = 0.85;
  p.mouth_y = -4.1;
  p.mouth_w = 2.7;
  p.lip_full = 0.35;
  p.chin_y = -6.9;
  p.chin = 0.35;
  p.cheek = 0.9;
  p.brow_ridge = 0.3;
  p.ears = 1.6;
  p.face_density = 1.8;
  p.skin = {0.93f, 0.70f, 0.52f};
  p.lips = {0.80f, 0.36f, 0.30f};
  p.brow = {0.45f, 0.22f, 0.08f};
  p.iris = {0.30f, 0.55f, 0.25f};
  p.jaw_degrees = 16.0;
  const Face f = build_face(p);

  Rig rig;
  rig.name = "character";
  rig.source = "builtin:character";
  rig.neutral_mesh = face_mesh(f);
  add_shape(rig, f, "jaw_cavity", [&](int v) -> V3 { return cavity_delta(f, v); });
  add_shape(rig, f, "smile_L", [&](int v) -> V3 { return smile_delta(f, v, 1.0); });
  add_shape(rig, f, "smile_R", [&](int v) -> V3 { return smile_delta(f, v, -1.0); });
  add_shape(rig, f, "frown_L", [&](int v) -> V3 { return frown_delta(f, v, 1.0); });
  add_shape(rig, f, "frown_R", [&](int v) -> V3 { return frown_delta(f, v, -1.0); });
  add_shape(rig, f, "brow_up_L", [&](int v) -> V3 { return brow_delta(f, v, 1.0, 1, 1, 0); });
  add_shape(rig, f, "brow_up_R", [&](int v) -> V3 { return brow_delta(f, v, -1.0, 1, 1, 0); });
  add_shape(rig, f, "brow_down_L", [&](int v) -> V3 { return brow_delta(f, v, 1.0, 0, 0, 1); });
  add_shape(rig, f, "brow_down_R", [&](int v) -> V3 { return brow_delta(f, v, -1.0, 0, 0, 1); });
  add_shape(rig, f, "lid_close_L", [&](int v) -> V3 { return f.blink_delta(v, 0); });
  add_shape(rig, f, "lid_close_R", [&](int v) -> V3 { return f.blink_delta(v, 1); });
  add_shape(rig, f, "pucker", [&](int v) -> V3 { return pucker_delta(f, v, 0.0); });
  // Correctives: an open smile pulls the corners further up and back.
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    add_shape(rig, f, s == 0 ? "smile_open_L" : "smile_open_R", [&](int v) -> V3 {
      return V3(0.25 * side, 0.25, -0.15).cwiseProduct(V3::Ones()) * smile_delta(f, v, side).norm();
    });
    rig.shapes.back().combination = {s == 0 ? "smile_L" : "smile_R", "jaw_cavity"};
  }

  auto control = [&](const std::string& name, const std::string& group, double lo, double hi) {
    Control c;
    c.name = name;
    c.group = group;
    c.min = lo;
    c.max = hi;
    rig.controls.push_back(c);
    return &rig.controls.back();
  };
  auto drive = [](Control* c, const std::string& shape, Curve curve) {
    c->drives.push_back(Drive{shape, std::move(curve)});
  };
  Control* c = control("mouth_open", "mouth", 0.0, 1.0);
  drive(c, "jaw_cavity", Curve{{0.0, 0.3, 1.0}, {0.0, 0.45, 1.0}});
  c = control("smile", "mouth", -1.0, 1.0);
  drive(c, "smile_L", Curve::linear(0.0, 0.0, 1.0, 1.0));
  drive(c, "smile_R", Curve::linear(0.0, 0.0, 1.0, 1.0));
  drive(c, "frown_L", Curve::linear(-1.0, 1.0, 0.0, 0.0));
  drive(c, "frown_R", Curve::linear(-1.0, 1.0, 0.0, 0.0));
  c = control("pucker", "mouth", 0.0, 1.0);
  drive(c, "pucker", Curve::linear(0.0, 0.0, 1.0, 1.0));
  c = control("brows", "brows", -1.0, 1.0);
  drive(c, "brow_up_L", Curve::linear(0.0, 0.0, 1.0, 1.0));
  drive(c, "brow_up_R", Curve::linear(0.0, 0.0, 1.0, 1.0));
  drive(c, "brow_down_L", Curve::linear(-1.0, 1.0, 0.0, 0.0));
  drive(c, "brow_down_R", Curve::linear(-1.0, 1.0, 0.0, 0.0));
  c = control("blink_L", "eyes", 0.0, 1.0);
  drive(c, "lid_close_L", Curve::linear(0.0, 0.0, 1.0, 1.0));
  c = control("blink_R", "eyes", 0.0, 1.0);
  drive(c, "lid_close_R", Curve::linear(0.0, 0.0, 1.0, 1.0));
  control("eyes_x", "eyes", -1.0, 1.0);  // the eye handle's two axes drive the eye joints
  control("eyes_y", "eyes", -1.0, 1.0);

  Joint jaw;
  jaw.name = "jaw";
  jaw.pivot = f.jaw_pivot;
  jaw.rotations.push_back(
      JointRotation{V3::UnitX(), "mouth_open", Curve::linear(0.0, 0.0, 1.0, p.jaw_degrees)});
  for (size_t v = 0; v < f.positions.size(); ++v)
    if (f.jaw_weight[v] > 0.0) {
      jaw.vertices.push_back(static_cast<uint32_t>(v));
      jaw.weights.push_back(static_cast<float>(f.jaw_weight[v]));
    }
  rig.joints.push_back(jaw);
  for (int e = 0; e < 2; ++e) {
    Joint eye;
    eye.name = e == 0 ? "eye_L" : "eye_R";
    eye.pivot = f.eye_center[e];
    // +eyes_x looks towards the character's left (+x), +eyes_y looks up.
    eye.rotations.push_back(
        JointRotation{V3::UnitY(), "eyes_x", Curve::linear(-1.0, -25.0, 1.0, 25.0)});
    eye.rotations.push_back(
        JointRotation{V3::UnitX(), "eyes_y", Curve::linear(-1.0, 20.0, 1.0, -20.0)});
    const Part part = e == 0 ? Part::kEyeLeft : Part::kEyeRight;
    for (size_t v = 0; v < f.positions.size(); ++v)
      if (f.info[v].part == part) {
        eye.vertices.push_back(static_cast<uint32_t>(v));
        eye.weights.push_back(1.0f);
      }
    rig.joints.push_back(eye);
  }
  rig.index();
  return rig;
}

}  // namespace rig
