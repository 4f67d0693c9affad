// Adjustments after the model as a user gives them: `retarget --adjust/--adjustments`, saved in
// the model and applied by `apply` (which can lay more over them), shown by `info`, a job
// method's "adjust"; bad ones refused with exit 2 naming the flag or the file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_util.h"
#include "retarget/model_io.h"
#include "sequence/sequence_io.h"

namespace fs = std::filesystem;

namespace {

fs::path dir() {
  static const fs::path d = [] {
    fs::path p = fs::path(RIGMAP_TEST_OUTPUT) / "cli_adjust" /
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p);
    std::ofstream src(p / "source.csv");
    src << "frame,jawOpen,smile,blink\n";
    for (int i = 0; i < 60; ++i) {
      const double t = i / 10.0;
      src << i << "," << 0.5 + 0.45 * std::sin(t) << "," << 0.5 + 0.3 * std::cos(1.7 * t) << ","
          << 0.2 + 0.2 * std::sin(2.3 * t) << "\n";
    }
    std::ofstream ex(p / "examples.csv");
    ex << "frame,ctrl_jaw,ctrl_smile\n0,0.1,0.2\n15,0.4,0.3\n30,0.9,0.1\n45,0.3,0.8\n59,0.5,0.5\n";
    return p;
  }();
  return d;
}

std::string p(const std::string& name) { return (dir() / name).string(); }

cli_test::RunResult run(const std::string& args) { return cli_test::rigmap(args); }

const std::string kFit = " --method rls-none-linear";

std::string retarget_args(const std::string& out) {
  return "retarget --source " + p("source.csv") + " --examples " + p("examples.csv") + kFit +
         " -o " + p(out);
}

double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

// The smile curve of the tests: 0:0;0.5:0.8;1:1, the end values held outside.
double smile_curve(double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x < 0.5 ? 0.8 * x / 0.5 : 0.8 + 0.2 * (x - 0.5) / 0.5;
}

const std::string kJaw = "ctrl_jaw:gain=2,offset=0.05,min=0.5,max=1.2";
const std::string kSmile = "'ctrl_smile:curve=0:0;0.5:0.8;1:1'";

}  // namespace

