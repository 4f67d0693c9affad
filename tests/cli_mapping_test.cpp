// A hand-made map as the user gives it: `rigmap retarget --method mapping --mapping MAP`,
// `--prior MAP` for auto, `rigmap eval --mapping`, and the refusals of a bad map (exit 2, the
// file and the line).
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
    fs::path p = fs::path(RIGMAP_TEST_OUTPUT) / "cli_mapping" /
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(p);
    fs::create_directories(p);
    // 60 frames x 3 curves, Live Link Face's spelling.
    std::ofstream src(p / "source.csv");
    src << "frame,JawOpen,MouthSmileLeft,EyeBlinkLeft\n";
    for (int i = 0; i < 60; ++i) {
      const double t = i / 10.0;
      src << i << "," << 0.5 + 0.4 * std::sin(t) << "," << 0.5 + 0.3 * std::cos(1.7 * t) << ","
          << 0.2 + 0.2 * std::sin(2.3 * t) << "\n";
    }
    // The map: mouth_open = 0.05 + 0.8 jaw, clamped to [0, 0.6]; smile_L = 1.25 smile - 0.1
    // blink.
    std::ofstream(p / "map.txt") << "Default\n\n"
                                    "JawOpen\nmouth_open = 0.8\n\n"
                                    "MouthSmileLeft\nsmile_L = 1.25\n\n"
                                    "EyeBlinkLeft\nsmile_L = -0.1\n\n"
                                    "(offset)\nmouth_open = 0.05\n\n"
                                    "(min)\nmouth_open = 0\n\n"
                                    "(max)\nmouth_open = 0.6\n";
    return p;
  }();
  return d;
}

std::string p(const std::string& name) { return (dir() / name).string(); }

void write(const std::string& name, const std::string& text) {
  std::ofstream(dir() / name) << text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The map's value of each output at each frame of the source.
double map_value(const retarget::Sequence& s, int row, const std::string& output) {
  const double jaw = s.values(row, 0), smile = s.values(row, 1), blink = s.values(row, 2);
  if (output == "mouth_open") return std::clamp(0.05 + 0.8 * jaw, 0.0, 0.6);
  return 1.25 * smile - 0.1 * blink;
}

}  // namespace

