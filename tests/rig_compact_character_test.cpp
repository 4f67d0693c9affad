// The compact stylised character (rig/compact_character.h): the checked-in rig/data/ict-character
// is what the generator writes from ../shared/data/ict-facekit, byte for byte;
// builtin:ict-character loads it, is not the actor (other proportions, other materials), has
// builtin:character's control names and correctives, and the built-in artist's poses drive it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rig/bind.h"
#include "rig/builtin.h"
#include "rig/builtin_performance.h"
#include "rig/compact_character.h"
#include "rig/evaluator.h"
#include "rig/rig.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const rig::Rig& character() {
  static const rig::Rig c = rig::load_rig("builtin:ict-character");
  return c;
}

const rig::Material* material_named(const rig::Mesh& mesh, const std::string& name) {
  for (const rig::Material& m : mesh.materials)
    if (m.name == name) return &m;
  return nullptr;
}

// The extent of the faces of `material` along each axis.
Eigen::Vector3f extent(const rig::Mesh& mesh, const std::string& material) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto f : mesh.trimesh.faces()) {
    if (mesh.materials[mesh.face_material[static_cast<size_t>(f.idx())]].name != material) continue;
    for (const auto v : mesh.trimesh.fv_range(f)) {
      const auto& p = mesh.trimesh.point(v);
      lo = lo.cwiseMin(Eigen::Vector3f(p[0], p[1], p[2]));
      hi = hi.cwiseMax(Eigen::Vector3f(p[0], p[1], p[2]));
    }
  }
  return hi - lo;
}

TEST(RigCompactCharacter, CheckedInFilesAreWhatTheGeneratorWrites) {
  const std::string ict = std::string(RIGMAP_SHARED_DATA) + "/ict-facekit";
  if (!fs::exists(ict + "/generic_neutral_mesh.obj"))
    GTEST_SKIP() << "ICT-FaceKit is not in ../shared/data (" << ict << ")";
  const fs::path out = fs::path(RIGMAP_TEST_OUTPUT) / "rig" / "ict-character";
  fs::remove_all(out);
  rig::make_compact_character(ict, out.string());
  const fs::path checked_in = fs::path(rig::rig_data_dir()) / "ict-character";
  for (const char* name : {"ict-character.obj", "ict-character.rig.json"}) {
    const std::string made = slurp(out / name);
    ASSERT_FALSE(made.empty()) << name;
    EXPECT_TRUE(made == slurp(checked_in / name))
        << name << " differs from the checked-in " << (checked_in / name)
        << ": run `make character` and commit the result";
  }
  EXPECT_EQ(slurp(checked_in / "LICENSE"), slurp(fs::path(ict) / "LICENSE"));
}

TEST(RigCompactCharacter, IsCompact) {
  const fs::path checked_in = fs::path(rig::rig_data_dir()) / "ict-character";
  std::uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(checked_in)) total += e.file_size();
  EXPECT_LE(total, 3u * 1000u * 1000u);
  EXPECT_TRUE(fs::exists(checked_in / "LICENSE"));
  EXPECT_LE(character().neutral_mesh.trimesh.n_vertices(), 7000u);
}

// builtin:character's controls, by name, so the built-in artist and every binding by those names
// pose it; its combination shapes are correctives of ICT's shapes.
TEST(RigCompactCharacter, HasTheCharacterControlsAndCorrectives) {
  const rig::Rig& c = character();
  const rig::Rig toy = rig::builtin_character();
  for (const rig::Control& control : toy.controls) {
    const int i = c.parameter_index(control.name);
    ASSERT_GE(i, 0) << control.name;
    EXPECT_EQ(c.controls[static_cast<size_t>(i)].min, control.min) << control.name;
    EXPECT_EQ(c.controls[static_cast<size_t>(i)].max, control.max) << control.name;
  }
  EXPECT_GE(c.controls.size(), 8u);
  EXPECT_LE(c.controls.size(), 16u);
  int combinations = 0;
  for (const rig::Blendshape& s : c.shapes) combinations += !s.combination.empty();
  EXPECT_GE(combinations, 2);
  // Every control drives shapes (no joints: ICT's shapes move the jaw and the eyes).
  for (const rig::Control& control : c.controls)
    EXPECT_FALSE(control.drives.empty()) << control.name;

  // The artist's poses bind every channel; a pose moves the mouth.
  const retarget::Sequence take = rig::builtin_performance();
  const retarget::Sequence poses = rig::builtin_artist_pose(take);
  const rig::BoundTrack bound = rig::bind_track(poses, c, "builtin artist");
  EXPECT_EQ(bound.num_bound(), static_cast<int>(poses.channels.size()));
  rig::Evaluator evaluator(c);
  Eigen::VectorXd p = c.default_parameters();
  const rig::TriMesh neutral = evaluator.evaluate(p).trimesh;
  p[c.parameter_index("mouth_open")] = 1.0;
  p[c.parameter_index("smile")] = 1.0;
  const rig::TriMesh& open = evaluator.evaluate(p).trimesh;
  float most_down = 0.0f;
  for (const auto v : open.vertices())
    most_down = std::min(most_down, open.point(v)[1] - neutral.point(v)[1]);
  EXPECT_LT(most_down, -1.0f);  // cm: the jaw opens
}

// Not the actor: larger eyes, a narrower jaw relative to the head, other colours.
TEST(RigCompactCharacter, IsNotTheActor) {
  const rig::Mesh& c = character().neutral_mesh;
  const rig::Mesh& a = rig::load_rig("builtin:ict-actor").neutral_mesh;
  EXPECT_GT(extent(c, "M_ScleraLeft").x(), 1.12f * extent(a, "M_ScleraLeft").x());
  for (const char* name : {"M_Face", "M_Lips", "M_IrisLeft", "M_ScleraLeft"}) {
    const rig::Material* mc = material_named(c, name);
    const rig::Material* ma = material_named(a, name);
    ASSERT_TRUE(mc && ma) << name;
    EXPECT_NE(mc->color, ma->color) << name;
  }
  // The eyes are painted as the actor's are: a pupil in each iris.
  ASSERT_EQ(c.vertex_tint.size(), c.trimesh.n_vertices());
  EXPECT_TRUE(std::any_of(c.vertex_tint.begin(), c.vertex_tint.end(),
                          [](const auto& t) { return t[0] < 0.1f; }));
}

}  // namespace
