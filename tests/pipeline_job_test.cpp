#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_util.h"
#include "pipeline/global.h"
#include "pipeline/job.h"

namespace fs = std::filesystem;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "job_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(Job, ListsEveryProblemAtOnce) {
  const std::string path = write_file("bad.json", R"({
    "source": {"sequence": "missing-take.csv"},
    "character": "nowhere.rig.json",
    "examples": {"file": "missing-examples.csv"},
    "methods": ["svr-lle-rbf", "magic-none-rbf", {"name": "rls-none-linear", "options": {"alfa": 1}}],
    "render": {"size": [8, 100000], "gl": "vulkan"},
    "colour": "blue"
  })");
  try {
    pipeline::read_job(path);
    FAIL() << "a job with problems was accepted";
  } catch (const pipeline::UsageError& e) {
    const std::string msg = e.what();
    for (const char* expected :
         {"8 problems", "missing-take.csv' does not exist", "nowhere.rig.json' does not exist",
          "missing-examples.csv' does not exist", "methods[1].name: 'magic-none-rbf'",
          "methods[2].options.alfa: unknown option", "render.size: 8x100000",
          "render.gl: 'vulkan' (expected osmesa or egl)", "colour: unknown key"}) {
      EXPECT_NE(msg.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                       << msg;
    }
    EXPECT_EQ(msg.find(path), 0u) << "the message starts with the job file";
  }
}

TEST(Job, ResolvesPathsRelativeToTheJobFileAndRoundTrips) {
  write_file("take.csv", "frame,a\n0,1\n1,2\n");
  write_file("examples.csv", "frame,p\n0,1\n1,2\n");
  const std::string path = write_file("good.json", R"({
    "source": "take.csv",
    "character": "builtin:character",
    "examples": "examples.csv",
    "methods": [{"name": "svr-lle-rbf", "caption": "SVR + LLE", "options": {"C": 10}}],
    "render": {"size": [200, 160], "plot": ["smile"]}
  })");
  const pipeline::JobSpec job = pipeline::read_job(path);
  EXPECT_EQ(fs::path(pipeline::resolve(job, job.source)),
            (fs::path(path).parent_path() / "take.csv").lexically_normal());
  EXPECT_EQ(pipeline::resolve(job, job.character), "builtin:character");
  ASSERT_EQ(job.methods.size(), 1u);
  EXPECT_EQ(job.methods[0].caption, "SVR + LLE");
  EXPECT_EQ(job.methods[0].options["C"], 10);
  EXPECT_EQ(job.width, 200);
  EXPECT_EQ(job.height, 160);

  // What to_json writes reads back to the same job.
  const std::string again = write_file("again.json", job.to_json().dump(2));
  const pipeline::JobSpec job2 = pipeline::read_job(again);
  EXPECT_EQ(job2.to_json(), job.to_json());
}

TEST(Job, AMethodsAdjustIsReadCheckedAndWrittenBack) {
  write_file("take.csv", "frame,a\n0,1\n1,2\n");
  write_file("examples.csv", "frame,p\n0,1\n1,2\n");
  const std::string path = write_file("adjust.json", R"({
    "source": "take.csv", "character": "builtin:character", "examples": "examples.csv",
    "methods": [{"name": "rls-none-linear", "adjust": {"p": {"gain": 1.5, "curve": [[0, 0], [1, 2]]}}}]
  })");
  const pipeline::JobSpec job = pipeline::read_job(path);
  std::vector<std::string> problems;
  const retarget::MethodSettings settings = pipeline::method_settings(job.methods[0], 0, problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(settings.spec.adjustments.entries.size(), 1u);
  EXPECT_EQ(settings.spec.adjustments.entries[0].where, "methods[0].adjust.p");
  EXPECT_EQ(*settings.spec.adjustments.entries[0].gain, 1.5);
  EXPECT_EQ(settings.spec.adjustments.entries[0].curve->back().output, 2.0);
  EXPECT_EQ(job.to_json()["methods"][0]["adjust"]["p"]["gain"], 1.5);
  const pipeline::JobSpec again =
      pipeline::read_job(write_file("adjust2.json", job.to_json().dump()));
  EXPECT_EQ(again.to_json(), job.to_json());
  // Every bad key is listed with its path, with the job's other problems.
  const std::string bad = write_file("adjust-bad.json", R"({
    "source": "take.csv", "character": "builtin:character", "examples": "examples.csv",
    "methods": [{"name": "rls-none-linear", "adjust": {"p": {"gain": "1.5"}}},
                {"name": "rls-none-linear", "adjust": {"p": {"curve": [[1, 0], [0, 1]]}}},
                {"name": "rls-none-linear", "adjust": [1]}]
  })");
  try {
    pipeline::read_job(bad);
    FAIL() << "bad adjustments were accepted";
  } catch (const pipeline::UsageError& e) {
    const std::string msg = e.what();
    for (const char* expected :
         {"3 problems", "methods[0].adjust.p.gain: expected a number, found \"1.5\"",
          "methods[1].adjust.p.curve[1]: points must be sorted by input",
          "methods[2].adjust: expected an object of output name -> {gain, offset, min, max, "
          "curve}, found [1]"}) {
      EXPECT_NE(msg.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                       << msg;
    }
  }
}

TEST(Job, RefusesMissingAndMalformedFiles) {
  EXPECT_THROW(pipeline::read_job(std::string(RIGMAP_TEST_OUTPUT) + "/no-such-job.json"),
               pipeline::UsageError);
  EXPECT_THROW(pipeline::read_job(write_file("broken.json", "{\"source\": ")),
               pipeline::UsageError);
  EXPECT_THROW(pipeline::read_job(RIGMAP_TEST_OUTPUT), pipeline::UsageError);
}

