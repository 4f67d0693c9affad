// The ICT-FaceKit head as an OBJ blendshape set, and the shipped ICT character rig.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "rig/evaluator.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace {

const std::string kIct = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";

// Loaded once: 58 OBJs.
const rig::Rig& ict() {
  static const rig::Rig r = rig::load_rig(kIct);
  return r;
}

TEST(RigIct, FolderImportHasTheHeadAndItsShapes) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  const rig::Rig& r = ict();
  EXPECT_EQ(r.neutral().trimesh.n_vertices(), 26719u);
  EXPECT_EQ(r.shapes.size(), 57u);
  EXPECT_TRUE(r.controls.empty());
  EXPECT_EQ(r.parameter_names().size(), 57u);
  EXPECT_GE(r.parameter_index("jawOpen"), 0);
  EXPECT_GE(r.parameter_index("eyeBlink_L"), 0);
  EXPECT_LT(r.parameter_index("identity000"), 0);  // identity components are not shapes
  // Groups by material survive triangulation.
  bool sclera = false;
  for (const auto& m : r.neutral().materials) sclera = sclera || m.name == "M_ScleraLeft";
  EXPECT_TRUE(sclera);
  EXPECT_EQ(r.neutral().face_material.size(), r.neutral().trimesh.n_faces());
}

TEST(RigIct, JawOpenReproducesItsObj) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  const rig::Rig& r = ict();
  rig::Evaluator ev(r);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(57);
  w[r.parameter_index("jawOpen")] = 1.0;
  const rig::Mesh& m = ev.evaluate(w);
  const rig::Mesh target = rig::read_mesh(kIct + "/jawOpen.obj");
  double worst = 0.0;
  for (auto v : target.trimesh.vertices()) {
    const auto d = m.trimesh.point(v) - target.trimesh.point(v);
    worst =
        std::max({worst, double(std::abs(d[0])), double(std::abs(d[1])), double(std::abs(d[2]))});
  }
  EXPECT_LT(worst, 1e-5);
  // It moved: the jaw opens by centimetres.
  double moved = 0.0;
  for (auto v : target.trimesh.vertices())
    moved =
        std::max(moved, double((target.trimesh.point(v) - r.neutral().trimesh.point(v)).norm()));
  EXPECT_GT(moved, 0.5);
}

TEST(RigIct, AnyWeightsGiveNeutralPlusSumOfDeltas) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  const rig::Rig& r = ict();
  // Dense reference from the OBJ files themselves (double precision).
  const rig::Mesh neutral = rig::read_mesh(kIct + "/generic_neutral_mesh.obj");
  const size_t nv = neutral.trimesh.n_vertices();
  std::vector<std::vector<Eigen::Vector3d>> delta;
  for (const std::string& name : r.parameter_names()) {
    const rig::Mesh s = rig::read_mesh(kIct + "/" + name + ".obj");
    std::vector<Eigen::Vector3d> d(nv);
    for (auto v : s.trimesh.vertices()) {
      const auto q = s.trimesh.point(v) - neutral.trimesh.point(v);
      d[static_cast<size_t>(v.idx())] = Eigen::Vector3d(q[0], q[1], q[2]);
    }
    delta.push_back(std::move(d));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  rig::Evaluator ev(r);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd w(57);
    for (int i = 0; i < 57; ++i) w[i] = trial == 0 ? 1.0 : u(rng) * (u(rng) < 0.5 ? 1.0 : 0.1);
    const rig::Mesh& m = ev.evaluate(w);
    double worst = 0.0;
    size_t worst_v = 0;
    for (size_t v = 0; v < nv; ++v) {
      const auto& p = neutral.trimesh.point(OpenMesh::VertexHandle(static_cast<int>(v)));
      Eigen::Vector3d e(p[0], p[1], p[2]);
      for (size_t s = 0; s < delta.size(); ++s) e += w[static_cast<Eigen::Index>(s)] * delta[s][v];
      const auto& q = m.trimesh.point(OpenMesh::VertexHandle(static_cast<int>(v)));
      const double err = (Eigen::Vector3d(q[0], q[1], q[2]) - e).cwiseAbs().maxCoeff();
      if (err > worst) worst = err, worst_v = v;
    }
    EXPECT_LT(worst, 1e-5) << "trial " << trial << ", vertex " << worst_v;
  }
}

TEST(RigIct, ShippedCharacterRigLoadsWithADataRoot) {
  if (!fs::is_directory(kIct)) GTEST_SKIP() << "needs " << kIct;
  rig::LoadOptions o;
  o.data_root = RIGMAP_SHARED_DATA;
  const rig::Rig c = rig::load_rig(std::string(RIGMAP_RIG_DATA) + "/ict-character.rig.json", o);
  for (const char* name :
       {"mouth_open", "smile", "brows", "blink_L", "blink_R", "eyes_x", "eyes_y"})
    EXPECT_GE(c.parameter_index(name), 0) << name;
  EXPECT_LT(c.parameter_index("jawOpen"), 0);  // an ARKit name binds to nothing here
  EXPECT_EQ(c.shapes.size(), 57u);
  // The identity components moved the neutral away from ICT's.
  const rig::Rig& a = ict();
  double moved = 0.0;
  for (auto v : c.neutral().trimesh.vertices())
    moved = std::max(moved,
                     double((c.neutral().trimesh.point(v) - a.neutral().trimesh.point(v)).norm()));
  EXPECT_GT(moved, 0.1);
  // smile = -1 drives the frown shapes, +1 the smile shapes.
  rig::Evaluator ev(c);
  Eigen::VectorXd p = c.default_parameters();
  p[c.parameter_index("smile")] = -1.0;
  ev.evaluate(p);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[c.shape_index("mouthFrown_L")], 1.0);
  EXPECT_DOUBLE_EQ(ev.shape_weights()[c.shape_index("mouthSmile_L")], 0.0);
  // Expression deltas are carried over unchanged.
  EXPECT_EQ(c.shapes[static_cast<size_t>(c.shape_index("jawOpen"))].vertices,
            a.shapes[static_cast<size_t>(a.shape_index("jawOpen"))].vertices);
}

}  // namespace
