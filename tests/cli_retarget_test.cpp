// `rigmap retarget`, `rigmap apply`, `rigmap suggest` as a user runs them: exit codes, outputs,
// nothing written on error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "retarget/model_io.h"
#include "sequence/error.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = [] {
    // ctest runs tests in parallel processes: each test gets its own folder.
    fs::path p = fs::path(RIGMAP_TEST_OUTPUT) / "cli_retarget" /
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p);
    // A small performance: 90 frames x 4 channels, frames 10..14 invalid (tracking lost).
    std::ofstream src(p / "source.csv");
    src << "frame,jawOpen,smile,blink,brow,valid\n";
    for (int i = 0; i < 90; ++i) {
      const double t = i / 15.0;
      const bool valid = i < 10 || i > 14;
      src << i << "," << (valid ? 0.5 + 0.4 * std::sin(t) : 0) << ","
          << (valid ? 0.5 + 0.3 * std::cos(1.7 * t) : 0) << ","
          << (valid ? 0.2 + 0.2 * std::sin(2.3 * t) : 0) << "," << (valid ? 0.1 * t : 0) << ","
          << (valid ? 1 : 0) << "\n";
    }
    std::ofstream ex(p / "examples.csv");
    ex << "frame,ctrl_jaw,ctrl_smile\n0,0.1,0.2\n20,0.4,0.3\n45,0.9,0.1\n70,0.3,0.8\n89,0.5,0.5\n";
    return p;
  }();
  return d;
}

// (Through a pipe: ctest runs these tests as parallel processes, so a shared log file would mix
// their outputs.)
int run(const std::string& args, std::string* out = nullptr) {
  const cli_test::RunResult r = cli_test::rigmap(args);
  if (out) *out = r.output;
  return r.status;
}

std::string p(const std::string& name) { return (dir() / name).string(); }

void write(const std::string& name, const std::string& text) {
  std::ofstream(dir() / name) << text;
}

// Nothing named `stem*` or a hidden temporary is left in the folder.
void expect_nothing_written(const std::string& stem) {
  for (const auto& e : fs::directory_iterator(dir())) {
    const std::string n = e.path().filename().string();
    EXPECT_NE(n.rfind(stem, 0), 0u) << n;
    EXPECT_EQ(n.find(".tmp"), std::string::npos) << n;
  }
}

