// `--neutral` on `rigmap retarget` and `rigmap apply`, and a job's source.neutral, as a user runs
// them: a model fitted on take A and applied to take B (A recorded with a drifted rest) with
// --neutral gives A's result; bad values exit 2 naming the flag or key and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.h"
#include "retarget/model_io.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = [] {
    fs::path p = fs::path(RIGMAP_TEST_OUTPUT) / "cli_neutral" /
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p);
    // Take A: 120 frames x 4 coefficients, resting (0.05, 0.1, 0.02, 0) on every 10th frame,
    // frame 33 invalid. Take B: the same performance with the tracker's rest 0.04 higher.
    for (const auto& [name, drift] :
         {std::pair<const char*, double>{"a.csv", 0.0}, {"b.csv", 0.04}}) {
      std::ofstream out(p / name);
      out << std::setprecision(17);  // B - 0.04 is A to the last bits, not to 6 digits
      out << "frame,jawOpen,mouthSmileLeft,browInnerUp,eyeBlinkLeft,valid\n";
      for (int i = 0; i < 120; ++i) {
        const bool rest = i % 10 == 0, valid = i != 33;
        const double t = i / 9.0;
        double v[4] = {0.05, 0.1, 0.02, 0.0};
        if (!rest) {
          v[0] += 0.4 + 0.3 * std::sin(t);
          v[1] += 0.3 + 0.2 * std::cos(1.3 * t);
          v[2] += 0.2 + 0.15 * std::sin(2.1 * t);
          v[3] += 0.3 + 0.3 * std::sin(0.7 * t);
        }
        out << i;
        for (double x : v) out << "," << (valid ? x + drift : 0.0);
        out << "," << (valid ? 1 : 0) << "\n";
      }
    }
    std::ofstream ex(p / "examples.csv");
    ex << "frame,ctrl_jaw,ctrl_smile\n0,0.0,0.1\n17,0.6,0.3\n45,0.9,0.2\n71,0.3,0.8\n"
          "99,0.5,0.4\n";
    return p;
  }();
  return d;
}

std::string p(const std::string& name) { return (dir() / name).string(); }

cli_test::RunResult run(const std::string& args) { return cli_test::rigmap(args); }

double max_difference(const std::string& a, const std::string& b) {
  const retarget::Sequence x = retarget::read_sequence(a), y = retarget::read_sequence(b);
  EXPECT_EQ(x.num_frames(), y.num_frames());
  if (x.values.rows() != y.values.rows() || x.values.cols() != y.values.cols()) return 1e300;
  return (x.values - y.values).cwiseAbs().maxCoeff();
}

}  // namespace

