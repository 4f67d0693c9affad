#include <gtest/gtest.h>

#include <ostream>
#include <sstream>

#include "retarget_sequence_test_util.h"
#include "sequence/csv.h"
#include "test_names.h"

using retarget::parse_csv;
using retarget::read_csv;

TEST(Csv, ReadsFrameColumnAndChannels) {
  const retarget::Sequence s = read_csv(seq_data("frames.csv"));
  EXPECT_EQ(s.format, "csv");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"jawOpen", "mouthSmile_L"}));
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1, 4}));
  EXPECT_EQ(s.values(1, 1), -1e-3);
  EXPECT_EQ(s.values(2, 0), 1.0);
  EXPECT_EQ(s.num_valid(), 3);
  EXPECT_EQ(s.fps, 30);
}

TEST(Csv, WithoutFrameColumnRowsAreFrames) {
  retarget::ReadOptions ro;
  ro.fps = 60;
  const retarget::Sequence s = read_csv(seq_data("noframe.csv"), ro);
  EXPECT_EQ(s.channels, (std::vector<std::string>{"jawOpen", "browInnerUp"}));
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(s.values(1, 1), 0.4);
  EXPECT_EQ(s.fps, 60);
}

TEST(Csv, ToleratesCrlfSpacesQuotesAndBlankLines) {
  const retarget::Sequence s =
      parse_csv("\"frame\", \"a\" ,b\r\n0, 1.5 ,2\r\n\r\n2,3,4\r\n\n", "mem.csv");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.frames, (std::vector<int64_t>{0, 2}));
  EXPECT_EQ(s.values(0, 0), 1.5);
  EXPECT_EQ(s.values(1, 1), 4);
}

TEST(Csv, ValidColumnIsTheMask) {
  const retarget::Sequence s = parse_csv("frame,a,valid\n0,1,1\n1,0,0\n2,3,1\n", "m.csv");
  EXPECT_EQ(s.channels, (std::vector<std::string>{"a"}));
  EXPECT_EQ(s.valid, (std::vector<uint8_t>{1, 0, 1}));
  const CaughtError e = catch_input_error([] { parse_csv("frame,a,valid\n0,1,2\n", "m.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 5);
}

TEST(Csv, WritesShortestRoundTripText) {
  retarget::Sequence s;
  s.channels = {"x"};
  s.values.resize(3, 1);
  s.values << 0.1, 1.0 / 3.0, -0.0;
  s.frames = {0, 5, 9};
  s.valid = {1, 1, 1};
  std::ostringstream out;
  retarget::write_csv(s, out);
  EXPECT_EQ(out.str(), "frame,x\n0,0.1\n5,0.3333333333333333\n9,0\n");
  const retarget::Sequence r = parse_csv(out.str(), "mem");
  EXPECT_EQ(r.values(1, 0), 1.0 / 3.0);
}

// Every bad-input case names the file, the line and the column (and the channel for values).
struct BadCsv {
  const char* file;
  int line;
  int column;  // 0: the message needs none
  const char* says;
};
// ctest lists each case by this (not a dump of the struct's bytes).
void PrintTo(const BadCsv& c, std::ostream* os) { *os << c.file; }

class CsvBadInput : public ::testing::TestWithParam<BadCsv> {};

TEST_P(CsvBadInput, NamesFileLineColumnAndWhat) {
  const BadCsv& c = GetParam();
  const std::string path = seq_data(c.file);
  const CaughtError e = catch_input_error([&] { read_csv(path); });
  ASSERT_TRUE(e.thrown) << c.file;
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, c.line) << e.message;
  EXPECT_EQ(e.column, c.column) << e.message;
  EXPECT_NE(e.message.find(c.says), std::string::npos) << e.message;
  EXPECT_EQ(e.message.rfind(path, 0), 0u) << "the message starts with the file: " << e.message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CsvBadInput,
    ::testing::Values(BadCsv{"empty.csv", 0, 0, "file is empty"},
                      BadCsv{"missing_header.csv", 1, 1, "header row was expected"},
                      BadCsv{"non_numeric.csv", 3, 3, "channel 'jawOpen': found 'abc'"},
                      BadCsv{"wrong_columns.csv", 3, 6, "found 2 cells, expected 3"},
                      BadCsv{"duplicate_frame.csv", 4, 1,
                             "duplicate frame index 1 (also on line 3)"},
                      BadCsv{"decreasing_frame.csv", 4, 1, "frame index 3 is not greater than 5"},
                      BadCsv{"nan.csv", 3, 7, "channel 'mouthSmile_L': found 'NaN' (not finite)"},
                      BadCsv{"inf.csv", 3, 3, "channel 'jawOpen': found 'inf' (not finite)"},
                      BadCsv{"duplicate_channel.csv", 1, 15, "duplicate channel name 'jawOpen'"}),
    test_names::by<BadCsv>([](const BadCsv& c) { return c.file; }));

TEST(Csv, MoreBadInput) {
  CaughtError e = catch_input_error([] { parse_csv("frame,a\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("no data rows"), std::string::npos) << e.message;
  e = catch_input_error([] { parse_csv("frame,a\n0.5,1\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(e.message.find("not an integer"), std::string::npos) << e.message;
  e = catch_input_error([] { parse_csv("frame,a\n-1,1\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("negative"), std::string::npos) << e.message;
  e = catch_input_error([] { parse_csv("frame,a\n0,\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("empty cell"), std::string::npos) << e.message;
  e = catch_input_error([] { parse_csv("frame,a,b\n0,1,2,3\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.column, 7);  // the first extra cell
  e = catch_input_error([] { parse_csv("frame,a\n0,1e999\n", "h.csv"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("not finite"), std::string::npos) << e.message;
}
