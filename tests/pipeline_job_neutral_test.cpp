// A job's source.neutral (retarget/neutral.h): read, written back by to_json, and refused with
// its key and value when it is neither "auto" nor a frame number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pipeline/global.h"
#include "pipeline/job.h"

namespace fs = std::filesystem;

namespace {

std::string job_with_neutral(const std::string& name, const std::string& neutral) {
  // ctest runs tests in parallel processes: each test gets its own folder.
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "job_neutral_test" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  std::ofstream(dir / "take.csv") << "frame,a\n0,1\n1,2\n";
  std::ofstream(dir / "examples.csv") << "frame,p\n0,1\n1,2\n";
  std::ofstream(dir / name) << R"({"source": {"sequence": "take.csv")"
                            << (neutral.empty() ? "" : ", \"neutral\": " + neutral)
                            << R"(}, "character": "builtin:character", "examples": "examples.csv",
                                  "methods": ["rls-none-linear"]})";
  return (dir / name).string();
}

}  // namespace

TEST(JobNeutral, ReadsAutoAndAFrameAndWritesThemBack) {
  const pipeline::JobSpec automatic = pipeline::read_job(job_with_neutral("auto.json", "\"auto\""));
  EXPECT_EQ(automatic.neutral.kind, retarget::NeutralSpec::Kind::kAuto);
  EXPECT_EQ(automatic.neutral.where, "source.neutral");
  EXPECT_EQ(automatic.to_json()["source"]["neutral"], "auto");
  const pipeline::JobSpec frame = pipeline::read_job(job_with_neutral("frame.json", "12"));
  EXPECT_EQ(frame.neutral.kind, retarget::NeutralSpec::Kind::kFrame);
  EXPECT_EQ(frame.neutral.frame, 12);
  EXPECT_EQ(frame.to_json()["source"]["neutral"], 12);
  // Without the key: none, and to_json writes none.
  const pipeline::JobSpec none = pipeline::read_job(job_with_neutral("none.json", ""));
  EXPECT_FALSE(none.neutral.enabled());
  EXPECT_FALSE(none.to_json()["source"].contains("neutral"));
}

TEST(JobNeutral, RefusesOtherValuesNamingTheKey) {
  for (const char* bad : {"\"sideways\"", "-1", "1.5", "true", "[3]"}) {
    try {
      pipeline::read_job(job_with_neutral("bad.json", bad));
      FAIL() << bad << " was accepted";
    } catch (const pipeline::UsageError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("source.neutral: expected \"auto\" or a frame number (an integer >= 0), "
                         "found " +
                         std::string(bad)),
                std::string::npos)
          << msg;
    }
  }
}
