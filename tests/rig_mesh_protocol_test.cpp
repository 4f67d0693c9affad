// The mesh evaluation protocol (rig/mesh_protocol.h) on a small rig: the truth is the solve of
// the transferred mesh, the truth's own vertex error is the fit floor, and wrong controls score
// worse.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "rig/error.h"
#include "rig/mesh_protocol.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace {

// A 3x3 grid of vertices in z = 0 with two blendshapes (no controls: the shape weights are the
// parameters), `scale` times as large.
rig::Rig grid_rig(const std::string& name, float scale, bool brow_named) {
  rig::Rig r;
  r.source = name;
  rig::TriMesh& mesh = r.neutral_mesh.trimesh;
  std::vector<rig::TriMesh::VertexHandle> v;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) v.push_back(mesh.add_vertex({scale * x, scale * y, 0.0f}));
  int faces = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      mesh.add_face(v[a], v[a + 1], v[a + 4]);
      mesh.add_face(v[a], v[a + 4], v[a + 3]);
      faces += 2;
    }
  r.neutral_mesh.materials.push_back(rig::Material{"skin"});
  r.neutral_mesh.face_material.assign(static_cast<size_t>(faces), 0);
  rig::Blendshape open;
  open.name = "jawOpen";
  open.vertices = {0, 1, 2};
  open.deltas.assign(3, Eigen::Vector3f(0, -0.5f, 0.2f));
  rig::Blendshape brow;
  brow.name = brow_named ? "browInnerUp" : "cheekPuff";
  brow.vertices = {6, 7, 8};
  brow.deltas.assign(3, Eigen::Vector3f(0, 0.3f, 0.1f));
  r.shapes = {open, brow};
  r.index();
  return r;
}

retarget::Sequence take(int frames) {
  retarget::Sequence s;
  s.channels = {"JawOpen", "BrowInnerUp", "unbound"};
  s.values.resize(frames, 3);
  for (int i = 0; i < frames; ++i) {
    s.values(i, 0) = 0.5 + 0.4 * std::sin(0.7 * i);
    s.values(i, 1) = 0.3 + 0.2 * std::cos(0.4 * i);
    s.values(i, 2) = 7.0;
    s.frames.push_back(i);
  }
  s.valid.assign(static_cast<size_t>(frames), 1);
  s.valid[3] = 0;
  return s;
}

}  // namespace

TEST(MeshProtocol, BindsTheSourceToTheActorByName) {
  const rig::Rig actor = grid_rig("actor", 1.0f, true);
  int bound = 0;
  const Eigen::MatrixXd p = rig::actor_parameters(actor, take(8), "take", &bound);
  EXPECT_EQ(bound, 2);
  ASSERT_EQ(p.cols(), 2);
  EXPECT_TRUE(p.col(0) == take(8).values.col(0));
  EXPECT_TRUE(p.col(1) == take(8).values.col(1));
  retarget::Sequence unrelated = take(8);
  unrelated.channels = {"a", "b", "c"};
  EXPECT_THROW(rig::actor_parameters(actor, unrelated, "take"), rig::InputError);
}

TEST(MeshProtocol, TheTruthReproducesTheTransferredMeshAndWrongControlsScoreWorse) {
  const rig::Rig actor = grid_rig("actor", 1.0f, true);
  // The character has other proportions but the same topology and the same kind of shapes: the
  // transferred displacement is within its reach.
  const rig::Rig character = grid_rig("character", 2.0f, true);
  const retarget::Sequence source = take(8);
  rig::MeshProtocolOptions options;
  options.unit_mm = 10.0;
  int progress_calls = 0;
  options.progress = [&](int) { ++progress_calls; };
  const rig::MeshProtocol protocol(actor, character, rig::actor_parameters(actor, source, "take"),
                                   source.valid, options);
  EXPECT_EQ(progress_calls, 8);
  // The same deltas on both rigs: the solve recovers the source's weights.
  ASSERT_EQ(protocol.truth().rows(), 8);
  EXPECT_LT((protocol.truth() - source.values.leftCols(2)).cwiseAbs().maxCoeff(), 1e-6);
  // Frame 3 is invalid: seven frames scored, on the six vertices the shapes move.
  EXPECT_EQ(protocol.scored_frames(), 7);
  EXPECT_EQ(protocol.scored_vertices(), 6);
  const rig::VertexErrors floor = protocol.fit_floor();
  EXPECT_LT(floor.max_mm, 1e-4);
  std::vector<int> rows = {0, 1, 2, 3, 4, 5, 6, 7};
  // Jaw 0.1 too open everywhere: the jaw vertices are 0.1 * |(0, -0.5, 0.2)| off, in mm.
  Eigen::MatrixXd wrong = protocol.truth();
  wrong.col(0).array() += 0.1;
  const rig::VertexErrors errors = protocol.vertex_errors(wrong, rows);
  const double jaw_error_mm = 0.1 * std::sqrt(0.25 + 0.04) * 10.0;
  EXPECT_NEAR(errors.max_mm, jaw_error_mm, 1e-4);
  EXPECT_NEAR(errors.mean_mm, jaw_error_mm / 2.0, 1e-4);  // 3 of the 6 vertices move
  // Unscored frames (the invalid one) add nothing.
  EXPECT_EQ(protocol.vertex_errors(wrong, {3}).max_mm, 0.0);
  EXPECT_EQ(rig::brow_parameters(character), std::vector<int>{1});
  EXPECT_TRUE(rig::brow_parameters(grid_rig("other", 1.0f, false)).empty());
}

TEST(MeshProtocol, RefusesRigsOfDifferentTopology) {
  const rig::Rig actor = grid_rig("actor", 1.0f, true);
  rig::Rig character = grid_rig("character", 1.0f, true);
  character.neutral_mesh.trimesh.add_vertex({5.0f, 5.0f, 0.0f});
  character.index();
  try {
    rig::MeshProtocol(actor, character, rig::actor_parameters(actor, take(4), "take"), {});
    ADD_FAILURE() << "different topologies were accepted";
  } catch (const rig::InputError& e) {
    EXPECT_EQ(e.file(), "character");
    EXPECT_NE(std::string(e.what()).find("one topology"), std::string::npos) << e.what();
  }
}
