// rig::Evaluator on a hand-made two-shape quad rig: exact positions, driven keys, combination
// shapes, a joint rotation, clamping reports, normals.
#include <gtest/gtest.h>

#include <cmath>

#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/rig.h"

namespace {

// A unit quad in the z = 0 plane (two triangles), vertices 0..3 counter-clockwise.
rig::Rig quad_rig() {
  rig::Rig r;
  r.source = "quad";
  rig::TriMesh& tm = r.neutral_mesh.trimesh;
  tm.request_vertex_normals();
  auto v0 = tm.add_vertex({0, 0, 0});
  auto v1 = tm.add_vertex({1, 0, 0});
  auto v2 = tm.add_vertex({1, 1, 0});
  auto v3 = tm.add_vertex({0, 1, 0});
  tm.add_face(v0, v1, v2);
  tm.add_face(v0, v2, v3);
  r.neutral_mesh.materials.push_back(rig::Material{"skin"});
  r.neutral_mesh.face_material = {0, 0};
  rig::Blendshape up;  // lifts vertex 2 by +z
  up.name = "up";
  up.vertices = {2};
  up.deltas = {Eigen::Vector3f(0, 0, 1)};
  rig::Blendshape right;  // moves vertices 1 and 2 by +x
  right.name = "right";
  right.vertices = {1, 2};
  right.deltas = {Eigen::Vector3f(0.5f, 0, 0), Eigen::Vector3f(0.5f, 0, 0)};
  r.shapes = {up, right};
  return r;
}

Eigen::Vector3f point(const rig::Mesh& m, int v) {
  const auto& p = m.trimesh.point(OpenMesh::VertexHandle(v));
  return Eigen::Vector3f(p[0], p[1], p[2]);
}

TEST(RigEvaluator, TwoShapeQuadExactPositions) {
  rig::Rig r = quad_rig();
  r.index();
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"up", "right"}));
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << 0.25, 0.5;
  const rig::Mesh& m = ev.evaluate(w);
  EXPECT_EQ(point(m, 0), Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(point(m, 1), Eigen::Vector3f(1.25f, 0, 0));
  EXPECT_EQ(point(m, 2), Eigen::Vector3f(1.25f, 1, 0.25f));
  EXPECT_EQ(point(m, 3), Eigen::Vector3f(0, 1, 0));
  // Back to neutral: nothing accumulates between frames.
  w << 0.0, 0.0;
  const rig::Mesh& n = ev.evaluate(w);
  EXPECT_EQ(point(n, 1), Eigen::Vector3f(1, 0, 0));
  EXPECT_EQ(point(n, 2), Eigen::Vector3f(1, 1, 0));
  // Flat quad: every normal is +z.
  for (int v = 0; v < 4; ++v) {
    const auto& nn = n.trimesh.normal(OpenMesh::VertexHandle(v));
    EXPECT_FLOAT_EQ(nn[2], 1.0f);
  }
  EXPECT_TRUE(ev.clamp_reports().empty());
}

TEST(RigEvaluator, NormalsFollowTheDeformation) {
  rig::Rig r = quad_rig();
  r.index();
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << 1.0, 0.0;
  const rig::Mesh& m = ev.evaluate(w);
  // Triangle (0,1,2) with 2 lifted to z = 1: normal (1,0,0)x(1,1,1) = (0,-1,1)/sqrt2.
  const auto& fn = m.trimesh.normal(OpenMesh::FaceHandle(0));
  EXPECT_NEAR(fn[0], 0.0f, 1e-6);
  EXPECT_NEAR(fn[1], -1.0f / std::sqrt(2.0f), 1e-6);
  EXPECT_NEAR(fn[2], 1.0f / std::sqrt(2.0f), 1e-6);
  // Vertex 1 touches only that triangle.
  const auto& vn = m.trimesh.normal(OpenMesh::VertexHandle(1));
  EXPECT_NEAR(vn[1], -1.0f / std::sqrt(2.0f), 1e-6);
}

