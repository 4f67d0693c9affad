// --look studio|flat on the command line and render.look in a job: studio is the default's pixels
// exactly, whether the occlusion comes from the cache folder or is baked in memory; flat renders
// other ones; a job that names no look writes the look it used into its job.json; a bad value is
// exit 2 naming the flag or the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.h"

namespace fs = std::filesystem;
using cli_test::rigmap;
using cli_test::slurp;

namespace {

std::string out_dir(const std::string& name) {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "look" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

}  // namespace

TEST(Look, StudioIsTheDefaultsPixelsAndFlatDiffers) {
  const std::string d = out_dir("render");
  std::ofstream(d + "/params.csv") << "frame,mouth_open,smile\n0,0.6,0.4\n";
  const std::string args = "render --rig builtin:ict-character --params " + d +
                           "/params.csv --size 96x96 -q -o " + d + "/";
  ASSERT_EQ(rigmap(args + "default").status, 0);
  ASSERT_EQ(rigmap(args + "flat --look flat").status, 0);
  const std::string cache = d + "/cache";
  const auto studio = cli_test::shell("RIGMAP_CACHE_DIR='" + cache + "' '" + RIGMAP_EXE + "' " +
                                      args + "studio --look studio");
  ASSERT_EQ(studio.status, 0) << studio.output;
  const std::string frame = "/frame_00000.png";
  const std::string plain = slurp(d + "/default" + frame);
  ASSERT_FALSE(plain.empty());
  EXPECT_EQ(slurp(d + "/studio" + frame), plain);
  EXPECT_NE(slurp(d + "/flat" + frame), plain);
  // The occlusion went beside the rig cache.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(cache))
    entries += e.path().extension() == ".ao" ? 1 : 0;
  EXPECT_EQ(entries, 1);
}

TEST(Look, ABadLookIsExit2NamingTheFlagOrTheKey) {
  const std::string d = out_dir("bad");
  std::ofstream(d + "/params.csv") << "frame,jawOpen\n0,0.2\n";
  const auto r = rigmap("render --rig builtin:actor --params " + d +
                        "/params.csv --size 32x32 --look shiny -o " + d + "/frames");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--look"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("shiny"), std::string::npos) << r.output;
  const auto c = rigmap("compare --panel m=builtin:actor:" + d + "/params.csv --look dull -o " + d +
                        "/compare");
  EXPECT_EQ(c.status, 2) << c.output;
  EXPECT_NE(c.output.find("--look"), std::string::npos) << c.output;

  nlohmann::json job = {{"version", 1},
                        {"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
                        {"character", "builtin:character"},
                        {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
                        {"methods", {"rls-none-linear"}},
                        {"render", {{"size", {32, 32}}, {"look", "shiny"}}}};
  std::ofstream(d + "/job.json") << job.dump(2);
  const auto run = rigmap("run " + d + "/job.json -o " + d + "/out");
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find("render.look"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("shiny"), std::string::npos) << run.output;
}

TEST(Look, AJobThatNamesNoLookRecordsStudioInItsManifest) {
  const std::string d = out_dir("job");
  nlohmann::json job = {{"version", 1},
                        {"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
                        {"character", "builtin:character"},
                        {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
                        {"methods", {"rls-none-linear"}},
                        {"outputs", {{"video", ""}, {"sheet", ""}}},
                        {"render", {{"size", {32, 32}}, {"frames", "0-1"}}}};
  std::ofstream(d + "/job.json") << job.dump(2);
  const auto run = rigmap("run " + d + "/job.json -q -o " + d + "/out");
  ASSERT_EQ(run.status, 0) << run.output;
  const auto manifest = nlohmann::json::parse(slurp(d + "/out/manifest.json"));
  EXPECT_EQ(manifest["job"]["render"]["look"], "studio");
  EXPECT_GT(manifest["render"]["occlusion_seconds"].get<double>(), 0.0);
  // Run again from the recorded job with the other look: other pixels, and that look recorded.
  nlohmann::json flat = manifest["job"];
  flat["render"]["look"] = "flat";
  std::ofstream(d + "/flat.json") << flat.dump(2);
  const auto again = rigmap("run " + d + "/flat.json -q -o " + d + "/flat");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(d + "/flat/manifest.json"))["job"]["render"]["look"],
            "flat");
  int compared = 0;
  for (const auto& e : fs::directory_iterator(d + "/out/frames")) {
    const std::string other = slurp(d + "/flat/frames/" + e.path().filename().string());
    ASSERT_FALSE(other.empty()) << e.path();
    EXPECT_NE(slurp(e.path().string()), other) << e.path();
    ++compared;
  }
  EXPECT_EQ(compared, 2);
}

TEST(Look, VerboseSaysWhereTheOcclusionCameFrom) {
  const std::string d = out_dir("verbose");
  std::ofstream(d + "/params.csv") << "frame,mouth_open\n0,0.3\n";
  const std::string render = "RIGMAP_CACHE_DIR='" + d + "/cache' '" + RIGMAP_EXE +
                             "' render --rig builtin:ict-character --params " + d +
                             "/params.csv --size 32x32 -v -o " + d + "/";
  const auto first = cli_test::shell(render + "first");
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("render: occlusion of 1 rig: 1 baked, 0 from the cache or memory"),
            std::string::npos)
      << first.output;
  const auto second = cli_test::shell(render + "second");
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("render: occlusion of 1 rig: 0 baked, 1 from the cache or memory"),
            std::string::npos)
      << second.output;
  EXPECT_EQ(slurp(d + "/first/frame_00000.png"), slurp(d + "/second/frame_00000.png"));
  // Flat bakes nothing and says nothing of it.
  const auto flat = rigmap("render --rig builtin:ict-character --params " + d +
                           "/params.csv --size 32x32 -v --look flat -o " + d + "/flat");
  ASSERT_EQ(flat.status, 0) << flat.output;
  EXPECT_EQ(flat.output.find("occlusion"), std::string::npos) << flat.output;
}