TEST(CliMapping, AppliesTheMapAsItIsWithoutExamples) {
  const cli_test::RunResult r =
      cli_test::rigmap("retarget --source " + p("source.csv") + " --method mapping --mapping " +
                       p("map.txt") + " -o " + p("out.csv") + " --model-out " + p("model.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "method: mapping (the map " + p("map.txt"))) << r.output;
  const retarget::Sequence src = retarget::read_sequence(p("source.csv"));
  const retarget::Sequence out = retarget::read_sequence(p("out.csv"));
  ASSERT_EQ(out.channels, (std::vector<std::string>{"mouth_open", "smile_L"}));
  ASSERT_EQ(out.num_frames(), 60);
  bool clamped = false;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(out.values(i, j), map_value(src, i, out.channels[j]), 1e-9) << i;
    }
    clamped = clamped || out.values(i, 0) == 0.6;
  }
  EXPECT_TRUE(clamped) << "the map's (max) clamps mouth_open";
  // The model says what it is, and apply gives the same track.
  const retarget::Model model = retarget::load_model(p("model.json"));
  EXPECT_EQ(model.method(), "mapping");
  EXPECT_TRUE(model.hand_made_map);
  EXPECT_EQ(model.map_file, p("map.txt"));
  const cli_test::RunResult info = cli_test::rigmap("info " + p("model.json"));
  EXPECT_EQ(info.status, 0) << info.output;
  EXPECT_TRUE(contains(info.output, "mapping")) << info.output;
  const cli_test::RunResult apply =
      cli_test::rigmap("apply --model " + p("model.json") + " --source " + p("source.csv") +
                       " -o " + p("applied.csv"));
  ASSERT_EQ(apply.status, 0) << apply.output;
  const retarget::Sequence applied = retarget::read_sequence(p("applied.csv"));
  EXPECT_LT((applied.values - out.values).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CliMapping, TakesTheExamplesOutputsAndACsvMap) {
  write("map.csv",
        "source,control,weight\nJawOpen,mouth_open,0.8\n(offset),mouth_open,0.05\n"
        "MouthSmileLeft,other,1\n");
  write("examples.csv", "frame,mouth_open,brow\n0,0.1,0\n30,0.2,0\n");
  const cli_test::RunResult r =
      cli_test::rigmap("retarget --source " + p("source.csv") + " --examples " + p("examples.csv") +
                       " --method mapping --mapping " + p("map.csv") + " -o " + p("out.csv"));
  ASSERT_EQ(r.status, 0) << r.output;
  // The control the outputs lack is reported; brow, which the map does not name, is 0.
  EXPECT_TRUE(contains(r.output, "controls are not outputs: other")) << r.output;
  const retarget::Sequence src = retarget::read_sequence(p("source.csv"));
  const retarget::Sequence out = retarget::read_sequence(p("out.csv"));
  ASSERT_EQ(out.channels, (std::vector<std::string>{"mouth_open", "brow"}));
  for (int i = 0; i < 60; ++i) {
    EXPECT_NEAR(out.values(i, 0), 0.05 + 0.8 * src.values(i, 0), 1e-9);
    EXPECT_EQ(out.values(i, 1), 0.0);
  }
}

TEST(CliMapping, AutoShrinksTowardThePrior) {
  // Examples posed from a linear map (4 frames): auto + the map as its prior recovers the map on
  // every frame; auto alone (ridge on 4 labels) does not. (The prior is the map's linear part:
  // its clamp is not used, auto clamps to the rig.)
  write("linear.txt",
        "JawOpen\nmouth_open = 0.8\n\nMouthSmileLeft\nsmile_L = 1.25\n\n"
        "EyeBlinkLeft\nsmile_L = -0.1\n\n(offset)\nmouth_open = 0.05\n");
  const retarget::Sequence src = retarget::read_sequence(p("source.csv"));
  auto linear = [&](int row, const std::string& output) {
    return output == "mouth_open" ? 0.05 + 0.8 * src.values(row, 0) : map_value(src, row, output);
  };
  std::string ex = "frame,mouth_open,smile_L\n";
  for (int f : {3, 17, 34, 51}) {
    ex += std::to_string(f) + "," + std::to_string(linear(f, "mouth_open")) + "," +
          std::to_string(linear(f, "smile_L")) + "\n";
  }
  write("examples.csv", ex);
  const std::string common =
      "retarget --source " + p("source.csv") + " --examples " + p("examples.csv");
  const cli_test::RunResult with =
      cli_test::rigmap(common + " --prior " + p("linear.txt") + " -o " + p("prior.csv"));
  ASSERT_EQ(with.status, 0) << with.output;
  EXPECT_TRUE(contains(with.output, "the map " + p("linear.txt"))) << with.output;
  const cli_test::RunResult without = cli_test::rigmap(common + " -o " + p("auto.csv"));
  ASSERT_EQ(without.status, 0) << without.output;
  const retarget::Sequence prior = retarget::read_sequence(p("prior.csv"));
  const retarget::Sequence plain = retarget::read_sequence(p("auto.csv"));
  double e_prior = 0, e_plain = 0;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 2; ++j) {
      const double truth = linear(i, prior.channels[j]);
      e_prior = std::max(e_prior, std::abs(prior.values(i, j) - truth));
      e_plain = std::max(e_plain, std::abs(plain.values(i, j) - truth));
    }
  }
  EXPECT_LT(e_prior, 1e-3);  // the labels are written with 6 digits
  EXPECT_GT(e_plain, 10 * e_prior);
  // --prior is auto's; --mapping is method mapping's.
  EXPECT_EQ(cli_test::rigmap(common + " --method rls-none-linear --prior " + p("map.txt") + " -o " +
                             p("x.csv"))
                .status,
            2);
  EXPECT_EQ(cli_test::rigmap(common + " --mapping " + p("map.txt") + " -o " + p("x.csv")).status,
            2);
  const cli_test::RunResult no_map = cli_test::rigmap("retarget --source " + p("source.csv") +
                                                      " --method mapping -o " + p("x.csv"));
  EXPECT_EQ(no_map.status, 2) << no_map.output;
  EXPECT_TRUE(contains(no_map.output, "--mapping")) << no_map.output;
  EXPECT_EQ(cli_test::rigmap("retarget --source " + p("source.csv") + " -o " + p("x.csv")).status,
            2);  // auto needs examples
}