TEST(RigEvaluator, DrivenKeysTwoSidedSlider) {
  rig::Rig r = quad_rig();
  rig::Control c;
  c.name = "smile";
  c.min = -1.0;
  c.max = 1.0;
  // Above 0 drives "up" through a curve with a knee; below 0 drives "right".
  c.drives.push_back({"up", rig::Curve{{0.0, 0.5, 1.0}, {0.0, 0.8, 1.0}}});
  c.drives.push_back({"right", rig::Curve::linear(-1.0, 1.0, 0.0, 0.0)});
  r.controls.push_back(c);
  r.index();
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"smile"}));
  rig::Evaluator ev(r);
  Eigen::VectorXd p(1);
  p << 0.25;  // up = 0.4 (halfway to the knee), right = 0
  ev.evaluate(p);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[0], 0.4);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[1], 0.0);
  EXPECT_FLOAT_EQ(point(ev.mesh(), 2).z(), 0.4f);
  p << 0.75;  // up = 0.9
  ev.evaluate(p);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[0], 0.9);
  p << -0.5;  // right = 0.5, up = 0
  ev.evaluate(p);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[0], 0.0);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[1], 0.5);
  EXPECT_FLOAT_EQ(point(ev.mesh(), 1).x(), 1.25f);
}

TEST(RigEvaluator, CombinationShapeIsTheProductOfItsInputs) {
  rig::Rig r = quad_rig();
  rig::Blendshape fix;
  fix.name = "up_right_fix";
  fix.vertices = {3};
  fix.deltas = {Eigen::Vector3f(0, 0, -2)};
  fix.combination = {"up", "right"};
  r.shapes.push_back(fix);
  r.index();
  // Combination shapes are not parameters.
  ASSERT_EQ(r.parameter_names(), (std::vector<std::string>{"up", "right"}));
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << 0.5, 0.0;
  ev.evaluate(w);
  EXPECT_EQ(point(ev.mesh(), 3).z(), 0.0f);
  w << 0.5, 0.6;
  ev.evaluate(w);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[2], 0.3);
  EXPECT_FLOAT_EQ(point(ev.mesh(), 3).z(), -0.6f);
}

TEST(RigEvaluator, CombinationCycleIsAnErrorNamingTheKey) {
  rig::Rig r = quad_rig();
  rig::Blendshape a, b;
  a.name = "a";
  a.combination = {"up", "b"};
  b.name = "b";
  b.combination = {"a", "right"};
  r.shapes.push_back(a);
  r.shapes.push_back(b);
  try {
    r.index();
    FAIL() << "a cycle was accepted";
  } catch (const rig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
    EXPECT_NE(e.where().find("combination"), std::string::npos) << e.where();
  }
}

TEST(RigEvaluator, JointRotationExact) {
  rig::Rig r = quad_rig();
  rig::Control c;
  c.name = "turn";
  c.min = 0.0;
  c.max = 1.0;
  r.controls.push_back(c);
  rig::Joint j;
  j.name = "hinge";
  j.pivot = Eigen::Vector3d(1, 0, 0);
  j.rotations.push_back(
      {Eigen::Vector3d::UnitZ(), "turn", rig::Curve::linear(0.0, 0.0, 1.0, 90.0)});
  j.vertices = {2, 3};
  j.weights = {1.0f, 0.5f};
  r.joints.push_back(j);
  r.index();
  rig::Evaluator ev(r);
  Eigen::VectorXd p(1);
  p << 1.0;
  ev.evaluate(p);
  // Vertex 2 (1,1,0) about pivot (1,0,0) by 90 deg about z -> (0,0,0).
  EXPECT_NEAR(point(ev.mesh(), 2).x(), 0.0f, 1e-6);
  EXPECT_NEAR(point(ev.mesh(), 2).y(), 0.0f, 1e-6);
  // Vertex 3 (0,1,0) -> rotated (0,-1,0)... relative (-1,1) -> (-1,-1) -> (0,-1); half weight:
  // (0,1) + 0.5 * ((0,-1) - (0,1)) = (0,0).
  EXPECT_NEAR(point(ev.mesh(), 3).x(), 0.0f, 1e-6);
  EXPECT_NEAR(point(ev.mesh(), 3).y(), 0.0f, 1e-6);
  // Unweighted vertices stay.
  EXPECT_EQ(point(ev.mesh(), 1), Eigen::Vector3f(1, 0, 0));
  p << 0.5;  // 45 degrees
  ev.evaluate(p);
  EXPECT_NEAR(point(ev.mesh(), 2).x(), 1.0f - std::sqrt(0.5f), 1e-6);
  EXPECT_NEAR(point(ev.mesh(), 2).y(), std::sqrt(0.5f), 1e-6);
}

