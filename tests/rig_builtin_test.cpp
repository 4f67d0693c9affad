// The built-in faces: names, sizes, determinism, and that the controls move what they say.
#include <gtest/gtest.h>

#include "rig/builtin.h"
#include "rig/evaluator.h"
#include "rig/rig.h"

namespace {

// Centroid of the vertices of the faces with `material`; side > 0 keeps x > 0, side < 0 x < 0.
Eigen::Vector3f centroid(const rig::Mesh& m, const std::string& material, int side = 0) {
  int mi = -1;
  for (size_t i = 0; i < m.materials.size(); ++i)
    if (m.materials[i].name == material) mi = static_cast<int>(i);
  EXPECT_GE(mi, 0) << material;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  int n = 0;
  for (auto f : m.trimesh.faces())
    if (m.face_material[static_cast<size_t>(f.idx())] == mi)
      for (auto v : m.trimesh.fv_range(f)) {
        const auto& p = m.trimesh.point(v);
        if ((side > 0 && p[0] <= 0) || (side < 0 && p[0] >= 0)) continue;
        c += Eigen::Vector3f(p[0], p[1], p[2]);
        ++n;
      }
  return n ? Eigen::Vector3f(c / float(n)) : c;
}

// The material of the front-most triangle that the ray (x, y, +inf) -> -z hits.
std::string seen_from_front(const rig::Mesh& m, float x, float y) {
  float best = -1e30f;
  std::string what = "nothing";
  for (auto f : m.trimesh.faces()) {
    Eigen::Vector3f p[3];
    int k = 0;
    for (auto v : m.trimesh.fv_range(f)) {
      const auto& q = m.trimesh.point(v);
      p[k++] = Eigen::Vector3f(q[0], q[1], q[2]);
    }
    const float d = (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) -
                    (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
    if (std::abs(d) < 1e-12f) continue;
    const float u =
        ((x - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (y - p[0].y())) / d;
    const float v =
        ((p[1].x() - p[0].x()) * (y - p[0].y()) - (x - p[0].x()) * (p[1].y() - p[0].y())) / d;
    if (u < 0 || v < 0 || u + v > 1) continue;
    const float z = p[0].z() + u * (p[1].z() - p[0].z()) + v * (p[2].z() - p[0].z());
    if (z > best) {
      best = z;
      what = m.materials[m.face_material[static_cast<size_t>(f.idx())]].name;
    }
  }
  return what;
}

TEST(RigBuiltin, ActorHasArkitNamedShapesAndNoControls) {
  const rig::Rig r = rig::load_rig("builtin:actor");
  EXPECT_TRUE(r.controls.empty());
  for (const char* n :
       {"jawOpen", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
        "mouthPucker", "mouthFunnel", "browInnerUp", "browDownLeft", "browOuterUpRight",
        "eyeBlinkLeft", "eyeBlinkRight", "eyeLookInLeft", "eyeLookOutRight", "eyeLookUpLeft",
        "eyeLookDownRight", "cheekPuff", "jawLeft", "noseSneerLeft"})
    EXPECT_GE(r.parameter_index(n), 0) << n;
  const size_t nv = r.neutral().trimesh.n_vertices();
  EXPECT_GE(nv, 5000u);
  EXPECT_LE(nv, 20000u);
  for (const char* m : {"skin", "lips", "sclera", "iris", "pupil", "teeth", "mouth"})
    EXPECT_GT(centroid(r.neutral(), m).norm(), 0.0f) << m;
}

TEST(RigBuiltin, CharacterHasItsOwnControlsAndTopology) {
  const rig::Rig a = rig::builtin_actor();
  const rig::Rig c = rig::builtin_character();
  for (const char* n : {"mouth_open", "smile", "brows", "blink_L", "blink_R", "eyes_x", "eyes_y"})
    EXPECT_GE(c.parameter_index(n), 0) << n;
  EXPECT_LT(c.parameter_index("jawOpen"), 0);
  EXPECT_NE(c.neutral().trimesh.n_vertices(), a.neutral().trimesh.n_vertices());
  EXPECT_GE(c.neutral().trimesh.n_vertices(), 5000u);
  EXPECT_EQ(c.joints.size(), 3u);  // jaw, eye_L, eye_R
  const int smile = c.parameter_index("smile");
  EXPECT_DOUBLE_EQ(c.parameter_min()[smile], -1.0);
  EXPECT_DOUBLE_EQ(c.parameter_max()[smile], 1.0);
}

TEST(RigBuiltin, Deterministic) {
  const rig::Rig a = rig::builtin_character();
  const rig::Rig b = rig::builtin_character();
  ASSERT_EQ(a.neutral().trimesh.n_vertices(), b.neutral().trimesh.n_vertices());
  for (auto v : a.neutral().trimesh.vertices())
    ASSERT_EQ(a.neutral().trimesh.point(v), b.neutral().trimesh.point(v));
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (size_t s = 0; s < a.shapes.size(); ++s)
    ASSERT_EQ(a.shapes[s].vertices, b.shapes[s].vertices);
}

TEST(RigBuiltin, OutwardUnitNormals) {
  for (const rig::Rig& r : {rig::builtin_actor(), rig::builtin_character()}) {
    const rig::TriMesh& tm = r.neutral().trimesh;
    // The top of the head faces up, the front-most skin point faces forward.
    int top = 0, front = 0;
    for (auto v : tm.vertices()) {
      if (tm.point(v)[1] > tm.point(OpenMesh::VertexHandle(top))[1]) top = v.idx();
      if (tm.point(v)[2] > tm.point(OpenMesh::VertexHandle(front))[2]) front = v.idx();
      ASSERT_NEAR(tm.normal(v).norm(), 1.0f, 1e-4);
    }
    EXPECT_GT(tm.normal(OpenMesh::VertexHandle(top))[1], 0.9f) << r.name;
    EXPECT_GT(tm.normal(OpenMesh::VertexHandle(front))[2], 0.5f) << r.name;
  }
}

TEST(RigBuiltin, MouthOpensEyesTurnLidsClose) {
  const rig::Rig c = rig::builtin_character();
  rig::Evaluator ev(c);
  const rig::Mesh& n = c.neutral();
  const Eigen::Vector3f teeth0 = centroid(n, "teeth");
  const Eigen::Vector3f pupil0 = centroid(n, "pupil");
  Eigen::VectorXd p = c.default_parameters();
  p[c.parameter_index("mouth_open")] = 1.0;
  p[c.parameter_index("eyes_x")] = 1.0;
  const rig::Mesh& m = ev.evaluate(p);
  // The lower teeth go down with the jaw: the teeth centroid drops.
  EXPECT_LT(centroid(m, "teeth").y(), teeth0.y() - 0.2f);
  // Both pupils turn towards +x.
  EXPECT_GT(centroid(m, "pupil").x(), pupil0.x() + 0.3f);
  // The dark mouth band opens: its area grows from almost nothing.
  auto area = [](const rig::Mesh& mesh, const std::string& mat) {
    int mi = -1;
    for (size_t i = 0; i < mesh.materials.size(); ++i)
      if (mesh.materials[i].name == mat) mi = static_cast<int>(i);
    double a = 0.0;
    for (auto f : mesh.trimesh.faces())
      if (mesh.face_material[static_cast<size_t>(f.idx())] == mi)
        a += mesh.trimesh.calc_face_area(f);
    return a;
  };
  const double closed = area(n, "mouth");
  const double open = area(m, "mouth");
  EXPECT_LT(closed, 0.2);
  EXPECT_GT(open, 2.0);
  // Blink: what a camera in front sees through the left pupil's centre is the pupil when the
  // eye is open and skin when the lid is closed.
  const rig::Rig a = rig::builtin_actor();
  rig::Evaluator ea(a);
  const Eigen::Vector3f pupil = centroid(a.neutral(), "pupil", +1);
  EXPECT_GT(pupil.x(), 1.0f);
  EXPECT_EQ(seen_from_front(a.neutral(), pupil.x(), pupil.y()), "pupil");
  Eigen::VectorXd w = a.default_parameters();
  w[a.parameter_index("eyeBlinkLeft")] = 1.0;
  EXPECT_EQ(seen_from_front(ea.evaluate(w), pupil.x(), pupil.y()), "skin");
  // The other eye stays open.
  EXPECT_EQ(seen_from_front(ea.mesh(), -pupil.x(), pupil.y()), "pupil");
}

TEST(RigBuiltin, ABlinkMovesOnlyTheLidsSkin) {
  // The lids come down over the eyeball by a few millimetres; the back of the head, which has
  // the socket's (x, y), stays where it is (it was pulled through the head to the lid).
  for (const rig::Rig& r : {rig::builtin_actor(), rig::builtin_character()}) {
    const bool actor = r.name == "actor";
    rig::Evaluator ev(r);
    Eigen::VectorXd p = r.default_parameters();
    p[r.parameter_index(actor ? "eyeBlinkLeft" : "blink_L")] = 1.0;
    const rig::Mesh& closed = ev.evaluate(p);
    const auto& before = r.neutral().trimesh.points();
    const auto& after = closed.trimesh.points();
    float largest = 0.0f, lowest_z_moved = 1e9f;
    for (size_t v = 0; v < r.neutral().trimesh.n_vertices(); ++v) {
      const float d = (after[v] - before[v]).norm();
      largest = std::max(largest, d);
      if (d > 1e-4f) lowest_z_moved = std::min(lowest_z_moved, before[v][2]);
    }
    EXPECT_GT(largest, 0.2f) << r.name;  // the lid moves
    EXPECT_LT(largest, 1.0f) << r.name;  // by less than a centimetre
    EXPECT_GT(lowest_z_moved, 0.0f) << r.name << ": a vertex behind the face moved";
  }
}

TEST(RigBuiltin, NoShapeMovesTheBackOfTheHead) {
  // The shapes' footprints are drawn in x and y, which the back of the head shares with the face:
  // every shape of both faces keeps the back half (z < -5 cm; the heads reach about -9) still.
  for (const rig::Rig& r : {rig::builtin_actor(), rig::builtin_character()}) {
    const auto& points = r.neutral().trimesh.points();
    for (const rig::Blendshape& shape : r.shapes) {
      int moved = 0;
      for (size_t k = 0; k < shape.vertices.size(); ++k)
        moved += points[shape.vertices[k]][2] < -5.0f && shape.deltas[k].norm() > 1e-4f;
      EXPECT_EQ(moved, 0) << r.name << " " << shape.name;
    }
  }
}

}  // namespace
