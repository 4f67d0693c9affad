// The compact ICT actor (rig/compact_actor.h): the checked-in rig/data/ict-actor is what the
// generator writes from ../shared/data/ict-facekit, byte for byte; builtin:ict-actor loads it and
// the built-in performance drives it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rig/bind.h"
#include "rig/builtin.h"
#include "rig/builtin_performance.h"
#include "rig/compact_actor.h"
#include "rig/evaluator.h"
#include "rig/rig.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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
  std::uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(checked_in)) total += e.file_size();
  EXPECT_LE(total, 3u * 1000u * 1000u);
}

TEST(RigCompactActor, BuiltinLoadsAndThePerformanceDrivesIt) {
  const rig::Rig actor = rig::load_rig("builtin:ict-actor");
  EXPECT_EQ(actor.shapes.size(), 51u);
  EXPECT_GE(actor.shape_index("eyeBlinkLeft"), 0);
  EXPECT_GE(actor.shape_index("browInnerUp"), 0);
  EXPECT_LT(actor.shape_index("eyeBlink_L"), 0);
  EXPECT_LE(actor.neutral_mesh.trimesh.n_vertices(), 6000u);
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

}  // namespace
