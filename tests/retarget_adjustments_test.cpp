// Adjustments after the model (retarget/adjustments.h): the order gain, offset, clamp, curve;
// the --adjust text and the JSON form with their errors (key paths, lines); binding to a model's
// outputs; the model applying and saving them.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "retarget/adjustments.h"
#include "retarget/model.h"
#include "retarget/model_io.h"
#include "sequence/error.h"
#include "sequence/json_place.h"

namespace {

namespace fs = std::filesystem;
using retarget::AdjustmentSpec;
using retarget::OutputAdjustment;

const double kInf = std::numeric_limits<double>::infinity();

// The message of the InputError `f` throws ("" when it throws none).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const retarget::InputError& e) {
    return e.what();
  }
  return "";
}

// A linear model y = X w + b of 2 inputs -> 2 outputs ("mouth_open", "smile").
retarget::Model linear_model() {
  retarget::Model m;
  m.options.kernel = retarget::KernelType::kLinear;
  m.input_channels = {"jawOpen", "smile"};
  m.output_channels = {"mouth_open", "smile"};
  m.weights = Eigen::MatrixXd::Identity(2, 2);
  m.bias = Eigen::RowVectorXd::Zero(2);
  m.input_mean = Eigen::RowVectorXd::Zero(2);
  m.input_std = Eigen::RowVectorXd::Ones(2);
  m.fit_frames = 4;
  m.num_labels = 2;
  m.feature_rank = 2;
  return m;
}

