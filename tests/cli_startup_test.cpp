// Start-up: `rigmap` runs the commands that neither render nor encode without loading the render
// stack (OpenImageIO, OSMesa, EGL, FFmpeg), and hands the others to rigmap-render beside it with
// the same argv (cli/executables.h), so that both answer every command line alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"

namespace fs = std::filesystem;

namespace {

fs::path test_dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "startup" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kRenderPart = (fs::path(RIGMAP_EXE).parent_path() / "rigmap-render").string();

cli_test::RunResult render_part(const std::string& args) {
  return cli_test::shell("'" + kRenderPart + "' " + args);
}

// The shared objects the dynamic loader maps for `rigmap ARGS` (LD_DEBUG=files), one per line as
// it names them, with the command's own output in `output`.
struct Loaded {
  int status = -1;
  std::string output;
  std::string libraries;
};

Loaded loaded_by(const std::string& args, const fs::path& dir) {
  const std::string log = (dir / "ld_debug").string();
  const cli_test::RunResult r =
      cli_test::shell("LD_DEBUG=files LD_DEBUG_OUTPUT='" + log + "' '" + RIGMAP_EXE + "' " + args);
  Loaded out;
  out.status = r.status;
  out.output = r.output;
  // LD_DEBUG_OUTPUT appends the pid; an exec'ed render part writes into the same file.
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("ld_debug", 0) != 0) continue;
    std::istringstream lines(cli_test::slurp(entry.path().string()));
    for (std::string line; std::getline(lines, line);) {
      const size_t at = line.find("file=");
      if (at != std::string::npos) out.libraries += line.substr(at + 5) + "\n";
    }
    fs::remove(entry.path());
  }
  return out;
}

// The commands that run in `rigmap` itself; every other one runs in the render part.
const char* const kLightCommands[] = {"info",    "convert",    "retarget", "apply",
                                      "suggest", "pose",       "rig",      "solve",
                                      "export",  "export-map", "timeline"};

const std::vector<std::string> kRenderStack = {"libOpenImageIO", "libOSMesa",   "libEGL",
                                               "libavcodec",     "libavformat", "libswscale"};

// The subcommand names under "Subcommands:" in `rigmap --help`.
std::vector<std::string> listed_commands(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream lines(help.substr(help.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    names.push_back(name);
  }
  return names;
}

}  // namespace

TEST(Startup, LightCommandsDoNotLoadTheRenderStack) {
  const fs::path dir = test_dir();
  const std::string csv = std::string(RIGMAP_TEST_DATA) + "/sequence/frames.csv";
  std::vector<std::string> light = {
      "--version",
      "--help",
      "info " + csv,
      "convert " + csv + " '" + (dir / "out.anim").string() + "'",
      "suggest -k 4 --source builtin:performance",
  };
  for (const char* name : kLightCommands) light.push_back(std::string(name) + " --help");
  for (const std::string& args : light) {
    const Loaded run = loaded_by(args, dir);
    EXPECT_EQ(run.status, 0) << args << "\n" << run.output;
    // The log is there (the loader wrote it), so the absence below means something.
    EXPECT_NE(run.libraries.find("libstdc++"), std::string::npos) << args << "\n" << run.libraries;
    for (const std::string& lib : kRenderStack) {
      EXPECT_EQ(run.libraries.find(lib), std::string::npos)
          << "rigmap " << args << " loaded " << lib << ":\n"
          << run.libraries;
    }
  }
}

TEST(Startup, RenderCommandsRunInTheRenderPartWithItsLibraries) {
  const fs::path dir = test_dir();
  const Loaded run = loaded_by("render --help", dir);
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("Render a rig driven by a parameter track"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("--params"), std::string::npos) << run.output;
  EXPECT_NE(run.libraries.find("libOpenImageIO"), std::string::npos) << run.libraries;
}

TEST(Startup, EveryCommandIsListedAndAnswersAsInTheRenderPart) {
  const cli_test::RunResult help = cli_test::rigmap("--help");
  ASSERT_EQ(help.status, 0) << help.output;
  EXPECT_EQ(help.output, render_part("--help").output);
  const std::vector<std::string> commands = listed_commands(help.output);
  for (const char* name : {"info", "convert", "retarget", "apply", "suggest", "pose", "rig",
                           "solve", "export", "timeline", "render", "compare", "sheet", "demo",
                           "run", "encode", "eval", "farm", "diff"}) {
    EXPECT_NE(std::find(commands.begin(), commands.end(), name), commands.end())
        << name << " is not listed:\n"
        << help.output;
  }
  // What `rigmap` answers itself reads as the render part's answer (which is the whole command
  // line): help, usage errors, bad input.
  std::vector<std::string> lines = {"", "nosuch", "info", "info /nonexistent/take.csv",
                                    "-q retarget --source /nonexistent/take.csv"};
  for (const char* name : kLightCommands) lines.push_back(std::string(name) + " --help");
  for (const std::string& line : lines) {
    const cli_test::RunResult light = cli_test::rigmap(line);
    const cli_test::RunResult full = render_part(line);
    EXPECT_EQ(light.status, full.status) << "rigmap " << line << "\n" << light.output;
    EXPECT_EQ(light.output, full.output) << "rigmap " << line;
  }
  // Every other command is handed over: its own help, its exit codes (commands.h).
  for (const std::string& name : commands) {
    if (std::find(std::begin(kLightCommands), std::end(kLightCommands), name) !=
        std::end(kLightCommands)) {
      continue;
    }
    const cli_test::RunResult r = cli_test::rigmap("-q " + name + " --help");
    EXPECT_EQ(r.status, 0) << name << "\n" << r.output;
    EXPECT_NE(r.output.find("Usage: rigmap " + name), std::string::npos) << r.output;
  }
  EXPECT_EQ(cli_test::rigmap("render").status, 1);
  EXPECT_EQ(cli_test::rigmap("info /nonexistent/take.csv").status, 2);
  EXPECT_EQ(cli_test::rigmap("render --rig builtin:actor --params /nonexistent/take.csv -o "
                             "/nonexistent/out")
                .status,
            2);
}

TEST(Startup, FarmScriptsRunTheRigmapThatWroteThem) {
  const fs::path dir = test_dir();
  const nlohmann::json job = {{"source", {{"sequence", "builtin:performance"}}},
                              {"character", "builtin:character"},
                              {"examples", {{"suggest", 6}, {"artist", "builtin:artist"}}},
                              {"methods", {"rls-lle-linear"}},
                              {"render", {{"size", {48, 48}}, {"frames", "0-23"}}}};
  std::ofstream(dir / "job.json") << job.dump(2);
  const cli_test::RunResult r =
      cli_test::rigmap("farm shell '" + (dir / "job.json").string() + "' --shards 2 -o '" +
                       (dir / "out").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string script = cli_test::slurp((dir / "out" / "farm" / "run.sh").string());
  const std::string rigmap = fs::canonical(RIGMAP_EXE).string();
  EXPECT_NE(script.find(rigmap), std::string::npos) << script;
  EXPECT_EQ(script.find("rigmap-render"), std::string::npos) << script;
}
