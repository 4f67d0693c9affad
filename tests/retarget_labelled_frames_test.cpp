// The one validation of labelled frames (retarget/labelled_frames.h): each rule refuses its case
// with the examples file and the example named.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "retarget/labelled_frames.h"
#include "sequence/error.h"

namespace {

// Frames 10..19, frame 14 lost by the tracker.
retarget::Sequence source() {
  retarget::Sequence s;
  s.channels = {"x"};
  s.values = Eigen::MatrixXd::Zero(10, 1);
  for (int i = 0; i < 10; ++i) {
    s.frames.push_back(10 + i);
    s.values(i, 0) = i;
  }
  s.valid.assign(10, 1);
  s.valid[4] = 0;
  return s;
}

retarget::Sequence examples(const std::vector<int64_t>& frames) {
  retarget::Sequence e;
  e.channels = {"p"};
  e.frames = frames;
  e.values = Eigen::MatrixXd::Constant(static_cast<long>(frames.size()), 1, 0.5);
  return e;
}

std::string refusal(const retarget::Sequence& ex, size_t min_labels = 2) {
  try {
    retarget::labelled_rows(source(), ex, "ex.csv", "take.csv", min_labels);
  } catch (const retarget::InputError& e) {
    EXPECT_EQ(e.file(), "ex.csv");
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(LabelledFrames, GivesTheSourceRowOfEachExampleInTheirOrder) {
  const std::vector<int> rows =
      retarget::labelled_rows(source(), examples({19, 10, 12}), "ex.csv", "take.csv");
  EXPECT_EQ(rows, (std::vector<int>{9, 0, 2}));
}

TEST(LabelledFrames, RefusesAFrameLabelledTwice) {
  EXPECT_NE(refusal(examples({10, 12, 10})).find("example 3 (frame 10): found the frame twice"),
            std::string::npos);
}

TEST(LabelledFrames, RefusesAnExampleMarkedInvalid) {
  retarget::Sequence ex = examples({10, 12});
  ex.valid = {1, 0};
  EXPECT_NE(refusal(ex).find("example 2 (frame 12): marked invalid"), std::string::npos);
}

TEST(LabelledFrames, RefusesNaNAndInfinity) {
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    retarget::Sequence ex = examples({10, 12});
    ex.values(0, 0) = bad;
    EXPECT_NE(refusal(ex).find("example 1 (frame 10): found NaN or infinity"), std::string::npos);
  }
}

TEST(LabelledFrames, RefusesAFrameTheSourceDoesNotHave) {
  const std::string m = refusal(examples({10, 25}));
  EXPECT_NE(m.find("example 2 (frame 25): not a frame of take.csv, expected a frame in 10..19"),
            std::string::npos)
      << m;
}

TEST(LabelledFrames, RefusesAFrameWhereTheSourceLostTracking) {
  EXPECT_NE(refusal(examples({10, 14})).find("example 2 (frame 14): tracking is lost"),
            std::string::npos);
}

TEST(LabelledFrames, RefusesTooFewLabels) {
  EXPECT_NE(refusal(examples({10})).find("found 1 labelled frame(s), expected at least 2"),
            std::string::npos);
  EXPECT_NE(refusal(examples({10, 11}), 3).find("expected at least 3"), std::string::npos);
  // Extending an empty set of posed frames needs none.
  EXPECT_EQ(refusal(examples({}), 0), "(accepted)");
}

TEST(LabelledFrames, RefusesExamplesWithoutParameterColumns) {
  retarget::Sequence ex = examples({10, 12});
  ex.channels.clear();
  ex.values.resize(2, 0);
  EXPECT_NE(refusal(ex).find("found no rig parameter columns"), std::string::npos);
}
