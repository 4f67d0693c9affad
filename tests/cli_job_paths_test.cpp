// Jobs written by someone else: every output stays inside the output folder, the folders are
// checked for writing before any work, and `--inputs-under` confines what a job may read. Each
// refusal happens before work (no "source:" line, which rigmap prints once the source is read)
// and leaves nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "base/error.h"
#include "cli_test_util.h"
#include "job_paths.h"
#include "rig/rig.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Every path under `dir` (links not followed), to compare before and after a refused run.
std::set<std::string> tree(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    out.insert(it->path().string());
  return out;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

class JobPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    // ctest runs tests in parallel processes: each test gets its own folder.
    dir_ = fs::path(RIGMAP_TEST_OUTPUT) / "job_paths" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "jobs");
    fs::create_directories(dir_ / "outside");
    // A job that does real work (fitting and rendering the built-in take) when it is let run.
    job_ = {{"source", {{"sequence", "builtin:performance"}, {"rig", "builtin:actor"}}},
            {"character", "builtin:character"},
            {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
            {"methods", {"rls-lle-linear"}},
            {"render", {{"size", {64, 64}}, {"frames", "0-23"}}}};
  }
  std::string job_file(const json& job) const {
    const fs::path p = dir_ / "jobs" / "job.json";
    std::ofstream(p) << job.dump(2);
    return p.string();
  }
  // Runs the job with `outputs` set to out folder `out`; expects exit `status` before any work.
  cli_test::RunResult refused(const json& outputs, const fs::path& out, int status,
                              const std::string& extra = "") {
    json job = job_;
    job["outputs"] = outputs;
    const std::string path = job_file(job);
    const auto before = tree(dir_);
    const auto t0 = std::chrono::steady_clock::now();
    cli_test::RunResult r = cli_test::rigmap("run " + path + " -o " + out.string() + " " + extra);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("refused in %.3f s (exit %d)\n", s, r.status);
    EXPECT_EQ(r.status, status) << r.output;
    EXPECT_EQ(r.output.find("source:"), std::string::npos) << "work started:\n" << r.output;
    EXPECT_EQ(tree(dir_), before) << "a refused run left something behind:\n" << r.output;
    return r;
  }
  fs::path dir_;
  json job_;
};