TEST(RigEvaluator, ClampingReportsOncePerParameter) {
  rig::Rig r = quad_rig();
  r.index();
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << 1.5, 0.5;
  ev.evaluate(w);
  EXPECT_FLOAT_EQ(point(ev.mesh(), 2).z(), 1.0f);  // clamped to max 1
  w << 2.0, -0.25;
  ev.evaluate(w);
  w << 0.5, 0.5;
  ev.evaluate(w);
  w << 3.0, 0.5;
  ev.evaluate(w);
  ASSERT_EQ(ev.clamp_reports().size(), 2u);
  const rig::ClampReport& a = ev.clamp_reports()[0];
  EXPECT_EQ(a.parameter, "up");
  EXPECT_DOUBLE_EQ(a.value, 1.5);
  EXPECT_EQ(a.evaluation, 0);
  EXPECT_EQ(a.count, 3);
  const rig::ClampReport& b = ev.clamp_reports()[1];
  EXPECT_EQ(b.parameter, "right");
  EXPECT_DOUBLE_EQ(b.value, -0.25);
  EXPECT_EQ(b.evaluation, 1);
  EXPECT_EQ(b.count, 1);
  EXPECT_DOUBLE_EQ(ev.clamped_parameters()[0], 1.0);
}

TEST(RigEvaluator, NanParameterIsClampedNotPropagated) {
  rig::Rig r = quad_rig();
  r.index();
  rig::Evaluator ev(r);
  Eigen::VectorXd w(2);
  w << std::nan(""), 0.0;
  const rig::Mesh& m = ev.evaluate(w);
  for (int v = 0; v < 4; ++v) EXPECT_TRUE(point(m, v).allFinite());
  ASSERT_EQ(ev.clamp_reports().size(), 1u);
  EXPECT_EQ(ev.clamp_reports()[0].parameter, "up");
}

TEST(RigEvaluator, DenseEvaluationAgreesWithSparse) {
  rig::Rig r = quad_rig();
  r.index();
  rig::Evaluator sparse(r), dense(r);
  Eigen::VectorXd w(2);
  w << 0.3, 0.7;
  const rig::Mesh& a = sparse.evaluate(w);
  const rig::Mesh& b = dense.evaluate_dense(w);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(point(a, v), point(b, v));
}

TEST(RigEvaluator, UnknownDriveShapeNamesTheKey) {
  rig::Rig r = quad_rig();
  rig::Control c;
  c.name = "x";
  c.drives.push_back({"nope", rig::Curve::linear(0, 0, 1, 1)});
  r.controls.push_back(c);
  try {
    r.index();
    FAIL();
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.where(), "controls[0].drives[0].shape");
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
}

TEST(RigEvaluator, WrongParameterCountThrows) {
  rig::Rig r = quad_rig();
  r.index();
  rig::Evaluator ev(r);
  EXPECT_THROW(ev.evaluate(Eigen::VectorXd::Zero(3)), rig::InputError);
}

TEST(RigCurve, PiecewiseLinearConstantBeyondEnds) {
  const rig::Curve c{{-1.0, 0.0, 2.0}, {3.0, 1.0, 2.0}};
  EXPECT_DOUBLE_EQ(c(-5.0), 3.0);
  EXPECT_DOUBLE_EQ(c(-0.5), 2.0);
  EXPECT_DOUBLE_EQ(c(1.0), 1.5);
  EXPECT_DOUBLE_EQ(c(9.0), 2.0);
}

}  // namespace
