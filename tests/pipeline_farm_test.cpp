// `rigmap farm`: the scripts of the farm recipe. What they say (the Slurm chain, quoting, options),
// that bash accepts them, and the shell scheduler's script run for real against a whole run.
// The Slurm scripts run on a real Slurm in `make test-farm` (tests/farm/test_farm.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_util.h"
#include "pipeline/farm.h"
#include "pipeline/global.h"

namespace fs = std::filesystem;

using cli_test::slurp;

namespace {

fs::path test_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "farm" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

pipeline::FarmSpec spec_in(const fs::path& dir) {
  pipeline::FarmSpec spec;
  spec.rigmap = "/opt/rig map/bin/rigmap";
  spec.job = (dir / "shot's job.json").string();
  spec.out_dir = (dir / "out").string();
  spec.video = "clip.mp4";
  spec.crf = 18;
  spec.preset = "fast";
  spec.shards = 4;
  spec.name = "rigmap-out";
  return spec;
}

// A small job of the built-in faces: 24 frames, 48x48 panels.
std::string write_job(const fs::path& dir, const std::string& source_rig) {
  const nlohmann::json job = {
      {"source", {{"sequence", "builtin:performance"}, {"rig", source_rig}}},
      {"character", "builtin:character"},
      {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
      {"methods", {"rls-lle-linear"}},
      {"render", {{"size", {48, 48}}, {"frames", "0-23"}}}};
  const std::string path = (dir / "job.json").string();
  std::ofstream(path) << job.dump(2);
  return path;
}

}  // namespace

TEST(FarmScripts, SlurmChainsFitRenderArrayAndEncode) {
  const fs::path dir = test_dir();
  pipeline::FarmSpec spec = spec_in(dir);
  spec.partition = "render";
  spec.cpus_per_task = 3;
  const std::vector<pipeline::FarmScript> s = pipeline::farm_scripts(spec);
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].file, "fit.sbatch");
  EXPECT_EQ(s[1].file, "render.sbatch");
  EXPECT_EQ(s[2].file, "encode.sbatch");
  EXPECT_EQ(s[3].file, "requeue.sh");
  EXPECT_EQ(s[4].file, "submit.sh");
  const std::string rigmap = "'/opt/rig map/bin/rigmap'";
  const std::string job = "'" + (dir / "shot'\\''s job.json").string() + "'";
  const std::string out = "'" + (dir / "out").string() + "'";
  const std::string logs = (dir / "out" / "logs").string();
  EXPECT_NE(s[0].text.find("exec " + rigmap + " run " + job + " -o " + out + " --stage fit\n"),
            std::string::npos)
      << s[0].text;
  EXPECT_NE(s[0].text.find("#SBATCH --output=" + logs + "/fit-%j.log\n"), std::string::npos);
  EXPECT_NE(s[1].text.find("#SBATCH --array=0-3\n"), std::string::npos) << s[1].text;
  EXPECT_NE(s[1].text.find("--stage render --shard \"${SLURM_ARRAY_TASK_ID}/4\"\n"),
            std::string::npos);
  EXPECT_NE(s[1].text.find("#SBATCH --output=" + logs + "/render-%A_%a.log\n"), std::string::npos);
  EXPECT_NE(s[2].text.find("exec " + rigmap + " encode " + out + " -o '" +
                           (dir / "out" / "clip.mp4").string() + "' --crf 18 --preset 'fast'\n"),
            std::string::npos)
      << s[2].text;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(s[i].text.find("#SBATCH --partition=render\n"), std::string::npos) << s[i].file;
    EXPECT_NE(s[i].text.find("#SBATCH --cpus-per-task=3\n"), std::string::npos) << s[i].file;
    EXPECT_EQ(s[i].text.rfind("#!/bin/bash\n", 0), 0u) << s[i].file;
  }
  EXPECT_NE(
      s[4].text.find("--dependency=afterok:$fit '" + (dir / "out/farm/render.sbatch").string()),
      std::string::npos)
      << s[4].text;
  EXPECT_NE(
      s[4].text.find("--dependency=afterok:$render '" + (dir / "out/farm/encode.sbatch").string()),
      std::string::npos);
  EXPECT_NE(s[3].text.find("scontrol requeue \"${render}_$i\""), std::string::npos) << s[3].text;
}

TEST(FarmScripts, DefaultsLeaveSlurmOptionsOutAndNoVideoMeansNoEncode) {
  const fs::path dir = test_dir();
  pipeline::FarmSpec spec = spec_in(dir);
  spec.video = "";
  const std::vector<pipeline::FarmScript> s = pipeline::farm_scripts(spec);
  ASSERT_EQ(s.size(), 4u);
  for (const pipeline::FarmScript& f : s) {
    EXPECT_NE(f.file, "encode.sbatch");
    EXPECT_EQ(f.text.find("--partition"), std::string::npos) << f.file;
    EXPECT_EQ(f.text.find("--cpus-per-task"), std::string::npos) << f.file;
    EXPECT_EQ(f.text.find("encode.sbatch"), std::string::npos) << f.file;
  }
}

