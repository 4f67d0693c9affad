#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "retarget_sequence_test_util.h"
#include "sequence/anim.h"
#include "sequence/sequence_io.h"
#include "test_names.h"

namespace {

const retarget::AnimCurve& curve_named(const retarget::AnimFile& f, const std::string& attr) {
  for (const auto& c : f.curves)
    if (c.attribute == attr) return c;
  ADD_FAILURE() << "no curve " << attr;
  return f.curves.front();
}

std::vector<double> column(const retarget::Sequence& s, const std::string& name) {
  const int j = s.channel_index(name);
  EXPECT_GE(j, 0) << name;
  std::vector<double> v;
  for (int r = 0; r < s.num_frames(); ++r) v.push_back(s.values(r, j));
  return v;
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want, double tol,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], want[i], tol) << what << " frame " << i;
}

}  // namespace

TEST(Anim, TimeUnits) {
  bool frames = false;
  EXPECT_EQ(retarget::anim_time_unit_rate("game"), 15);
  EXPECT_EQ(retarget::anim_time_unit_rate("film"), 24);
  EXPECT_EQ(retarget::anim_time_unit_rate("pal"), 25);
  EXPECT_EQ(retarget::anim_time_unit_rate("ntsc"), 30);
  EXPECT_EQ(retarget::anim_time_unit_rate("show"), 48);
  EXPECT_EQ(retarget::anim_time_unit_rate("palf"), 50);
  EXPECT_EQ(retarget::anim_time_unit_rate("ntscf"), 60);
  EXPECT_EQ(retarget::anim_time_unit_rate("120fps"), 120);
  EXPECT_NEAR(retarget::anim_time_unit_rate("29.97fps"), 29.97, 1e-3);
  EXPECT_NEAR(retarget::anim_time_unit_rate("23.976fps"), 23.976, 1e-3);
  EXPECT_EQ(retarget::anim_time_unit_rate("sec", &frames), 1);
  EXPECT_FALSE(frames);
  EXPECT_EQ(retarget::anim_time_unit_rate("millisec"), 1000);
  EXPECT_EQ(retarget::anim_time_unit_rate("fortnight"), 0);
  EXPECT_EQ(retarget::anim_time_unit_rate("fps"), 0);
  EXPECT_EQ(retarget::anim_time_unit_for_fps(30), "ntsc");
  EXPECT_EQ(retarget::anim_time_unit_for_fps(24), "film");
  EXPECT_EQ(retarget::anim_time_unit_for_fps(60), "ntscf");
  EXPECT_EQ(retarget::anim_time_unit_for_fps(120), "120fps");
  EXPECT_EQ(retarget::anim_time_unit_for_fps(29.97), "29.97fps");
  EXPECT_EQ(retarget::anim_time_unit_for_fps(30.37), "");
}