std::string scratch(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(RIGMAP_TEST_OUTPUT) / "retarget_adjustments";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace

TEST(Adjustments, GainOffsetThenClampThenCurve) {
  OutputAdjustment a;
  a.gain = 2.0;
  a.offset = 0.1;
  a.min = 0.0;
  a.max = 1.0;
  a.curve = {{0.0, 0.0}, {0.5, 0.8}, {1.0, 1.0}};
  EXPECT_DOUBLE_EQ(a.apply(0.2), 0.8);              // 2 * 0.2 + 0.1 = 0.5 -> 0.8
  EXPECT_DOUBLE_EQ(a.apply(0.3), 0.8 + 0.4 * 0.2);  // 0.7: 40% of the way 0.5 -> 1
  EXPECT_DOUBLE_EQ(a.apply(-1.0), 0.0);             // -1.9 clamped to 0
  EXPECT_DOUBLE_EQ(a.apply(0.9), 1.0);              // 1.9 clamped to 1
  EXPECT_DOUBLE_EQ(a.apply(0.0), 0.1 * 0.8 / 0.5);  // 0.1 -> 0.16
  EXPECT_FALSE(a.is_linear());
  a.curve.clear();
  EXPECT_TRUE(a.is_linear());
  EXPECT_DOUBLE_EQ(a.apply(0.3), 0.7);
  EXPECT_TRUE(OutputAdjustment().is_identity());
  EXPECT_EQ(OutputAdjustment().apply(-3.25), -3.25);
}

TEST(Adjustments, ACurveHoldsItsEndValuesAndNeedNotBeMonotone) {
  const std::vector<retarget::CurvePoint> hump = {{0.0, 0.0}, {0.5, 1.0}, {1.0, 0.0}};
  EXPECT_DOUBLE_EQ(retarget::evaluate_curve(hump, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(retarget::evaluate_curve(hump, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(retarget::evaluate_curve(hump, 0.75), 0.5);
  const std::vector<retarget::CurvePoint> ramp = {{0.2, 0.1}, {0.8, 0.9}};
  EXPECT_EQ(retarget::evaluate_curve(ramp, -5.0), 0.1);
  EXPECT_EQ(retarget::evaluate_curve(ramp, 0.2), 0.1);
  EXPECT_EQ(retarget::evaluate_curve(ramp, 0.8), 0.9);
  EXPECT_EQ(retarget::evaluate_curve(ramp, 7.0), 0.9);
  EXPECT_DOUBLE_EQ(retarget::evaluate_curve(ramp, 0.5), 0.5);
}

TEST(Adjustments, ParsesTheFlagText) {
  const AdjustmentSpec spec = retarget::parse_adjust_flag(
      "mouth_open:gain=1.2, offset=0.05,min=0,max=none,curve=0:0;0.5:0.7;1:1");
  ASSERT_EQ(spec.entries.size(), 1u);
  const retarget::AdjustmentEntry& e = spec.entries[0];
  EXPECT_EQ(e.output, "mouth_open");
  EXPECT_EQ(e.where, "--adjust");
  EXPECT_EQ(*e.gain, 1.2);
  EXPECT_EQ(*e.offset, 0.05);
  EXPECT_EQ(*e.min, 0.0);
  EXPECT_EQ(*e.max, kInf);
  ASSERT_EQ(e.curve->size(), 3u);
  EXPECT_EQ((*e.curve)[1].input, 0.5);
  EXPECT_EQ((*e.curve)[1].output, 0.7);
  const AdjustmentSpec only_gain = retarget::parse_adjust_flag("smile:gain=-1");
  EXPECT_EQ(*only_gain.entries[0].gain, -1.0);
  EXPECT_FALSE(only_gain.entries[0].offset.has_value());
  EXPECT_FALSE(only_gain.entries[0].curve.has_value());
}

TEST(Adjustments, BadFlagTextNamesTheFlagAndTheKey) {
  auto parse = [](const std::string& text) {
    return error_of([&] { retarget::parse_adjust_flag(text); });
  };
  EXPECT_EQ(parse("mouth_open:gan=2"),
            "--adjust: 'mouth_open:gan=2': unknown key 'gan' (expected gain, offset, min, max, "
            "curve)");
  EXPECT_EQ(parse("mouth_open:gain=big"),
            "--adjust: 'mouth_open:gain=big': gain: expected a finite number, found 'big'");
  EXPECT_EQ(parse("mouth_open:gain=nan"),
            "--adjust: 'mouth_open:gain=nan': gain: expected a finite number, found 'nan'");
  EXPECT_EQ(parse("gain=2"),
            "--adjust: 'gain=2': expected OUTPUT:KEY=VALUE,... (keys gain, offset, min, max, "
            "curve)");
  EXPECT_EQ(parse("mouth_open:curve=0:0;1:1;0.5:0.7"),
            "--adjust: 'mouth_open:curve=0:0;1:1;0.5:0.7': curve: points must be sorted by input "
            "(each input above the one before: 0.5 follows 1)");
  EXPECT_EQ(parse("mouth_open:curve=0:0"),
            "--adjust: 'mouth_open:curve=0:0': curve: a curve needs at least 2 points [input, "
            "output]");
  EXPECT_EQ(parse("mouth_open:curve=0:0;1"),
            "--adjust: 'mouth_open:curve=0:0;1': curve point 2: expected INPUT:OUTPUT (two finite "
            "numbers), found '1'");
}

TEST(Adjustments, JsonErrorsNameTheFileTheLineAndTheKeyPath) {
  const std::string text =
      "{\n"
      "  \"smile\": {\"gain\": 0.5},\n"
      "  \"mouth_open\": {\n"
      "    \"curve\": [[0, 0], [0.5, 0.7], [0.4, 1]]\n"
      "  }\n"
      "}\n";
  EXPECT_EQ(error_of([&] { retarget::parse_adjustments_json(text, "adj.json"); }),
            "adj.json:4:35: mouth_open.curve[2]: points must be sorted by input (each input above "
            "the one before: 0.4 follows 0.5)");
  EXPECT_EQ(error_of([&] {
              retarget::parse_adjustments_json("{\"smile\": {\"gain\": \"x\"}}", "", "adjust",
                                               false);
            }),
            "adjust.smile.gain: expected a number, found \"x\"");
  EXPECT_EQ(error_of([&] {
              retarget::parse_adjustments_json("{\n \"smile\": {\"gian\": 1}}", "adj.json");
            }),
            "adj.json:2:20: smile.gian: unknown key (expected gain, offset, min, max, curve)");
  EXPECT_EQ(error_of([&] {
              retarget::parse_adjustments_json("{\n \"smile\": {,}}", "adj.json");
            }).rfind("adj.json:2:12: not valid JSON", 0),
            0u);
  EXPECT_EQ(error_of([&] { retarget::parse_adjustments_json("[1]", "adj.json"); }),
            "adj.json:1:1: expected an object of output name -> {gain, offset, min, max, curve}, "
            "found [1]");
}

TEST(Adjustments, TheFileIsReadWithPlacesAndBoundByName) {
  const std::string path = scratch("adj.json",
                                   "{\n"
                                   "  \"mouth_open\": {\"gain\": 1.5, \"min\": 0, \"max\": null},\n"
                                   "  \"mouht_open\": {\"offset\": 0.1}\n"
                                   "}\n");
  const AdjustmentSpec spec = retarget::read_adjustments_file(path);
  ASSERT_EQ(spec.entries.size(), 2u);  // (in the order of their names)
  ASSERT_EQ(spec.entries[1].output, "mouth_open");
  EXPECT_EQ(spec.entries[1].where, path + ":2:17: mouth_open");
  EXPECT_EQ(*spec.entries[1].gain, 1.5);
  EXPECT_EQ(*spec.entries[1].max, kInf);
  EXPECT_FALSE(spec.entries[1].offset.has_value());
  EXPECT_EQ(error_of([&] {
              retarget::bind_adjustments(spec, {"mouth_open", "smile"});
            }),
            path + ":3:17: mouht_open: unknown output 'mouht_open' (outputs: mouth_open, smile)");
  EXPECT_EQ(error_of([&] { retarget::read_adjustments_file(path + ".missing"); }),
            path + ".missing: cannot open the adjustments file");
}

TEST(Adjustments, BindingLaysEntriesOverTheBaseKeyByKey) {
  AdjustmentSpec spec = retarget::parse_adjust_flag("smile:gain=2,curve=0:0;1:0.5");
  spec.append(retarget::parse_adjust_flag("smile:offset=0.25"));
  spec.append(retarget::parse_adjust_flag("smile:gain=3"));
  const std::vector<OutputAdjustment> bound =
      retarget::bind_adjustments(spec, {"mouth_open", "smile"});
  ASSERT_EQ(bound.size(), 2u);
  EXPECT_TRUE(bound[0].is_identity());
  EXPECT_EQ(bound[1].gain, 3.0);
  EXPECT_EQ(bound[1].offset, 0.25);
  EXPECT_EQ(bound[1].curve.size(), 2u);
  // Over a base: only the keys named change.
  const std::vector<OutputAdjustment> over = retarget::bind_adjustments(
      retarget::parse_adjust_flag("smile:gain=1"), {"mouth_open", "smile"}, bound);
  EXPECT_EQ(over[1].gain, 1.0);
  EXPECT_EQ(over[1].offset, 0.25);
  EXPECT_EQ(over[1].curve.size(), 2u);
  // The identity everywhere binds to nothing.
  EXPECT_TRUE(retarget::bind_adjustments(retarget::parse_adjust_flag("smile:gain=1,offset=0"),
                                         {"mouth_open", "smile"})
                  .empty());
  EXPECT_EQ(error_of([&] {
              retarget::bind_adjustments(retarget::parse_adjust_flag("mouht_open:gain=2"),
                                         {"mouth_open", "smile"});
            }),
            "--adjust: unknown output 'mouht_open' (outputs: mouth_open, smile)");
  EXPECT_EQ(error_of([&] {
              retarget::bind_adjustments(retarget::parse_adjust_flag("smile:min=0.8,max=0.2"),
                                         {"mouth_open", "smile"});
            }),
            "--adjust: min 0.8 is above max 0.2 (output 'smile')");
}

TEST(Adjustments, FormatGivesTheFlagTextBack) {
  OutputAdjustment a;
  a.gain = 1.2;
  a.offset = 0.05;
  a.min = 0;
  a.curve = {{0, 0}, {0.5, 0.7}, {1, 1}};
  const std::string text = retarget::format_adjustment(a);
  EXPECT_EQ(text, "gain=1.2,offset=0.05,min=0,curve=0:0;0.5:0.7;1:1");
  const std::vector<OutputAdjustment> back =
      retarget::bind_adjustments(retarget::parse_adjust_flag("y:" + text), {"y"});
  EXPECT_EQ(back[0].gain, a.gain);
  EXPECT_EQ(back[0].offset, a.offset);
  EXPECT_EQ(back[0].min, a.min);
  EXPECT_EQ(back[0].max, kInf);
  EXPECT_EQ(back[0].curve.size(), 3u);
  EXPECT_EQ(retarget::format_adjustment(OutputAdjustment()), "");
  EXPECT_EQ(retarget::adjustment_lines(back, {"mouth_open"}),
            std::vector<std::string>{"mouth_open: " + text});
}

TEST(Adjustments, TheModelAppliesThemAfterItsOwnClamp) {
  retarget::Model m = linear_model();
  m.output_lower = Eigen::RowVectorXd::Constant(2, 0.0);
  m.output_upper = Eigen::RowVectorXd::Constant(2, 1.0);
  m.adjustments = retarget::bind_adjustments(
      retarget::parse_adjust_flag("mouth_open:gain=2,offset=0.1,max=1.5"), m.output_channels);
  Eigen::MatrixXd X(3, 2);
  X << 0.2, 0.3, 3.0, -1.0, -2.0, 0.5;
  const Eigen::MatrixXd F = m.apply(X);
  EXPECT_DOUBLE_EQ(F(0, 0), 0.5);  // 2 * 0.2 + 0.1
  EXPECT_DOUBLE_EQ(F(1, 0), 1.5);  // 3 clamped to 1 by the model, then 2.1 clamped to 1.5
  EXPECT_DOUBLE_EQ(F(2, 0), 0.1);  // -2 clamped to 0, then + 0.1
  EXPECT_EQ(F(0, 1), 0.3);         // smile: no adjustment
  EXPECT_EQ(F(1, 1), 0.0);
  EXPECT_EQ(F(2, 1), 0.5);
}

TEST(Adjustments, SavedInTheModelFileAndReadBack) {
  retarget::Model m = linear_model();
  m.adjustments = retarget::bind_adjustments(
      retarget::parse_adjust_flag("smile:gain=1.25,min=0,curve=0:0;0.5:0.75;1:1"),
      m.output_channels);
  const std::string text = retarget::model_to_json_text(m);
  EXPECT_NE(text.find("\"version\": 3"), std::string::npos);
  EXPECT_NE(text.find("\"adjustments\": {\n  \"smile\": {\n   \"curve\": [\n    [\n     0.0,"),
            std::string::npos)
      << text;
  const retarget::Model back = retarget::model_from_json_text(text, "m.json");
  ASSERT_EQ(back.adjustments.size(), 2u);
  EXPECT_TRUE(back.adjustments[0].is_identity());
  EXPECT_EQ(back.adjustments[1].gain, 1.25);
  EXPECT_EQ(back.adjustments[1].min, 0.0);
  EXPECT_EQ(back.adjustments[1].max, kInf);
  EXPECT_EQ(back.adjustments[1].curve.size(), 3u);
  EXPECT_EQ(retarget::model_to_json_text(back), text);
  Eigen::MatrixXd X(1, 2);
  X << 0.5, 0.4;
  EXPECT_DOUBLE_EQ(back.apply(X)(0, 1), 0.75);  // 1.25 * 0.4 = 0.5 -> 0.75
  // A model without adjustments is written as before: version 1, no key.
  const std::string plain = retarget::model_to_json_text(linear_model());
  EXPECT_NE(plain.find("\"version\": 1"), std::string::npos);
  EXPECT_EQ(plain.find("adjustments"), std::string::npos);
  EXPECT_TRUE(retarget::model_from_json_text(plain, "m.json").adjustments.empty());
}

TEST(Adjustments, BadAdjustmentsInAModelFileNameTheKey) {
  std::string text = retarget::model_to_json_text(linear_model());
  const std::string anchor = "\"bias\"";
  std::string bad = text;
  bad.insert(bad.find(anchor), "\"adjustments\": {\"smile\": {\"gain\": true}},\n ");
  EXPECT_EQ(error_of([&] { retarget::model_from_json_text(bad, "m.json"); }),
            "m.json: key 'adjustments.smile.gain': expected a number, found true");
  bad = text;
  bad.insert(bad.find(anchor), "\"adjustments\": {\"smiel\": {\"gain\": 2}},\n ");
  EXPECT_EQ(error_of([&] { retarget::model_from_json_text(bad, "m.json"); }),
            "m.json: key 'adjustments.smiel': unknown output 'smiel' (outputs: mouth_open, smile)");
}

TEST(JsonPlace, FindsTheValueAtAKeyPath) {
  const std::string text = "{\"a\": {\"b\": [10, 20,\n   30]},\n \"c\": 1}";
  EXPECT_EQ(retarget::json_place(text, {"a", "b", "2"}).line, 2);
  EXPECT_EQ(retarget::json_place(text, {"a", "b", "2"}).column, 4);
  EXPECT_EQ(retarget::json_place(text, {"a", "b", "1"}).column, 18);
  EXPECT_EQ(retarget::json_place(text, {"c"}).line, 3);
  EXPECT_EQ(retarget::json_place(text, {"c"}).column, 7);
  EXPECT_EQ(retarget::json_place(text, {"d"}).line, 0);
  EXPECT_EQ(retarget::json_place(text, {"a", "b", "3"}).line, 0);
  EXPECT_EQ(retarget::json_place("{bad", {"a"}).line, 0);
  EXPECT_EQ(retarget::json_byte_place("ab\ncd", 5).line, 2);
  EXPECT_EQ(retarget::json_byte_place("ab\ncd", 5).column, 2);
}
