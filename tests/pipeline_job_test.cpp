#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
