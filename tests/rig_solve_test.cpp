// rig::solve_rig: known control values recovered from posed meshes (a quad rig with controls,
// kinked curves, a combination shape and a joint; the built-in character), bounds, sequences with
// smoothness, and the expression transfer of the mesh ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "rig/builtin.h"
#include "rig/error.h"
#include "rig/evaluator.h"
#include "rig/rig.h"
#include "rig/solve.h"

namespace {

// A 3x3 grid of vertices in z = 0; shapes move disjoint and overlapping vertex sets.
rig::Rig quad_rig(bool with_controls, bool with_combo, bool with_joint) {
  rig::Rig r;
  r.source = "quad";
  rig::TriMesh& tm = r.neutral_mesh.trimesh;
  tm.request_vertex_normals();
  std::vector<rig::TriMesh::VertexHandle> v;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) v.push_back(tm.add_vertex({float(x), float(y), 0.0f}));
  int faces = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      tm.add_face(v[a], v[a + 1], v[a + 4]);
      tm.add_face(v[a], v[a + 4], v[a + 3]);
      faces += 2;
    }
  r.neutral_mesh.materials.push_back(rig::Material{"skin"});
  r.neutral_mesh.face_material.assign(static_cast<size_t>(faces), 0);
  auto shape = [](const std::string& name, std::vector<uint32_t> vs, Eigen::Vector3f d) {
    rig::Blendshape b;
    b.name = name;
    b.vertices = vs;
    b.deltas.assign(vs.size(), d);
    return b;
  };
  r.shapes = {shape("up", {2, 5}, {0, 0, 1}), shape("down", {2, 5, 8}, {0, 0.3f, -1}),
              shape("right", {1, 4}, {0.5f, 0, 0.2f}), shape("far", {6, 7}, {0, 0.4f, 0.1f})};
  if (with_combo) {
    rig::Blendshape c = shape("up_right", {4, 5}, {0.2f, 0.2f, 0.3f});
    c.combination = {"up", "right"};
    r.shapes.push_back(c);
  }
  if (with_controls) {
    rig::Control a{"updown", "mouth", -1, 1, 0, {}};
    a.drives.push_back({"up", rig::Curve{{0, 1}, {0, 1}}});
    a.drives.push_back({"down", rig::Curve{{-1, 0}, {1, 0}}});
    rig::Control b{"right", "mouth", 0, 2, 0, {}};
    b.drives.push_back({"right", rig::Curve{{0, 0.5, 2}, {0, 0.2, 1.0}}});  // a kink at 0.5
    rig::Control c{"far", "brows", 0, 1, 0, {}};
    c.drives.push_back({"far", rig::Curve::linear(0, 0, 1, 1)});
    r.controls = {a, b, c};
  }
  if (with_joint) {
    rig::Joint j;
    j.name = "jaw";
    j.pivot = Eigen::Vector3d(1, 0, 0);
    j.rotations.push_back(
        {Eigen::Vector3d::UnitX(), with_controls ? "far" : "far", rig::Curve::linear(0, 0, 1, 30)});
    j.vertices = {0, 1, 3};
    j.weights = {1.0f, 0.5f, 0.8f};
    r.joints.push_back(j);
  }
  r.index();
  return r;
}

