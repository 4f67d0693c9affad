// rigmap export and a job's outputs.gltf: the clip validates, and read back by rigmap's importer it
// gives the vertices `rigmap pose` writes; bad input is exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "gltf_test_util.h"
#include "rig/builtin.h"
#include "rig/mesh_io.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class CliExport : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder per test: ctest runs them in parallel.
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "cli_export" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(CliExport, BuiltinCharacterValidatesAndMatchesPose) {
  const rig::Rig character = rig::builtin_character();
  const std::string track = (dir_ / "track.csv").string();
  retarget::write_sequence(gltf_test::moving_track(character, 24), track);
  const std::string glb = (dir_ / "clip.glb").string();
  const auto r =
      cli_test::rigmap("export --rig builtin:character --params " + track + " -o " + glb);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("24 frames at 30 fps, 14 morph targets"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 joints"), std::string::npos) << r.output;

  json report;
  gltf_test::validate(glb, report);
  if (!HasFailure() && !IsSkipped()) {
    EXPECT_EQ(report["issues"]["numErrors"], 0) << gltf_test::messages(report);
    EXPECT_EQ(report["issues"]["numWarnings"], 0) << gltf_test::messages(report);
  }

  const gltf_test::ReadBack back(glb);
  for (int frame : {0, 9, 23}) {
    const std::string obj = (dir_ / ("pose" + std::to_string(frame) + ".obj")).string();
    const auto p = cli_test::rigmap("pose --rig builtin:character --params " + track + " --frame " +
                                    std::to_string(frame) + " -o " + obj);
    ASSERT_EQ(p.status, 0) << p.output;
    const rig::Mesh posed = rig::read_mesh(obj);
    EXPECT_LE(gltf_test::max_difference(back.positions(static_cast<size_t>(frame)), posed), 1e-5)
        << "frame " << frame;
  }
}

TEST_F(CliExport, BadInputIsExitTwo) {
  const std::string track = (dir_ / "track.csv").string();
  retarget::write_sequence(gltf_test::moving_track(rig::builtin_character(), 3), track);
  auto r = cli_test::rigmap("export --rig builtin:character --params " + track + " -o " +
                            (dir_ / "clip.fbx").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("clip.fbx"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(".glb or .gltf"), std::string::npos) << r.output;
  // A track none of whose channels names a parameter of the rig.
  r = cli_test::rigmap("export --rig builtin:character --params builtin:performance -o " +
                       (dir_ / "clip.glb").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("builtin:performance"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "clip.glb"));
}

TEST_F(CliExport, JobWritesAClipPerMethod) {
  std::string take = "frame,jawOpen,mouthSmileLeft\n";
  for (int i = 0; i < 20; ++i)
    take += std::to_string(i) + "," + std::to_string(i / 20.0) + "," + std::to_string(i % 3) + "\n";
  std::ofstream(dir_ / "take.csv") << take;
  std::ofstream(dir_ / "examples.csv") << "frame,mouth_open\n0,0\n5,0.2\n10,0.5\n15,0.7\n";
  const json job = {{"source", "take.csv"},
                    {"character", "builtin:character"},
                    {"examples", "examples.csv"},
                    {"methods", {"rls-none-linear"}},
                    {"outputs", {{"video", ""}, {"frames", ""}, {"sheet", ""}, {"gltf", "gltf"}}}};
  std::ofstream(dir_ / "job.json") << job.dump();
  const fs::path out = dir_ / "out";
  const auto r = cli_test::rigmap("run " + (dir_ / "job.json").string() + " -o " + out.string() +
                                  " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string glb = (out / "gltf" / "rls-none-linear.glb").string();
  ASSERT_TRUE(fs::exists(glb)) << r.output;
  // The clip is the method's track on the character: a key per frame, mouth_open's weights.
  const gltf_test::ReadBack back(glb);
  EXPECT_EQ(back.clip.times.size(), 20u);
  const std::string pose_obj = (dir_ / "pose.obj").string();
  const auto p = cli_test::rigmap("pose --rig builtin:character --params " +
                                  (out / "tracks" / "rls-none-linear.csv").string() +
                                  " --frame 15 -o " + pose_obj);
  ASSERT_EQ(p.status, 0) << p.output;
  EXPECT_LE(gltf_test::max_difference(back.positions(15), rig::read_mesh(pose_obj)), 1e-5);
  // The stage's manifest lists it.
  EXPECT_NE(cli_test::slurp((out / "manifest-fit.json").string()).find("rls-none-linear.glb"),
            std::string::npos);
}

}  // namespace
