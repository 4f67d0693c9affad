#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "retarget/linear_map.h"
#include "sequence/error.h"
#include "test_files.h"

using retarget::LinearMap;
using retarget::MapFormat;

namespace {

const std::string kUnreal = std::string(RIGMAP_SHARED_DATA) + "/livelinkface/unreal_mapping.txt";

const retarget::MapOutput* find_output(const LinearMap& map, const std::string& control) {
  for (const auto& o : map.outputs) {
    if (o.control == control) return &o;
  }
  return nullptr;
}

// The message of the InputError that parsing `text` raises ("" when it parses).
std::string error_of(const std::string& text, MapFormat format = MapFormat::kText) {
  try {
    retarget::parse_linear_map(text, "map.txt", format);
  } catch (const retarget::InputError& e) {
    return e.what();
  }
  return "";
}

int line_of(const std::string& text, MapFormat format = MapFormat::kText) {
  try {
    retarget::parse_linear_map(text, "map.txt", format);
  } catch (const retarget::InputError& e) {
    return e.line();
  }
  return -1;
}

}  // namespace

TEST(LinearMap, ReadsUnrealsMappingPose) {
  const LinearMap map = retarget::read_linear_map(kUnreal);
  EXPECT_EQ(map.file, kUnreal);
  EXPECT_EQ(map.pose, "Default");
  // 51 ARKit curves, 369 "control = weight" lines.
  size_t terms = 0;
  for (const auto& o : map.outputs) terms += o.terms.size();
  EXPECT_EQ(terms, 369u);
  const auto* blink = find_output(map, "CTRL_expressions_eyeBlinkL");
  ASSERT_NE(blink, nullptr);
  ASSERT_EQ(blink->terms.size(), 1u);
  EXPECT_EQ(blink->terms[0].source, "EyeBlinkLeft");
  EXPECT_EQ(blink->terms[0].weight, 1.0);
  EXPECT_EQ(blink->terms[0].line, 4);
  EXPECT_EQ(blink->line, 4);
  EXPECT_EQ(blink->offset, 0.0);
  EXPECT_TRUE(std::isinf(blink->lower) && blink->lower < 0);
  // A control driven by two curves keeps both terms in file order.
  const auto* squint = find_output(map, "head_wm1_normal_head_wm1_squintInner_L");
  ASSERT_NE(squint, nullptr);
  ASSERT_EQ(squint->terms.size(), 2u);
  EXPECT_EQ(squint->terms[0].source, "EyeBlinkLeft");
  EXPECT_DOUBLE_EQ(squint->terms[0].weight, 0.3);
  EXPECT_EQ(squint->terms[1].source, "EyeSquintLeft");
  EXPECT_DOUBLE_EQ(squint->terms[1].weight, 0.8);
  // The first control named is the first output.
  EXPECT_EQ(map.outputs.front().control, "CTRL_expressions_eyeBlinkL");
  // Tiny weights read exactly as written.
  const auto* squint_r = find_output(map, "CTRL_expressions_eyeSquintInnerR");
  ASSERT_NE(squint_r, nullptr);
  bool tiny = false;
  for (const auto& t : squint_r->terms)
    tiny = tiny || (t.source == "EyeWideRight" && t.weight == -1e-06);
  EXPECT_TRUE(tiny);
}

TEST(LinearMap, BindsUnrealsMapToATakeByCanonicalName) {
  const LinearMap map = retarget::read_linear_map(kUnreal);
  // The take spells curves as Live Link Face's csv or ARKit's camelCase.
  const std::vector<std::string> inputs = {"eyeBlinkLeft", "EyeSquintLeft", "jawOpen", "Nothing"};
  const std::vector<std::string> outputs = {"CTRL_expressions_jawOpen",
                                            "head_wm1_normal_head_wm1_squintInner_L", "other"};
  const retarget::BoundMap b = retarget::bind_linear_map(map, inputs, outputs);
  ASSERT_EQ(b.weights.rows(), 4);
  ASSERT_EQ(b.weights.cols(), 3);
  EXPECT_EQ(b.weights(2, 0), 1.0);  // jawOpen -> CTRL_expressions_jawOpen
  EXPECT_DOUBLE_EQ(b.weights(0, 1), 0.3);
  EXPECT_DOUBLE_EQ(b.weights(1, 1), 0.8);
  EXPECT_EQ(b.weights.col(2).cwiseAbs().sum(), 0.0);  // not in the map: 0, no clamp
  EXPECT_EQ(b.weights.row(3).cwiseAbs().sum(), 0.0);
  EXPECT_TRUE(std::isinf(b.upper(2)));
  EXPECT_FALSE(b.unmatched_controls.empty());  // the map's other controls
  EXPECT_FALSE(b.unmatched_sources.empty());   // e.g. MouthFunnel: not in this take
}

