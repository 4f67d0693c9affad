// `rigmap export-map` as a user runs it: a linear model's map written as text and csv reads back
// to `rigmap apply`'s numbers; the Maya script rebuilds them in a stub of maya.cmds and the
// Blender script in Blender's drivers; a kernel model is refused with the reason (exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "retarget/linear_map.h"
#include "retarget/suggest.h"
#include "rig/builtin_performance.h"
#include "sequence/sequence.h"
#include "sequence/sequence_io.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A folder per test, with the built-in take and eight frames of it posed on builtin:character.
fs::path dir() {
  const fs::path d = fs::path(RIGMAP_TEST_OUTPUT) / "cli_export_map" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(d);
  fs::create_directories(d);
  const retarget::Sequence perf = rig::builtin_performance();
  retarget::write_sequence(perf, (d / "take.csv").string());
  const std::vector<int> rows = retarget::suggest_frames(perf.values, 8, {});
  retarget::write_sequence(rig::builtin_artist_pose(perf, rows), (d / "ex.csv").string());
  return d;
}

// Fits `method` (with `extra` flags) and applies the model to the take: model.json, applied.csv.
void fit_and_apply(const fs::path& d, const std::string& name, const std::string& flags) {
  cli_test::RunResult r = cli_test::rigmap(
      "retarget --source " + q(d / "take.csv") + " --examples " + q(d / "ex.csv") + " -o " +
      q(d / (name + "_fit.csv")) + " --model-out " + q(d / (name + ".json")) + " " + flags);
  ASSERT_EQ(r.status, 0) << r.output;
  r = cli_test::rigmap("apply --model " + q(d / (name + ".json")) + " --source " +
                       q(d / "take.csv") + " -o " + q(d / (name + "_applied.csv")));
  ASSERT_EQ(r.status, 0) << r.output;
}

// The largest difference between two tracks of the same frames (by the first one's channels).
double max_difference(const retarget::Sequence& a, const retarget::Sequence& b) {
  EXPECT_EQ(a.num_frames(), b.num_frames());
  double worst = 0.0;
  for (int c = 0; c < a.num_channels(); ++c) {
    const int k = b.channel_index(a.channels[static_cast<size_t>(c)]);
    EXPECT_GE(k, 0) << a.channels[static_cast<size_t>(c)];
    if (k < 0 || a.num_frames() != b.num_frames()) return INFINITY;
    worst = std::max(worst, (a.values.col(c) - b.values.col(k)).cwiseAbs().maxCoeff());
  }
  return worst;
}

// The map file read back (the reader rigmap's `mapping` method uses) and run on the take.
retarget::Sequence run_map_file(const fs::path& map_file, const retarget::Sequence& take,
                                const retarget::Sequence& applied) {
  const retarget::LinearMap map = retarget::read_linear_map(map_file.string());
  const retarget::BoundMap b = retarget::bind_linear_map(map, take.channels, applied.channels);
  EXPECT_TRUE(b.unmatched_sources.empty());
  EXPECT_TRUE(b.unmatched_controls.empty());
  retarget::Sequence out = applied;
  out.values = take.values * b.weights;
  out.values.rowwise() += b.offset;
  for (long j = 0; j < out.values.cols(); ++j) {
    out.values.col(j) = out.values.col(j).cwiseMax(b.lower(j)).cwiseMin(b.upper(j));
  }
  return out;
}

TEST(CliExportMap, TextAndCsvReadBackToApplysNumbers) {
  const fs::path d = dir();
  fit_and_apply(d, "linear", "--method rls-none-linear");
  fit_and_apply(d, "auto", "--rig builtin:character");  // 8 labels: linear parts, the rig's clamps
  const retarget::Sequence take = retarget::read_sequence((d / "take.csv").string());
  for (const std::string name : {"linear", "auto"}) {
    const retarget::Sequence applied =
        retarget::read_sequence((d / (name + "_applied.csv")).string());
    for (const std::string ext : {".txt", ".csv"}) {
      const fs::path map = d / (name + "_map" + ext);
      const cli_test::RunResult r =
          cli_test::rigmap("export-map " + q(d / (name + ".json")) + " -o " + q(map));
      ASSERT_EQ(r.status, 0) << r.output;
      EXPECT_NE(r.output.find(ext == ".txt" ? "text map" : "csv map"), std::string::npos)
          << r.output;
      EXPECT_LE(max_difference(applied, run_map_file(map, take, applied)), 1e-9) << name << ext;
    }
    // The format named, whatever the extension.
    const cli_test::RunResult r = cli_test::rigmap("export-map " + q(d / (name + ".json")) +
                                                   " -o " + q(d / "named.map") + " --format csv");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(cli_test::slurp((d / "named.map").string()).rfind("source,control,weight\n", 0), 0u);
  }
  // The auto model clamps to the rig's ranges: the text map says so.
  const std::string text = cli_test::slurp((d / "auto_map.txt").string());
  EXPECT_EQ(text.rfind("auto\n\n(offset)\n", 0), 0u) << text.substr(0, 200);
  EXPECT_NE(text.find("\n(min)\n"), std::string::npos);
  EXPECT_NE(text.find("\n(max)\n"), std::string::npos);
}

