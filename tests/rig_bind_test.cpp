// rig/bind.h: a track's channels bound to a rig's parameters by canonical name, one row of
// parameters per frame, undriven parameters at their defaults, and the report of what bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>

#include "base/error.h"
#include "rig/bind.h"
#include "rig/rig.h"
#include "sequence/sequence.h"

namespace {

// The built-in character with a non-zero default on `brows`, so that "at its default" and "0"
// are told apart.
rig::Rig character_with_brows_default(double value) {
  rig::Rig rig = rig::load_rig("builtin:character");
  for (rig::Control& control : rig.controls) {
    if (control.name == "brows") control.default_value = value;
  }
  rig.index();
  return rig;
}

retarget::Sequence track(const std::vector<std::string>& channels, int frames) {
  retarget::Sequence sequence;
  sequence.channels = channels;
  sequence.values.resize(frames, static_cast<Eigen::Index>(channels.size()));
  for (int r = 0; r < frames; ++r) {
    sequence.frames.push_back(r);
    for (size_t c = 0; c < channels.size(); ++c) {
      sequence.values(r, static_cast<Eigen::Index>(c)) = 0.1 * (r + 1) + 0.01 * c;
    }
  }
  return sequence;
}

TEST(RigBind, ChannelsDriveTheirParametersByCanonicalNameAndTheRestStayAtDefaults) {
  const rig::Rig rig = character_with_brows_default(0.25);
  // MouthOpen and SMILE name mouth_open and smile in another case and spelling; TongueOut and
  // HeadYaw name nothing on this rig.
  const retarget::Sequence take = track({"MouthOpen", "TongueOut", "SMILE", "HeadYaw"}, 4);
  const rig::BoundTrack bound = rig::bind_track(take, rig, "take.csv");
  const int mouth_open = rig.parameter_index("mouth_open");
  const int smile = rig.parameter_index("smile");
  const int brows = rig.parameter_index("brows");
  ASSERT_GE(mouth_open, 0);
  ASSERT_GE(smile, 0);
  ASSERT_GE(brows, 0);
  ASSERT_EQ(bound.parameters.rows(), 4);
  ASSERT_EQ(bound.parameters.cols(), static_cast<Eigen::Index>(rig.parameter_names().size()));
  const Eigen::VectorXd defaults = rig.default_parameters();
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(bound.parameters(r, mouth_open), take.values(r, 0));
    EXPECT_EQ(bound.parameters(r, smile), take.values(r, 2));
    EXPECT_EQ(bound.parameters(r, brows), 0.25);
    for (Eigen::Index p = 0; p < defaults.size(); ++p) {
      if (p != mouth_open && p != smile) {
        EXPECT_EQ(bound.parameters(r, p), defaults[p]) << p;
      }
    }
  }
  EXPECT_EQ(bound.num_bound(), 2);
  EXPECT_EQ(bound.unmatched_channels(), (std::vector<std::string>{"TongueOut", "HeadYaw"}));
  EXPECT_EQ(bound.undriven_parameters().size(), rig.parameter_names().size() - 2);
  EXPECT_NE(
      std::find(bound.undriven_parameters().begin(), bound.undriven_parameters().end(), "brows"),
      bound.undriven_parameters().end());
  EXPECT_EQ(bound.summary(rig), "drives 2 of " + std::to_string(rig.parameter_names().size()) +
                                    " parameters of builtin:character; channels that drive "
                                    "nothing: TongueOut HeadYaw");
}

TEST(RigBind, ATrackThatDrivesNothingIsBadInputNamingTheTrackAndTheRig) {
  const rig::Rig rig = rig::load_rig("builtin:character");
  const retarget::Sequence take = track({"TongueOut", "HeadYaw"}, 2);
  try {
    rig::bind_track(take, rig, "take.csv");
    FAIL() << "bound a track that names no parameter";
  } catch (const rigmap::InputError& e) {
    EXPECT_EQ(e.file(), "take.csv");
    const std::string message = e.what();
    EXPECT_NE(message.find("builtin:character"), std::string::npos) << message;
    EXPECT_NE(message.find("TongueOut"), std::string::npos) << message;
  }
}

TEST(RigBind, AnEmptyTrackBindsToNoRows) {
  const rig::Rig rig = rig::load_rig("builtin:character");
  const rig::BoundTrack bound = rig::bind_track(track({"smile"}, 0), rig, "empty.csv");
  EXPECT_EQ(bound.parameters.rows(), 0);
  EXPECT_EQ(bound.num_bound(), 1);
}

}  // namespace

TEST(ChannelRanges, EachChannelGetsItsParametersRange) {
  const rig::Rig rig = rig::load_rig("builtin:character");
  const rig::ChannelRanges r = rig::channel_ranges(rig, {"smile", "Mouth_Open", "not_a_control"});
  ASSERT_EQ(r.min.size(), 3u);
  EXPECT_EQ(r.bound, 2);
  EXPECT_EQ(r.min[0], -1.0);
  EXPECT_EQ(r.max[0], 1.0);
  EXPECT_EQ(r.min[1], 0.0);
  EXPECT_EQ(r.max[1], 1.0);
  // No parameter: no clamp.
  EXPECT_EQ(r.min[2], -std::numeric_limits<double>::max());
  EXPECT_EQ(r.max[2], std::numeric_limits<double>::max());
}