TEST(CliNeutral, ApplyOnAnotherTakeCalibratesOntoTheFitTakesNeutral) {
  cli_test::RunResult r = run("retarget --source " + p("a.csv") + " --examples " +
                              p("examples.csv") + " -o " + p("a_fit.csv") + " --model-out " +
                              p("model.json") + " --method rls-none-linear --neutral auto");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("neutral: auto, recorded in the model"), std::string::npos) << r.output;
  const retarget::Model model = retarget::load_model(p("model.json"));
  ASSERT_EQ(model.neutral.size(), 4);
  EXPECT_NEAR(model.neutral(0), 0.05, 1e-12);
  EXPECT_NEAR(model.neutral(3), 0.0, 1e-12);

  // Without --neutral, B's drift comes through; with it, B gives A's result.
  r = run("apply --model " + p("model.json") + " --source " + p("b.csv") + " -o " + p("b_raw.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("apply --model " + p("model.json") + " --source " + p("b.csv") + " -o " + p("b_cal.csv") +
          " --neutral auto");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("neutral: the take's (auto) calibrated onto the model's"),
            std::string::npos)
      << r.output;
  EXPECT_GT(max_difference(p("b_raw.csv"), p("a_fit.csv")), 0.01);
  EXPECT_LT(max_difference(p("b_cal.csv"), p("a_fit.csv")), 1e-6);
  // A frame of B as its neutral: frame 20 rests, so the same result.
  r = run("apply --model " + p("model.json") + " --source " + p("b.csv") + " -o " +
          p("b_frame.csv") + " --neutral 20");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_LT(max_difference(p("b_frame.csv"), p("a_fit.csv")), 1e-6);
  // The same take onto its own neutral: the same file as the fit wrote.
  r = run("apply --model " + p("model.json") + " --source " + p("a.csv") + " -o " +
          p("a_self.csv") + " --neutral auto");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cli_test::slurp(p("a_self.csv")), cli_test::slurp(p("a_fit.csv")));

  // `rigmap info` shows the recorded neutral.
  r = run("info " + p("model.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("neutral:      jawOpen=0.05 mouthSmileLeft=0.1"), std::string::npos)
      << r.output;
}

TEST(CliNeutral, BadValuesExitTwoNamingTheFlagAndTheValue) {
  const std::string fit = "retarget --source " + p("a.csv") + " --examples " + p("examples.csv") +
                          " -o " + p("x.csv") + " --method rls-none-linear";
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{fit + " --neutral abc", "--neutral: expected \"auto\" or a frame"},
                        Case{fit + " --neutral=-4", "'-4'"}, Case{fit + " --neutral 2.5", "'2.5'"},
                        Case{fit + " --neutral 5000", "--neutral: frame 5000 is not a frame of"},
                        Case{fit + " --neutral 33", "--neutral: frame 33 of"}}) {
    const cli_test::RunResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(p("x.csv"))) << c.args;
  }
  // apply: a model fitted without a neutral has nothing to calibrate onto.
  cli_test::RunResult r = run(fit + " --model-out " + p("plain.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  r = run("apply --model " + p("plain.json") + " --source " + p("b.csv") + " -o " + p("y.csv") +
          " --neutral auto");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--neutral: auto: the model records no neutral"), std::string::npos)
      << r.output;
  r = run("apply --model " + p("plain.json") + " --source " + p("b.csv") + " -o " + p("y.csv") +
          " --neutral nope");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("'nope'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(p("y.csv")));
}

TEST(CliNeutral, AJobsSourceNeutralIsRecordedInEveryModel) {
  auto job = [&](const nlohmann::json& neutral, const std::string& name) {
    nlohmann::json j = {{"source", {{"sequence", p("a.csv")}, {"neutral", neutral}}},
                        {"character", "builtin:character"},
                        {"examples", {{"file", p("examples.csv")}}},
                        {"methods", {"rls-none-linear", "rls-lle-linear"}}};
    std::ofstream(p(name)) << j.dump(2);
    return p(name);
  };
  cli_test::RunResult r =
      run("run " + job("auto", "job.json") + " -o " + p("out") + " --stage fit -q");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* m : {"rls-none-linear", "rls-lle-linear"}) {
    const retarget::Model model = retarget::load_model(p("out/models/") + m + ".json");
    ASSERT_EQ(model.neutral.size(), 4) << m;
    EXPECT_NEAR(model.neutral(1), 0.1, 1e-12) << m;
  }
  // The job's model applied to B with --neutral gives the job's track of A.
  r = run("apply --model " + p("out/models/rls-none-linear.json") + " --source " + p("b.csv") +
          " -o " + p("b_job.csv") + " --neutral auto");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_LT(max_difference(p("b_job.csv"), p("out/tracks/rls-none-linear.csv")), 1e-6);

  r = run("run " + job("sideways", "bad.json") + " -o " + p("bad") + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("source.neutral: expected \"auto\" or a frame number"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\"sideways\""), std::string::npos) << r.output;
  r = run("run " + job(5000, "far.json") + " -o " + p("far") + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("source.neutral: frame 5000 is not a frame of"), std::string::npos)
      << r.output;
}