TEST(CliMapping, RefusesBadMapsNamingTheFileAndLine) {
  struct Bad {
    const char* name;
    std::string text;
    std::string expected;  // in the error
  };
  const Bad bad[] = {
      {"malformed.txt", "JawOpen\nmouth_open = 0.8\nthis is not a line\n", "malformed.txt:3:"},
      {"nan.txt", "JawOpen\nmouth_open = nan\n",
       "nan.txt:2:14: found 'nan' as the weight, "
       "expected a finite number"},
      {"twice.txt", "JawOpen\nmouth_open = 0.8\nmouth_open = 0.7\n", "twice.txt:3:"},
      {"no_curve.txt", "TongueOut\nmouth_open = 1\n", "no_curve.txt:2: the map names no curve"},
      {"no_control.txt", "JawOpen\nCTRL_jaw = 1\n", "no_control.txt:2: the map names no control"},
      {"bad.csv", "source,control,weight\nJawOpen,mouth_open\n", "bad.csv:2:"},
  };
  write("examples.csv", "frame,mouth_open,smile_L\n0,0.1,0.2\n30,0.2,0.3\n");
  for (const Bad& b : bad) {
    write(b.name, b.text);
    for (const std::string& flags :
         {std::string(" --method mapping --mapping "), std::string(" --prior ")}) {
      const cli_test::RunResult r =
          cli_test::rigmap("retarget --source " + p("source.csv") + " --examples " +
                           p("examples.csv") + flags + p(b.name) + " -o " + p("x.csv"));
      EXPECT_EQ(r.status, 2) << b.name << flags << r.output;
      EXPECT_TRUE(contains(r.output, p("") + b.expected)) << b.name << flags << r.output;
      EXPECT_FALSE(fs::exists(p("x.csv"))) << b.name;
    }
  }
}

TEST(CliMapping, EvalScoresTheMapBesideTheMethods) {
  // A truth posed by the map itself: method mapping scores 0 at every label count.
  const retarget::Sequence src = retarget::read_sequence(p("source.csv"));
  std::string truth = "frame,mouth_open,smile_L\n";
  char line[128];
  for (int i = 0; i < 60; ++i) {
    std::snprintf(line, sizeof line, "%d,%.17g,%.17g\n", i, map_value(src, i, "mouth_open"),
                  map_value(src, i, "smile_L"));
    truth += line;
  }
  write("truth.csv", truth);
  const cli_test::RunResult r = cli_test::rigmap(
      "eval --source " + p("source.csv") + " --truth " + p("truth.csv") + " --mapping " +
      p("map.txt") +
      " --methods mapping,rls-none-linear,auto --labels 4,6 --seeds 2 --views 0 -o " + p("eval"));
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(p("eval") + "/results.csv");
  std::string header, row;
  std::getline(in, header);
  int mapping_rows = 0;
  while (std::getline(in, row)) {
    if (row.rfind("mapping,", 0) != 0) continue;
    ++mapping_rows;
    // method,selection,labels,seed,rmse,...: the rmse of the map is 0.
    size_t at = 0;
    for (int k = 0; k < 4; ++k) at = row.find(',', at) + 1;
    EXPECT_LT(std::atof(row.c_str() + at), 1e-12) << row;
  }
  EXPECT_GT(mapping_rows, 0);
  EXPECT_EQ(cli_test::rigmap("eval --source " + p("source.csv") + " --truth " + p("truth.csv") +
                             " --methods mapping --labels 4 --seeds 1 --views 0 -o " + p("eval2"))
                .status,
            2);  // mapping without --mapping
}