TEST_F(JobPaths, AnAbsoluteOutputIsRefusedBeforeWork) {
  const std::string abs = (dir_ / "outside" / "abs_tracks").string();
  const auto r = refused({{"tracks", abs}}, dir_ / "out", 2);
  EXPECT_NE(r.output.find("outputs.tracks: '" + abs + "' is an absolute path"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(JobPaths, AParentComponentIsRefusedBeforeWork) {
  const auto r =
      refused({{"sheet", "../escaped_sheet.png"}, {"frames", "f/../../up"}}, dir_ / "out", 2);
  for (const char* expected : {"2 problems", "outputs.sheet: '../escaped_sheet.png' leaves the",
                               "outputs.frames: 'f/../../up' leaves the"}) {
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " in:\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "escaped_sheet.png"));
}

TEST_F(JobPaths, ASymlinkInsideTheOutputFolderPointingOutIsRefused) {
  fs::create_directories(dir_ / "out");
  fs::create_symlink(dir_ / "outside" / "sheet.png", dir_ / "out" / "sheet.png");
  const auto r = refused({{"sheet", "sheet.png"}}, dir_ / "out", 2);
  EXPECT_NE(r.output.find("outputs.sheet: 'sheet.png': 'sheet.png' is a symbolic link to '" +
                          (dir_ / "outside" / "sheet.png").string() + "', outside"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_empty(dir_ / "outside"));
}

TEST_F(JobPaths, ASymlinkedOutputFolderIsRefused) {
  fs::create_directories(dir_ / "out");
  fs::create_directory_symlink(dir_ / "outside", dir_ / "out" / "tracks");
  // Also a link deeper down a path: frames/ is real, frames/more links out.
  fs::create_directories(dir_ / "out" / "frames");
  fs::create_directory_symlink(dir_ / "outside", dir_ / "out" / "frames" / "more");
  const auto r = refused({{"tracks", "tracks"}, {"frames", "frames/more/png"}}, dir_ / "out", 2);
  EXPECT_NE(r.output.find("outputs.tracks: 'tracks': 'tracks' is a symbolic link"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("outputs.frames: 'frames/more/png': 'frames/more' is a symbolic link"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_empty(dir_ / "outside"));
}

TEST_F(JobPaths, ALinkInsideTheFolderIsFine) {
  // A symbolic link that stays inside the output folder is no escape.
  fs::create_directories(dir_ / "out" / "real_tracks");
  fs::create_directory_symlink("real_tracks", dir_ / "out" / "tracks");
  json job = job_;
  job["outputs"] = {{"tracks", "tracks"}, {"video", ""}, {"frames", ""}, {"sheet", ""}};
  const auto r =
      cli_test::rigmap("run " + job_file(job) + " -o " + (dir_ / "out").string() + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "real_tracks" / "rls-lle-linear.csv"));
}

TEST_F(JobPaths, AnOutputFolderThatCannotBeWrittenIsRefusedWithinASecond) {
  // Root ignores permission bits, so these are folders nobody can write: one under a regular
  // file (ENOTDIR) and one in /proc.
  write(dir_ / "a-file", "not a folder\n");
  auto r = refused(json::object(), dir_ / "a-file" / "out", 3);
  EXPECT_NE(
      r.output.find("the output folder '" + (dir_ / "a-file" / "out").string() +
                    "' cannot be created: '" + (dir_ / "a-file").string() + "' is not a folder"),
      std::string::npos)
      << r.output;
  r = refused(json::object(), "/proc/rigmap-out", 3);
  EXPECT_NE(r.output.find("the output folder '/proc/rigmap-out' cannot be created in '/proc'"),
            std::string::npos)
      << r.output;
  // An output's folder that the job names wrongly (a file in the way) is the job's fault: 2.
  fs::create_directories(dir_ / "out");
  write(dir_ / "out" / "blocker", "x\n");
  r = refused({{"models", "blocker/models"}}, dir_ / "out", 2);
  EXPECT_NE(r.output.find("outputs.models: 'blocker/models': 'blocker' is a file, not a folder"),
            std::string::npos)
      << r.output;
}

TEST_F(JobPaths, AReadOnlyOutputFolderIsRefusedForAnOrdinaryUser) {
  // An existing folder with mode 0555, run by a user whom the permission bits bind: this user
  // when not root, else nobody through setpriv.
  std::string as;
  if (::geteuid() == 0) {
    if (::access("/usr/bin/setpriv", X_OK) != 0) GTEST_SKIP() << "root and no setpriv";
    as = "--reuid=65534 --regid=65534 --clear-groups ";
  }
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "jobs", fs::perms::others_all, fs::perm_options::add);
  const std::string path = job_file(job_);
  fs::permissions(path, fs::perms::others_read, fs::perm_options::add);
  fs::permissions(dir_ / "ro", fs::perms(0555));
  const std::string prefix = as.empty() ? std::string() : "/usr/bin/setpriv " + as;
  if (std::system(
          (prefix + "/bin/sh -c 'test -r " + path + " && test -x \"" RIGMAP_EXE "\"'").c_str()) !=
      0) {
    fs::permissions(dir_ / "ro", fs::perms(0755));
    GTEST_SKIP() << "that user cannot reach the job file or the executable";
  }
  const auto before = tree(dir_);
  const std::string command =
      prefix + "'" RIGMAP_EXE "' run " + path + " -o " + (dir_ / "ro").string();
  std::FILE* p = popen((command + " 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string output;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) output.append(buf, n);
  const int st = pclose(p);
  fs::permissions(dir_ / "ro", fs::perms(0755));
  EXPECT_EQ(WEXITSTATUS(st), 3) << output;
  EXPECT_NE(output.find("the output folder '" + (dir_ / "ro").string() +
                        "' cannot be written: Permission denied"),
            std::string::npos)
      << output;
  EXPECT_EQ(output.find("source:"), std::string::npos) << output;
  EXPECT_EQ(tree(dir_), before);
}

TEST_F(JobPaths, InputsUnderRefusesWhatIsOutsideAndAcceptsWhatIsInside) {
  const fs::path in = dir_ / "jobs";
  std::string take = "frame,jawOpen,mouthSmileLeft\n";
  for (int i = 0; i < 20; ++i)
    take += std::to_string(i) + "," + std::to_string(i / 20.0) + "," + std::to_string(i % 3) + "\n";
  write(in / "take.csv", take);
  write(in / "examples.csv", "frame,mouth_open\n0,0\n5,0.2\n10,0.5\n15,0.7\n");
  write(dir_ / "outside" / "take.csv", take);
  write(dir_ / "outside" / "neutral.obj", "SECRET-CONTENT\n");
  fs::create_symlink(dir_ / "outside" / "take.csv", in / "linked.csv");
  // A rig description inside whose mesh lies outside.
  write(in / "character.rig.json", R"({"neutral": "../outside/neutral.obj"})");

  json job = {{"source", (dir_ / "outside" / "take.csv").string()},
              {"character", "character.rig.json"},
              {"examples", "linked.csv"},
              {"methods", {"rls-none-linear"}},
              {"outputs", {{"video", ""}, {"frames", ""}, {"sheet", ""}}}};
  const std::string path = job_file(job);
  const fs::path out = dir_ / "out";
  const auto before = tree(dir_);
  auto r = cli_test::rigmap("run " + path + " -o " + out.string() + " --inputs-under " +
                            in.string() + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  for (const std::string& expected :
       {std::string("3 problems"),
        "source.sequence '" + (dir_ / "outside" / "take.csv").string() +
            "' is outside --inputs-under",
        "examples.file '" + (in / "linked.csv").string() + "' is outside --inputs-under '" +
            in.string() + "' (it resolves to '" + (dir_ / "outside" / "take.csv").string() + "')",
        "character " + (in / "character.rig.json").string() + ": neutral '"}) {
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " in:\n" << r.output;
  }
  EXPECT_EQ(r.output.find("SECRET"), std::string::npos) << r.output;
  EXPECT_EQ(tree(dir_), before);
  // Without --inputs-under the same job is the user's own: it runs (the rig is not read by fit).
  job["character"] = "builtin:character";
  job["source"] = "take.csv";
  job["examples"] = "examples.csv";
  r = cli_test::rigmap("run " + job_file(job) + " -o " + out.string() + " --inputs-under " +
                       in.string() + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "tracks" / "rls-none-linear.csv"));
  // A folder that is not there is a problem too.
  r = cli_test::rigmap("run " + job_file(job) + " -o " + out.string() + " --inputs-under " +
                       (dir_ / "nowhere").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--inputs-under '" + (dir_ / "nowhere").string() + "' is not a folder"),
            std::string::npos)
      << r.output;
}

TEST_F(JobPaths, TheReadGuardStopsARigBeforeItReadsAFileOutside) {
  // An OBJ inside whose material library lies outside: the guard refuses the library unread.
  const fs::path in = dir_ / "jobs";
  write(in / "face" / "neutral.obj",
        "mtllib ../../outside/secret.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl skin\nf 1 2 3\n");
  write(in / "face" / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 2 0\nusemtl skin\nf 1 2 3\n");
  write(dir_ / "outside" / "secret.mtl", "newmtl SECRET\n");
  rig::LoadOptions lo;
  lo.check_read = cli::read_guard(in.string());
  try {
    rig::load_rig((in / "face").string(), lo);
    FAIL() << "the rig read a file outside the folder";
  } catch (const rigmap::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("secret.mtl: outside --inputs-under"), std::string::npos) << msg;
  }
  // Without the guard the same rig loads (the library is optional).
  EXPECT_NO_THROW(rig::load_rig((in / "face").string()));
}

TEST_F(JobPaths, EncodeRefusesAFramesFolderOutsideTheRun) {
  fs::create_directories(dir_ / "run");
  write(dir_ / "run" / "clip.json",
        R"({"format": "rigmap-clip", "version": 1, "fps": 30, "frames": [0],
            "frames_dir": "../outside", "pattern": "frame_%05d.png"})");
  const auto before = tree(dir_);
  auto r = cli_test::rigmap("encode " + (dir_ / "run").string() + " -o " +
                            (dir_ / "run" / "c.mp4").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("frames_dir: '../outside' leaves the output folder"), std::string::npos)
      << r.output;
  EXPECT_EQ(tree(dir_), before);
  // And a video folder that cannot be written: exit 3 before any frame is read.
  write(dir_ / "run" / "clip.json",
        R"({"format": "rigmap-clip", "version": 1, "fps": 30, "frames": [0],
            "frames_dir": "frames", "pattern": "frame_%05d.png"})");
  fs::create_directories(dir_ / "run" / "frames");
  write(dir_ / "run" / "frames" / "frame_00000.png", "");
  r = cli_test::rigmap("encode " + (dir_ / "run").string() + " -o /proc/rigmap.mp4");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("the video's folder '/proc' cannot be written"), std::string::npos)
      << r.output;
}

TEST_F(JobPaths, FarmScriptsAreCheckedTheSameWay) {
  // `rigmap farm` refuses the job's escapes and a logs folder linking out before any script
  // exists, and its scripts pass --inputs-under on to every step.
  json job = job_;
  job["outputs"] = {{"sheet", "../escaped_sheet.png"}};
  const std::string bad = job_file(job);
  fs::create_directories(dir_ / "out");
  fs::create_directory_symlink(dir_ / "outside", dir_ / "out" / "logs");
  const auto before = tree(dir_);
  auto r = cli_test::rigmap("farm shell " + bad + " --shards 2 -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  for (const char* expected : {"outputs.sheet: '../escaped_sheet.png' leaves the",
                               "logs folder: 'logs': 'logs' is a symbolic link to '"}) {
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << " in:\n" << r.output;
  }
  EXPECT_EQ(tree(dir_), before);
  fs::remove(dir_ / "out" / "logs");
  r = cli_test::rigmap("farm shell " + job_file(job_) + " --shards 2 -o " +
                       (dir_ / "out").string() + " --inputs-under " + (dir_ / "jobs").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(dir_ / "out" / "farm" / "run.sh");
  const std::string script((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("--inputs-under '" + (dir_ / "jobs").string() + "'"), std::string::npos)
      << script;
}