TEST(CliExportMap, MayaScriptRebuildsApplyInAStubOfMayaCmds) {
  const std::string python = python_with("csv");
  if (python.empty()) GTEST_SKIP() << "no python3";
  const fs::path d = dir();
  fit_and_apply(d, "auto", "--rig builtin:character");
  const cli_test::RunResult r =
      cli_test::rigmap("export-map " + q(d / "auto.json") + " -o " + q(d / "map.py") +
                       " --format maya-py --maya-source-node ARKit --maya-target "
                       "'rig_{control}.translateY'");
  ASSERT_EQ(r.status, 0) << r.output;
  const cli_test::RunResult run =
      cli_test::shell(python + " " + q(fs::path(RIGMAP_TEST_DATA) / "maya_map_run.py") + " " +
                      q(d / "map.py") + " " + q(d / "take.csv") + " " + q(d / "maya.csv"));
  ASSERT_EQ(run.status, 0) << run.output;
  // The stub's scene is empty: the script creates the source node and the controls' nodes.
  EXPECT_NE(run.output.find("controls driven from ARKit; created the transforms rig_"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find(", ARKit"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(" attributes\n"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("clamp "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("multiplyDivide "), std::string::npos) << run.output;
  const retarget::Sequence applied = retarget::read_sequence((d / "auto_applied.csv").string());
  const retarget::Sequence maya = retarget::read_sequence((d / "maya.csv").string());
  EXPECT_LE(max_difference(applied, maya), 1e-6);
}

TEST(CliExportMap, BlenderScriptDrivesShapeKeysAndProperties) {
  const char* blender = "/usr/bin/blender";
  if (!fs::exists(blender)) {
    GTEST_SKIP() << "Blender is not installed (Debian's blender package; make test installs it)";
  }
  const fs::path d = dir();
  fit_and_apply(d, "auto", "--rig builtin:character");
  fit_and_apply(d, "linear", "--method rls-none-linear");
  const std::string runner = (fs::path(RIGMAP_TEST_DATA) / "blender_map_run.py").string();
  for (const std::string drive : {"shape-keys", "properties"}) {
    const std::string name = drive == "shape-keys" ? "auto" : "linear";
    const fs::path script = d / (name + "_blender.py");
    const cli_test::RunResult r = cli_test::rigmap(
        "export-map " + q(d / (name + ".json")) + " -o " + q(script) +
        " --format blender-py --blender-object Character --blender-drive " + drive);
    ASSERT_EQ(r.status, 0) << r.output;
    const fs::path out = d / (name + "_blender.csv");
    const cli_test::RunResult run =
        cli_test::shell(std::string(blender) + " -b --factory-startup --python " + q(runner) +
                        " -- " + q(script) + " " + q(d / "take.csv") + " " + q(out) + " " + drive);
    ASSERT_EQ(run.status, 0) << run.output;
    ASSERT_NE(run.output.find("rigmap test: "), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("Traceback"), std::string::npos) << run.output;
    const retarget::Sequence applied =
        retarget::read_sequence((d / (name + "_applied.csv")).string());
    EXPECT_LE(max_difference(applied, retarget::read_sequence(out.string())), 1e-6) << drive;
  }
}

TEST(CliExportMap, KernelModelIsRefusedWithTheReason) {
  const fs::path d = dir();
  fit_and_apply(d, "rbf", "--method rls-lle-rbf");
  const cli_test::RunResult r =
      cli_test::rigmap("export-map " + q(d / "rbf.json") + " -o " + q(d / "map.txt"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("rbf.json: export-map: output '"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("' is an rbf kernel ridge on "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" landmarks, not a linear map"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "map.txt"));
  EXPECT_EQ(leftover_temporaries((d / "map.txt").string()), 0);
}

TEST(CliExportMap, BadInputExitsTwo) {
  const fs::path d = dir();
  fit_and_apply(d, "linear", "--method rls-none-linear");
  const std::string model = q(d / "linear.json");
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"export-map " + q(d / "missing.json") + " -o " + q(d / "m.txt"), "missing.json"},
      {"export-map " + model + " -o " + q(d / "m.txt") + " --format xlsx", "--format"},
      {"export-map " + model + " -o " + q(d / "m.py"), ".py"},
      {"export-map " + model + " -o " + model, "is the model file"},
      {"export-map " + q(d / "take.csv") + " -o " + q(d / "m.txt"), "take.csv"},
      {"export-map " + model + " -o " + q(d / "m.py") + " --format maya-py --maya-target nodot",
       "--maya-target"},
  };
  for (const Case& c : cases) {
    const cli_test::RunResult r = cli_test::rigmap(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(d / "m.txt"));
  EXPECT_FALSE(fs::exists(d / "m.py"));
  const cli_test::RunResult help = cli_test::rigmap("export-map --help");
  EXPECT_EQ(help.status, 0);
  for (const char* word : {"maya-py", "blender-py", "--maya-source-node", "--blender-drive"}) {
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  }
}

}  // namespace