TEST(CliMapping, JobMethodsTakeTheMapAndThePrior) {
  // The built-in take (ARKit curves) onto the built-in character.
  write("job_map.txt",
        "JawOpen\nmouth_open = 0.9\nno_such_control = 1\n\nMouthSmileLeft\nsmile = 0.5\n\n"
        "MouthSmileRight\nsmile = 0.5\n");
  write("job.json", R"({
    "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
    "character": "builtin:character",
    "examples": {"suggest": 6, "artist": "builtin:artist"},
    "methods": [{"name": "mapping", "caption": "the map", "mapping": "job_map.txt"},
                {"name": "auto", "prior": "job_map.txt"}],
    "render": {"size": [64, 64], "frames": "0-3"}
  })");
  const cli_test::RunResult r =
      cli_test::rigmap("run " + p("job.json") + " -o " + p("run") + " --stage fit");
  ASSERT_EQ(r.status, 0) << r.output;
  // The job's log warns of what the map leaves unbound, as `retarget` does, for both methods.
  EXPECT_TRUE(contains(r.output, "fit: mapping: warning: " + p("job_map.txt") +
                                     ": 1 controls are not outputs: no_such_control"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "fit: auto: warning: ")) << r.output;
  const retarget::Model model = retarget::load_model(p("run/models/mapping.json"));
  EXPECT_EQ(model.method(), "mapping");
  // The job's track is `retarget --method mapping`'s on the same take and outputs.
  const cli_test::RunResult cli =
      cli_test::rigmap("retarget --source builtin:performance --method mapping --mapping " +
                       p("job_map.txt") + " --rig builtin:character -o " + p("cli.csv"));
  ASSERT_EQ(cli.status, 0) << cli.output;
  EXPECT_TRUE(contains(
      cli.output, "warning: " + p("job_map.txt") + ": 1 controls are not outputs: no_such_control"))
      << cli.output;
  const retarget::Sequence job_track = retarget::read_sequence(p("run/tracks/mapping.csv"));
  const retarget::Sequence cli_track = retarget::read_sequence(p("cli.csv"));
  ASSERT_EQ(job_track.num_frames(), cli_track.num_frames());
  const auto mouth = std::find(job_track.channels.begin(), job_track.channels.end(), "mouth_open");
  const auto mouth_cli =
      std::find(cli_track.channels.begin(), cli_track.channels.end(), "mouth_open");
  ASSERT_NE(mouth, job_track.channels.end());
  ASSERT_NE(mouth_cli, cli_track.channels.end());
  const long jc = mouth - job_track.channels.begin(), cc = mouth_cli - cli_track.channels.begin();
  EXPECT_GT(job_track.values.col(jc).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT((job_track.values.col(jc) - cli_track.values.col(cc)).cwiseAbs().maxCoeff(), 1e-9);
  // auto's choices name the map where it took the prior.
  const std::string auto_json = cli_test::slurp(p("run/models/auto.json"));
  EXPECT_TRUE(contains(auto_json, "job_map.txt")) << auto_json.substr(0, 2000);

  // A mapping with no map, a map on the wrong method, a missing map file: exit 2, each named.
  write("bad_job.json", R"({
    "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
    "character": "builtin:character",
    "examples": {"suggest": 6, "artist": "builtin:artist"},
    "methods": [{"name": "mapping"}, {"name": "rls-none-linear", "prior": "job_map.txt"},
                {"name": "auto", "prior": "missing_map.txt"}]
  })");
  const cli_test::RunResult bad =
      cli_test::rigmap("run " + p("bad_job.json") + " -o " + p("bad") + " --stage fit");
  EXPECT_EQ(bad.status, 2) << bad.output;
  for (const char* expected :
       {"methods[0].mapping: missing", "methods[1].prior: used by method auto only",
        "methods[2].prior", "missing_map.txt' does not exist"}) {
    EXPECT_TRUE(contains(bad.output, expected)) << expected << "\n" << bad.output;
  }
  // A malformed map in a job: exit 2 naming the map's file and line.
  write("broken_map.txt", "JawOpen\nmouth_open = x\n");
  write("broken_job.json", R"({
    "source": {"sequence": "builtin:performance", "rig": "builtin:actor"},
    "character": "builtin:character",
    "examples": {"suggest": 6, "artist": "builtin:artist"},
    "methods": [{"name": "mapping", "mapping": "broken_map.txt"}]
  })");
  const cli_test::RunResult broken =
      cli_test::rigmap("run " + p("broken_job.json") + " -o " + p("broken") + " --stage fit");
  EXPECT_EQ(broken.status, 2) << broken.output;
  EXPECT_TRUE(contains(broken.output, "broken_map.txt:2:14:")) << broken.output;
}
