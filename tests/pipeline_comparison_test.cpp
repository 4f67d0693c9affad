// pipeline::build_comparison without drawing: the panels, the options and the rows a spec makes,
// and the bad input it refuses (naming the option as the front door calls it).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "pipeline/comparison.h"
#include "pipeline/global.h"
#include "rig/rig.h"

namespace {

std::shared_ptr<const rig::Rig> character() {
  static const auto rig = std::make_shared<const rig::Rig>(rig::load_rig("builtin:character"));
  return rig;
}

// A 10-frame track of the character opening its mouth by `scale`.
retarget::Sequence track(double scale, int64_t first = 0) {
  retarget::Sequence s;
  s.channels = {"mouth_open", "smile"};
  s.values.resize(10, 2);
  for (int i = 0; i < 10; ++i) {
    s.values(i, 0) = scale * i / 9.0;
    s.values(i, 1) = 0.5;
    s.frames.push_back(first + i);
  }
  s.valid.assign(10, 1);
  return s;
}

pipeline::ComparisonSpec two_methods() {
  pipeline::ComparisonSpec spec;
  spec.panels = {{"a", character(), track(1.0), "a.csv"}, {"b", character(), track(0.5), "b.csv"}};
  spec.look.width = 32;
  spec.look.height = 24;
  return spec;
}

std::string message_of(const pipeline::ComparisonSpec& spec) {
  try {
    pipeline::build_comparison(spec);
  } catch (const pipeline::UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Comparison, ATruthAddsItsPanelAndARowOfErrorViews) {
  pipeline::ComparisonSpec spec = two_methods();
  spec.source = pipeline::ComparisonSpec::Source::performance;
  spec.source_performance = {"", character(), track(1.0), "take.csv"};
  spec.selection.first = 2;
  spec.selection.last = 7;
  spec.selection.every = 2;
  spec.plot = {"mouth_open"};
  const pipeline::Comparison plain = pipeline::build_comparison(spec);
  ASSERT_EQ(plain.panels.size(), 3u);
  EXPECT_EQ(plain.panels[0].caption, "source: " + character()->name);
  EXPECT_EQ(plain.rows, (std::vector<int>{2, 4, 6}));
  EXPECT_EQ(plain.options.panel_width, 32);
  ASSERT_EQ(plain.options.curves.names.size(), 1u);
  EXPECT_TRUE(plain.options.curves_over_run);
  EXPECT_FALSE(plain.panels[1].guesses);

  spec.truth = pipeline::PosedTrack{"truth", nullptr, track(0.8), "truth.csv"};
  spec.error_max_mm = 3.0;
  const pipeline::Comparison with_truth = pipeline::build_comparison(spec);
  // source, truth, a, b; blank, blank, error: a, error: b.
  ASSERT_EQ(with_truth.panels.size(), 8u);
  EXPECT_EQ(with_truth.panels[1].caption, "truth");
  EXPECT_EQ(with_truth.panels[1].rig, character().get()) << "the first panel's rig";
  EXPECT_EQ(with_truth.panels[6].caption, "error: a");
  EXPECT_EQ(with_truth.panels[7].error_of, 3);
  EXPECT_EQ(with_truth.options.columns, 4);
  EXPECT_EQ(with_truth.options.error.max_mm, 3.0);
}

TEST(Comparison, AJobsStripHasEveryMethodsCurvesOverTheWholeClip) {
  pipeline::ComparisonSpec spec = two_methods();
  spec.plot = {"mouth_open", "smile"};
  spec.plot_each_panel = true;
  spec.strip_over_timeline = true;
  spec.extrapolation = std::vector<double>(10, 0.5);
  spec.extrapolation[9] = 2.0;
  spec.labelled = {0, 3};
  const pipeline::Comparison clip = pipeline::build_comparison(spec);
  EXPECT_EQ(clip.options.curves.names, (std::vector<std::string>{"mouth_open (a)", "smile (a)",
                                                                 "mouth_open (b)", "smile (b)"}));
  EXPECT_FALSE(clip.options.curves_over_run);
  EXPECT_EQ(clip.options.extrapolation.size(), 10u);
  EXPECT_TRUE(clip.panels[0].guesses && clip.panels[1].guesses);
}

TEST(Comparison, TheReviewOptionsNameTheMethodsAndTheShot) {
  pipeline::ComparisonSpec spec = two_methods();
  spec.review.burnins = true;
  spec.review.date = "2026-01-02";
  spec.subject.shot = "out";
  const pipeline::Comparison clip = pipeline::build_comparison(spec);
  EXPECT_EQ(clip.options.burnins.fields.at("methods"), "a, b");
  EXPECT_EQ(clip.options.burnins.fields.at("shot"), "out");
  EXPECT_EQ(clip.options.burnins.fields.at("date"), "2026-01-02");
  EXPECT_TRUE(clip.options.slate.fields.empty()) << "no slate asked for";
  spec.review.shot = "sh010";
  EXPECT_EQ(pipeline::build_comparison(spec).options.burnins.fields.at("shot"), "sh010");
}

TEST(Comparison, BadInputNamesTheOption) {
  pipeline::ComparisonSpec spec = two_methods();
  spec.panels[1].track = track(0.5, 1);
  EXPECT_NE(message_of(spec).find("--panel b: b.csv has other frames than a.csv"),
            std::string::npos)
      << message_of(spec);
  spec = two_methods();
  spec.examples = track(1.0);
  spec.examples_name = "ex.csv";
  spec.names.examples = "examples";
  spec.names.source = "source";
  EXPECT_NE(message_of(spec).find("examples needs source to be a track"), std::string::npos);
  spec = two_methods();
  spec.truth = pipeline::PosedTrack{"truth", nullptr, track(1.0), "truth.csv"};
  spec.error_max_mm = -1;
  spec.names.error_max = "render.error_max_mm";
  EXPECT_NE(message_of(spec).find("render.error_max_mm: expected >= 0"), std::string::npos);
  spec = two_methods();
  spec.selection.first = 100;
  EXPECT_NE(message_of(spec).find("selects no frame"), std::string::npos);
  spec = two_methods();
  spec.look.width = 1;
  EXPECT_NE(message_of(spec).find("size 1x24"), std::string::npos);
  spec = two_methods();
  spec.panels[0].rig = nullptr;
  EXPECT_NE(message_of(spec).find("has no rig"), std::string::npos);
}
