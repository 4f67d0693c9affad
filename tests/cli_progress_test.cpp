#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "progress.h"

namespace {
std::string read_all(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}
}  // namespace

TEST(Progress, LogModePrintsPlainLinesAndASummary) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    cli::Progress p("render", 100, false, f, false);
    for (int i = 1; i <= 100; ++i) p.update(i);
    p.finish();
    p.finish();  // once only
  }
  const std::string s = read_all(f);
  std::fclose(f);
  EXPECT_EQ(s.find('\r'), std::string::npos) << "no carriage returns in a log";
  EXPECT_NE(s.find("render: 10/100 frames (10%)"), std::string::npos) << s;
  EXPECT_NE(s.find("render: 100 frames in"), std::string::npos) << s;
  size_t summaries = 0;
  for (size_t at = 0; (at = s.find("frames in", at)) != std::string::npos; ++at) ++summaries;
  EXPECT_EQ(summaries, 1u);
}

TEST(Progress, QuietPrintsNothing) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    cli::Progress p("fit", 10, true, f, true);
    for (int i = 1; i <= 10; ++i) p.update(i);
    p.finish();
  }
  EXPECT_EQ(read_all(f), "");
  std::fclose(f);
}

TEST(Progress, TerminalModeDrawsABar) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    cli::Progress p("render", 4, false, f, true);
    p.update(4);  // the last frame always draws
    p.finish();
  }
  const std::string s = read_all(f);
  std::fclose(f);
  EXPECT_NE(s.find("[##############################] 4/4"), std::string::npos) << s;
  EXPECT_NE(s.find("render: 4 frames in"), std::string::npos) << s;
}

TEST(FormatDuration, ReadsLikeAClock) {
  EXPECT_EQ(cli::format_duration(3.25), "3.2 s");
  EXPECT_EQ(cli::format_duration(65), "1:05");
  EXPECT_EQ(cli::format_duration(3725), "1:02:05");
  EXPECT_EQ(cli::format_duration(-1), "?");
}
