// `rigmap pose`, `rigmap rig from-obj` and `rigmap info` on meshes and rigs, run as the binary.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.h"
#include "rig/builtin.h"
#include "rig/mesh_io.h"
#include "rig/rig_io.h"

namespace fs = std::filesystem;

namespace {

std::string out_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "rig_cli";
  fs::create_directories(d);
  return d.string();
}

// Runs rigmap with args; returns the exit status, stdout+stderr in *out. (Through a pipe: ctest
// runs these tests as parallel processes, so a shared log file would mix their outputs.)
int rigmap(const std::string& args, std::string* out) {
  const cli_test::RunResult r = cli_test::rigmap(args);
  *out = r.output;
  return r.status;
}

TEST(RigCommands, PoseWithSetWritesTheMesh) {
  const std::string obj = out_dir() + "/smile.obj";
  fs::remove(obj);
  std::string out;
  ASSERT_EQ(
      rigmap("pose --rig builtin:character --set smile=1 --set mouth_open=0.5 -o " + obj, &out), 0)
      << out;
  const rig::Mesh m = rig::read_mesh(obj);
  const rig::Rig c = rig::builtin_character();
  ASSERT_EQ(m.trimesh.n_vertices(), c.neutral().trimesh.n_vertices());
  double moved = 0.0;
  for (auto v : m.trimesh.vertices())
    moved = std::max(moved, double((m.trimesh.point(v) - c.neutral().trimesh.point(v)).norm()));
  EXPECT_GT(moved, 0.5);
  EXPECT_EQ(m.materials.size(), c.neutral().materials.size());
}

TEST(RigCommands, PoseClampsAndWarns) {
  const std::string obj = out_dir() + "/clamped.obj";
  std::string out;
  ASSERT_EQ(rigmap("pose --rig builtin:character --set smile=3 -o " + obj, &out), 0) << out;
  EXPECT_NE(out.find("smile = 3 clamped to [-1, 1]"), std::string::npos) << out;
}

TEST(RigCommands, PoseErrors) {
  std::string out;
  EXPECT_EQ(rigmap("pose --rig builtin:character --set grin=1 -o " + out_dir() + "/x.obj", &out), 2)
      << out;
  EXPECT_NE(out.find("no parameter 'grin'"), std::string::npos) << out;
  EXPECT_EQ(rigmap("pose --rig builtin:nobody --set a=1 -o " + out_dir() + "/x.obj", &out), 2)
      << out;
  EXPECT_EQ(rigmap("pose --set a=1 -o " + out_dir() + "/x.obj", &out), 1) << out;  // --rig missing
  EXPECT_FALSE(fs::exists(out_dir() + "/x.obj"));
}

TEST(RigCommands, PoseFromALiveLinkFaceTakeBindsByName) {
  const std::string take = std::string(RIGMAP_SHARED_DATA) + "/livelinkface/alex_rom_3.csv";
  if (!fs::exists(take)) GTEST_SKIP() << "needs " << take;
  const std::string obj = out_dir() + "/take.obj";
  std::string out;
  ASSERT_EQ(rigmap("pose --rig builtin:actor --params " + take + " --frame 1200 -o " + obj, &out),
            0)
      << out;
  const rig::Mesh m = rig::read_mesh(obj);
  const rig::Rig a = rig::builtin_actor();
  double moved = 0.0;
  for (auto v : m.trimesh.vertices())
    moved = std::max(moved, double((m.trimesh.point(v) - a.neutral().trimesh.point(v)).norm()));
  EXPECT_GT(moved, 0.01);
  // The character's controls are not ARKit-named: nothing binds.
  EXPECT_EQ(rigmap("pose --rig builtin:character --params " + take + " -o " + obj + "2", &out), 2)
      << out;
}

TEST(RigCommands, FromObjAndInfo) {
  const std::string dir = std::string(RIGMAP_TEST_DATA) + "/rig/objset";
  const std::string json = out_dir() + "/objset.rig.json";
  fs::remove(json);
  std::string out;
  ASSERT_EQ(rigmap("rig from-obj " + dir + " -o " + json, &out), 0) << out;
  EXPECT_EQ(rig::read_rig_json(json).shapes.size(), 2u);
  ASSERT_EQ(rigmap("info " + dir + "/neutral.obj", &out), 0) << out;
  EXPECT_NE(out.find("vertices   6"), std::string::npos) << out;
  EXPECT_NE(out.find("right"), std::string::npos) << out;
  ASSERT_EQ(rigmap("info " + json, &out), 0) << out;
  EXPECT_NE(out.find("shapes     2"), std::string::npos) << out;
  EXPECT_NE(out.find("wide"), std::string::npos) << out;
  EXPECT_EQ(rigmap("rig from-obj " + dir + "/nothing -o " + json, &out), 2) << out;
}

}  // namespace