TEST(LinearMap, ReadsReservedBlocksAndBlockOrder) {
  const std::string text =
      "JawOpen\n"
      "mouth_open = 0.8\n"
      "jaw = 1\n"
      "MouthSmileLeft\n"  // a block may follow another without a blank line
      "smile_L = 1.25\n"
      "\n"
      "(offset)\n"
      "mouth_open = 0.05\n"
      "smile_L = -0.1\n"
      "\n"
      "(min)\n"
      "mouth_open = 0\n"
      "(max)\n"
      "mouth_open = 1\n";
  const LinearMap map = retarget::parse_linear_map(text, "m.txt", MapFormat::kText);
  EXPECT_EQ(map.pose, "");
  ASSERT_EQ(map.outputs.size(), 3u);
  EXPECT_EQ(map.outputs[0].control, "mouth_open");
  EXPECT_EQ(map.outputs[0].offset, 0.05);
  EXPECT_EQ(map.outputs[0].lower, 0.0);
  EXPECT_EQ(map.outputs[0].upper, 1.0);
  EXPECT_EQ(map.outputs[1].control, "jaw");
  EXPECT_EQ(map.outputs[2].control, "smile_L");
  EXPECT_EQ(map.outputs[2].terms[0].weight, 1.25);
  EXPECT_EQ(map.outputs[2].terms[0].line, 5);
  EXPECT_EQ(map.outputs[2].offset, -0.1);

  const retarget::BoundMap b =
      retarget::bind_linear_map(map, {"mouthSmile_L", "jawOpen"}, {"smile_L", "mouth_open"});
  EXPECT_EQ(b.weights(0, 0), 1.25);  // mouthSmile_L is MouthSmileLeft by canonical name
  EXPECT_EQ(b.weights(1, 1), 0.8);
  EXPECT_EQ(b.offset(0), -0.1);
  EXPECT_EQ(b.offset(1), 0.05);
  EXPECT_EQ(b.lower(1), 0.0);
  EXPECT_EQ(b.upper(1), 1.0);
  ASSERT_EQ(b.unmatched_controls.size(), 1u);
  EXPECT_EQ(b.unmatched_controls[0], "jaw");
}

TEST(LinearMap, ReadsCsvTables) {
  const std::string text =
      "source,control,weight\n"
      "JawOpen,mouth_open,0.8\n"
      "JawOpen, jaw ,1\n"
      "MouthSmileLeft,smile_L,1.25\n"
      "(offset),mouth_open,0.05\n"
      "(min),mouth_open,0\n"
      "(max),mouth_open,1\n";
  const LinearMap map = retarget::parse_linear_map(text, "m.csv", MapFormat::kCsv);
  ASSERT_EQ(map.outputs.size(), 3u);
  EXPECT_EQ(map.outputs[0].control, "mouth_open");
  ASSERT_EQ(map.outputs[0].terms.size(), 1u);
  EXPECT_EQ(map.outputs[0].terms[0].line, 2);
  EXPECT_EQ(map.outputs[0].offset, 0.05);
  EXPECT_EQ(map.outputs[0].upper, 1.0);
  EXPECT_EQ(map.outputs[1].control, "jaw");  // fields are trimmed
  // Read from a file: csv by the extension, and by the header under another one.
  const std::string csv = test_output("linear_map.csv"), txt = test_output("linear_map_csv.txt");
  write_text(csv, text);
  write_text(txt, text);
  EXPECT_EQ(retarget::read_linear_map(csv).outputs.size(), 3u);
  EXPECT_EQ(retarget::read_linear_map(txt).outputs.size(), 3u);
}

