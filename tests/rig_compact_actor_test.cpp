// The compact ICT actor (rig/compact_actor.h): the checked-in rig/data/ict-actor is what the
// generator writes from ../shared/data/ict-facekit, byte for byte; builtin:ict-actor loads it, has
// its lips as M_Lips faces and its eyes painted as the full mesh's, and the built-in performance
// and a Live Link Face take drive it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "rig/bind.h"
#include "rig/builtin.h"
#include "rig/builtin_performance.h"
#include "rig/compact_actor.h"
#include "rig/evaluator.h"
#include "rig/materials.h"
#include "rig/mesh_io.h"
#include "rig/rig.h"
#include "rig/sequence_source.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// builtin:ict-actor, loaded once for this file.
const rig::Rig& ict_actor() {
  static const rig::Rig actor = rig::load_rig("builtin:ict-actor");
  return actor;
}

int material_named(const rig::Mesh& mesh, const std::string& name) {
  for (size_t i = 0; i < mesh.materials.size(); ++i)
    if (mesh.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

TEST(RigCompactActor, CheckedInFilesAreWhatTheGeneratorWrites) {
  const std::string ict = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";
  if (!fs::exists(ict + "/generic_neutral_mesh.obj"))
    GTEST_SKIP() << "ICT-FaceKit is not in ../shared/data (" << ict << ")";
  const fs::path out = fs::path(RIGMAP_TEST_OUTPUT) / "rig" / "ict-actor";
  fs::remove_all(out);
  rig::make_compact_actor(ict, out.string());
  const fs::path checked_in = fs::path(rig::rig_data_dir()) / "ict-actor";
  for (const char* name : {"ict-actor.obj", "ict-actor.rig.json"}) {
    const std::string made = slurp(out / name);
    ASSERT_FALSE(made.empty()) << name;
    EXPECT_TRUE(made == slurp(checked_in / name))
        << name << " differs from the checked-in " << (checked_in / name)
        << ": run `make actor` and commit the result";
  }
  EXPECT_EQ(slurp(checked_in / "LICENSE"), slurp(fs::path(ict) / "LICENSE"));
  // Every vertex the full mesh's eye painting resolves is kept.
  const rig::Mesh full = rig::read_mesh(ict + "/generic_neutral_mesh.obj");
  EXPECT_EQ(rig::painted_eye_vertices(ict_actor().neutral_mesh).size(),
            rig::painted_eye_vertices(full).size());
  std::uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(checked_in)) total += e.file_size();
  EXPECT_LE(total, 3u * 1000u * 1000u);
}

TEST(RigCompactActor, BuiltinLoadsAndThePerformanceDrivesIt) {
  const rig::Rig& actor = ict_actor();
  EXPECT_EQ(actor.shapes.size(), 51u);
  EXPECT_GE(actor.shape_index("eyeBlinkLeft"), 0);
  EXPECT_GE(actor.shape_index("browInnerUp"), 0);
  EXPECT_LT(actor.shape_index("eyeBlink_L"), 0);
  EXPECT_LE(actor.neutral_mesh.trimesh.n_vertices(), 7000u);
  // The eyes are painted (rig/materials.h): the decimated sclera keeps a clear cornea.
  ASSERT_EQ(actor.neutral_mesh.vertex_tint.size(), actor.neutral_mesh.trimesh.n_vertices());
  const retarget::Sequence take = rig::builtin_performance();
  const rig::BoundTrack bound = rig::bind_track(take, actor, "builtin performance");
  EXPECT_EQ(bound.num_bound(), static_cast<int>(take.channels.size()));
  EXPECT_TRUE(bound.unmatched_channels().empty());
  // A blink closes the left eye: the upper lid moves down.
  rig::Evaluator evaluator(actor);
  Eigen::VectorXd p = actor.default_parameters();
  const rig::TriMesh neutral = evaluator.evaluate(p).trimesh;
  p[actor.parameter_index("eyeBlinkLeft")] = 1.0;
  const rig::TriMesh& blink = evaluator.evaluate(p).trimesh;
  float most_down = 0.0f;
  for (const auto v : blink.vertices())
    most_down = std::min(most_down, blink.point(v)[1] - neutral.point(v)[1]);
  EXPECT_LT(most_down, -0.3f);  // cm
}

TEST(RigCompactActor, LipsAreFacesOfTheirOwn) {
  const rig::Mesh& mesh = ict_actor().neutral_mesh;
  const int lips = material_named(mesh, "M_Lips");
  ASSERT_GE(lips, 0);
  const rig::Material& material = mesh.materials[static_cast<size_t>(lips)];
  EXPECT_EQ(material.color, rig::known_material("M_Lips")->color);
  EXPECT_TRUE(material.visible);
  // The lip faces span the mouth: about 5 cm wide, centred, below the eyes and the nose tip.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  int faces = 0;
  for (const auto f : mesh.trimesh.faces()) {
    if (mesh.face_material[static_cast<size_t>(f.idx())] != lips) continue;
    ++faces;
    for (const auto v : mesh.trimesh.fv_range(f)) {
      const auto& p = mesh.trimesh.point(v);
      lo = lo.cwiseMin(Eigen::Vector3f(p[0], p[1], p[2]));
      hi = hi.cwiseMax(Eigen::Vector3f(p[0], p[1], p[2]));
    }
  }
  EXPECT_GE(faces, 60);
  EXPECT_GT(hi.x() - lo.x(), 3.5f);
  EXPECT_LT(hi.x() - lo.x(), 7.0f);
  EXPECT_LT(std::abs(hi.x() + lo.x()), 0.6f);
  EXPECT_GT(hi.y() - lo.y(), 1.0f);
  EXPECT_LT(hi.y() - lo.y(), 3.5f);
  float nose_tip_y = 0.0f, front = -1e9f;
  for (const auto v : mesh.trimesh.vertices())
    if (mesh.trimesh.point(v)[2] > front) {
      front = mesh.trimesh.point(v)[2];
      nose_tip_y = mesh.trimesh.point(v)[1];
    }
  EXPECT_LT(hi.y(), nose_tip_y);
}

TEST(RigCompactActor, EachEyeHasAPupilAndAClearCornea) {
  const rig::Mesh& mesh = ict_actor().neutral_mesh;
  ASSERT_EQ(mesh.vertex_tint.size(), mesh.trimesh.n_vertices());
  // Each eye has a dark pupil (tint 0.08 at its centre, rig/materials.h) over several vertices
  // and a clear cornea over the sclera.
  for (const char* side : {"Left", "Right"}) {
    std::set<int> pupil, clear;
    for (const auto f : mesh.trimesh.faces()) {
      const std::string& name =
          mesh.materials[mesh.face_material[static_cast<size_t>(f.idx())]].name;
      for (const auto v : mesh.trimesh.fv_range(f)) {
        const auto& t = mesh.vertex_tint[static_cast<size_t>(v.idx())];
        if (name == std::string("M_Iris") + side && t[0] < 0.1f) pupil.insert(v.idx());
        if (name == std::string("M_Sclera") + side && t[3] == 0.0f) clear.insert(v.idx());
      }
    }
    EXPECT_GE(pupil.size(), 30u) << side;
    EXPECT_GE(clear.size(), 30u) << side;
  }
}

// A Live Link Face take (52 blendshape channels and the head and eye rotations) drives every
// shape; tongueOut, which ICT has no shape for, drives nothing, as the rotations do not.
TEST(RigCompactActor, ALiveLinkFaceTakeBindsEveryShape) {
  const std::string take_path = std::string(RIGMAP_SHARED_DATA) + "/livelinkface/S07-001.csv";
  if (!fs::exists(take_path))
    GTEST_SKIP() << "no Live Link Face take in ../shared (" << take_path << ")";
  const retarget::Sequence take = rig::load_sequence(take_path);
  const rig::Rig& actor = ict_actor();
  const rig::BoundTrack bound = rig::bind_track(take, actor, take_path);
  EXPECT_EQ(bound.num_bound(), 51);
  EXPECT_TRUE(bound.undriven_parameters().empty());
  const auto& unmatched = bound.unmatched_channels();
  EXPECT_NE(std::find(unmatched.begin(), unmatched.end(), "TongueOut"), unmatched.end());
  EXPECT_EQ(unmatched.size(), take.channels.size() - 51u);  // TongueOut and the rotations
  rig::Evaluator evaluator(actor);
  const Eigen::Index row = bound.parameters.rows() / 2;
  const rig::TriMesh& posed = evaluator.evaluate(bound.parameters.row(row).transpose()).trimesh;
  for (const auto v : posed.vertices())
    ASSERT_TRUE(std::isfinite(posed.point(v)[0] + posed.point(v)[1] + posed.point(v)[2]));
}

}  // namespace