TEST(CliAdjust, RetargetAppliesSavesAndShowsThem) {
  auto r = run(retarget_args("plain.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  r = run(retarget_args("adjusted.csv") + " --adjust " + kJaw + " --adjust " + kSmile +
          " --model-out " + p("model.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("adjusted: ctrl_jaw: gain=2,offset=0.05,min=0.5,max=1.2\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("adjusted: ctrl_smile: curve=0:0;0.5:0.8;1:1\n"), std::string::npos)
      << r.output;
  const retarget::Sequence plain = retarget::read_sequence(p("plain.csv"));
  const retarget::Sequence adjusted = retarget::read_sequence(p("adjusted.csv"));
  ASSERT_EQ(adjusted.num_frames(), 60);
  int clamped_low = 0, clamped_high = 0;
  for (int i = 0; i < 60; ++i) {
    const double jaw = plain.values(i, 0), smile = plain.values(i, 1);
    EXPECT_NEAR(adjusted.values(i, 0), clamp(2 * jaw + 0.05, 0.5, 1.2), 1e-12) << i;
    EXPECT_NEAR(adjusted.values(i, 1), smile_curve(smile), 1e-12) << i;
    clamped_low += adjusted.values(i, 0) == 0.5;
    clamped_high += adjusted.values(i, 0) == 1.2;
  }
  EXPECT_GT(clamped_low, 0);  // the take reaches both bounds
  EXPECT_GT(clamped_high, 0);
  EXPECT_LT(plain.values.col(1).minCoeff(), 0.0);  // the smile curve holds its end value 0
  // apply gives retarget's file; the model file round-trips; info lists the adjustments.
  r = run("apply --model " + p("model.json") + " --source " + p("source.csv") + " -o " +
          p("applied.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cli_test::slurp(p("applied.csv")), cli_test::slurp(p("adjusted.csv")));
  const std::string text = cli_test::slurp(p("model.json"));
  EXPECT_NE(text.find("\"version\": 3"), std::string::npos);
  retarget::save_model(retarget::load_model(p("model.json")), p("again.json"));
  EXPECT_EQ(cli_test::slurp(p("again.json")), text);
  r = run("info " + p("model.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("  adjustments after the model (y' = curve(clamp(gain*y + offset, min, "
                          "max))):\n    ctrl_jaw: gain=2,offset=0.05,min=0.5,max=1.2\n    "
                          "ctrl_smile: curve=0:0;0.5:0.8;1:1\n"),
            std::string::npos)
      << r.output;
}

TEST(CliAdjust, ApplyLaysItsOwnOverTheModelsOrClearsThem) {
  ASSERT_EQ(run(retarget_args("plain.csv")).status, 0);
  ASSERT_EQ(run(retarget_args("adjusted.csv") + " --adjust " + kJaw + " --adjust " + kSmile +
                " --model-out " + p("model.json"))
                .status,
            0);
  std::ofstream(p("more.json")) << "{\"ctrl_jaw\": {\"gain\": 1, \"max\": null}}\n";
  const std::string apply = "apply --model " + p("model.json") + " --source " + p("source.csv");
  // The file sets the jaw's gain to 1 and drops its max; --adjust then sets its offset.
  auto r = run(apply + " --adjustments " + p("more.json") + " --adjust ctrl_jaw:offset=-0.1 -o " +
               p("over.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("adjusted: ctrl_jaw: offset=-0.1,min=0.5\n"), std::string::npos)
      << r.output;
  const retarget::Sequence plain = retarget::read_sequence(p("plain.csv"));
  const retarget::Sequence over = retarget::read_sequence(p("over.csv"));
  for (int i = 0; i < 60; ++i) {
    EXPECT_NEAR(over.values(i, 0), std::max(plain.values(i, 0) - 0.1, 0.5), 1e-12) << i;
    EXPECT_NEAR(over.values(i, 1), smile_curve(plain.values(i, 1)), 1e-12) << i;
  }
  // --clear-adjustments: the model alone gives the unadjusted fit.
  r = run(apply + " --clear-adjustments -o " + p("cleared.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(cli_test::slurp(p("cleared.csv")), cli_test::slurp(p("plain.csv")));
  EXPECT_EQ(r.output.find("adjusted:"), std::string::npos) << r.output;
}

TEST(CliAdjust, BadAdjustmentsExitTwoNamingTheFlagOrTheFileLineAndKey) {
  auto r = run(retarget_args("bad.csv") + " --adjust ctrl_jwa:gain=2");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--adjust: unknown output 'ctrl_jwa' (outputs: ctrl_jaw, ctrl_smile)"),
            std::string::npos)
      << r.output;
  r = run(retarget_args("bad.csv") + " --adjust ctrl_jaw:gain=lots");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--adjust: 'ctrl_jaw:gain=lots': gain: expected a finite number, found "
                          "'lots'"),
            std::string::npos)
      << r.output;
  std::ofstream(p("adj.json")) << "{\n  \"ctrl_jaw\": {\n    \"gain\": 2,\n"
                                  "    \"curve\": [[0, 0], [1, 1], [0.5, 0.2]]\n  }\n}\n";
  r = run(retarget_args("bad.csv") + " --adjustments " + p("adj.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(p("adj.json") + ":4:31: ctrl_jaw.curve[2]: points must be sorted by "
                                          "input"),
            std::string::npos)
      << r.output;
  std::ofstream(p("typo.json")) << "{\"ctrl_jaw\": {\"gain\": 2}\n\"ctrl_smile\": {}}\n";
  r = run(retarget_args("bad.csv") + " --adjustments " + p("typo.json"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(p("typo.json") + ":2:12: not valid JSON"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(p("bad.csv")));
  // apply checks against the model's outputs before it reads the source.
  ASSERT_EQ(run(retarget_args("fit.csv") + " --model-out " + p("model.json")).status, 0);
  r = run("apply --model " + p("model.json") + " --source " + p("missing.csv") +
          " --adjust ctrl_smile:min=0.9,max=0.1 -o " + p("bad.csv"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--adjust: min 0.9 is above max 0.1 (output 'ctrl_smile')"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(p("bad.csv")));
}

TEST(CliAdjust, AJobMethodsAdjustIsSavedWithItsModel) {
  const std::string job = p("job.json");
  std::ofstream(job) << R"({
  "source": "source.csv",
  "character": "builtin:character",
  "examples": "examples.csv",
  "methods": [
    {"name": "rls-none-linear"},
    {"name": "rls-none-linear", "adjust": {"ctrl_jaw": {"gain": 2, "offset": 0.05, "min": 0.1,
                                           "max": 1.2}}}
  ]
})";
  auto r = run("run " + job + " -o " + p("out") + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  const retarget::Sequence plain = retarget::read_sequence(p("out/tracks/rls-none-linear.csv"));
  const retarget::Sequence adjusted =
      retarget::read_sequence(p("out/tracks/rls-none-linear-2.csv"));
  for (int i = 0; i < 60; ++i) {
    EXPECT_NEAR(adjusted.values(i, 0), clamp(2 * plain.values(i, 0) + 0.05, 0.1, 1.2), 1e-12);
    EXPECT_EQ(adjusted.values(i, 1), plain.values(i, 1));
  }
  const retarget::Model model = retarget::load_model(p("out/models/rls-none-linear-2.json"));
  ASSERT_EQ(model.adjustments.size(), 2u);
  EXPECT_EQ(model.adjustments[0].gain, 2.0);
  EXPECT_TRUE(model.adjustments[1].is_identity());
  // Bad values are refused with the key's path before any work; unknown outputs before any fit.
  std::ofstream(p("bad.json")) << R"({"source": "source.csv", "character": "builtin:character",
    "examples": "examples.csv",
    "methods": [{"name": "rls-none-linear", "adjust": {"ctrl_jaw": {"gain": "2"}}}]})";
  r = run("run " + p("bad.json") + " -o " + p("bad") + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("methods[0].adjust.ctrl_jaw.gain: expected a number, found \"2\""),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(p("bad")));
  std::ofstream(p("unknown.json")) << R"({"source": "source.csv", "character": "builtin:character",
    "examples": "examples.csv",
    "methods": ["rls-none-linear", {"name": "rls-none-linear", "adjust": {"jaw": {"gain": 2}}}]})";
  r = run("run " + p("unknown.json") + " -o " + p("unknown") + " --stage fit");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("methods[1].adjust.jaw: unknown output 'jaw' (outputs: ctrl_jaw, "
                          "ctrl_smile)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(p("unknown/models/rls-none-linear.json")));
}