// tangents.anim: each curve's expected samples are worked out by hand from Maya's rules (see the
// comments), at 24 fps, frames 0..8.
TEST(Anim, TangentRulesSampleAsMayaDoes) {
  const std::string path = seq_data("tangents.anim");
  const retarget::Sequence s = retarget::read_sequence(path);
  EXPECT_EQ(s.fps, 24);
  ASSERT_EQ(s.frames, (std::vector<int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(s.num_channels(), 8);  // node-only and static lines add none
  // step holds each key's value; stepnext jumps to the next key's value right after a key.
  expect_near_all(column(s, "step"), {1, 1, 1, 1, 3, 3, 3, 3, 5}, 0, "step");
  expect_near_all(column(s, "stepnext"), {1, 3, 3, 3, 3, 5, 5, 5, 5}, 0, "stepnext");
  // linear through a fractional breakdown key at 2.5, and linear post-infinity.
  expect_near_all(column(s, "linear"), {0, 2, 4, 6, 8, 10, 12, 14, 16}, 1e-12, "linear");
  // flat: 3s^2 - 2s^3 over the segment.
  std::vector<double> flat;
  for (int f = 0; f <= 8; ++f) {
    const double u = f / 8.0;
    flat.push_back(3 * u * u - 2 * u * u * u);
  }
  expect_near_all(column(s, "flat"), flat, 1e-12, "flat");
  // fixed at 45 degrees = slope 1 per frame at both ends: the straight line v = t.
  expect_near_all(column(s, "fixed"), {0, 1, 2, 3, 4, 5, 6, 7, 8}, 1e-12, "fixed");
  // weighted, weights 3 on a 3-frame segment: control points at 1/3, 2/3: smoothstep.
  expect_near_all(column(s, "weighted"), {0, 7.0 / 27, 20.0 / 27, 1, 1, 1, 1, 1, 1}, 1e-9,
                  "weighted");
  // spline: slopes 1 (end key), 0, 0; clamped keys within 0.05 of a neighbour are flat.
  //   f1 = 0.125*2*1 + 0.5*2 = 1.25; f3 = 1; f5 = 1; f7 = 2.01.
  const std::vector<double> spline = column(s, "spline");
  EXPECT_NEAR(spline[1], 1.25, 1e-12);
  EXPECT_NEAR(spline[3], 1.0, 1e-12);
  EXPECT_NEAR(spline[5], 1.0, 1e-12);
  EXPECT_NEAR(spline[7], 2.01, 1e-12);
  // auto/plateau: end keys flat; key 1 takes the spline slope 0.75 (under 3x either side);
  // the plateau key at 4 would overshoot the gentle side and goes flat, the one at 6 is an
  // extreme and is flat.
  const std::vector<double> au = column(s, "auto");
  EXPECT_NEAR(au[1], 0.5 - 0.125 * 2 * 0.75, 1e-12);
  EXPECT_NEAR(au[3], 0.5 * 1 + 0.125 * 2 * 0.75 + 0.5 * 3, 1e-12);
  EXPECT_NEAR(au[5], 3.05, 1e-12);
  EXPECT_NEAR(au[7], 1.55, 1e-12);
  const std::vector<double> keys = {0, 1, 3, 3.1, 0};
  for (int f = 0; f <= 8; f += 2) EXPECT_EQ(au[f], keys[f / 2]) << "frame " << f;
}

TEST(Anim, InfinityModes) {
  const retarget::AnimFile f =
      retarget::parse_anim(detail_read(seq_data("tangents.anim")), "tangents.anim");
  EXPECT_EQ(f.time_unit, "film");
  EXPECT_EQ(f.curves.size(), 8u);
  EXPECT_EQ(f.static_lines.size(), 2u);  // `anim grp` and the static visibility line
  const retarget::AnimCurve& lin = curve_named(f, "linear");
  EXPECT_NEAR(lin.evaluate(-1), -2, 1e-12);  // linear pre-infinity
  const retarget::AnimCurve& au = curve_named(f, "auto");
  EXPECT_NEAR(au.evaluate(9), au.evaluate(1), 1e-12);  // cycle
  EXPECT_NEAR(au.evaluate(18), au.evaluate(2), 1e-12);
  EXPECT_EQ(au.evaluate(-5), 0);  // constant pre-infinity
  EXPECT_TRUE(curve_named(f, "linear").keys[1].breakdown);
  EXPECT_TRUE(curve_named(f, "weighted").weighted);
}

TEST(Anim, CommentsAndLayoutDoNotMatter) {
  // Both comment styles, statements split across lines and several on one line.
  const std::string text =
      "# exported by hand\nanimVersion 1.1; timeUnit pal; // PAL\n"
      "anim a a n 0 1 0; animData { input time; # a comment\n output unitless;\n"
      "  keys { 0 1 linear linear 1 0 0; 2 3 linear\n linear 1 0 0; } }\n";
  const retarget::AnimFile f = retarget::parse_anim(text, "mem.anim");
  ASSERT_EQ(f.curves.size(), 1u);
  EXPECT_EQ(f.units_per_second, 25);
  EXPECT_EQ(f.curves[0].keys.size(), 2u);
  EXPECT_DOUBLE_EQ(f.curves[0].evaluate(1), 2);
}

TEST(Anim, WeightsShapeWeightedCurves) {
  auto make = [](double out_weight) {
    std::string text =
        "animVersion 1.1;\ntimeUnit film;\nanim a a n 0 1 0;\nanimData {\n  input time;\n"
        "  output unitless;\n  weighted 1;\n  keys {\n    0 0 fixed fixed 0 0 0 0 3 0 " +
        std::to_string(out_weight) + ";\n    3 1 fixed fixed 0 0 0 0 3 0 3;\n  }\n}\n";
    return retarget::parse_anim(text, "mem.anim").curves[0];
  };
  const retarget::AnimCurve even = make(3), heavy = make(9);
  EXPECT_NEAR(even.evaluate(1), 7.0 / 27, 1e-9);
  // A heavier out weight keeps the curve near the first key's value for longer.
  EXPECT_LT(heavy.evaluate(1), even.evaluate(1) - 0.01);
  EXPECT_NEAR(heavy.evaluate(3), 1, 1e-12);
  // Monotone in time even so.
  for (double t = 0; t < 3; t += 0.25)
    EXPECT_LE(heavy.evaluate(t), heavy.evaluate(t + 0.25) + 1e-12);
}

TEST(Anim, ReadsMayasExample) {
  const std::string path = shared_data("maya-anim/example.anim");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const retarget::AnimFile f = retarget::parse_anim(detail_read(path), path);
  EXPECT_EQ(f.time_unit, "ntscf");
  EXPECT_EQ(f.units_per_second, 60);
  int spline_step = 0, autos = 0;
  for (const auto& c : f.curves) {
    for (const auto& k : c.keys) {
      spline_step +=
          k.in == retarget::AnimTangent::kSpline && k.out == retarget::AnimTangent::kStep;
      autos += k.in == retarget::AnimTangent::kAuto;
    }
  }
  EXPECT_EQ(f.curves.size(), 20u);       // joint2 and joint5: visibility, translate, rotate, scale
  EXPECT_EQ(f.static_lines.size(), 3u);  // the node-only lines of joint1, joint3, joint4
  EXPECT_GT(spline_step, 0);
  EXPECT_GT(autos, 0);
  const retarget::Sequence s = retarget::read_sequence(path);
  EXPECT_EQ(s.fps, 60);
  EXPECT_EQ(s.frames.front(), 1);
  EXPECT_EQ(s.frames.back(), 4);
  // joint2.translateX: auto keys 1 -> 1.3784618 and 3 -> 2.4244321, both ends flat.
  const int j = s.channel_index("joint2.translateX");
  ASSERT_GE(j, 0);
  EXPECT_NEAR(s.values(0, j), 1.3784618, 1e-12);
  EXPECT_NEAR(s.values(1, j), 0.5 * (1.3784618 + 2.4244321), 1e-12);  // flat ends: midpoint
  EXPECT_NEAR(s.values(2, j), 2.4244321, 1e-12);
  EXPECT_NEAR(s.values(3, j), 2.4244321, 1e-12);  // constant post-infinity
  // joint2.visibility: stepped, 1 then 1.
  EXPECT_EQ(s.values(1, s.channel_index("joint2.visibility")), 1);
}

TEST(Anim, ReadsFrontWith216CurvesAnd8640Keys) {
  const std::string path = shared_data("maya-anim/Front.anim");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const retarget::AnimFile f = retarget::parse_anim(detail_read(path), path);
  EXPECT_EQ(f.curves.size(), 216u);
  EXPECT_EQ(f.num_keys(), 8640);
  int fixed = 0;
  for (const auto& c : f.curves) fixed += c.keys.front().in == retarget::AnimTangent::kFixed;
  EXPECT_EQ(fixed, 216);
  const retarget::Sequence s = retarget::read_sequence(path);
  EXPECT_EQ(s.num_channels(), 216);
  EXPECT_EQ(s.fps, 60);
  EXPECT_EQ(s.frames.front(), 1);  // first key at 1.00002
  EXPECT_EQ(s.frames.back(), 40);  // last at 40.00002
  EXPECT_EQ(s.num_frames(), 40);
  // Every channel at every frame is finite, and linear keys are met within their time jitter.
  EXPECT_TRUE(s.values.allFinite());
  for (const auto& c : f.curves) {
    const int j = s.channel_index(c.node + "." + c.attribute);
    ASSERT_GE(j, 0) << c.node << "." << c.attribute;
    for (const auto& k : c.keys) {
      const double fr = std::round(k.time);
      const int row = s.row_of_frame(static_cast<int64_t>(fr));
      if (row < 0) continue;
      const double tolerance =
          1e-3 * (1 + std::abs(k.value)) + 1e-3 * std::abs(c.evaluate(k.time + 1) - k.value);
      ASSERT_NEAR(s.values(row, j), k.value, tolerance)
          << c.node << "." << c.attribute << " @" << k.time;
    }
  }
}

TEST(Anim, RejectsTheConverterFileQuicklyWithAClearMessage) {
  const std::string path = shared_data("maya-anim/not-maya-malformed.anim");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const auto start = std::chrono::steady_clock::now();
  const CaughtError e = catch_input_error([&] { retarget::read_sequence(path); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(e.thrown);
  EXPECT_LT(seconds, 5.0);
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, 16);  // the first key line
  EXPECT_GT(e.column, 0);
  EXPECT_NE(e.message.find("has 7 fields, expected 11"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("inAngle inWeight outAngle outWeight"), std::string::npos) << e.message;
}

struct BadAnim {
  const char* file;
  int line;
  const char* says;
};
// ctest lists each case by this (not a dump of the struct's bytes).
void PrintTo(const BadAnim& c, std::ostream* os) { *os << c.file; }
class AnimBadInput : public ::testing::TestWithParam<BadAnim> {};

TEST_P(AnimBadInput, NamesFileLineAndWhat) {
  const std::string path = seq_data(GetParam().file);
  const CaughtError e = catch_input_error([&] { retarget::read_sequence(path); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, path);
  EXPECT_EQ(e.line, GetParam().line) << e.message;
  EXPECT_NE(e.message.find(GetParam().says), std::string::npos) << e.message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, AnimBadInput,
    ::testing::Values(BadAnim{"truncated.anim", 13, "file ends inside the keys of rig.jawOpen"},
                      BadAnim{"unknown_timeunit.anim", 2, "unknown timeUnit 'fortnight'"},
                      BadAnim{"fixed_missing_fields.anim", 11, "has 7 fields, expected 11"}),
    test_names::by<BadAnim>([](const BadAnim& c) { return c.file; }));

TEST(Anim, MoreBadInput) {
  auto err = [](const std::string& text) {
    return catch_input_error([&] { retarget::parse_anim(text, "m.anim"); });
  };
  CaughtError e = err("");
  EXPECT_TRUE(e.thrown);
  e = err("frame,a\n0,1\n");
  EXPECT_NE(e.message.find("not a Maya .anim"), std::string::npos) << e.message;
  const std::string head =
      "animVersion 1.1;\ntimeUnit film;\nanim a a n 0 1 0;\nanimData {\n  keys {\n";
  e = err(head + "    0 0 linear bogus 1 0 0;\n  }\n}\n");
  EXPECT_EQ(e.line, 6);
  EXPECT_NE(e.message.find("unknown out-tangent type 'bogus'"), std::string::npos) << e.message;
  e = err(head + "    1 0 linear linear 1 0 0;\n    1 2 linear linear 1 0 0;\n  }\n}\n");
  EXPECT_EQ(e.line, 7);
  EXPECT_NE(e.message.find("not after the previous key"), std::string::npos) << e.message;
  e = err(head + "    0 x linear linear 1 0 0;\n  }\n}\n");
  EXPECT_EQ(e.line, 6);
  EXPECT_EQ(e.column, 7);
  e = err(head + "    0 nan linear linear 1 0 0;\n  }\n}\n");
  EXPECT_NE(e.message.find("finite"), std::string::npos) << e.message;
  e = err(head + "    0 1 linear linear 1 0 0 5 1;\n  }\n}\n");
  EXPECT_NE(e.message.find("has 9 fields, expected 7"), std::string::npos) << e.message;
  e = err("animVersion 1.1;\nanim a a n 0 1 0;\nanimData {\n  input unitless;\n");
  EXPECT_NE(e.message.find("driven-key"), std::string::npos) << e.message;
  e = err("animVersion 1.1;\nanim a a n 0 1 0;\nanimData {\n  input time;\n");
  EXPECT_NE(e.message.find("truncated"), std::string::npos) << e.message;
  e = err("animVersion 1.1;\ntimeUnit ntsc");
  EXPECT_NE(e.message.find("lacks its ';'"), std::string::npos) << e.message;
  // Key times far apart are refused rather than sampled into billions of frames.
  const retarget::AnimFile far = retarget::parse_anim(
      head + "    0 0 linear linear 1 0 0;\n    1e12 1 linear linear 1 0 0;\n  }\n}\n", "m.anim");
  e = catch_input_error([&] { retarget::anim_to_sequence(far, "m.anim"); });
  ASSERT_TRUE(e.thrown);
  EXPECT_NE(e.message.find("key times span 1e+12 frames"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("a sequence may hold"), std::string::npos) << e.message;
}

TEST(Anim, WriterNamesTimeUnitAndRejectsBadNames) {
  retarget::Sequence s;
  s.channels = {"jawOpen", "other.translateX"};
  s.values.resize(2, 2);
  s.values << 0, 1, 0.5, 2;
  s.frames = {0, 1};
  s.valid = {1, 1};
  s.fps = 30;
  std::ostringstream out;
  retarget::write_anim(s, out, {}, "o.anim");
  EXPECT_NE(out.str().find("timeUnit ntsc;"), std::string::npos);
  EXPECT_NE(out.str().find("anim jawOpen jawOpen rig 0 1 0;"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("anim translateX translateX other 0 1 0;"), std::string::npos);
  const retarget::Sequence r =
      retarget::anim_to_sequence(retarget::parse_anim(out.str(), "o.anim"), "o.anim");
  EXPECT_EQ(r.channels, (std::vector<std::string>{"rig.jawOpen", "other.translateX"}));
  s.channels[0] = "jaw open";
  CaughtError e = catch_input_error([&] {
    std::ostringstream o;
    retarget::write_anim(s, o, {}, "o.anim");
  });
  EXPECT_NE(e.message.find("'jaw open'"), std::string::npos) << e.message;
  s.channels[0] = "jawOpen";
  s.fps = 30.37;
  e = catch_input_error([&] {
    std::ostringstream o;
    retarget::write_anim(s, o, {}, "o.anim");
  });
  EXPECT_NE(e.message.find("no Maya timeUnit"), std::string::npos) << e.message;
}

TEST(Anim, FrontRoundTripsThroughRigmapsWriter) {
  const std::string path = shared_data("maya-anim/Front.anim");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "would read " << path;
  const retarget::Sequence s = retarget::read_sequence(path);
  const std::string out = test_output("Front_rigmap.anim");
  retarget::write_sequence(s, out);
  const retarget::Sequence r = retarget::read_sequence(out);
  EXPECT_EQ(r.channels, s.channels);
  EXPECT_EQ(r.frames, s.frames);
  EXPECT_EQ(r.fps, s.fps);
  EXPECT_TRUE(r.values == s.values);
}