TEST(Job, WrongTypesSayWhatWasExpected) {
  const std::string path = write_file("wrong_types.json", R"({
    "source": {"sequence": "builtin:performance", "audio_offset": "soon"},
    "render": {"error_max_mm": "big", "crf": 1.5, "view": 3}
  })");
  try {
    pipeline::read_job(path);
    FAIL() << "a job with wrong types was accepted";
  } catch (const pipeline::UsageError& e) {
    const std::string msg = e.what();
    for (const char* expected : {"source.audio_offset: expected a number, found \"soon\"",
                                 "render.error_max_mm: expected a number, found \"big\"",
                                 "render.crf: expected an integer, found 1.5",
                                 "render.view: expected a string, found 3"}) {
      EXPECT_NE(msg.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                       << msg;
    }
  }
}

// A key misspelt at any level of the job is refused before any work, named by its path, with
// exit status 2; so is an option value that retarget's option parser refuses.
TEST(Job, AMisspeltKeyAtAnyLevelIsExit2NamingItsPath) {
  const struct {
    const char* name;
    const char* job;
    const char* expected;
  } cases[] = {
      {"method.json", R"({"source": "builtin:performance", "character": "builtin:character",
          "examples": {"suggest": 8, "artist": "builtin:artist"},
          "methods": [{"name": "auto", "smoth": 0.5}]})",
       "methods[0].smoth: unknown key"},
      {"render.json", R"({"source": "builtin:performance", "character": "builtin:character",
          "examples": {"suggest": 8, "artist": "builtin:artist"}, "methods": ["auto"],
          "render": {"szie": 3}})",
       "render.szie: unknown key"},
      {"outputs.json", R"({"source": "builtin:performance", "character": "builtin:character",
          "examples": {"suggest": 8, "artist": "builtin:artist"}, "methods": ["auto"],
          "outputs": {"vidoe": "a.mp4"}})",
       "outputs.vidoe: unknown key"},
      {"examples.json", R"({"source": "builtin:performance", "character": "builtin:character",
          "examples": {"suggest": 8, "artist": "builtin:artist", "count": 3}, "methods": ["auto"]})",
       "examples.count: unknown key"},
      {"option-type.json", R"({"source": "builtin:performance", "character": "builtin:character",
          "examples": {"suggest": 8, "artist": "builtin:artist"},
          "methods": [{"name": "rls-lle-rbf", "options": {"neighbors": 1.5, "gamma": "wide"}}]})",
       "methods[0].options.neighbors: expected an integer >= 1, found 1.5"},
  };
  for (const auto& c : cases) {
    const std::string path = write_file(c.name, c.job);
    const fs::path out = fs::path(RIGMAP_TEST_OUTPUT) / "job_test" / "typo-out";
    fs::remove_all(out);
    const cli_test::RunResult r = cli_test::rigmap("run '" + path + "' -o '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << c.name << ":\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ":\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "tracks")) << c.name << ": work started";
  }
  // gamma's word is "scale"; anything else says so.
  const std::string path = write_file("gamma.json", cases[4].job);
  const cli_test::RunResult r =
      cli_test::rigmap("run '" + path + "' -o '" + RIGMAP_TEST_OUTPUT + "/job_test/g'");
  EXPECT_NE(r.output.find("methods[0].options.gamma: expected a number > 0 or \"scale\", found "
                          "\"wide\""),
            std::string::npos)
      << r.output;
}

// source.mirror and source.swap read as --mirror and --swap do, round trip through to_json, and
// are refused with their path when malformed.
TEST(Job, SourceHandednessKeys) {
  write_file("take_lr.csv", "frame,MouthLeft,MouthRight\n0,0.1,0.2\n1,0.3,0.4\n");
  write_file("examples_lr.csv", "frame,p\n0,1\n1,2\n");
  const std::string path = write_file("handed.json", R"({
    "source": {"sequence": "take_lr.csv", "mirror": true, "swap": ["MouthLeft,MouthRight"]},
    "character": "builtin:character",
    "examples": "examples_lr.csv",
    "methods": ["rls-none-linear"]
  })");
  const pipeline::JobSpec job = pipeline::read_job(path);
  EXPECT_TRUE(job.source_read.mirror);
  ASSERT_EQ(job.source_read.swap.size(), 1u);
  EXPECT_EQ(job.source_read.swap[0].first, "MouthLeft");
  EXPECT_EQ(job.source_read.swap[0].second, "MouthRight");
  const pipeline::JobSpec again =
      pipeline::read_job(write_file("handed_again.json", job.to_json().dump(2)));
  EXPECT_EQ(again.to_json(), job.to_json());

  const std::string bad = write_file("handed_bad.json", R"({
    "source": {"sequence": "take_lr.csv", "mirror": "yes", "swap": ["MouthLeft", 3]},
    "character": "builtin:character",
    "examples": "examples_lr.csv",
    "methods": ["rls-none-linear"]
  })");
  try {
    pipeline::read_job(bad);
    FAIL() << "a malformed source.mirror / source.swap was accepted";
  } catch (const pipeline::UsageError& e) {
    const std::string msg = e.what();
    for (const char* expected :
         {"source.mirror: expected true or false, found \"yes\"",
          "source.swap[0]: expected \"A,B\" (two different channel names), found \"MouthLeft\"",
          "source.swap[1]: expected \"A,B\" (two channel names), found 3"}) {
      EXPECT_NE(msg.find(expected), std::string::npos) << "missing '" << expected << "' in:\n"
                                                       << msg;
    }
  }
}