double max_abs(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

Eigen::MatrixXd float_pose(const rig::Rig& r, const Eigen::VectorXd& p) {
  rig::Evaluator ev(r);
  return rig::mesh_positions(ev.evaluate(p));
}

TEST(RigSolve, DoublePoseMatchesTheEvaluator) {
  const rig::Rig r = quad_rig(true, true, true);
  Eigen::VectorXd p(3);
  p << -0.4, 1.3, 0.7;
  const Eigen::MatrixXd a = rig::pose_positions(r, p);
  const Eigen::MatrixXd b = float_pose(r, p);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6);
  const rig::Rig c = rig::builtin_character();
  std::mt19937 rng(3);
  Eigen::VectorXd q = c.default_parameters();
  for (int i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(c.parameter_min()[i], c.parameter_max()[i]);
    q[i] = u(rng);
  }
  EXPECT_LT((rig::pose_positions(c, q) - float_pose(c, q)).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(RigSolve, RecoversShapeWeightsOfARigWithoutControls) {
  const rig::Rig r = quad_rig(false, false, false);
  Eigen::VectorXd truth(4);
  truth << 0.3, 0.8, 0.55, 0.1;
  const rig::SolveResult s = rig::solve_rig(r, rig::pose_positions(r, truth));
  EXPECT_LT(max_abs(s.parameters, truth), 1e-9) << s.parameters.transpose();
  EXPECT_LT(s.residual_max, 1e-9);
  // From the float mesh that rig::Evaluator poses.
  const rig::SolveResult f = rig::solve_rig(r, float_pose(r, truth));
  EXPECT_LT(max_abs(f.parameters, truth), 1e-6);
}

TEST(RigSolve, RecoversControlsAcrossKinksCombinationsAndAJoint) {
  const rig::Rig r = quad_rig(true, true, true);
  // Both sides of every kink (updown at 0, right at 0.5), and values at the range ends.
  const std::vector<std::array<double, 3>> cases = {
      {0.6, 1.7, 0.4}, {-0.7, 0.2, 0.9}, {-1.0, 2.0, 1.0}, {0.0, 0.5, 0.0}, {0.25, 0.49, 0.05}};
  for (const auto& c : cases) {
    Eigen::VectorXd truth(3);
    truth << c[0], c[1], c[2];
    const rig::SolveResult s = rig::solve_rig(r, rig::pose_positions(r, truth));
    EXPECT_LT(max_abs(s.parameters, truth), 1e-6)
        << "truth " << truth.transpose() << " got " << s.parameters.transpose();
    EXPECT_LT(s.residual_max, 1e-6);
  }
}

TEST(RigSolve, StaysWithinTheRanges) {
  const rig::Rig r = quad_rig(true, false, false);
  // A target beyond the range: vertex 2 and 5 lifted by 3 (updown max is 1).
  Eigen::MatrixXd target = rig::pose_positions(r, r.default_parameters());
  target(2, 2) += 3.0;
  target(5, 2) += 3.0;
  const rig::SolveResult s = rig::solve_rig(r, target);
  EXPECT_DOUBLE_EQ(s.parameters[0], 1.0);
  EXPECT_NEAR(s.parameters[1], 0.0, 1e-9);
  EXPECT_NEAR(s.parameters[2], 0.0, 1e-9);
  EXPECT_NEAR(s.residual_max, 2.0, 1e-9);
}

TEST(RigSolve, RecoversTheBuiltinCharactersControls) {
  const rig::Rig c = rig::builtin_character();
  std::mt19937 rng(11);
  rig::RigSolver solver(c);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd truth = c.default_parameters();
    for (int i = 0; i < truth.size(); ++i) {
      std::uniform_real_distribution<double> u(c.parameter_min()[i], c.parameter_max()[i]);
      truth[i] = u(rng);
    }
    const rig::SolveResult s = solver.solve(solver.pose(truth));
    EXPECT_LT(max_abs(s.parameters, truth), 1e-6)
        << "trial " << trial << ": truth " << truth.transpose() << "\n got "
        << s.parameters.transpose();
    // The float mesh of rig::Evaluator: recovered to its precision.
    const rig::SolveResult f = solver.solve(float_pose(c, truth));
    EXPECT_LT(max_abs(f.parameters, truth), 1e-4) << "trial " << trial;
  }
}

TEST(RigSolve, SequenceSmoothnessPullsNeighboursTogether) {
  const rig::Rig r = quad_rig(true, false, false);
  std::vector<Eigen::MatrixXd> targets;
  std::vector<Eigen::VectorXd> truth;
  for (int t = 0; t < 6; ++t) {
    Eigen::VectorXd p(3);
    p << 0.1 * t, t % 2 ? 1.0 : 0.2, 0.5;  // control 1 alternates: rough
    truth.push_back(p);
    targets.push_back(rig::pose_positions(r, p));
  }
  std::vector<rig::SolveResult> res;
  const Eigen::MatrixXd exact = rig::solve_rig_sequence(r, targets, {}, &res);
  ASSERT_EQ(res.size(), 6u);
  for (int t = 0; t < 6; ++t)
    EXPECT_LT(max_abs(exact.row(t).transpose(), truth[static_cast<size_t>(t)]), 1e-9);
  rig::SolveOptions o;
  o.smoothness = 1.0;
  const Eigen::MatrixXd smooth = rig::solve_rig_sequence(r, targets, o);
  auto jitter = [](const Eigen::MatrixXd& m) {
    double s = 0;
    for (int t = 1; t < m.rows(); ++t) s += (m.row(t) - m.row(t - 1)).squaredNorm();
    return s;
  };
  EXPECT_LT(jitter(smooth), 0.8 * jitter(exact));
  // Still within range and finite.
  EXPECT_TRUE(smooth.allFinite());
  EXPECT_GE(smooth.col(1).minCoeff(), 0.0);
}

TEST(RigSolve, RejectsAnotherTopology) {
  const rig::Rig r = quad_rig(true, false, false);
  EXPECT_THROW(rig::solve_rig(r, Eigen::MatrixXd::Zero(4, 3)), rig::InputError);
  Eigen::MatrixXd t = rig::pose_positions(r, r.default_parameters());
  t(0, 0) = std::nan("");
  EXPECT_THROW(rig::solve_rig(r, t), rig::InputError);
}

TEST(RigSolve, TransferIsNeutralPlusTheActorsDisplacement) {
  Eigen::MatrixXd an(2, 3), ap(2, 3), cn(2, 3);
  an << 0, 0, 0, 1, 0, 0;
  ap << 0, 0.5, 0, 1, 0, 2;
  cn << 10, 0, 0, 12, 1, 0;
  const Eigen::MatrixXd t = rig::transfer_expression(an, ap, cn);
  Eigen::MatrixXd expect(2, 3);
  expect << 10, 0.5, 0, 12, 1, 2;
  EXPECT_EQ(t, expect);
  EXPECT_THROW(rig::transfer_expression(an, ap, Eigen::MatrixXd::Zero(3, 3)), rig::InputError);
}

TEST(RigSolve, IctCharacterRecoversItsControlsFromATransferredActorPose) {
  const std::string ict = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";
  if (!std::filesystem::is_directory(ict)) GTEST_SKIP() << "needs " << ict;
  rig::LoadOptions o;
  o.data_root = RIGMAP_SHARED_DATA;
  const rig::Rig c = rig::load_rig(std::string(RIGMAP_RIG_DATA) + "/ict-character.rig.json", o);
  rig::RigSolver solver(c);
  Eigen::VectorXd truth = c.default_parameters();
  truth[c.parameter_index("mouth_open")] = 0.7;
  truth[c.parameter_index("smile")] = -0.4;
  truth[c.parameter_index("brows")] = 0.6;
  truth[c.parameter_index("eyes_x")] = 0.3;
  const rig::SolveResult s = solver.solve(solver.pose(truth));
  EXPECT_LT(max_abs(s.parameters, truth), 1e-6) << s.parameters.transpose();
}

}  // namespace
