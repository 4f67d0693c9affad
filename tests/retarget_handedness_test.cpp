// A source's handedness (sequence/handedness.h): --mirror trades every left/right pair by
// canonical name and negates yaw and roll; --swap A,B trades two channels; read_sequence applies
// both after the scale; bad swaps name the file and the channel.
#include <gtest/gtest.h>

#include <string>

#include "retarget_sequence_test_util.h"
#include "sequence/handedness.h"
#include "sequence/sequence_io.h"

namespace {

// One frame; channel j holds j + 1 (so every trade and sign is visible).
retarget::Sequence take(const std::vector<std::string>& channels) {
  retarget::Sequence s;
  s.channels = channels;
  s.values.resize(2, static_cast<int>(channels.size()));
  for (int j = 0; j < s.num_channels(); ++j) {
    s.values(0, j) = j + 1;
    s.values(1, j) = 10 * (j + 1);
  }
  s.frames = {0, 1};
  return s;
}

double at(const retarget::Sequence& s, const std::string& name, int row = 0) {
  const int j = s.channel_index(name);
  EXPECT_GE(j, 0) << name;
  return j < 0 ? 0.0 : s.values(row, j);
}

TEST(Handedness, MirrorTradesSidedPairsAndNegatesYawAndRoll) {
  retarget::Sequence s =
      take({"EyeBlinkLeft", "EyeBlinkRight", "JawOpen", "MouthLeft", "MouthRight", "JawLeft",
            "JawRight", "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch",
            "RightEyeYaw", "RightEyePitch", "CheekSquintLeft", "browDown_L", "browDown_R"});
  retarget::apply_handedness(s, true, {}, "take.csv");
  EXPECT_EQ(at(s, "EyeBlinkLeft"), 2);
  EXPECT_EQ(at(s, "EyeBlinkRight"), 1);
  EXPECT_EQ(at(s, "EyeBlinkRight", 1), 10);
  EXPECT_EQ(at(s, "JawOpen"), 3);  // no side: as it was
  EXPECT_EQ(at(s, "MouthLeft"), 5);
  EXPECT_EQ(at(s, "MouthRight"), 4);
  EXPECT_EQ(at(s, "JawLeft"), 7);
  EXPECT_EQ(at(s, "JawRight"), 6);
  EXPECT_EQ(at(s, "HeadYaw"), -8);
  EXPECT_EQ(at(s, "HeadPitch"), 9);  // about the horizontal axis: unchanged
  EXPECT_EQ(at(s, "HeadRoll"), -10);
  EXPECT_EQ(at(s, "LeftEyeYaw"), -13);  // the right eye's, negated
  EXPECT_EQ(at(s, "RightEyeYaw"), -11);
  EXPECT_EQ(at(s, "LeftEyePitch"), 14);
  EXPECT_EQ(at(s, "RightEyePitch"), 12);
  EXPECT_EQ(at(s, "CheekSquintLeft"), 15);  // no right side in this source: left alone
  EXPECT_EQ(at(s, "browDown_L"), 17);       // ICT / Maya spelling pairs too
  EXPECT_EQ(at(s, "browDown_R"), 16);
  ASSERT_FALSE(s.notes.empty());
  const std::string& note = s.notes.back();
  EXPECT_EQ(note.rfind("mirror: traded 6 left/right pairs", 0), 0u) << note;
  EXPECT_NE(note.find("negated HeadYaw, HeadRoll, LeftEyeYaw, RightEyeYaw"), std::string::npos)
      << note;
  EXPECT_NE(note.find("no other side for CheekSquintLeft"), std::string::npos) << note;
  // Mirroring twice gives the take back.
  retarget::apply_handedness(s, true, {}, "take.csv");
  const retarget::Sequence original = take(s.channels);
  EXPECT_TRUE(s.values.isApprox(original.values)) << s.values;
}

TEST(Handedness, SwapsTradeTwoChannelsAfterTheMirror) {
  retarget::Sequence s = take({"MouthLeft", "MouthRight", "JawOpen"});
  retarget::apply_handedness(s, false, {{"mouthLeft", "MouthRight"}}, "take.csv");  // canonical
  EXPECT_EQ(at(s, "MouthLeft"), 2);
  EXPECT_EQ(at(s, "MouthRight"), 1);
  EXPECT_EQ(s.notes.back(), "swap: MouthLeft <-> MouthRight");
  // Mirror then the swap: the two trades cancel for this pair.
  retarget::Sequence t = take({"MouthLeft", "MouthRight", "JawOpen"});
  retarget::apply_handedness(t, true, {{"MouthLeft", "MouthRight"}}, "take.csv");
  EXPECT_EQ(at(t, "MouthLeft"), 1);
  EXPECT_EQ(at(t, "MouthRight"), 2);
}

TEST(Handedness, BadSwapsNameTheFileAndTheChannel) {
  retarget::Sequence s = take({"MouthLeft", "MouthRight"});
  const CaughtError missing = catch_input_error([&] {
    retarget::apply_handedness(s, false, {{"MouthLeft", "MouthSide"}}, "take.csv");
  });
  ASSERT_TRUE(missing.thrown);
  EXPECT_EQ(missing.file, "take.csv");
  EXPECT_NE(missing.message.find("no channel MouthSide"), std::string::npos) << missing.message;
  EXPECT_NE(missing.message.find("MouthLeft, MouthRight"), std::string::npos) << missing.message;
  const CaughtError same = catch_input_error([&] {
    retarget::apply_handedness(s, false, {{"MouthLeft", "mouthLeft"}}, "take.csv");
  });
  ASSERT_TRUE(same.thrown);
  EXPECT_NE(same.message.find("the same channel"), std::string::npos) << same.message;
  for (const char* text : {"MouthLeft", "MouthLeft,", ",MouthRight", "A,B,C", "A,A"}) {
    const CaughtError bad =
        catch_input_error([&] { retarget::parse_channel_swap(text, "--swap"); });
    EXPECT_TRUE(bad.thrown) << text;
    EXPECT_EQ(bad.file, "--swap") << text;
  }
  EXPECT_EQ(retarget::parse_channel_swap("MouthLeft,MouthRight", "--swap"),
            retarget::ChannelSwap("MouthLeft", "MouthRight"));
}

TEST(Handedness, ReadSequenceMirrorsAfterTheScale) {
  const std::string path = test_output("handedness_take.csv");
  write_text(path,
             "frame,EyeBlinkLeft,EyeBlinkRight,HeadYaw\n"
             "0,80,20,0.25\n"
             "1,40,60,-0.5\n");
  retarget::ReadOptions options;
  options.scale = retarget::kAutoScale;  // 0-100 -> x0.01 (not the head angle)
  options.mirror = true;
  const retarget::Sequence s = retarget::read_sequence(path, options);
  EXPECT_DOUBLE_EQ(at(s, "EyeBlinkLeft"), 0.2);
  EXPECT_DOUBLE_EQ(at(s, "EyeBlinkRight"), 0.8);
  EXPECT_DOUBLE_EQ(at(s, "HeadYaw", 1), 0.5);
  // Without either, the take as written (scaled).
  options.mirror = false;
  EXPECT_DOUBLE_EQ(at(retarget::read_sequence(path, options), "EyeBlinkLeft"), 0.8);
  // A swap naming no channel of the file is refused naming the file.
  options.swap = {{"EyeBlinkLeft", "EyeWideLeft"}};
  const CaughtError e = catch_input_error([&] { retarget::read_sequence(path, options); });
  ASSERT_TRUE(e.thrown);
  EXPECT_EQ(e.file, path);
}

}  // namespace