TEST(LinearMap, RefusesMalformedTextNamingTheLine) {
  // A line that is neither a curve nor "control = weight".
  EXPECT_EQ(line_of("JawOpen\nmouth_open = 1\nnot a line\n"), 3);
  EXPECT_NE(error_of("JawOpen\nmouth_open = 1\nnot a line\n").find("map.txt:3:"),
            std::string::npos);
  // A weight that is not a number: the line and the weight's column.
  const std::string bad = error_of("JawOpen\nmouth_open = 1\njaw = abc\n");
  EXPECT_NE(bad.find("map.txt:3:7:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("expected a number"), std::string::npos) << bad;
  // Non-finite weights.
  for (const char* w : {"nan", "inf", "-inf", "1e999"}) {
    const std::string e = error_of(std::string("JawOpen\nmouth_open = ") + w + "\n");
    EXPECT_NE(e.find("map.txt:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("finite"), std::string::npos) << e;
  }
  // A term before any curve.
  EXPECT_EQ(line_of("\nmouth_open = 1\n"), 2);
  // A control twice in one block names both lines.
  const std::string twice = error_of("JawOpen\nmouth_open = 1\njaw = 1\nmouth_open = 2\n");
  EXPECT_NE(twice.find("map.txt:4:"), std::string::npos) << twice;
  EXPECT_NE(twice.find("first at line 2"), std::string::npos) << twice;
  // ... and twice in a reserved block.
  EXPECT_EQ(line_of("JawOpen\njaw = 1\n\n(offset)\njaw = 1\njaw = 2\n"), 6);
  // An unknown reserved block, a curve with no terms, a block twice, min above max.
  EXPECT_EQ(line_of("JawOpen\njaw = 1\n\n(gain)\njaw = 2\n"), 4);
  EXPECT_EQ(line_of("JawOpen\njaw = 1\n\nMouthClose\n\nEyeBlinkLeft\nblink = 1\n"), 4);
  EXPECT_EQ(line_of("JawOpen\njaw = 1\n\nJawOpen\nmouth = 1\n"), 4);
  EXPECT_EQ(line_of("JawOpen\njaw = 1\n(min)\njaw = 1\n(max)\njaw = 0\n"), 6);
  // A map with no terms at all.
  EXPECT_NE(error_of("Default\n\n").find("no terms"), std::string::npos);
  EXPECT_NE(error_of("").find("no terms"), std::string::npos);
}

TEST(LinearMap, RefusesMalformedCsvNamingTheLine) {
  const std::string h = "source,control,weight\n";
  EXPECT_EQ(line_of("frame,a,b\nJawOpen,jaw,1\n", MapFormat::kCsv), 1);  // no header
  EXPECT_EQ(line_of(h + "JawOpen,jaw,1\nJawOpen,jaw\n", MapFormat::kCsv), 3);
  EXPECT_EQ(line_of(h + "JawOpen,jaw,1\nJawOpen,mouth,x\n", MapFormat::kCsv), 3);
  const std::string nan = error_of(h + "JawOpen,jaw,nan\n", MapFormat::kCsv);
  EXPECT_NE(nan.find("map.txt:2:13:"), std::string::npos) << nan;
  EXPECT_NE(nan.find("finite"), std::string::npos) << nan;
  const std::string twice = error_of(h + "JawOpen,jaw,1\nJawOpen,jaw,2\n", MapFormat::kCsv);
  EXPECT_NE(twice.find("map.txt:3:"), std::string::npos) << twice;
  EXPECT_NE(twice.find("named twice"), std::string::npos) << twice;
  EXPECT_EQ(line_of(h + "(gain),jaw,2\n", MapFormat::kCsv), 2);
  EXPECT_EQ(line_of(h + ",jaw,2\n", MapFormat::kCsv), 2);
}

TEST(LinearMap, RefusesAMapThatNamesNothingKnown) {
  const LinearMap map =
      retarget::parse_linear_map("JawOpen\njaw = 1\nmouth = 2\n", "map.txt", MapFormat::kText);
  try {
    retarget::bind_linear_map(map, {"jawOpen"}, {"brow_L", "brow_R"});
    FAIL() << "no control of the rig";
  } catch (const retarget::InputError& e) {
    EXPECT_EQ(e.file(), "map.txt");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("names no control"), std::string::npos) << e.what();
  }
  try {
    retarget::bind_linear_map(map, {"eyeBlinkLeft", "browDownLeft"}, {"jaw"});
    FAIL() << "no curve of the take";
  } catch (const retarget::InputError& e) {
    EXPECT_EQ(e.file(), "map.txt");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("names no curve"), std::string::npos) << e.what();
  }
}

TEST(LinearMap, FormatsByName) {
  EXPECT_EQ(retarget::parse_map_format("txt"), MapFormat::kText);
  EXPECT_EQ(retarget::parse_map_format("text"), MapFormat::kText);
  EXPECT_EQ(retarget::parse_map_format("csv"), MapFormat::kCsv);
  EXPECT_EQ(retarget::parse_map_format("maya-py"), MapFormat::kMayaPy);
  EXPECT_EQ(retarget::parse_map_format("blender-py"), MapFormat::kBlenderPy);
  EXPECT_THROW(retarget::parse_map_format("json"), retarget::InputError);
  EXPECT_EQ(retarget::map_format_for_path("a/b.CSV"), MapFormat::kCsv);
  EXPECT_EQ(retarget::map_format_for_path("a/b.txt"), MapFormat::kText);
  EXPECT_EQ(retarget::map_format_for_path("map"), MapFormat::kText);
  EXPECT_THROW(retarget::map_format_for_path("drivers.py"), retarget::InputError);
  EXPECT_THROW(retarget::read_linear_map("/nonexistent/map.txt"), retarget::InputError);
}