std::string read(const std::string& name) {
  std::ifstream in(dir() / name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(CliRetarget, RetargetThenApplyGivesTheSameFile) {
  std::string out;
  ASSERT_EQ(run("retarget --source " + p("source.csv") + " --examples " + p("examples.csv") +
                    " -o " + p("fit.csv") + " --model-out " + p("model.json") +
                    " --method rls-lle-rbf --landmarks 40",
                &out),
            0)
      << out;
  EXPECT_NE(out.find("rls-lle-rbf"), std::string::npos) << out;
  EXPECT_NE(out.find("5 invalid frames"), std::string::npos) << out;
  const retarget::Sequence fit = retarget::read_sequence(p("fit.csv"));
  ASSERT_EQ(fit.num_frames(), 90);
  ASSERT_EQ(fit.channels, (std::vector<std::string>{"ctrl_jaw", "ctrl_smile"}));
  EXPECT_TRUE(fit.values.allFinite());
  // Invalid frames 10..14: the nearest valid frame's result (9 for 10..12 with ties earlier, 15).
  EXPECT_TRUE(fit.values.row(10) == fit.values.row(9));
  EXPECT_TRUE(fit.values.row(12) == fit.values.row(9));
  EXPECT_TRUE(fit.values.row(13) == fit.values.row(15));
  // The labelled frames come out close to their labels.
  EXPECT_NEAR(fit.values(45, 0), 0.9, 0.1);
  ASSERT_EQ(run("apply --model " + p("model.json") + " --source " + p("source.csv") + " -o " +
                    p("applied.csv"),
                &out),
            0)
      << out;
  EXPECT_EQ(read("fit.csv"), read("applied.csv"));
  // The model file holds what the brief says, and loads back to the same numbers.
  const retarget::Model m = retarget::load_model(p("model.json"));
  EXPECT_EQ(m.output_channels, fit.channels);
  EXPECT_EQ(m.input_channels.size(), 4u);
  EXPECT_EQ(m.landmarks.rows(), 40);
  EXPECT_EQ(m.fit_frames, 85);
  const std::string again = p("model2.json");
  retarget::save_model(m, again);
  EXPECT_EQ(read("model.json"), read("model2.json"));
}

TEST(CliRetarget, SelectLooPrintsAndStoresTheChosenValues) {
  std::string out;
  ASSERT_EQ(run("retarget --source " + p("source.csv") + " --examples " + p("examples.csv") +
                    " -o " + p("loo.anim") +
                    " --select loo --solver svr --kernel linear "
                    "--regularizer laplacian --model-out " +
                    p("loo.json"),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("leave-one-out"), std::string::npos) << out;
  EXPECT_NE(out.find("C="), std::string::npos) << out;
  const std::string model = read("loo.json");
  EXPECT_NE(model.find("\"selection\""), std::string::npos);
  EXPECT_NE(model.find("svr-laplacian-linear"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir() / "loo.anim"));
}

TEST(CliRetarget, SuggestPrintsKValidFrames) {
  std::string out;
  ASSERT_EQ(run("suggest --source " + p("source.csv") + " -k 6", &out), 0) << out;
  std::istringstream in(out);
  std::vector<int> frames;
  for (int f; in >> f;) frames.push_back(f);
  ASSERT_EQ(frames.size(), 6u) << out;
  for (int f : frames) EXPECT_TRUE(f < 10 || f > 14) << f;
  // Extending the examples: none of theirs is suggested again.
  ASSERT_EQ(
      run("suggest --source " + p("source.csv") + " -k 3 --examples " + p("examples.csv"), &out), 0)
      << out;
  std::istringstream in2(out);
  int count = 0;
  for (int f; in2 >> f; ++count) {
    for (int e : {0, 20, 45, 70, 89}) EXPECT_NE(f, e);
  }
  EXPECT_EQ(count, 3);
}

TEST(CliRetarget, BadExamplesExitTwoAndWriteNothing) {
  const std::string base = "retarget --source " + p("source.csv") + " -o " + p("bad_out.csv") +
                           " --model-out " + p("bad_model.json") + " --examples ";
  struct Case {
    const char* name;
    const char* text;
    const char* message;
  } cases[] = {
      {"ex_range.csv", "frame,a\n0,0.1\n500,0.2\n", "not a frame"},
      {"ex_invalid.csv", "frame,a\n0,0.1\n12,0.2\n", "invalid"},
      {"ex_one.csv", "frame,a\n0,0.1\n", "at least 2"},
      {"ex_nan.csv", "frame,a\n0,0.1\n5,nan\n", "ex_nan.csv"},
      {"ex_dup.csv", "frame,a\n5,0.1\n5,0.2\n", "ex_dup.csv"},
  };
  for (const Case& c : cases) {
    write(c.name, c.text);
    std::string out;
    EXPECT_EQ(run(base + p(c.name), &out), 2) << c.name << ": " << out;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.name << ": " << out;
    expect_nothing_written("bad_");
  }
}

TEST(CliRetarget, BadOptionsAndModels) {
  std::string out;
  const std::string base =
      "--source " + p("source.csv") + " --examples " + p("examples.csv") + " -o " + p("bad_o.csv");
  EXPECT_EQ(run("retarget " + base + " --solver ridge", &out), 1) << out;
  EXPECT_EQ(run("retarget " + base + " --alpha 0", &out), 2) << out;
  EXPECT_NE(out.find("--alpha"), std::string::npos) << out;
  EXPECT_EQ(run("retarget " + base + " --gamma fast", &out), 2) << out;
  EXPECT_EQ(run("retarget --source " + p("source.csv") + " --examples " + p("examples.csv") +
                    " -o " + p("bad_o.txt"),
                &out),
            2)
      << out;
  expect_nothing_written("bad_");
  write("bad_model.json", "{\"format\": \"rigmap-model\", \"version\": 1, \"options\": {}}");
  EXPECT_EQ(run("apply --model " + p("bad_model.json") + " --source " + p("source.csv") + " -o " +
                    p("bad_applied.csv"),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("options.solver"), std::string::npos) << out;
  write("bad_model.json", "{ not json");
  EXPECT_EQ(run("apply --model " + p("bad_model.json") + " --source " + p("source.csv") + " -o " +
                    p("bad_applied.csv"),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("bad_model.json:1:"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() / "bad_applied.csv"));
  fs::remove(dir() / "bad_model.json");
  // A model applied to a source without its channels.
  write("other.csv", "frame,x,y\n0,1,2\n1,2,3\n");
  ASSERT_EQ(run("retarget --source " + p("source.csv") + " --examples " + p("examples.csv") +
                    " -o " + p("m.csv") + " --model-out " + p("m.json") + " --kernel linear",
                &out),
            0)
      << out;
  EXPECT_EQ(run("apply --model " + p("m.json") + " --source " + p("other.csv") + " -o " +
                    p("bad_applied.csv"),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("jawOpen"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir() / "bad_applied.csv"));
}

TEST(CliRetarget, TakesTheBuiltinPerformanceAsSource) {
  std::string out;
  ASSERT_EQ(run("suggest --source builtin:performance -k 8 --pose-to " + p("builtin_ex.csv"), &out),
            0)
      << out;
  ASSERT_EQ(run("retarget --source builtin:performance --examples " + p("builtin_ex.csv") + " -o " +
                    p("builtin_fit.csv"),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("builtin:performance: 240 frames (240 valid), 8 labels"), std::string::npos)
      << out;
  const retarget::Sequence fit = retarget::read_sequence(p("builtin_fit.csv"));
  EXPECT_EQ(fit.num_frames(), 240);
  const retarget::Sequence examples = retarget::read_sequence(p("builtin_ex.csv"));
  EXPECT_EQ(fit.channels, examples.channels);
  // An unknown built-in name is bad input.
  EXPECT_EQ(run("retarget --source builtin:take --examples " + p("builtin_ex.csv") + " -o " +
                    p("never.csv"),
                &out),
            2)
      << out;
  EXPECT_NE(out.find("builtin:take"), std::string::npos) << out;
  expect_nothing_written("never");
}