TEST(FarmScripts, RefusesBadSpecs) {
  const fs::path dir = test_dir();
  pipeline::FarmSpec spec = spec_in(dir);
  spec.shards = 0;
  EXPECT_THROW(pipeline::farm_scripts(spec), pipeline::UsageError);
  spec = spec_in(dir);
  spec.job = "relative/job.json";
  EXPECT_THROW(pipeline::farm_scripts(spec), pipeline::UsageError);
  spec = spec_in(dir);
  spec.scheduler = "pbs";
  EXPECT_THROW(pipeline::farm_scripts(spec), pipeline::UsageError);
}

TEST(FarmScripts, WrittenExecutableAndBashAcceptsThem) {
  const fs::path dir = test_dir();
  for (const char* scheduler : {"slurm", "shell"}) {
    pipeline::FarmSpec spec = spec_in(dir);
    spec.scheduler = scheduler;
    const std::vector<std::string> paths = pipeline::write_farm_scripts(spec);
    EXPECT_TRUE(fs::is_directory(dir / "out" / "logs"));
    for (const std::string& p : paths) {
      EXPECT_NE(fs::status(p).permissions() & fs::perms::owner_exec, fs::perms::none) << p;
      EXPECT_EQ(std::system(("bash -n '" + p + "'").c_str()), 0) << p << ":\n" << slurp(p);
    }
  }
  for (const auto& e : fs::directory_iterator(dir / "out" / "farm")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

TEST(FarmCommand, ShellScriptEqualsAWholeRun) {
  const fs::path dir = test_dir();
  const std::string job = write_job(dir, "builtin:actor");
  cli_test::RunResult r = cli_test::rigmap("run " + job + " -q -o " + (dir / "whole").string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = cli_test::rigmap("farm shell " + job + " --shards 3 -o " + (dir / "farm").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path script = dir / "farm" / "farm" / "run.sh";
  EXPECT_NE(r.output.find(script.string()), std::string::npos) << r.output;
  ASSERT_EQ(std::system(("'" + script.string() + "' >/dev/null").c_str()), 0)
      << slurp(dir / "farm" / "logs" / "render-0.log");
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "whole" / "frames")) {
    EXPECT_EQ(slurp(e.path()), slurp(dir / "farm" / "frames" / e.path().filename()))
        << e.path().filename();
    ++frames;
  }
  EXPECT_EQ(frames, 24);
  EXPECT_EQ(slurp(dir / "whole" / "comparison.mp4"), slurp(dir / "farm" / "comparison.mp4"));
  for (const char* log : {"fit.log", "render-0.log", "render-2.log", "encode.log"}) {
    EXPECT_TRUE(fs::exists(dir / "farm" / "logs" / log)) << log;
  }
}

TEST(FarmCommand, AFailingShardStopsTheShellScriptBeforeEncode) {
  const fs::path dir = test_dir();
  std::ofstream(dir / "broken.rig.json") << "{\"not\": \"a rig\"";
  const std::string job = write_job(dir, "broken.rig.json");
  cli_test::RunResult r = cli_test::rigmap("farm shell " + job + " --shards 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = (dir / "farm" / "run.sh").string();
  const int status =
      std::system(("'" + script + "' 2>'" + (dir / "err.txt").string() + "'").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << "a shard's exit code, bad input";
  EXPECT_NE(slurp(dir / "err.txt").find("shard 1/2 failed (exit 2)"), std::string::npos)
      << slurp(dir / "err.txt");
  EXPECT_FALSE(fs::exists(dir / "logs" / "encode.log")) << "encode ran after a failed shard";
  EXPECT_FALSE(fs::exists(dir / "comparison.mp4"));
}

TEST(FarmCommand, BadJobOrNoSbatchFailsClearly) {
  const fs::path dir = test_dir();
  const nlohmann::json bad = {{"source", {{"sequence", "missing.csv"}}},
                              {"character", "builtin:character"},
                              {"methods", {"rls-lle-linear"}}};
  std::ofstream(dir / "bad.json") << bad.dump();
  cli_test::RunResult r =
      cli_test::rigmap("farm slurm " + (dir / "bad.json").string() + " --shards 2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("missing.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "farm")) << "scripts written for a bad job";

  const std::string job = write_job(dir, "builtin:actor");
  r = cli_test::rigmap("farm slurm " + job + " --shards 0");
  EXPECT_NE(r.status, 0) << r.output;
  // Submitting where Slurm's commands are missing: exit 3 and why.
  const std::string command = std::string("PATH=/nonexistent '") + RIGMAP_EXE + "' farm slurm " +
                              job + " --shards 2 --submit 2>&1";
  std::FILE* p = popen(command.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 3) << output;
  EXPECT_NE(output.find("sbatch is not on PATH"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "farm" / "jobs.env")) << "nothing was submitted";
}
